"""Corollary 6 (duality between coplanar points and lines).

    If the matrices M_p of two distinct points on a plane are of rank ≤ 1, then the matrix M_l associated to the
    line determined by the two points is of rank ≤ 1. If the matrices M_l of two distinct lines on a plane are of
    rank ≤ 1, then the matrix M_p associated to the intersection of the two lines is of rank ≤ 1.

Main results, each a claim of `STATEMENT`:
- ``corollary-6/points-to-line``: for two points [X, W], [Y, Z] with images x_i^j and l_i = x_i¹ × x_i² (eq. 48),
  M_l K = 0 with K = [(l_1, 0), (X × l_1, W‖l_1‖²), (Y × l_1, Z‖l_1‖²)] of rank 3 wherever l_1 ≠ 0, so
  rank M_l ≤ 1;
- ``corollary-6/lines-to-point``: for two lines through P = [X, W] with directions V, Y and x_i = l_i¹ × l_i²,
  x_i = δ_i·(R_i X + W T_i) with δ_i = det(R_i X + W T_i, R_i V, R_i Y), and M_p [1, δ_1 W]ᵀ = 0, so
  rank M_p ≤ 1 (no hypothesis).
"""

from __future__ import annotations

import random
from typing import Any

from mvrank.linalg import Matrix, Vector, cross, dot, matvec
from mvrank.matrix import m_l, m_p
from mvrank.proofs import configurations as cf
from mvrank.proofs.claims import Claim, Size, Statement
from mvrank.proofs.kernel import AllViews, Inverse, Kernel, Product, Ring, Step, Uses, column, vector_names
from mvrank.proofs.lemma_1 import all_views as point_views
from mvrank.proofs.lemma_2 import all_views as line_views
from mvrank.proofs.searches import rank_search

QUOTE = ("If the matrices M_p of two distinct points on a plane are of rank less than or equal to 1, then the matrix "
         "M_l associated to the line determined by the two points is of rank less than or equal to 1. On the other "
         "hand, if the matrices M_l of two distinct lines on a plane are of rank less than or equal to 1, then the "
         "matrix M_p associated to the intersection of the two lines is of rank less than or equal to 1.")
QUOTE_POINTS = ("If the matrices M_p of two distinct points on a plane are of rank less than or equal to 1, then the "
                "matrix M_l associated to the line determined by the two points is of rank less than or equal to 1.")
QUOTE_LINES = ("if the matrices M_l of two distinct lines on a plane are of rank less than or equal to 1, then the "
               "matrix M_p associated to the intersection of the two lines is of rank less than or equal to 1.")


# --- corollary-6/points-to-line ----------------------------------------------------------------------------------


def two_points(m: int) -> tuple[Ring, Vector, Any, Vector, Any, list, list[Vector]]:
    """Points [X, W], [Y, Z] (free, homogeneous), generic cameras and l_i = x_i¹ × x_i² (eq. 48)."""
    ring = Ring(vector_names("X") + ["W"] + vector_names("Y") + ["Z"] + cf.cameras_names(m))
    X, W, Y, Z = ring.vec("X"), ring("W"), ring.vec("Y"), ring("Z")
    motions = cf.motions(ring, m)
    first = [list(X)] + [cf.image(c, X, W) for c in motions]
    second = [list(Y)] + [cf.image(c, Y, Z) for c in motions]
    return ring, X, W, Y, Z, motions, [cross(a, b) for a, b in zip(first, second, strict=True)]


def points_kernel_steps(m: int, bound: int = 1) -> list[Step]:
    ring, X, W, Y, Z, motions, l = two_points(m)
    one, zero = ring.const(1), ring.zero()
    l1 = l[0]
    n = dot(l1, l1)
    xl, yl = cross(X, l1), cross(Y, l1)
    K: Matrix = [[l1[r], xl[r], yl[r]] for r in range(3)] + [[zero, W * n, Z * n]]
    L: Matrix = [list(l1) + [zero], list(Y) + [zero], list(X) + [zero]]
    diag = [n, -n, n]
    if bound < 1:  # claim more: e_4 as a fourth kernel column (it is not one)
        K = [row + [one if r == 3 else zero] for r, row in enumerate(K)]
        L = L + [[zero, zero, zero, one]]
        diag = diag + [one]
    Ml = m_l(l, motions)
    return [Kernel(f"m = {m}: M_l K = 0 for l_i = x_i¹ × x_i², K = [(l_1, 0), (X × l_1, W‖l_1‖²), (Y × l_1, Z‖l_1‖²)] "
                   f"(row i: ‖l_1‖² l_iᵀx_i^j = 0): rank M_l ≤ {4 - len(K[0])}", Ml, K,
                   Inverse("L·K = diag(‖l_1‖², −‖l_1‖², ‖l_1‖²" + (", 1)" if bound < 1 else ")")
                           + " with L = [l_1ᵀ; Yᵀ; Xᵀ] (0 last)", K, L, diag,
                           "l_1 = X × Y ≠ 0 (the line of the two points misses o_1)", ring), ring)]


def points_to_line(bound: int = 1) -> Claim:
    def refute(size: Size) -> list[Step]:
        def build(m: int):
            ring, *_, motions, l = two_points(m)
            return ring, {"M_l": m_l(l, motions)}

        def sampler(ring: Ring, rng: random.Random) -> dict[str, Any]:
            point = cf.random_point(ring, rng)
            if rng.random() < 0.25:
                point["Z"] = 0  # the second point at infinity
            return point

        return [rank_search(f"random exact pairs of points and cameras: rank M_l(x_i¹ × x_i²) ≤ {bound}", build,
                            list(range(2, size.views("lines") + 1)), lambda r, m: r["M_l"] <= bound, size.trials,
                            size.seed, sampler)]

    return Claim(
        "corollary-6/points-to-line", f"two points give a line with rank M_l ≤ {bound}", QUOTE_POINTS,
        "For every m ≥ 2, points [X, W], [Y, Z] of P³ with images x_1¹ = X, x_1² = Y, x_i¹ = R_i X + W T_i, "
        "x_i² = R_i Y + Z T_i (whose M_p have rank ≤ 1, Lemma 1) and l_1 = X × Y ≠ 0: the coimages "
        f"l_i = x_i¹ × x_i² (eq. 48) satisfy rank M_l ≤ {bound}.",
        ("field ℝ", "two points of P³ (at infinity allowed), l_1 = x_1¹ × x_1² ≠ 0", "any cameras"),
        proof=lambda size: [s for m in range(2, size.views("lines") + 1) for s in points_kernel_steps(m, bound)] + [
            Uses("the images of each point have rank M_p ≤ 1", "lemma-1/upper-bound"), line_views(size)],
        refute=refute,
        note="'On a plane' is no restriction: two points always lie on a plane. The hypothesis 'M_p of rank ≤ 1' "
             "is read as: the x_i^j are the images of two points (rank M_p ≤ 1 then holds, Lemma 1). Where "
             "x_1¹ × x_1² = 0 (the line through o_1) l_1 = 0 and M_l = [0, l_iᵀT_i] = 0 anyway, but Lemma 2 needs "
             "l_1 ≠ 0.")


# --- corollary-6/lines-to-point ----------------------------------------------------------------------------------


def two_lines(m: int) -> tuple[Ring, Vector, Any, list, list[Vector], list[Vector], list[Vector], list[Any]]:
    """Lines through P = [X, W] with directions V, Y; coimages l_i^k; x_i = l_i¹ × l_i²; p_i = R_i X + W T_i;
    δ_i = det(p_i, R_i V, R_i Y)."""
    ring = Ring(vector_names("X") + ["W"] + vector_names("V") + vector_names("Y") + cf.cameras_names(m))
    X, W, V, Y = ring.vec("X"), ring("W"), ring.vec("V"), ring.vec("Y")
    motions = cf.motions(ring, m)
    p = [list(X)] + [cf.image(c, X, W) for c in motions]
    a = [list(V)] + [matvec(c.R, V) for c in motions]
    b = [list(Y)] + [matvec(c.R, Y) for c in motions]
    l1 = [cross(pi, ai) for pi, ai in zip(p, a, strict=True)]
    l2 = [cross(pi, bi) for pi, bi in zip(p, b, strict=True)]
    x = [cross(u, v) for u, v in zip(l1, l2, strict=True)]
    delta = [dot(pi, cross(ai, bi)) for pi, ai, bi in zip(p, a, b, strict=True)]
    return ring, X, W, motions, p, x, [l1, l2], delta


def lines_kernel_steps(m: int, bound: int = 1) -> list[Step]:
    ring, _, W, motions, p, x, _, delta = two_lines(m)
    one, zero = ring.const(1), ring.zero()
    Mp = m_p(x, motions)
    k = column([one, delta[0] * W]) if bound >= 1 else [[one, zero], [delta[0] * W, one]]
    pick = [[one, zero]] if bound >= 1 else [[one, zero], [-delta[0] * W, one]]
    return [
        Product(f"m = {m}: x_i = l_i¹ × l_i² = δ_i·(R_i X + W T_i), δ_i = det(R_i X + W T_i, R_i V, R_i Y), "
                f"for i = 1 … {m} ((p × a) × (p × b) = det(p, a, b)·p)", [xi for xi in x], None,
                [[d * e for e in pi] for d, pi in zip(delta, p, strict=True)], ring),
        Kernel(f"m = {m}: M_p [1, δ_1 W]ᵀ = δ_iδ_1 p̂_i(R_i X + W T_i) = 0: rank M_p ≤ {2 - len(k[0])}", Mp, k,
               Inverse("the kernel vectors are independent", k, pick, [one] * len(k[0]), "always", ring), ring),
    ]


def stacked_two_lines(m: int) -> tuple[Matrix, list[Matrix]]:
    """M_p of x_i = l_i¹ × l_i² for m views and its row groups built one view at a time (for `AllViews`)."""
    _, _, _, motions, _, x, _, _ = two_lines(m)
    return m_p(x, motions), [m_p([x[0], x[i]], [motions[i - 1]]) for i in range(1, m)]


def lines_to_point(bound: int = 1) -> Claim:
    def refute(size: Size) -> list[Step]:
        def build(m: int):
            ring, _, _, motions, _, x, _, _ = two_lines(m)
            return ring, {"M_p": m_p(x, motions)}

        def sampler(ring: Ring, rng: random.Random) -> dict[str, Any]:
            point = cf.random_point(ring, rng)
            if rng.random() < 0.25:
                point["W"] = 0  # the common point at infinity: two parallel lines
            return point

        return [rank_search(f"random exact pairs of intersecting lines and cameras: rank M_p(l_i¹ × l_i²) ≤ {bound}",
                            build, list(range(2, size.views("points") + 1)), lambda r, m: r["M_p"] <= bound,
                            size.trials, size.seed, sampler)]

    def proof(size: Size) -> list[Step]:
        views = range(2, size.views("points") + 1)
        return [s for m in views for s in lines_kernel_steps(m, bound)] + [
            Uses("the coimages of each line have rank M_l ≤ 1", "lemma-2/upper-bound"),
            point_views(size),
            AllViews("every m: M_p of the intersections is the stack of its row groups", stacked_two_lines, 2,
                     size.views("points"), "each identity is one view's row group, the same for every view i ≥ 2")]

    return Claim(
        "corollary-6/lines-to-point", f"two lines give their intersection with rank M_p ≤ {bound}", QUOTE_LINES,
        "For every m ≥ 2, two lines through P = [X, W] with directions V, Y (coimages l_1^k = X × V, X × Y and "
        "l_i¹ = (R_i X + W T_i) × R_i V, l_i² = (R_i X + W T_i) × R_i Y, whose M_l have rank ≤ 1, Lemma 2): the "
        f"images x_i = l_i¹ × l_i² (eq. 48) satisfy rank M_p ≤ {bound}.",
        ("field ℝ", "two lines through one point of P³ (W = 0: parallel lines)", "any cameras"),
        proof=proof, refute=refute,
        note="Two lines through a common point are always coplanar, so 'on a plane' is no restriction once they "
             "meet; 'distinct' is not needed for the bound (δ_i = 0 gives x_i = 0 and zero rows). The hypothesis "
             "'M_l of rank ≤ 1' is read as: the l_i^k are coimages of two intersecting lines.")


STATEMENT = Statement("corollary-6", "Duality between coplanar points and lines", QUOTE,
                      (points_to_line(), lines_to_point()), where="Section 3.3.3, Corollary 6, Fig. 5")
