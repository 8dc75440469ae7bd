"""Comment 2 (geometric interpretation of M_l).

    Since rank(M_l) ≤ 1, each row of M_l represents the same (homogeneous) coordinates in ℝ⁴. Normalised to
    [v_1, v_2, v_3, 1]ᵀ, v = [v_1, v_2, v_3, 0]ᵀ is exactly the direction of L and 1/‖v‖ is exactly the
    distance of L to the reference camera centre o_1.

Main results, each a claim of `STATEMENT`, for the line through [X, W] with direction V and the coimages
l_1 = σ(X × V) (σ ≠ 0: a coimage is defined up to scale), l_i = (R_i X + W T_i) × R_i V:
- ``comment-2/direction``: row_i(M_l) = c_i·[σ W Vᵀ, 1] with c_i = l_iᵀT_i (a polynomial identity), so every
  normalisable row gives v = σW·V, parallel to the direction V of L;
- ``comment-2/distance-scale``: 1/‖v‖ = d(o_1, L)/‖l_1‖ exactly (c_i²‖l_1‖²W²‖V‖² = ‖r_i‖²‖X × V‖², r_i the
  first three entries of row i);
- ``comment-2/distance``: false as stated: 1/‖v‖ scales with the arbitrary scale of the coimage l_1, the
  distance does not; the sentence holds exactly when ‖l_1‖ = 1 (an exact witness each way).
"""

from __future__ import annotations

import random
from typing import Any

import flint

from mvrank.linalg import Matrix, cross, dot
from mvrank.matrix import m_l
from mvrank.proofs import configurations as cf
from mvrank.proofs.claims import Claim, Size, Statement
from mvrank.proofs.kernel import Product, Step, Witness, evaluate
from mvrank.proofs.lemma_2 import all_views
from mvrank.proofs.searches import vanish_search

QUOTE = ("Since rank(M_l) ≤ 1, each row of M_l represents the same (homogeneous) coordinates in R⁴. If we normalize "
         "them to be [v1, v2, v3, 1]ᵀ ∈ R⁴, the vector v = [v1, v2, v3, 0]ᵀ ∈ R⁴ is exactly the direction of the "
         "line L and 1/‖v‖ is exactly the distance of the line to the camera center of the reference camera frame.")
QUOTE_DIRECTION = ("each row of M_l represents the same (homogeneous) coordinates in R⁴. If we normalize them to be "
                   "[v1, v2, v3, 1]ᵀ ∈ R⁴, the vector v = [v1, v2, v3, 0]ᵀ ∈ R⁴ is exactly the direction of the "
                   "line L")
QUOTE_DISTANCE = ("and 1/‖v‖ is exactly the distance of the line to the camera center of the reference camera "
                  "frame")


def scaled_config(m: int) -> tuple[cf.LineConfig, list[list[Any]], Matrix, Any]:
    """The line configuration with the coimage l_1 = σ(X × V) (σ a ring variable ``sigma``), its coimages,
    M_l (the one M) and σ."""
    c = cf.line_config(m, extra=["sigma"])
    sigma = c.ring("sigma")
    l = [[sigma * e for e in c.coimages[0]]] + c.coimages[1:]
    return c, l, m_l(l, c.motions), sigma


# --- comment-2/direction ---------------------------------------------------------------------------------------


def direction_rows(c: cf.LineConfig, l: list[list[Any]], sigma: Any, with_scale: bool = True) -> Matrix:
    """The paper's reading, row i = c_i·[s V, 1] with c_i = l_iᵀT_i and s = σW (with `with_scale`) or s = 1
    (v = V exactly, the false variant)."""
    s = sigma * c.W if with_scale else c.ring.const(1)
    rows = []
    for li, cam in zip(l[1:], c.motions, strict=True):
        ci = dot(li, cam.T)
        rows.append([ci * s * v for v in c.V] + [ci])
    return rows


def direction_steps(m: int, with_scale: bool = True) -> list[Step]:
    c, l, Ml, sigma = scaled_config(m)
    what = "σW·V" if with_scale else "V"
    return [Product(f"m = {m}: row_i(M_l) = l_iᵀT_i·[{what}, 1] for i = 2 … {m} ((R_iᵀl_i) × l_1 = "
                    "σ[(l_iᵀR_iV)X − (l_iᵀR_iX)V] = σW(l_iᵀT_i)V, since l_iᵀR_iV = 0 and l_iᵀR_iX = −W l_iᵀT_i)",
                    Ml, None, direction_rows(c, l, sigma, with_scale), c.ring)]


def direction(with_scale: bool = True) -> Claim:
    def search(size: Size) -> list[Step]:
        def build(m: int):
            c, l, Ml, sigma = scaled_config(m)
            want = direction_rows(c, l, sigma, with_scale)
            return c.ring, {f"row {i + 2}, entry {k + 1}": Ml[i][k] - want[i][k] for i in range(m - 1)
                            for k in range(3)}

        return [vanish_search("random exact lines, cameras and coimage scales: row_i(M_l) − c_i[" +
                              ("σW·V" if with_scale else "V") + ", 1] = 0", build,
                              list(range(2, size.views("lines") + 1)), size.trials, size.seed)]

    v = "σW·V" if with_scale else "V"
    return Claim(
        "comment-2/direction", f"rows of M_l are l_iᵀT_i·[{v}, 1]: v is the direction of L", QUOTE_DIRECTION,
        f"For every m ≥ 2, the line through [X, W] with direction V, coimages l_1 = σ(X × V) (σ ≠ 0 the arbitrary "
        f"scale of the coimage) and l_i = (R_i X + W T_i) × R_i V: row_i(M_l) = (l_iᵀT_i)·[{v}, 1] identically. "
        f"So the rows are proportional, and each row with l_iᵀT_i ≠ 0 normalises to [{v}, 1]: v = [{v}, 0] is "
        "parallel to the direction of L when W ≠ 0.",
        ("field ℝ", "corresponding coimages of one line (eq. 9), any scale of l_1", "any cameras"),
        proof=lambda size: [s for m in range(2, size.views("lines") + 1) for s in direction_steps(m, with_scale)]
        + [all_views(size)],
        refute=search,
        note="The normalisation needs some l_iᵀT_i ≠ 0 (false when every centre lies on the plane of o_1 and L, "
             "Corollary 4) and W ≠ 0: for a line at infinity (W = 0, Remark 1) the rows are [0, 0, 0, l_iᵀT_i] and "
             "v = 0. 'Exactly the direction' holds as a direction (up to scale): the vector is v = σW·V, whose "
             "length depends on the scale σ of l_1 (see comment-2/distance). The row is proportional to [W·V, 1] "
             "(to [V, 1/W]), not to [V, W].")


# --- comment-2/distance-scale and comment-2/distance -----------------------------------------------------------


def distance_polys(c: cf.LineConfig, l: list[list[Any]], Ml: Matrix, view: int) -> dict[str, Any]:
    """For row i = `view`: r_i (first three entries), c_i, d² = ‖X × V‖²/(W²‖V‖²) and 1/‖v‖² = c_i²/‖r_i‖²
    as numerator/denominator polynomials."""
    row = Ml[view - 2]
    r, ci = row[:3], row[3]
    xv = cross(c.X, c.V)
    return {"r2": dot(r, r), "c2": ci * ci, "d2_num": dot(xv, xv), "d2_den": c.W * c.W * dot(c.V, c.V),
            "l1": dot(l[0], l[0]), "c": ci}


def scale_steps(m: int, normalised: bool = True) -> list[Step]:
    c, l, Ml, _ = scaled_config(m)
    lhs, rhs = [], []
    for i in range(2, m + 1):
        p = distance_polys(c, l, Ml, i)
        lhs.append(p["c2"] * (p["l1"] if normalised else 1) * p["d2_den"])
        rhs.append(p["r2"] * p["d2_num"])
    return [Product(f"m = {m}: c_i²·" + ("‖l_1‖²·" if normalised else "") + "W²‖V‖² = ‖r_i‖²·‖X × V‖² for "
                    f"i = 2 … {m}, i.e. 1/‖v‖² = d(o_1, L)²" + ("/‖l_1‖²" if normalised else "")
                    + " with d² = ‖X × V‖²/(W²‖V‖²)", [lhs], None, [rhs], c.ring)]


def distance_scale(normalised: bool = True) -> Claim:
    return Claim(
        "comment-2/distance-scale", "1/‖v‖ = d(o_1, L)/‖l_1‖" if normalised else "1/‖v‖ = d(o_1, L)", QUOTE_DISTANCE,
        "For every m ≥ 2, the line through [X, W] (W ≠ 0) with direction V, coimages l_1 = σ(X × V), "
        "l_i = (R_i X + W T_i) × R_i V, and each row i of M_l = [r_i, c_i] with c_i ≠ 0: "
        "1/‖v‖² = c_i²/‖r_i‖² equals d(o_1, L)²" + ("/‖l_1‖²" if normalised else "")
        + ", d(o_1, L)² = ‖X × V‖²/(W²‖V‖²) (a polynomial identity after clearing denominators).",
        ("field ℝ", "W ≠ 0 (a finite line) and V ≠ 0", "c_i = l_iᵀT_i ≠ 0 (the row normalises)",
         "any scale σ ≠ 0 of l_1", "any cameras"),
        proof=lambda size: [s for m in range(2, size.views("lines") + 1) for s in scale_steps(m, normalised)],
        note="The exact form of Comment 2's distance: 1/‖v‖ = d(o_1, L)/‖l_1‖, so the paper's sentence holds "
             "exactly for unit coimages ‖l_1‖ = 1 (and v = σW·V has ‖v‖ = ‖l_1‖/d). Also ‖v‖·d = ‖l_1‖ "
             "identically: the product is the scale of the coimage, not 1.")


LINE_REFUTE = {"X_1": 1, "X_2": 2, "X_3": 0, "W": 1, "V_1": 0, "V_2": 0, "V_3": 1, "sigma": 1}
# l_1 = X × V = (2, −1, 0): ‖l_1‖² = 5, d² = 5, so 1/‖v‖² = d²/‖l_1‖² = 1 ≠ 5.
LINE_UNIT = {"X_1": flint.fmpq(-8, 5), "X_2": flint.fmpq(6, 5), "X_3": 0, "W": 1, "V_1": 0, "V_2": 0, "V_3": 1,
             "sigma": flint.fmpq(1, 2)}
# l_1 = (1/2)(6/5, 8/5, 0) = (3/5, 4/5, 0): a unit coimage; d = 2, and 1/‖v‖² = 4 = d².


def distance_witness(line: dict[str, Any], seed: int, refutes: bool, m: int = 3) -> Witness:
    c, l, Ml, _ = scaled_config(m)
    point = cf.random_point(c.ring, random.Random(f"comment-2/distance:{seed}"), fixed=line)
    p = distance_polys(c, l, Ml, 2)
    at = {k: evaluate([[v]], c.ring, point)[0][0] for k, v in p.items()}
    inv_v2, d2 = at["c2"] / at["r2"], at["d2_num"] / at["d2_den"]
    gap = p["c2"] * p["d2_den"] - p["r2"] * p["d2_num"]  # ∝ 1/‖v‖² − d²
    text = (f"m = {m}, rotations and translations at a rational point, the line through {_vec(line, 'X')} with "
            f"direction {_vec(line, 'V')}, coimage l_1 = {line['sigma']}·(X × V) with ‖l_1‖² = {at['l1']}: "
            f"rank M_l = 1, row 2 normalises (c_2 = {at['c']}), 1/‖v‖² = {inv_v2} and d(o_1, L)² = {d2}")
    checks = [("c_2 = l_2ᵀT_2 (the row normalises)", p["c"]), ("W", c.W)]
    if refutes:
        return Witness(text + ": they differ, so 1/‖v‖ is not the distance", c.ring, point,
                       ranks=[("M_l", Ml, 1)], nonzero=checks + [("c_2²W²‖V‖² − ‖r_2‖²‖X × V‖² (∝ 1/‖v‖² − d²)", gap)],
                       refutes=True)
    return Witness(text + ": equal, as the sentence says, at this unit coimage", c.ring, point,
                   ranks=[("M_l", Ml, 1)], nonzero=checks,
                   zero=[("c_2²W²‖V‖² − ‖r_2‖²‖X × V‖² (∝ 1/‖v‖² − d²)", gap), ("‖l_1‖² − 1", p["l1"] - 1)])


def _vec(point: dict[str, Any], base: str) -> str:
    return "(" + ", ".join(str(flint.fmpq(point[f"{base}_{k}"])) for k in (1, 2, 3)) + ")"


def distance() -> Claim:
    return Claim(
        "comment-2/distance", "1/‖v‖ is the distance of L to o_1", QUOTE_DISTANCE,
        "For the coimages of a line (l_1 any nonzero coimage, as everywhere in the paper) and v from a row of "
        "M_l normalised to [v, 1]: 1/‖v‖ = d(o_1, L). Decided on exact rationals by comparing squares "
        "(1/‖v‖² = c_i²/‖r_i‖² and d² = ‖X × V‖²/(W²‖V‖²), both rational).",
        ("field ℝ", "coimages of one line, l_1 of any nonzero scale", "a row with l_iᵀT_i ≠ 0", "W ≠ 0"),
        refute=lambda size: [distance_witness(LINE_REFUTE, size.seed, refutes=True)],
        evidence=lambda size: [distance_witness(LINE_UNIT, size.seed, refutes=False)],
        note="False as stated: scaling the coimage l_1 by s scales the first three entries of every row of M_l "
             "by s and not the last, so v scales by s while the distance does not. The exact relation is "
             "1/‖v‖ = d(o_1, L)/‖l_1‖ (comment-2/distance-scale): the sentence is true exactly when the coimage "
             "l_1 is a unit vector, a normalisation the paper does not state (Ma et al. 2001 may assume it).")


STATEMENT = Statement("comment-2", "Geometric interpretation of M_l", QUOTE,
                      (direction(), distance_scale(), distance()), where="Section 3.2, Comment 2")
