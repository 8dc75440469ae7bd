"""Corollary 7 (planar features and homography), eq. (53), with the coplanarity matrix M̃_pl (49).

    Appending [π¹D_1, π²] (53) to M (50) keeps the rank condition of Theorem 1 for features on the plane π.

Main results, each a claim of `STATEMENT`:
- ``corollary-7/bounds``: for features on π, the kernel vectors of Theorem 1 ([1, W] for D_1 = x_1; w_l, w_X for
  D_1 = l̂_1 with point rows; w_l, w_X, w_V with line rows of one line only) annihilate the plane row, and M is a
  submatrix of the new M, so both bounds stay; Kernel certificates for mixed patterns with the plane row;
- ``corollary-7/all-constraints``: verified (ideal-theoretic: Singular's answers at seeded exact cameras);
- ``corollary-7/multi-quadratic`` (false as stated): every 2×2 minor of M̃_pl (49) has degree ≤ 1 in every image
  x_i^j — the constraints are multilinear, not "quadratic in each x_i^j";
- ``corollary-7/coplanar-rank`` (verified): four coplanar points give rank M̃_pl ≤ 1, four points in general
  position rank 2.
"""

from __future__ import annotations

import random
from collections import Counter
from itertools import cycle, islice
from typing import Any

import flint

from mvrank.features import project_point
from mvrank.linalg import Vector, cross, dot
from mvrank.matrix import Feature, line, m_coplanar, multiple_view_matrix, point
from mvrank.numeric.scenes import moving_cameras, vector
from mvrank.proofs import configurations as cf
from mvrank.proofs import ideal_steps
from mvrank.proofs.claims import Claim, Size, Statement
from mvrank.proofs.corollary_5 import KINDS
from mvrank.proofs.kernel import (
    Factorisation,
    Inverse,
    Kernel,
    Product,
    Ring,
    Search,
    Step,
    Sweep,
    Uses,
    column,
    evaluate,
    exact_rank,
    vector_names,
)
from mvrank.proofs.lemma_3 import inclusion_kernel, kernel_inclusion
from mvrank.symbolic.families import derive
from mvrank.symbolic.structure import group_of, is_image_group

QUOTE = ("Suppose that all features are in a plane and coordinates X of any point on it satisfy the equation πX = 0 "
         "for some vector π^T ∈ R⁴. Denote π = [π¹, π²] with π^{1T} ∈ R³, π² ∈ R. Then simply append the matrix "
         "[π¹D_1 π²] (53) to the matrix M in its formal definition (50). The rank condition on the new M remains "
         "exactly the same as in Theorem 1.")

ROW_TYPES = ("x", "l", "x+l")


def _rows(ring: Ring, x: list[Vector], kinds: list[str]) -> list[list[Feature]]:
    """The stack D_i^⊥ for each view i ≥ 2: x̂_i, a line x_i × S_i through x_i, or both."""
    rows = []
    for i, kind in enumerate(kinds, start=2):
        stack = []
        if "x" in kind:
            stack.append(point(x[i - 1]))
        if "l" in kind:
            stack.append(line(cf.lines_through(ring, x[i - 1], i)[0]))
        rows.append(stack)
    return rows


def mixed(m: int, d1: str, on_plane: bool = True):
    """M (50) with the plane row (53) for a finite point [X, 1] on π (and, for D_1 = l̂_1, the line through it with
    direction V on π: π¹ = V × B); views 2 … m cycle through the row types x, l, x+l. Returns (ring, M, K, kinds)."""
    kinds = list(islice(cycle(ROW_TYPES), m - 1))
    pi2_extra = [] if on_plane else ["pi2"]
    if d1 == "point":
        c = cf.point_config(m, extra=vector_names("pi1") + pi2_extra + cf.through_names(m), homogeneous=False)
        ring = c.ring
        pi1 = ring.vec("pi1")
        pi2 = -dot(pi1, c.X) if on_plane else ring("pi2")
        M = multiple_view_matrix(point(c.X), _rows(ring, c.images, kinds), c.motions, [*pi1, pi2])
        return ring, M, column([ring.const(1), c.W]), kinds, c
    c = cf.line_config(m, extra=vector_names("B") + pi2_extra + cf.through_names(m), homogeneous=False)
    ring = c.ring
    pi1 = cross(c.V, ring.vec("B"))
    pi2 = -dot(pi1, c.X) if on_plane else ring("pi2")
    l1 = c.coimages[0]
    M = multiple_view_matrix(line(l1), _rows(ring, c.images, kinds), c.motions, [*pi1, pi2])
    return ring, M, inclusion_kernel(ring, c.X, c.W, l1), kinds, c


def plane_row_steps(on_plane: bool = True) -> list[Step]:
    """The plane row (53) times Theorem 1's kernel vectors: zero for features on π (m-independent: the row only
    involves view 1)."""
    steps: list[Step] = []
    ring, M, K, _, c = mixed(2, "point", on_plane)
    steps.append(Product("[π¹x_1, π²]·[1, W]ᵀ = π¹X + π² = 0 (D_1 = x_1, the point on π)", [M[-1]], K,
                         [[0]], ring))
    ring, M, K, _, c = mixed(2, "line", on_plane)
    steps.append(Product("[π¹l̂_1, π²]·[w_l, w_X] = [0, ‖l_1‖²(π¹X + π²)] = 0 (D_1 = l̂_1 with point rows)", [M[-1]],
                         K, [[0, 0]], ring))
    wV = cross(c.V, c.coimages[0]) + [ring.zero()]
    steps.append(Product("[π¹l̂_1, π²]·w_V = ‖l_1‖²π¹V = 0 (D_1 = l̂_1 with line rows of L only: w_V = (V × l_1, 0))",
                         [M[-1]], column(wV), [[0]], ring))
    return steps


def kernel_steps(m: int, on_plane: bool = True) -> list[Step]:
    out: list[Step] = []
    ring, M, K, kinds, c = mixed(m, "point", on_plane)
    one, zero = ring.const(1), ring.zero()
    out.append(Kernel(f"m = {m}, D_1 = x_1, views {'/'.join(kinds)}, plane row: M[1, W]ᵀ = 0: rank ≤ 1", M, K,
                      Inverse("[1, W] ≠ 0", K, [[one, zero]], [one], "always", ring), ring))
    ring, M, K, kinds, c = mixed(m, "line", on_plane)
    out += kernel_inclusion(ring, M, c.X, c.W, c.coimages[0],
                            f"m = {m}, D_1 = l̂_1, views {'/'.join(kinds)}, plane row")[:1]
    return out


def bounds(on_plane: bool = True) -> Claim:
    def proof(size: Size) -> list[Step]:
        steps = plane_row_steps(on_plane)
        for m in range(2, size.views("planar") + 1):
            steps += kernel_steps(m, on_plane)
        steps += [Uses("Theorem 1's upper bound, case (51): the kernel w_l, w_X of every row type",
                       "theorem-1/case-51-upper"),
                  Uses("Theorem 1's upper bound, case (52)", "theorem-1/case-52-upper"),
                  Uses("the lower bound of case (51): M is a submatrix of the new M, so its rank is not lower",
                       "theorem-1/case-51-lower")]
        return steps

    def search(size: Size) -> list[Step]:
        def instance(rng: random.Random) -> tuple[bool, dict[str, Any]]:
            m = rng.randint(2, size.views("planar"))
            d1 = rng.choice(("point", "line"))
            key = (m, d1)
            if key not in cache:
                cache[key] = mixed(m, d1, on_plane)
            ring, M, _, kinds, _ = cache[key]
            pt = cf.random_point(ring, rng)
            r = exact_rank(evaluate(M, ring, pt))
            bound = 2 if d1 == "line" else 1
            return r <= bound, {"m": m, "D1": d1, "views": kinds, "rank": r, "bound": bound}

        cache: dict = {}
        return [Search("random exact planar features, mixed patterns, plane row appended: rank ≤ Theorem 1's bound",
                       instance, size.trials, size.seed)]

    return Claim(
        "corollary-7/bounds", "the plane row (53) keeps Theorem 1's bounds", QUOTE,
        "For every m ≥ 2 and every pattern, features on the plane π (a finite point [X, 1] on π, the line through it "
        "on π, lines through the point's images): M (50) with [π¹D_1, π²] appended satisfies Theorem 1's bounds — "
        "the plane row is annihilated by Theorem 1's kernel vectors, and M is a submatrix of the new matrix.",
        ("field ℝ", "every feature on π (finite point, W = 1)", "any cameras"),
        proof=proof, refute=search,
        evidence=lambda size: [Sweep("the kinds with a plane: Theorem 1's bounds with the plane row", list(KINDS),
                                     size.scenes, size.seed)],
        note="Only the plane row is new, and it involves view 1 only, so three m-independent products carry the "
             "argument; Kernel certificates for patterns cycling x / l / x+l with the plane row check it directly.")


# --- corollary-7/all-constraints -------------------------------------------------------------------------------


def all_constraints() -> Claim:
    return Claim(
        "corollary-7/all-constraints", "the new rank condition implies all constraints among planar features",
        "The rank condition on the new matrix M then implies all constraints among multiple images of these planar "
        "features, as well as the special constraint previously known as homography.",
        "For a fixed plane and fixed generic cameras, every polynomial in x_1 … x_m vanishing on the images of the "
        "points of the plane lies in the ideal generated by the 2×2 minors of M_p with the plane row (44), after "
        "saturation by the irrelevant ideal ⟨x1⟩ of view 1.",
        ("field ℂ or ℝ", "ideal-theoretic", "point features",
         "fixed generic cameras and plane (checked at seeded exact "
         "ones, m = 3, 4)"),
        evidence=lambda size: ideal_steps.asked(
            size, "planar", "I₂(M_p + plane row) vs J_π", ("equal", "equal-after-saturation by ⟨x1⟩"),
            "the minors with the plane row generate J_π after saturation by ⟨x1⟩ (Singular)")
        + ideal_steps.asked(size, "planar", "(45) as written vs J_π", ("equal", "equal-after-saturation by ⟨x1⟩"),
                            "the homography constraints (45) alone generate J_π after saturation by ⟨x1⟩ (Singular)"),
        note="corollary-5/homography shows that the homography constraints (45)–(47) are among the minors. The "
             "ideal comparison covers point features only: planar lines and mixed planar patterns (M_l, M_lp with "
             "the plane row) are not asked of Singular, so the corollary's 'all constraints' is checked for "
             "points.")


# --- corollary-7/multi-quadratic -------------------------------------------------------------------------------


def group_degrees(poly: Any, names: tuple[str, ...]) -> dict[str, int]:
    """The degree of `poly` in each image group (x{i}, x{i}k{j}), exactly: map each variable v of group g to v·t_g
    (an injective map on monomials) and read the degrees of the t_g."""
    groups = sorted({group_of(n) for n in names if is_image_group(group_of(n))})
    ctx = flint.fmpz_mpoly_ctx.get(tuple(names) + tuple(f"t_{g}" for g in groups), "degrevlex")
    gens = ctx.gens()
    n = len(names)
    img = [gens[k] * gens[n + groups.index(group_of(v))] if is_image_group(group_of(v)) else gens[k]
           for k, v in enumerate(names)]
    degs = poly.compose(*img, ctx=ctx).degrees()[n:]
    return dict(zip(groups, degs, strict=True))


def coplanar_degrees(views: list[int], most: int = 1) -> tuple[bool, str, dict[str, Any]]:
    table: Counter = Counter()
    per_view: Counter = Counter()
    worst = 0
    total = 0
    for m in views:
        cs = derive("coplanar", m)
        for mn in cs.minors:
            d = group_degrees(mn.poly, cs.names)
            worst = max(worst, *d.values())
            table[(m, tuple(sorted(Counter(d.values()).items())))] += 1
            view_sum: dict[str, int] = {}
            for g, k in d.items():
                view = g.split("k")[0]
                view_sum[view] = view_sum.get(view, 0) + k
            per_view[(m, tuple(sorted(view_sum.items())))] += 1
            total += 1
    holds = worst <= most and total > 0
    data = {"minors": total, "largest degree in one image": worst,
            "degree counts per minor (m, {degree: images})": {str(k): v for k, v in table.items()},
            "degree per view (sum over its four images)": {str(k): v for k, v in per_view.items()}}
    detail = (f"{total} distinct 2×2 minors of M̃_pl (49) for m = {', '.join(map(str, views))}: the largest degree in "
              f"any single image x_i^j is {worst}" + (" — every minor is multilinear in the x_i^j" if holds else ""))
    return holds, detail, data


def multi_quadratic() -> Claim:
    return Claim(
        "corollary-7/multi-quadratic", "the coplanarity constraints (49) are quadratic in each image",
        "Following the process in Section 3.3.3, the above corollary reduces to rank conditions on matrices of the "
        "type in (49), which in turn, give multi-quadratic constraints on the images involved. … Instead, these "
        "equations are typically quadratic in each x_i^j, j = 1, 2, 3, 4, i = 1, 2, …, m.",
        "The 2×2 minors of M̃_pl (49), built from free images x_i^j of four points by (48) (derive('coplanar', m), "
        "m = 2 … 5; 2, 3 with --quick), have degree 2 in (some) single images x_i^j. Refuted if every minor has "
        "degree ≤ 1 in every x_i^j.",
        ("field ℚ (polynomial identities)", "free images x_i^j, generic cameras"),
        refute=lambda size: [Factorisation("the degree of every 2×2 minor of M̃_pl in each image x_i^j (exact)",
                                           lambda: coplanar_degrees(list(range(2, size.views("planar") + 1))),
                                           refutes=True)],
        note="Every minor has degree exactly 1 in each of the eight images x_i^j it involves (multilinear; total "
             "degree 10, 8 of it in the images, for every m checked: 2 … 5); what is "
             "quadratic is the degree in a view's pair of images through one virtual line (l_i^1 = x̂_i^1x_i^2 is "
             "bilinear), and view 1's four images enter with degree 4 through x_1^5. 'Quadratic in each x_i^j' and "
             "'multi-quadratic' are false for the images as the paper names them; the README's finding (m = 2, 3) is "
             "confirmed and extended to m = 5.")


# --- corollary-7/coplanar-rank ---------------------------------------------------------------------------------


def _images(cams, points: list[Vector]) -> list[list[Vector]]:
    return [[project_point(cam, [*p, flint.fmpq(1)]) for p in points] for cam in cams]


def coplanar_instance(views: list[int]):
    def instance(rng: random.Random) -> tuple[bool, dict[str, Any]]:
        m = views[rng.randrange(len(views))]
        cams = moving_cameras(rng, m)
        A, B = vector(rng, 3), vector(rng, 3)
        through_o1 = rng.random() < 0.2  # π² = 0: the plane seen edge-on from o_1 (x_1^5 = 0)
        C = [2 * a - 3 * b for a, b in zip(A, B, strict=True)] if through_o1 else vector(rng, 3)
        s, t = cf.rational(rng), cf.rational(rng)
        D = [a + s * (b - a) + t * (c - a) for a, b, c in zip(A, B, C, strict=True)]
        E = vector(rng, 3)  # off the plane (generically)
        on = m_coplanar(_images(cams, [A, B, C, D]), cams[1:])
        off = m_coplanar(_images(cams, [A, B, C, E]), cams[1:])
        r_on, r_off = exact_rank(on), exact_rank(off)
        return r_on <= 1 and r_off == 2, {"m": m, "rank coplanar": r_on, "rank general": r_off,
                                          "plane through o_1": through_o1,
                                          "points": [[str(c) for c in p] for p in (A, B, C, D, E)]}

    return instance


def coplanar_rank() -> Claim:
    return Claim(
        "corollary-7/coplanar-rank", "rank M̃_pl ≤ 1 exactly for coplanar points",
        "the coplanar constraint is equivalent to the following matrix: M̃_pl = … ∈ R^{[2(m−1)]×2} (49) satisfying "
        "rank(M̃_pl) ≤ 1 condition.",
        "For m = 2 … 4, exact random cameras and four points: M̃_pl (49) (mvrank.matrix.m_coplanar on the projected "
        "images) has rank ≤ 1 when the points are coplanar (planes through o_1 included) and rank 2 when the fourth "
        "point is off the plane of the first three.",
        ("field ℝ", "exact rational scenes", "four points, three of them not collinear"),
        refute=lambda size: [Search("exact coplanar and non-coplanar quadruples: rank M̃_pl ≤ 1 and = 2",
                                    coplanar_instance(list(range(2, size.views("planar") + 1))), size.trials,
                                    size.seed)],
        note="Checked on exact scenes, not proved: M̃_pl is M_pl for the virtual point x_1^5 and the virtual lines, so "
             "lemma-4's kernel applies when the virtual features are images of p^5 = L^1 ∩ L^2; the converse (rank 2 "
             "off the plane) is a generic statement.")


STATEMENT = Statement("corollary-7", "Planar features and homography", QUOTE,
                      (bounds(), all_constraints(), multi_quadratic(), coplanar_rank()),
                      where="Section 4, eq. (53); Section 3.3.3, eq. (49)")
