"""Corollary 5 (rank conditions for planar features), eqs. (44)–(47).

    M_p, M_pl with the row [π¹x_1, π²] and M_l, M_lp with the row [π¹l̂_1, π²] keep the ranks of Lemmas 1–4.

Main results, each a claim of `STATEMENT`:
- ``corollary-5/bounds``: for features on the plane π (π through the point: π² = −π¹X with W = 1; through the line:
  π¹ = V × B), the kernels of Lemmas 1–4 ([1, W]; w_l, w_X, w_V; w_l, w_X; [1, W]) also annihilate the plane row,
  so rank ≤ 1, 1, 2, 1; appending a row cannot lower a rank, so the lower bounds stay; generic ranks are attained;
- ``corollary-5/homography``: the 2×2 minors of M_p with the plane row are −(45); x̂_i(π²R_i − T_iπ¹)x_1 = −(45), so
  where π² ≠ 0 they are the homography constraints (46); the minors of M_l with the plane row are (47) (times 1)
  or π²-combinations of them; (45) vanishes on points of the plane.
"""

from __future__ import annotations

import random
from typing import Any

from mvrank.geometry import hat
from mvrank.linalg import Matrix, Vector, cross, dot, matmul, matvec
from mvrank.matrix import Pattern, m_l, m_lp, m_p, m_pl
from mvrank.proofs import configurations as cf
from mvrank.proofs.claims import Claim, Size, Statement
from mvrank.proofs.kernel import (
    AllViews,
    Inverse,
    Kernel,
    Membership,
    Product,
    Ring,
    Step,
    Sweep,
    Uses,
    Witness,
    column,
    vector_names,
)
from mvrank.proofs.lemma_3 import import_poly, kernel_inclusion
from mvrank.proofs.searches import rank_search, vanish_search
from mvrank.symbolic import classical
from mvrank.symbolic.families import derive
from mvrank.symbolic.symbols import symbol_names

QUOTE = ("Given a point p and a line L lying on a plane P which is specified by the vector π ∈ R⁴, in Lemmas 1 and 4, "
         "append the matrix [π¹x_1 π²] to the matrices M_p and M_pl; in Lemmas 2 and 3, append the matrix "
         "[π¹l̂_1 π²] to the matrices M_l and M_lp. Then the rank conditions on the new matrices M_p, M_l, M_lp and "
         "M_pl remain the same as in Lemmas 1–4.")

KINDS = ("planar-points", "planar-lines", "mismatched-plane", "plane-through-o1")
BOUNDS = {"M_p": 1, "M_l": 1, "M_lp": 2, "M_pl": 1}


def planar(m: int, name: str, on_plane: bool = True) -> tuple[Ring, Matrix, Matrix, Inverse | None, dict[str, Any]]:
    """(ring, M with the plane row, kernel K, its inverse or None (then `kernel_inclusion` is used), parts).

    The point is [X, 1] (W = 1); a plane through it is π = [π¹, −π¹X]; a plane through the line (direction V) is
    π¹ = V × B, π² = −π¹X. With ``on_plane=False`` π² is a free variable instead (a control: features off π).
    """
    pi2_extra = [] if on_plane else ["pi2"]
    if name in ("M_p", "M_pl"):
        extra = vector_names("pi1") + pi2_extra + (cf.through_names(m) if name == "M_pl" else [])
        c = cf.point_config(m, extra=extra, homogeneous=False)
        ring, x = c.ring, c.images
        pi1 = ring.vec("pi1")
        pi2 = -dot(pi1, c.X) if on_plane else ring("pi2")
        plane = [*pi1, pi2]
        if name == "M_p":
            M = m_p(x, c.motions, plane)
        else:
            M = m_pl(x[0], [cf.lines_through(ring, x[i], i + 1)[0] for i in range(1, m)], c.motions, plane)
        one, zero = ring.const(1), ring.zero()
        K = column([one, c.W])
        return ring, M, K, Inverse("[1, W] ≠ 0", K, [[one, zero]], [one], "always", ring), {"X": c.X, "W": c.W}
    c = cf.line_config(m, extra=vector_names("B") + pi2_extra, homogeneous=False)
    ring = c.ring
    l1 = c.coimages[0]
    pi1 = cross(c.V, ring.vec("B"))
    pi2 = -dot(pi1, c.X) if on_plane else ring("pi2")
    plane = [*pi1, pi2]
    M = m_l(c.coimages, c.motions, plane) if name == "M_l" else m_lp(l1, c.images[1:], c.motions, plane)
    return ring, M, [], None, {"X": c.X, "W": c.W, "V": c.V, "l1": l1}


def kernel_steps(m: int, name: str, on_plane: bool = True) -> list[Step]:
    ring, M, K, inv, parts = planar(m, name, on_plane)
    what = f"m = {m}, {name} with the plane row"
    if inv is not None:
        return [Kernel(f"{what}: M·[1, W]ᵀ = 0 (the plane row gives π¹X + π² = 0): rank ≤ 1", M, K, inv, ring)]
    X, W, l1 = parts["X"], parts["W"], parts["l1"]
    if name == "M_l":  # w_V = (V × l_1, 0) as well: π¹l̂_1(V × l_1) = ‖l_1‖²π¹V = 0
        return kernel_inclusion(ring, M, X, W, l1, what, extra=cross(parts["V"], l1) + [ring.zero()])
    return kernel_inclusion(ring, M, X, W, l1, what)


def generic_witness(m: int, name: str, seed: int) -> Witness:
    ring, M, _, _, _ = planar(m, name)
    point = cf.random_point(ring, random.Random(f"corollary-5/generic:{seed}:{m}:{name}"))
    return Witness(f"m = {m}: a generic planar configuration has rank {name} (with the plane row) = {BOUNDS[name]}",
                   ring, point, ranks=[(name, M, BOUNDS[name])])


def stacked_planar(m: int) -> tuple[Matrix, list[Matrix]]:
    """M_lp with the plane row, and its blocks: one per view, then the plane row (which involves view 1 only)."""
    M = planar(m, "M_lp")[1]
    return M, [M[3 * k:3 * k + 3] for k in range(m - 1)] + [[M[-1]]]


def bounds(on_plane: bool = True) -> Claim:
    def proof(size: Size) -> list[Step]:
        steps: list[Step] = []
        for m in range(2, size.views("planar") + 1):
            for name in BOUNDS:
                steps += kernel_steps(m, name, on_plane)
                steps.append(generic_witness(m, name, size.seed))
        steps += [Uses("the lower bound 1 ≤ rank M_lp: appending a row cannot lower the rank", "lemma-3/lower-bound"),
                  AllViews("every m: the plane row is appended once", stacked_planar, 2, size.views("planar"),
                           "the plane row involves view 1 only and the other rows are those of Lemmas 1–4, one block "
                           "per view, so M·K = 0 is the same per-view identity plus one m-independent row")]
        return steps

    def search(size: Size) -> list[Step]:
        out = []
        for name, bound in BOUNDS.items():
            def build_one(m: int, name: str = name):
                ring, M, _, _, _ = planar(m, name, on_plane)
                return ring, {name: M}

            out.append(rank_search(f"random exact {name} configurations on a plane, plane row appended: rank ≤ {bound}",
                                   build_one, list(range(2, size.views("planar") + 1)),
                                   lambda r, m, name=name, bound=bound: r[name] <= bound, size.trials, size.seed))
        return out

    where = "on the plane" if on_plane else "and a plane π with free π² (features off π)"
    return Claim(
        "corollary-5/bounds", "the plane row keeps the ranks of Lemmas 1–4", QUOTE,
        f"For every m ≥ 2, a point [X, 1] and a line through it (direction V) {where}, cameras generic: M_p, M_pl with "
        "[π¹x_1, π²] and M_l, M_lp with [π¹l̂_1, π²] appended have rank ≤ 1, 1, 1, 2 respectively (kernels), rank "
        "M_lp ≥ 1 stays (a submatrix), and these ranks are attained generically.",
        ("field ℝ", "point and line on the plane π (finite point, W = 1)", "lines of M_pl: any lines through the point",
         "any cameras"),
        proof=proof, refute=search,
        evidence=lambda size: [Sweep("planar kinds: Theorem 1's bounds with the plane row", list(KINDS), size.scenes,
                                     size.seed)],
        note="The point is taken finite (W = 1) so that every plane through it is π = [π¹, −π¹X]; for a point at "
             "infinity on π the plane row of M_p is [0, π²] and the kernel [1, 0] is unchanged. The lines in M_pl "
             "need not lie on π: only x_1's row is appended.")


# --- corollary-5/homography -----------------------------------------------------------------------------------


def eq45(x1: Vector, xi: Vector, R: Matrix, T: Vector, pi1: Vector, pi2: Any, sign: int = -1) -> Vector:
    """(45): x̂_iT_i π¹x_1 − x̂_iR_ix_1 π² (``sign=+1`` flips the second term: a control)."""
    a, b = cross(xi, T), cross(xi, matvec(R, x1))
    s = dot(pi1, x1)
    return [a[r] * s + sign * b[r] * pi2 for r in range(3)]


def homography_steps(m: int, sign: int = -1) -> list[Step]:
    pat = Pattern("point", tuple(("point",) for _ in range(m - 1)), True)
    ring = Ring(symbol_names(pat))
    x = [ring.vec(f"x{i}") for i in range(1, m + 1)]
    motions = cf.motions(ring, m)
    pi1, pi2 = ring.vec("pi1"), ring("pi2")
    M = m_p(x, motions, [*pi1, pi2])
    p = len(M) - 1
    minors, forms, homs = [], [], []
    for k, cam in enumerate(motions):
        e = eq45(x[0], x[k + 1], cam.R, cam.T, pi1, pi2, sign)
        H = [[pi2 * cam.R[r][c] - cam.T[r] * pi1[c] for c in range(3)] for r in range(3)]  # π²H_i = π²R_i − T_iπ¹
        homs.append(Product(f"m = {m}, view {k + 2}: x̂_i(π²R_i − T_iπ¹)x_1 = −(45): where π² ≠ 0, (45)/π² is the "
                            "homography constraint (46) x̂_iH_ix_1 = 0, H_i = R_i − T_iπ¹/π²", hat(x[k + 1]),
                            column(matvec(H, x[0])), column([-v for v in e]), ring))
        for r in range(3):
            a = 3 * k + r
            minors.append(M[a][0] * M[p][1] - M[a][1] * M[p][0])
            forms.append(-e[r])
    steps: list[Step] = [Product(f"m = {m}: the 2×2 minors of M_p (44) with the plane row (rows of view i, last row) "
                                 "are −(45)", column(minors), None, column(forms), ring)] + homs
    # (45) on points of the plane: x_1 = X, x_i = R_iX + T_i, π² = −π¹X
    c = cf.point_config(m, extra=vector_names("pi1"), homogeneous=False)
    q1 = c.ring.vec("pi1")
    vals = [v for k, cam in enumerate(c.motions)
            for v in eq45(c.images[0], c.images[k + 1], cam.R, cam.T, q1, -dot(q1, c.X), sign)]
    steps.append(Product(f"m = {m}: (45) vanishes for every point of the plane ((π¹X)·x̂_i(T_i + R_iX) = 0)",
                         column(vals), None, [[0] for _ in vals], c.ring))
    return steps + match_steps("homography-points", m) + match_steps("homography-lines", m)


def match_steps(family: str, m: int) -> list[Step]:
    """The identities of classical.match as re-checkable steps: minor = q·(π²·form) with q = factor/π², and for the
    minors of M_l without the T column π²·minor(c, d) = (π¹l̂_1)_d·minor(c, T) − (π¹l̂_1)_c·minor(d, T)."""
    cs = derive(family, m)
    ids = classical.match(cs)
    ring = Ring(cs.names)
    pi1, pi2 = ring.vec("pi1"), ring("pi2")
    x1, l1 = (ring.vec("x1"), None) if family == "homography-points" else (None, ring.vec("l1"))
    qs, forms, dets, steps = [], [], [], []
    with_T: dict[tuple[int, int], Any] = {}
    for ident in ids:
        mn = cs.minors[ident.minor]
        a = next(lab for lab in mn.labels if lab.view != 0)
        if ident.relation != "multiple":
            continue
        cam = ring.camera(a.view)
        H = [[pi2 * cam.R[r][c] - cam.T[r] * pi1[c] for c in range(3)] for r in range(3)]
        if family == "homography-points":
            form = matvec(hat(ring.vec(f"x{a.view}")), matvec(H, x1))[a.row]
        else:
            col = mn.cols[0]
            form = matmul([ring.vec(f"l{a.view}")], matmul(H, hat(l1)))[0][col]
            with_T[(a.view, col)] = import_poly(ring, mn.det)
        q, r = divmod(import_poly(ring, ident.factor), pi2)
        qs.append(q if r == 0 else import_poly(ring, ident.factor))
        forms.append(form)
        dets.append(import_poly(ring, mn.det))
    D = [[qs[r] if r == c else ring.zero() for c in range(len(qs))] for r in range(len(qs))]
    eq = "(46)" if family == "homography-points" else "(47)"
    named = sorted({str(q) for q in qs})
    steps.append(Product(f"m = {m}, {family}: {len(qs)} minors = q·[π²·{eq}] (π²H_i = π²R_i − T_iπ¹); "
                         f"q = factor/π² from classical.match: {', '.join(named)}", D, column(forms), column(dets),
                         ring))
    if family == "homography-lines":
        row = matmul([pi1], hat(l1))[0]
        for ident in ids:
            if ident.relation == "multiple":
                continue
            mn = cs.minors[ident.minor]
            a = next(lab for lab in mn.labels if lab.view != 0)
            c, d = mn.cols
            steps.append(Membership(f"m = {m}: π²·minor(view {a.view}, cols {c + 1},{d + 1}) = (π¹l̂_1)_{d + 1}·"
                                    f"minor(cols {c + 1},4) − (π¹l̂_1)_{c + 1}·minor(cols {d + 1},4): a consequence of "
                                    "(47) where π² ≠ 0", import_poly(ring, mn.det),
                                    [with_T[(a.view, c)], with_T[(a.view, d)]], [row[d], -row[c]], ring,
                                    multiplier=pi2))
    return steps


def homography(sign: int = -1) -> Claim:
    def search(size: Size) -> list[Step]:
        def build(m: int):
            c = cf.point_config(m, extra=vector_names("pi1"), homogeneous=False)
            q1 = c.ring.vec("pi1")
            polys = {f"(45)_{k + 2},{r + 1}": v for k, cam in enumerate(c.motions)
                     for r, v in enumerate(eq45(c.images[0], c.images[k + 1], cam.R, cam.T, q1, -dot(q1, c.X), sign))}
            return c.ring, polys

        return [vanish_search("(45) on random exact points of random planes", build,
                              list(range(2, size.views("planar") + 1)), size.trials, size.seed)]

    return Claim(
        "corollary-5/homography", "the plane-row minors are the homography constraints (45)–(47)",
        "by considering the sub-matrix consisting of the i th group of three rows of M_p and its last row) "
        "x̂_iT_iπ¹x_1 − x̂_iR_ix_1π² = 0, i = 2, …, m. (45) When the plane P does not cross the camera center o_1, "
        "i.e., π² ≠ 0, these equations give exactly the well-known homography constraints for planar image feature "
        "points x̂_i(R_i − (1/π²)T_iπ¹)x_1 = 0 (46) … Similarly from the rank condition on M_l, we can obtain "
        "homography in terms of line features l_i^T(R_i − (1/π²)T_iπ¹)l̂_1 = 0, i = 2, …, m (47)",
        "For m = 2 … 4, free images/coimages, plane and cameras: the 2×2 minors of M_p (44) using the plane row are "
        "−(45) entry by entry; x̂_i(π²R_i − T_iπ¹)x_1 = −(45), which for π² ≠ 0 is π² times (46); the plane-row minors "
        "of M_l with the T column are [l_iᵀ(π²R_i − T_iπ¹)l̂_1]_c = π²·(47) and the others are π²-combinations of "
        "those; (45) vanishes for every point of the plane.",
        ("field ℚ (polynomial identities)", "(46)/(47) as rational forms need π² ≠ 0"),
        proof=lambda size: [s for m in range(2, size.views("planar") + 1) for s in homography_steps(m, sign)],
        refute=search,
        note="When π² = 0 (the plane through o_1, kind plane-through-o1) the homography H_i = R_i − T_iπ¹/π² of (46) "
             "and (47) is undefined, while (45) — the minors themselves — still holds (it reads x̂_iT_i π¹x_1 = 0, "
             "and π¹x_1 = 0 there). The sign: the minor det[[a, b], [π¹x_1, π²]] is −(45).")


STATEMENT = Statement("corollary-5", "Rank conditions for planar features", QUOTE, (bounds(), homography()),
                      where="Section 3.3.3, eqs. (44)–(47)")
