"""Section 5.1 (case 2 of Theorem 1: 0 ≤ rank(M) ≤ 1), eqs. (54), (55), Figs. 7 and 8.

    (a) rank(M) = 1: the generic case;      (b) rank(M) = 0: the degenerate configurations.

Main results, each a claim of `STATEMENT`:
- ``section-5.1/generic``: generic corresponding features of every case-(52) kind have rank 1 (verified);
- ``section-5.1/rank-zero-points``: rank M_p = 0 iff the point lies on the line through all the centres
  (``corollary-2/rank-zero-line``);
- ``section-5.1/rank-zero-lines``: rank M_l = 0 iff the line and all the centres lie in one plane
  (``corollary-4/rank-zero-plane``);
- ``section-5.1/eq55``: the point-line-line-line-point-point matrix (55) and its degenerate configuration of Fig. 8
  (verified on exact scenes);
- ``section-5.1/m-pl-unique-line``: false as stated — with one point feature, rank M_pl = 1 does not determine a
  line L for m ≥ 4: coimages of three different lines through p give rank 1 while their planes meet in a point.
"""

from __future__ import annotations

import random
from typing import Any

from mvrank.linalg import Vector, cross, dot, matvec
from mvrank.matrix import Pattern, m_pl, n_l
from mvrank.numeric.scenes import camera, generate, reference, vector
from mvrank.proofs import theorem_1 as t1
from mvrank.proofs.claims import Claim, Size, Statement
from mvrank.proofs.kernel import Ring, Step, Sweep, Uses, Witness
from mvrank.proofs.searches import rank_search
from mvrank.symbolic.symbols import camera_values, symbol_names

QUOTE = ("For case 2, there are only two interesting sub-cases, depending on the value of the rank of M, are: "
         "(a) rank(M) = 1, and (b) rank(M) = 0. (54)")

GENERIC_KINDS = ("points", "lines", "lines-through-point", "mixed-55", "planar-points", "planar-lines",
                 "occluded-points")


# --- section-5.1/generic -----------------------------------------------------------------------------------------


def generic(expected: int = 1) -> Claim:
    def search(size: Size) -> list[Step]:
        def build(m: int):
            c = t1.config(m, per_view=2)
            texts = ["/".join(["x"] + (["x", "l", "x+l"] * m)[: m - 1]), "/".join(["l"] + ["L"] * (m - 1)),
                     "/".join(["x"] + (["L", "x+L", "l+l", "-"] * m)[: m - 1])]
            return c.ring, {t: t1.matrix(c, t) for t in texts}

        return [rank_search(f"random exact corresponding features, case (52) patterns: rank M = {expected}", build,
                            list(range(2, size.views("mixed") + 1)),
                            lambda r, m: all(v == expected for v in r.values()), size.trials, size.seed,
                            t1.generic_point)]

    return Claim(
        "section-5.1/generic", f"rank(M) = {expected} in the generic case (a)",
        "Case (a), when rank of M is 1, corresponds to the generic case for which, regardless of the particular "
        "choice of features in M, all these features satisfy the incidence condition.",
        f"For generic corresponding features of every case-(52) pattern (points, lines, lines through a point, "
        f"eq. (55), planar features, occluded views): rank M = {expected}.",
        ("corresponding features", "generic configurations", "exact rational scenes"),
        refute=search,
        evidence=lambda size: [Sweep("generic case-(52) kinds", list(GENERIC_KINDS), size.scenes, size.seed)],
        note="Checked in the generic direction (generic ⇒ rank 1; Lemma 1's generic-rank certificate is the "
             "symbolic form). The converse in the next sentence ('all the lines features (if at least 3 are "
             "present in M) come from a unique 3-D line L') fails for mixed M: the witness of "
             "section-5.1/m-pl-unique-line has three line features, rank 1 and no common line.")


# --- section-5.1/rank-zero-points, rank-zero-lines -----------------------------------------------------------


def rank_zero_points() -> Claim:
    return Claim(
        "section-5.1/rank-zero-points", "rank(M) = 0 for points: p on the line through the centres",
        "When there are more than two point features present in M, the 3-D location of the point p can be "
        "determined up to a line which connects all camera centers (related to these point features);",
        "For every m ≥ 2 and R_i invertible: M_p = 0 iff o_1, p and every o_i are collinear (p on the line through "
        "all the centres); the same holds for the point rows of any M with D_1 = x_1, view by view.",
        ("R_i invertible", "images of one point"),
        proof=lambda size: [
            Uses("M_p = 0 ⟺ o_1, p, o_i collinear for every i (row group by row group)", "corollary-2/rank-zero-line"),
            t1.scene_witness("the configuration occurs: rank M_p = 0",
                             generate("point-on-baseline", size.seed, size.views("points")), 0)],
        note="'More than two point features' is imprecise: two point features (m = 2) already give rank 0 iff p "
             "is on the baseline o_1o_2 (Corollary 2 holds for every m ≥ 2).")


def rank_zero_lines() -> Claim:
    return Claim(
        "section-5.1/rank-zero-lines", "rank(M) = 0 for lines: L and the centres in one plane",
        "When there are more than three line features present in M, the 3-D location of the line L can be "
        "determined up to the plane on which all related camera centers must lie;",
        "For every m ≥ 2 and R_i invertible: M_l = 0 iff every centre o_i lies on the plane through o_1 and L.",
        ("R_i invertible", "coimages of one line"),
        proof=lambda size: [
            Uses("M_l = 0 ⟺ every o_i on the plane of o_1 and L", "corollary-4/rank-zero-plane"),
            t1.scene_witness("the configuration occurs: rank M_l = 0",
                             generate("line-coplanar-centres", size.seed, size.views("lines")), 0)],
        note="'More than three line features' is imprecise: Corollary 4 holds for every m ≥ 2 line features.")


# --- section-5.1/eq55 ----------------------------------------------------------------------------------------


def eq55() -> Claim:
    return Claim(
        "section-5.1/eq55", "eq. (55): rank 0 in the configuration of Fig. 8",
        "When both point and line features are present in M, we can usually determine the point p up to a line "
        "(connecting all camera centers related to the point features) which lies on the same plane on which the "
        "rest of the camera centers (related to the line features) and the line L must lie.",
        "For the 9×2 matrix (55) (m = 6, more views adding points): rank 0 when o_1, o_5, o_6 and p lie on one "
        "line K and o_2, o_3, o_4 and L (through p) lie in one plane Σ ⊃ K (Fig. 8); rank 1 for generic "
        "corresponding features and for p and L moved 10⁻ᵏ off Σ.",
        ("exact rational scenes", "R_i rotations"),
        evidence=lambda size: [
            Sweep("eq. (55): degenerate, near-degenerate and generic", ["eq55-degenerate", "near-eq55-degenerate",
                                                                          "mixed-55"], size.scenes, size.seed),
            t1.scene_witness("Fig. 8: every row of (55) vanishes", generate("eq55-degenerate", size.seed, 6), 0)],
        note="'Usually' is not made precise; the scenes realise the sufficient configuration of Fig. 8 (the "
             "generator eq55-degenerate), not a characterisation of rank 0.")


# --- section-5.1/m-pl-unique-line --------------------------------------------------------------------------------


def unique_line_witness(m: int, seed: int, distinct: bool = True) -> Witness:
    """x_1 of a point p and, in views 2…m, coimages of lines through p: different lines (`distinct`) or one line.

    Checks: every plane l_iᵀΠ_i contains p, rank M_pl = 1, and the rank of the planes [l_iᵀR_i, l_iᵀT_i]
    (m − 1 for distinct lines up to 3, 2 for one line)."""
    pat = Pattern("point", tuple(("line",) for _ in range(m - 1)))
    ring = Ring(symbol_names(pat))
    rng = random.Random(f"section-5.1/m-pl-unique-line:{seed}:{m}:{distinct}")
    p: Vector = vector(rng, 3)
    cams = [camera(rng) for _ in range(m - 1)]
    while any(all(t == 0 for t in cam.T) for cam in cams):  # a camera at o_1 would see no plane
        cams = [camera(rng) for _ in range(m - 1)]
    shared = vector(rng, 3)
    pt: dict[str, Any] = {f"x1_{c + 1}": p[c] for c in range(3)}
    for i, cam in enumerate(cams, start=2):
        d = vector(rng, 3) if distinct else shared  # the direction of the line through p seen in view i
        xi = [a + b for a, b in zip(matvec(cam.R, p), cam.T, strict=True)]
        li = cross(xi, matvec(cam.R, d))
        pt.update({f"l{i}_{c + 1}": li[c] for c in range(3)})
    pt.update(camera_values([reference()] + cams))
    x1, ls = ring.vec("x1"), [ring.vec(f"l{i}") for i in range(2, m + 1)]
    motions = [ring.camera(i) for i in range(2, m + 1)]
    planes = n_l(motions, ls)  # the rows l_iᵀΠ_i, i = 2 … m
    on_p = [(f"l_{i}ᵀ(R_{i}x_1 + T_{i}): the plane of l_{i} contains p = [x_1, 1]",
             dot(ls[i - 2], [a + b for a, b in zip(matvec(motions[i - 2].R, x1), motions[i - 2].T, strict=True)]))
            for i in range(2, m + 1)]
    want = min(m - 1, 3) if distinct else min(m - 1, 2)
    return Witness(f"m = {m}: coimages of {'different lines' if distinct else 'one line'} through p: rank M_pl = 1, "
                   f"the planes l_iᵀΠ_i (i = 2 … {m}) have rank {want}"
                   + (" — they meet in the point p only, no line is determined" if distinct and want == 3 else ""),
                   ring, pt, ranks=[("M_pl", m_pl(x1, ls, motions), 1), ("[l_iᵀR_i, l_iᵀT_i]", planes, want)],
                   zero=on_p, refutes=distinct and want == 3)


def m_pl_unique_line(m: int = 4) -> Claim:
    return Claim(
        "section-5.1/m-pl-unique-line", "one point feature: rank M_pl = 1 determines L",
        "If, for example, there is only one point feature x_1 present in M_pl, then the rank of M_pl being 1 "
        "implies that the line L is uniquely determined by l_2, …, l_m.",
        "For m ≥ 4, an image x_1 of a point p and coimages l_2 … l_m of lines through p (Lemma 4's hypothesis: "
        "they need not be of one line) with rank M_pl = 1: the planes l_iᵀΠ_i meet in a unique line "
        "(rank [l_iᵀR_i, l_iᵀT_i] = 2).",
        ("lines through the point (Lemma 4)", "rank M_pl = 1", "exact rational cameras (rotations)"),
        refute=lambda size: [unique_line_witness(m, size.seed)],
        evidence=lambda size: [unique_line_witness(3, size.seed), unique_line_witness(m, size.seed, distinct=False)],
        note="False for m ≥ 4 when the lines need not correspond, as Lemma 4 allows ('these coimages do not have to "
             "correspond to the same line'; Fig. 4): three planes through p meet in p only. True for m = 3 (two "
             "distinct planes meet in a line) and when l_2 … l_m are coimages of one line (evidence witnesses). "
             "The same witness refutes the line part of case (a)'s 'all the lines features (if at least 3 are "
             "present in M) come from a unique 3-D line L' for mixed M.")


STATEMENT = Statement("section-5.1", "Case 2: 0 ≤ rank(M) ≤ 1", QUOTE,
                      (generic(), rank_zero_points(), rank_zero_lines(), eq55(), m_pl_unique_line()),
                      where="Section 5.1, eqs. (54), (55), Figs. 7, 8")
