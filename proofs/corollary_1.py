"""Corollary 1 (algebraic relationships among multiple views of a point), eqs. (18), (19).

    rank M_p ≤ 1  ⟺  every 2×2 minor of M_p vanishes: the bilinear (18) and trilinear (19) constraints.

Main results, each a claim of `STATEMENT`:
- ``corollary-1/two-and-three-view``: {rank N_p ≤ m + 3} = {every 2×2 minor of M_p vanishes} (x_i ≠ 0 over ℝ,
  by Lemma 1), and every 2×2 minor of M_p involves the images of at most three views 1, i, j — as zero sets
  (holds set-theoretically);
- ``corollary-1/trilinear-implies-bilinear``: for i ≠ j the nine equations (19)_{ij} imply (18)_i unless
  x̂_jT_j = x̂_jR_jx_1 = 0 (p on the line o_1o_j), by (‖a_j‖² + ‖b_j‖²)(a_i × b_i) ∈ (entries of (19)_{ij}) and
  a_i × b_i = −(x_iᵀT̂_iR_ix_1)x_i; for i = j, (19)_{ii} implies (18)_i with no exception;
- ``corollary-1/trilinear-form``: the paper's x̂_i(T_ix_1ᵀR_jᵀ − R_ix_1T_jᵀ)x̂_j is exactly the 3×3 array of 2×2
  minors of M_p from row groups i, j, and vanishes on the images of a point;
- ``corollary-1/generators``: "the bilinear and trilinear constraints are the generators of the ideal", read with
  the bilinear and trilinear constraints of all pairs and triples of views — verified by Gröbner bases (Singular,
  seeded exact cameras, m = 3, 4): they generate the multiview ideal J;
- ``corollary-1/generators-as-written``: the same with (18) and (19) exactly as derived (view 1 in every
  constraint) — false: each of them lies in (x_11, x_12, x_13), the epipolar constraint of views 2, 3 does not
  (a witness with x_1 = 0 where all of (18), (19) vanish and it does not);
- ``corollary-1/quadrilinear``: every point quadrilinear constraint Q satisfies x_{1a}·Q ∈ (2×2 minors of M_p) for
  a = 1, 2, 3, so Q lies in the saturation of that ideal by x_1 (holds after saturation).

The helpers `row_group` (the columns a_i = x̂_iR_ix_1, b_i = x̂_iT_i of M_p's row group i, read off the one M)
and `bilinear` (the paper's x_iᵀT̂_iR_ix_1 of eq. 18) are shared with `corollary_2` and `comment_1`.
"""

from __future__ import annotations

import random
from itertools import product
from math import comb
from typing import Any

from mvrank.geometry import Camera, hat
from mvrank.linalg import Matrix, Vector, cross, det3, dot, matmul, matvec, transpose
from mvrank.matrix import m_p
from mvrank.proofs import configurations as cf
from mvrank.proofs import ideal_steps
from mvrank.proofs.claims import Claim, Size, Statement
from mvrank.proofs.kernel import (
    AllViews,
    Degrees,
    Membership,
    Product,
    Ring,
    Search,
    Step,
    Uses,
    Witness,
    column,
    vector_names,
)
from mvrank.proofs.lemma_1 import free_images, reference, stacked_points
from mvrank.proofs.searches import vanish_search
from mvrank.symbolic.families import derive
from mvrank.symbolic.structure import group_of, is_image_group

QUOTE = ("For any given m images of a point p ∈ E³ relative to m camera frames, the rank condition on M_p implies "
         "the following: 1. Any algebraic constraints among m images algebraically depend on those involving only "
         "two and three images at a time. Formulae of these constraints are given by (18) and (19) respectively. "
         "2. The three-view constraints (19) in general imply the two-view constraints (18), except when "
         "x̂_iT_i = x̂_iR_ix_1 = 0 for some i. This corresponds to a degenerate case in which the point p lies on "
         "the line through the optical centers o_1, o_i.")


# --- shared helpers -------------------------------------------------------------------------------------------


def row_group(M: Matrix, i: int) -> tuple[Vector, Vector]:
    """(a_i, b_i) = (x̂_iR_ix_1, x̂_iT_i): the two columns of row group i ≥ 2 of M_p (16), read off the matrix."""
    rows = M[3 * (i - 2): 3 * (i - 2) + 3]
    return [r[0] for r in rows], [r[1] for r in rows]


def bilinear(x1: Vector, xi: Vector, cam: Camera) -> Any:
    """x_iᵀ T̂_i R_i x_1, eq. (18) as the paper writes it."""
    return dot(xi, matvec(hat(cam.T), matvec(cam.R, x1)))


def paper_trilinear(x1: Vector, xi: Vector, xj: Vector, ci: Camera, cj: Camera, sign: int = -1) -> Matrix:
    """x̂_i (T_i x_1ᵀ R_jᵀ + sign·R_i x_1 T_jᵀ) x̂_j: eq. (19) as the paper writes it (sign = −1)."""
    Rix1, Rjx1 = matvec(ci.R, x1), matvec(cj.R, x1)
    inner = [[ci.T[r] * Rjx1[s] + sign * Rix1[r] * cj.T[s] for s in range(3)] for r in range(3)]
    return matmul(matmul(hat(xi), inner), hat(xj))


def minors_array(M: Matrix, i: int, j: int) -> Matrix:
    """[det M_p[((i, r), (j, s)), :]]_{r, s}: the 2×2 minors with one row from group i (first), one from group j."""
    ri, rj = 3 * (i - 2), 3 * (j - 2)
    return [[M[ri + r][0] * M[rj + s][1] - M[ri + r][1] * M[rj + s][0] for s in range(3)] for r in range(3)]


def points_all_views(text: str, size: Size, argument: str) -> AllViews:
    return AllViews(text, stacked_points, 2, size.views("points"), argument)


def pairs(m: int, distinct: bool = True) -> list[tuple[int, int]]:
    """The ordered pairs of views (i, j), 2 ≤ i, j ≤ m, that are new at m (max(i, j) = m)."""
    return [(i, j) for i in range(2, m + 1) for j in range(2, m + 1) if max(i, j) == m and (i != j or not distinct)]


def cofactor(R: Matrix) -> Matrix:
    """cof(R)[r][c] = (−1)^{r+c} · (the minor of R without row r and column c); adj(R) = cof(R)ᵀ."""
    out = []
    for r in range(3):
        row = []
        for c in range(3):
            rs, cs = [k for k in range(3) if k != r], [k for k in range(3) if k != c]
            minor = R[rs[0]][cs[0]] * R[rs[1]][cs[1]] - R[rs[0]][cs[1]] * R[rs[1]][cs[0]]
            row.append(minor if (r + c) % 2 == 0 else -minor)
        out.append(row)
    return out


_EPS = {(0, 1, 2): 1, (1, 2, 0): 1, (2, 0, 1): 1, (0, 2, 1): -1, (2, 1, 0): -1, (1, 0, 2): -1}

# --- corollary-1/two-and-three-view -----------------------------------------------------------------------------


def _images_of(minor: Any, names: tuple[str, ...]) -> set[str]:
    """The image groups (x1, x2, …) of the variables a minor's polynomial involves."""
    degs = minor.poly.degrees()
    return {group_of(n) for n, d in zip(names, degs, strict=True) if d > 0 and is_image_group(group_of(n))}


def three_view_degrees(m: int, max_images: int = 3) -> Degrees:
    cs = derive("trilinear", m)
    names = cs.names
    total = comb(3 * (m - 1), 2)

    def predicate(minors: Any) -> tuple[bool, str]:
        if len(minors) + cs.zeros + cs.duplicates != total:
            return False, f"{len(minors)} + {cs.zeros} + {cs.duplicates} minors, expected all {total}"
        for mi in minors:
            groups = _images_of(mi, names)
            allowed = {"x1"} | {f"x{v}" for v in mi.views}
            if not groups <= allowed or len(groups) > max_images:
                return False, (f"the minor of rows {list(mi.rows)} involves the images {sorted(groups)} "
                               f"(views {list(mi.views)}), more than {max_images}")
        return True, (f"all {total} 2×2 minors of M_p ({len(minors)} distinct nonzero): each involves only x_1 and "
                      f"the images of the ≤ 2 views its rows come from (≤ {max_images} images)")

    return Degrees(f"m = {m}: every 2×2 minor of M_p involves at most {max_images} images (x_1, x_i, x_j)",
                   cs.minors, predicate)


def _three_view_search(size: Size, max_images: int) -> Search:
    cache: dict[int, Any] = {}
    views = list(range(3, size.views("points") + 1))

    def instance(rng: random.Random) -> tuple[bool, dict[str, Any]]:
        m = views[rng.randrange(len(views))]
        if m not in cache:
            cache[m] = derive("trilinear", m)
        cs = cache[m]
        mi = cs.minors[rng.randrange(len(cs.minors))]
        groups = _images_of(mi, cs.names)
        return len(groups) <= max_images, {"m": m, "rows": list(mi.rows), "images": sorted(groups)}

    return Search(f"random 2×2 minors of M_p: at most {max_images} images each", instance, size.trials, size.seed)


def two_and_three_view(max_images: int = 3) -> Claim:
    def proof(size: Size) -> list[Step]:
        return [Uses("for x_i ≠ 0 over ℝ: rank N_p ≤ m + 3 ⟺ rank M_p ≤ 1 ⟺ every 2×2 minor of M_p vanishes "
                     "(M_p has two columns)", "lemma-1/rank-identity")] + [
            three_view_degrees(m, max_images) for m in range(3, size.views("points") + 1)] + [
            points_all_views("every m: M_p is the stack of its row groups", size,
                             "a 2×2 minor takes two rows, hence at most two row groups i, j, and a row group i "
                             "involves only x_1, x_i and (R_i, T_i); so for every m each minor involves at most the "
                             "images x_1, x_i, x_j")]

    return Claim(
        "corollary-1/two-and-three-view",
        f"{{rank N_p ≤ m+3}} is cut out by the 2×2 minors of M_p, each in ≤ {max_images} images",
        "Any algebraic constraints among m images algebraically depend on those involving only two and three images "
        "at a time. … Now, the matrix M_p in (16) is rank deficient if and only if all its 2×2 minors have "
        "determinant zero. Since all such minors involve images x_i from up to three views, these constraints are "
        "sufficient to characterize all relationships among the m views.",
        "For every m ≥ 3, images x_1 … x_m ∈ ℝ³ with x_i ≠ 0 and cameras Π_1 = [I, 0], Π_i = [R_i, T_i]: the set "
        "{rank N_p ≤ m + 3} equals the common zero set of the 2×2 minors of M_p (Lemma 1), and each of these minors "
        f"is a polynomial in x_1, x_i, x_j only (the views of its two rows): at most {max_images} images. "
        "A statement about zero sets; the ideal-theoretic 'algebraically depend' is corollary-1/generators.",
        ("field ℝ (Lemma 1's xᵢᵀxᵢ > 0)", "every image x_i ≠ 0", "any images, corresponding or not",
         "generic (symbolic) cameras"),
        sense="holds-set-theoretically",
        proof=proof,
        refute=lambda size: [_three_view_search(size, max_images)],
        note="'Algebraically depend' is read as: the zero set of all constraints among m images is cut out by "
             "constraints in two and three images. The paper's argument ('the reduction only eliminates nonzero "
             "factors') gives equality of zero sets over ℝ (where xᵢᵀxᵢ ≠ 0), not of ideals: the minors of N_p and "
             "of M_p differ by factors such as xᵢᵀxᵢ and the coordinates of x_1. The ideal-theoretic reading is "
             "corollary-1/generators (open).")


# --- corollary-1/trilinear-implies-bilinear ---------------------------------------------------------------------


def wedge(ai: Vector, bi: Vector, aj: Vector, bj: Vector) -> Matrix:
    """W_ij = a_i b_jᵀ − b_i a_jᵀ: the left side of (19), entry (r, s) the minor of rows (i, r), (j, s)."""
    return [[ai[r] * bj[s] - bi[r] * aj[s] for s in range(3)] for r in range(3)]


def cross_quotients(k: int, ai: Vector, bi: Vector, aj: Vector, bj: Vector) -> list[Any]:
    """q_rs with Σ q_rs W_rs = ((W b_j) × b_i + (W a_j) × a_i)_k = (‖a_j‖² + ‖b_j‖²)(a_i × b_i)_k."""
    out = []
    for r in range(3):
        for s in range(3):
            q = 0 * ai[0]
            for t in range(3):
                e = _EPS.get((k, r, t), 0)
                if e:
                    q = q + e * (bj[s] * bi[t] + aj[s] * ai[t])
            out.append(q)
    return out


def implies_steps(m: int, exception: bool = True) -> list[Step]:
    """For the pairs (i, j) new at m: a_i × b_i = −(18)_i x_i, and h·(a_i × b_i) ∈ (W_ij) (h = 1 when i = j)."""
    ring, x, motions = free_images(m)
    M = m_p(x, motions)
    groups = {i: row_group(M, i) for i in range(2, m + 1)}
    steps: list[Step] = []
    ai, bi = groups[m]
    e = bilinear(x[0], x[m - 1], motions[m - 2])
    steps.append(Product(f"m = {m}: a_{m} × b_{m} = −(x_{m}ᵀT̂_{m}R_{m}x_1)·x_{m} (the two columns of row group {m} "
                         f"are parallel iff (18)_{m} holds, x_{m} ≠ 0)", column(cross(ai, bi)), None,
                         column([-e * c for c in x[m - 1]]), ring))
    W = wedge(ai, bi, ai, bi)
    where = {0: (1, 2), 1: (2, 0), 2: (0, 1)}
    for k in range(3):
        r0, s0 = where[k]
        q = [1 if (r, s) == (r0, s0) else 0 for r in range(3) for s in range(3)]
        steps.append(Membership(f"m = {m}: (a_{m} × b_{m})_{k + 1} is an entry of (19)_{{{m}{m}}} (i = j: no "
                                "exception)", cross(ai, bi)[k], [w for row in W for w in row], q, ring))
    for i, j in pairs(m):
        ai, bi = groups[i]
        aj, bj = groups[j]
        W = wedge(ai, bi, aj, bj)
        h = dot(aj, aj) + dot(bj, bj) if exception else 1
        for k in range(3):
            steps.append(Membership(
                f"m = {m}, i = {i}, j = {j}: (‖a_j‖² + ‖b_j‖²)·(a_i × b_i)_{k + 1} ∈ (entries of (19)_{{{i}{j}}}) "
                "by (W b_j) × b_i + (W a_j) × a_i" if exception else
                f"m = {m}, i = {i}, j = {j}: (a_i × b_i)_{k + 1} ∈ (entries of (19)_{{{i}{j}}}) (no multiplier)",
                cross(ai, bi)[k], [w for row in W for w in row], cross_quotients(k, ai, bi, aj, bj), ring,
                multiplier=h))
    return steps


def exception_point(seed: int) -> tuple[Ring, dict[str, Any], dict[str, Any]]:
    """Free images for m = 3 with p on the line o_1o_3 (x_1 = −R_3ᵀT_3/2 ∝ o_3, x_3 = T_3/2) and x_2 random."""
    ring, x, motions = free_images(3)
    rng = random.Random(f"corollary-1/exception:{seed}")
    point = cf.random_point(ring, rng)  # R_3 a rotation: o_3 = −R_3ᵀT_3
    R3 = [[point[f"R3_{r}{c}"] for c in (1, 2, 3)] for r in (1, 2, 3)]
    T3 = [point[f"T3_{r}"] for r in (1, 2, 3)]
    o3 = [-v for v in matvec(transpose(R3), T3)]
    for c in range(3):
        point[f"x1_{c + 1}"] = o3[c] / 2  # X = o_3 / 2, halfway between o_1 and o_3
        point[f"x3_{c + 1}"] = T3[c] / 2  # R_3X + T_3 = T_3 / 2
    return ring, point, {"x": x, "motions": motions}


def exception_witness(seed: int, refutes: bool) -> Witness:
    ring, point, parts = exception_point(seed)
    x, motions = parts["x"], parts["motions"]
    M = m_p(x, motions)
    a2, b2 = row_group(M, 2)
    a3, b3 = row_group(M, 3)
    W = wedge(a2, b2, a3, b3)
    return Witness(
        "p = o_3/2 on the line o_1o_3, x_1, x_3 its images, x_2 an unrelated image: a_3 = b_3 = 0, so all nine "
        "entries of (19)_{23} vanish, but (18)_2 ≠ 0" + (" — (19)_{23} does not imply (18)_2" if refutes else
                                                          ": the exception is real"),
        ring, point,
        zero=[(f"(a_3, b_3)_{k + 1}", v) for k, v in enumerate(a3 + b3)]
        + [(f"W_23[{r + 1},{s + 1}]", W[r][s]) for r in range(3) for s in range(3)],
        nonzero=[("x_2ᵀT̂_2R_2x_1 (18)", bilinear(x[0], x[1], motions[0]))]
        + [(f"x_{i + 1}", dot(x[i], x[i])) for i in range(3)],
        refutes=refutes)


def trilinear_implies_bilinear(exception: bool = True) -> Claim:
    def proof(size: Size) -> list[Step]:
        steps = [s for m in range(2, size.views("points") + 1) for s in implies_steps(m, exception)]
        steps.append(Uses("on the images of a point, a_j = b_j = 0 iff o_1, p, o_j are collinear "
                          "(Corollary 2's row group [−W c_j, c_j])", "corollary-2/rank-zero-line"))
        if exception:
            steps.append(exception_witness(size.seed, False))
        steps.append(points_all_views("every m: M_p is the stack of its row groups", size,
                                      "each identity involves the row groups i and j only (views 1, i, j); "
                                      "renaming the views gives it for every pair in every m"))
        return steps

    return Claim(
        "corollary-1/trilinear-implies-bilinear",
        "(19)_ij ⇒ (18)_i unless p is on the line o_1o_j; (19)_ii ⇒ (18)_i always" if exception else
        "(19)_ij ⇒ (18)_i for all i, j (no exception)",
        "The three-view constraints (19) in general imply the two-view constraints (18), except when "
        "x̂_iT_i = x̂_iR_ix_1 = 0 for some i. … For the second claim, notice that, for i = j, the trilinear Eq. (19) "
        "implies that x̂_iT_i and x̂_iR_ix_1 are linearly dependent, except the case that both vectors are zeros.",
        "Over ℝ, for images x_1, x_i, x_j with x_i ≠ 0 and any cameras, write a_k = x̂_kR_kx_1, b_k = x̂_kT_k (the "
        "columns of row group k of M_p). For i ≠ j: the nine equations (19)_{ij} (W_ij = a_ib_jᵀ − b_ia_jᵀ = 0) imply "
        "(18)_i " + ("unless a_j = b_j = 0 (for corresponding images: p on the line o_1o_j)" if exception else
                     "without exception")
        + "; for i = j, (19)_{ii} implies (18)_i without exception.",
        ("field ℝ (‖a_j‖² + ‖b_j‖² = 0 only if a_j = b_j = 0)", "x_i ≠ 0", "any images (the certificates are "
         "identities in free images)", "generic (symbolic) cameras"),
        proof=proof,
        refute=None if exception else (lambda size: [exception_witness(size.seed, True)]),
        note="The paper's exception 'x̂_iT_i = x̂_iR_ix_1 = 0 for some i' concerns the OTHER view j of the pair: "
             "(19)_{ij} fails to imply (18)_i exactly when row group j vanishes (p on the line o_1o_j), whatever "
             "view i does. With i = j, which (19) includes ('for i, j = 2, 3, …, m'), the entries of (19)_{ii} are "
             "± the components of a_i × b_i = −(18)_i·x_i, so (19)_{ii} implies (18)_i with no exception; the "
             "paper's proof of the second claim says this, while the statement lists an exception.")


# --- corollary-1/trilinear-form ---------------------------------------------------------------------------------


def form_steps(m: int, sign: int = -1) -> list[Step]:
    ring, x, motions = free_images(m)
    M = m_p(x, motions)
    c = cf.point_config(m)
    cams = {i: motions[i - 2] for i in range(2, m + 1)}
    ccams = {i: c.motions[i - 2] for i in range(2, m + 1)}
    im = c.images
    zero = [[0] * 3 for _ in range(3)]
    steps: list[Step] = []
    for i, j in pairs(m, distinct=False):
        F = paper_trilinear(x[0], x[i - 1], x[j - 1], cams[i], cams[j], sign)
        steps.append(Product(f"m = {m}: x̂_{i}(T_{i}x_1ᵀR_{j}ᵀ {'−' if sign < 0 else '+'} R_{i}x_1T_{j}ᵀ)x̂_{j} = "
                             f"[det M_p[(({i}, r), ({j}, s)), :]]_{{r,s}} (free images)", F, None,
                             minors_array(M, i, j), ring))
        Fc = paper_trilinear(im[0], im[i - 1], im[j - 1], ccams[i], ccams[j], sign)
        steps.append(Product(f"m = {m}: (19)_{{{i}{j}}} = 0 on the images x_1 = X, x_k = R_kX + WT_k", Fc, None,
                             zero, c.ring))
    return steps


def form_search(size: Size, sign: int) -> Search:
    def build(m: int):
        c = cf.point_config(m)
        im = c.images
        polys = {}
        for i, j in pairs(m, distinct=False):
            F = paper_trilinear(im[0], im[i - 1], im[j - 1], c.motions[i - 2], c.motions[j - 2], sign)
            polys.update({f"(19)_{i}{j}[{r + 1},{s + 1}]": F[r][s] for r in range(3) for s in range(3)})
        return c.ring, polys

    return vanish_search(f"random exact points: (19) with sign {sign:+d} vanishes", build,
                         list(range(2, size.views("points") + 1)), size.trials, size.seed)


def trilinear_form(sign: int = -1) -> Claim:
    op = "−" if sign < 0 else "+"

    def proof(size: Size) -> list[Step]:
        return [s for m in range(2, size.views("points") + 1) for s in form_steps(m, sign)] + [
            points_all_views("every m: M_p is the stack of its row groups", size,
                             "(19)_{ij} involves views 1, i, j only; the identities for the pairs new at each "
                             "m ≤ the bound are the same identity with the views renamed, so they hold for every m")]

    return Claim(
        "corollary-1/trilinear-form",
        f"(19) x̂_i(T_ix_1ᵀR_jᵀ {op} R_ix_1T_jᵀ)x̂_j = the 2×2 minors of row groups i, j; = 0 on images",
        "Now further consider the ith and jth row groups of the matrix M_p together, we obtain: "
        "(x̂_iR_ix_1)(x̂_jT_j)ᵀ − (x̂_iT_i)(x̂_jR_jx_1)ᵀ = 0 ⇒ x̂_i(T_ix_1ᵀR_jᵀ − R_ix_1T_jᵀ)x̂_j = 0, (19) for "
        "i, j = 2, 3, …, m.",
        f"For m ≥ 2 and views 2 ≤ i, j ≤ m (i = j included): (a) for free images, x̂_i(T_ix_1ᵀR_jᵀ {op} "
        "R_ix_1T_jᵀ)x̂_j has entry (r, s) equal to the 2×2 minor of M_p with rows (i, r), (j, s) in that order (so the "
        "two lines of (19) are the same matrix, with no sign change); (b) it vanishes identically on the images "
        "x_1 = X, x_k = R_kX + WT_k of a point.",
        ("any field", "free images for (a); the images of any point of P³ for (b)", "generic (symbolic) cameras"),
        proof=proof,
        refute=lambda size: [form_search(size, sign)],
        note="Both lines of (19) are the same matrix: (x̂_jv)ᵀ = −vᵀx̂_j turns a_ib_jᵀ − b_ia_jᵀ into "
             "x̂_i(T_ix_1ᵀR_jᵀ − R_ix_1T_jᵀ)x̂_j exactly. For i > j the array is the minors with the row of group i "
             "first, i.e. minus the minors in M_p's row order.")


# --- corollary-1/generators ---------------------------------------------------------------------------------------

GENERATORS_QUOTE = ("Hence the bilinear and trilinear constraints are the generators of the ideal of polynomial "
                    "equations that multiple corresponding images of a point need to satisfy.⁷ … 7. That is any other "
                    "polynomials that the images satisfy must contain these polynomials as factors.")


def generators() -> Claim:
    return Claim(
        "corollary-1/generators",
        "the bilinear and trilinear constraints (all pairs, all triples) generate the ideal of corresponding images",
        GENERATORS_QUOTE,
        "For fixed generic cameras, the ideal of all polynomials in x_1 … x_m vanishing on the corresponding images "
        "of points is generated by the bilinear constraints of all pairs of views and the trilinear constraints of "
        "all triples of views (any view as the reference).",
        ("field ℝ", "fixed generic cameras (checked at seeded exact cameras, m = 3, 4)", "corresponding images"),
        evidence=lambda size: ideal_steps.asked(
            size, "points-pairs-triples", "(18)+(19) of all pairs and triples vs J", ("equal",),
            "(18) of every pair + (19) of every triple (each its own reference) generate J (Singular)")
        + ideal_steps.asked(size, "points-minors", "I₂(M_p) vs J", ("equal-after-saturation by ⟨x1⟩·…",),
                            "the 2×2 minors of M_p generate J only after saturation by every view's irrelevant ideal"),
        note="Decided by Gröbner bases (mvrank ideals points-pairs-triples): equal, as Agarwal–Pryhuber–Thomas (2019) "
             "state for the bifocal and trifocal polynomials. "
             "Footnote 7 ('must contain these polynomials as factors') is not what generating an ideal means: "
             "generating means every vanishing polynomial is a combination Σ qᵢgᵢ, not a multiple of each gᵢ. The "
             "set-theoretic part is corollary-1/two-and-three-view. Read literally, with (18) and (19) exactly as "
             "derived (view 1 the reference in every constraint), the statement is false: "
             "corollary-1/generators-as-written. As ideals the 2×2 minors of M_p need at least a saturation: they "
             "vanish identically when x_1 = 0 (the column x̂_iR_ix_1 is zero) and when some x_i = 0 (row group i is "
             "zero), points that are not images.")


def epipolar_23(x2: Vector, x3: Vector, c2: Camera, c3: Camera) -> Any:
    """x_3ᵀ T̂' R' x_2 with R' = R_3 adj(R_2), T' = det(R_2) T_3 − R_3 adj(R_2) T_2: the epipolar constraint of views
    2 and 3 (det R_2 times the relative motion from frame 2 to frame 3)."""
    adj = transpose(cofactor(c2.R))
    Rp = matmul(c3.R, adj)
    d = det3(c2.R)
    Tp = [d * t - s for t, s in zip(c3.T, matvec(Rp, c2.T), strict=True)]
    return dot(x3, matvec(hat(Tp), matvec(Rp, x2)))


def as_written_witness(seed: int) -> Witness:
    ring, x, motions = free_images(3)
    point = cf.random_point(ring, random.Random(f"corollary-1/generators:{seed}"),
                            fixed={f"x1_{c}": 0 for c in (1, 2, 3)})
    gens = [(f"(18)_{i}", bilinear(x[0], x[i - 1], motions[i - 2])) for i in (2, 3)]
    for i, j in ((2, 2), (2, 3), (3, 2), (3, 3)):
        F = paper_trilinear(x[0], x[i - 1], x[j - 1], motions[i - 2], motions[j - 2])
        gens += [(f"(19)_{i}{j}[{r + 1},{s + 1}]", F[r][s]) for r in range(3) for s in range(3)]
    f = epipolar_23(x[1], x[2], motions[0], motions[1])
    return Witness("m = 3, rational cameras, x_1 = 0, x_2 and x_3 random: every (18)_i and every entry of (19)_ij "
                   "vanishes (each is linear in x_1), but the epipolar constraint f = x_3ᵀT̂'R'x_2 of views 2, 3 "
                   "does not; so f ∉ ((18), (19)) (a combination Σ qᵢgᵢ would vanish there), while f vanishes on "
                   "all corresponding images (the evidence)", ring, point, zero=gens, nonzero=[("f", f)],
                   refutes=True)


def as_written_evidence(size: Size) -> list[Step]:
    c = cf.point_config(3)
    f = epipolar_23(c.images[1], c.images[2], c.motions[0], c.motions[1])
    return [Product("f = x_3ᵀT̂'R'x_2 (R' = R_3 adj R_2, T' = det(R_2)T_3 − R_3 adj(R_2)T_2) vanishes identically "
                    "on the images x_1 = X, x_i = R_iX + WT_i: f is one of the polynomials the images satisfy",
                    [[f]], None, [[0]], c.ring)]


def generators_as_written() -> Claim:
    return Claim(
        "corollary-1/generators-as-written",
        "(18)_i and (19)_ij (view 1 the reference) generate the ideal of corresponding images",
        GENERATORS_QUOTE,
        "For m = 3 (hence for every m ≥ 3, restricting to views 1, 2, 3), the polynomials (18)_i (i = 2, 3) and the "
        "entries of (19)_ij (i, j = 2, 3) as the paper derives them, with view 1 the reference, generate the ideal "
        "of the polynomials in x_1, x_2, x_3 that vanish on all corresponding images (over ℚ[x] with rational "
        "cameras, or over ℚ[x, R, T]).",
        ("field ℝ (or ℚ)", "rational (or symbolic) cameras", "corresponding images"),
        refute=lambda size: [as_written_witness(size.seed)],
        evidence=lambda size: as_written_evidence(size) + ideal_steps.asked(
            size, "points-paper", "(18)+(19) as written vs J", ("equal-after-saturation by ⟨x1⟩",),
            "(18) + (19) as written generate J after saturation by ⟨x1⟩ (Singular)"),
        note="Every term of every (18)_i and (19)_ij contains a coordinate of x_1 (the first column of M_p is linear "
             "in x_1), so their ideal lies in (x_11, x_12, x_13); the epipolar constraint between views 2 and 3 "
             "involves no x_1, vanishes on corresponding images, and is not in that ideal. The paper's list needs "
             "the bilinear constraints of every pair of views (and saturation), which is corollary-1/generators.")


# --- corollary-1/quadrilinear ---------------------------------------------------------------------------------------


def _det(M: Matrix) -> Any:
    """Determinant by Laplace expansion along the first row (small matrices of polynomials)."""
    if len(M) == 1:
        return M[0][0]
    total = M[0][0] - M[0][0]
    for c, a in enumerate(M[0]):
        if a == 0:
            continue
        d = _det([row[:c] + row[c + 1:] for row in M[1:]])
        total = total + a * d if c % 2 == 0 else total - a * d
    return total


def _quadrilinear_ring(off: int | None) -> tuple[Ring, list[Vector], list[Camera], Vector | None]:
    ring0, _, _ = free_images(4)
    names = list(ring0.names) + (vector_names(f"S{off}k1") if off is not None else [])
    ring = Ring(names)
    x = [ring.vec(f"x{i}") for i in range(1, 5)]
    return ring, x, [ring.camera(i) for i in range(2, 5)], (ring.vec(f"S{off}k1") if off is not None else None)


def quadrilinear_lines(x: list[Vector], rows: tuple[int, ...], off: int | None, S: Vector | None) -> list[Vector]:
    """l_k = row rows[k] of x̂_k (a line through x_k); for view `off`, the free line S instead (not through x_k)."""
    return [list(S) if (off == k + 1 and S is not None) else hat(x[k])[rows[k]] for k in range(4)]


def quadrilinear_q(lines: list[Vector], cams: list[Camera]) -> Any:
    """Q = det[l_1ᵀΠ_1; l_2ᵀΠ_2; l_3ᵀΠ_3; l_4ᵀΠ_4] (the point quadrilinear constraint)."""
    return _det([matmul([l], cam.P)[0] for l, cam in zip(lines, cams, strict=True)])


def quadrilinear_step(ring: Ring, x: list[Vector], motions: list[Camera], rows: tuple[int, ...], a: int,
                      off: int | None, S: Vector | None) -> Membership:
    """det G·Q = Σ q·(2×2 minors of M_p), G = [[x_1, e_b, e_c, 0], [0, 0, 0, 1]]: expand det(A G) along its first
    row [0, l_1ᵀe_b, l_1ᵀe_c, 0] (l_1ᵀx_1 = 0), then each 3×3 cofactor along its middle column; its first and
    last columns are rows of M_p."""
    one, zero = ring.const(1), ring.zero()
    cams = [reference(ring)] + motions
    lines = quadrilinear_lines(x, rows, off, S)
    A = [matmul([l], cam.P)[0] for l, cam in zip(lines, cams, strict=True)]
    b, c = [n for n in range(3) if n != a]
    G = [[x[0][r], one if r == b else zero, one if r == c else zero, zero] for r in range(3)] + [
        [zero, zero, zero, one]]
    B = matmul(A, G)
    M = m_p(x, motions)
    gens, quotients = [], []
    for t in (1, 2):  # the first row's entries B[0][1], B[0][2]; cofactor columns (0, 3 − t, 3)
        mid = 3 - t
        for k in range(3):  # the middle column's entry in row k + 1, the 2×2 minor of the other two rows
            p, q = [n for n in range(3) if n != k]
            rp, rq = 3 * p + rows[p + 1], 3 * q + rows[q + 1]
            gens.append(M[rp][0] * M[rq][1] - M[rp][1] * M[rq][0])
            quotients.append((-1) ** t * (-1) ** (k + 1) * B[0][t] * B[k + 1][mid])
    detG = _det(G)
    label = f"l_k = row {tuple(r + 1 for r in rows)} of x̂_k" + (f", l_{off} any line" if off is not None else "")
    return Membership(f"{label}: det G·Q = ±x_1{a + 1}·Q ∈ (2×2 minors of M_p)", quadrilinear_q(lines, cams), gens,
                      quotients, ring, multiplier=detG)


def quadrilinear_steps(size: Size, off: int | None = None) -> list[Step]:
    ring, x, motions, S = _quadrilinear_ring(off)
    choices = list(product(range(3), repeat=4))
    if size.quick:
        choices = [(r, r, r, r) for r in range(3)] + [(0, 1, 2, 0), (2, 0, 1, 1)]
    return [quadrilinear_step(ring, x, motions, rows, a, off, S) for rows in choices for a in range(3)]


def quadrilinear_search(size: Size, off: int | None) -> Search:
    def build(m: int):
        extra = vector_names(f"S{off}k1") if off is not None else []
        c = cf.point_config(4, extra=extra)
        S = c.ring.vec(f"S{off}k1") if off is not None else None
        cams = [reference(c.ring)] + c.motions
        polys = {}
        for rows in product(range(3), repeat=4):
            polys[f"Q{tuple(r + 1 for r in rows)}"] = quadrilinear_q(quadrilinear_lines(c.images, rows, off, S), cams)
        return c.ring, polys

    return vanish_search("random exact points, 4 views: every quadrilinear Q vanishes on corresponding images",
                         build, [4], size.trials, size.seed)


def quadrilinear(off: int | None = None) -> Claim:
    return Claim(
        "corollary-1/quadrilinear",
        "x_1a·Q ∈ (2×2 minors of M_p) for every point quadrilinear Q" + (
            "" if off is None else f" (l_{off} any line)"),
        "The so-called quadrilinear constraints (Triggs, 1995; Shashua and Wolf, 2000), in the point feature case, "
        "do not impose any algebraically independent constraints on the four images other than the trilinear and "
        "bilinear ones.",
        "For m = 4, free images x_1 … x_4, generic cameras, and l_k a row of x̂_k (a line through x_k"
        + ("" if off is None else f"; for view {off}: any line") + "), the quadrilinear "
        "Q = det[l_1ᵀΠ_1; l_2ᵀΠ_2; l_3ᵀΠ_3; l_4ᵀΠ_4] satisfies x_1a·Q ∈ I = (2×2 minors of M_p) for a = 1, 2, 3 "
        "(all 81 choices of rows), so Q ∈ I : (x_11, x_12, x_13)^∞: Q vanishes wherever rank M_p ≤ 1 and x_1 ≠ 0. "
        "For m > 4, each quadrilinear involves four views and is this statement with the views renamed.",
        ("any field", "free images (the certificate is an identity)", "generic (symbolic) cameras",
         "x_1 ≠ 0 (the saturation)"),
        sense="holds-after-saturation",
        proof=lambda size: quadrilinear_steps(size, off),
        refute=lambda size: [quadrilinear_search(size, off)],
        note="'Algebraically independent' is read as membership in the ideal of the bilinear and trilinear "
             "constraints after saturation by x_1: the certificate is x_1a·Q = Σ q·(2×2 minors), from Laplace "
             "expansion of det([l_kᵀΠ_k]·G). Whether Q itself (without the factor x_1a) lies in the ideal is not "
             "decided here (Gröbner bases).")


STATEMENT = Statement("corollary-1", "Algebraic relationships among multiple views of a point", QUOTE,
                      (two_and_three_view(), trilinear_implies_bilinear(), trilinear_form(), generators(),
                       generators_as_written(), quadrilinear()), where="Section 3.1, eqs. (18), (19)")
