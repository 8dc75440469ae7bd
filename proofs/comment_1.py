"""Comment 1 (geometric interpretation of M_p), Section 3.1.

    M_p [1, W]ᵀ = 0:  x̂_iR_ix_1 = −W·x̂_iT_i for every i, with one W;  for x_1 = X/λ_1: M_p [λ_1, 1]ᵀ = 0.

Main results, each a claim of `STATEMENT`:
- ``comment-1/epipolar-normals``: b_i = x̂_iT_i is orthogonal to x_i and T_i, and a_i = x̂_iR_ix_1 to x_i and R_ix_1
  for any images, with T_iᵀa_i = −x_iᵀT̂_iR_ix_1 (eq. 18), zero on corresponding images; so on the images of a
  point both are normals of the epipolar plane span{x_i, T_i} (frame i), a_i × b_i = 0, and a_i = −W·b_i for every
  i with the same W (the scale is the same for all frame pairs);
- ``comment-1/kernel-depth``: for x_1 free, a depth λ_1 (the variable ``D1``), X = λ_1x_1 and
  x_i = λ_1R_ix_1 + T_i: M_p [λ_1, 1]ᵀ = 0 identically; where rank M_p = 1 the kernel is span{[λ_1, 1]}, so the
  depth is k_1/k_2 of any kernel vector. For a point at infinity (W = 0) the kernel is [1, 0]: no finite depth.
"""

from __future__ import annotations

import random

from mvrank.linalg import Matrix, Vector, cross, dot, matvec
from mvrank.matrix import m_p
from mvrank.proofs import configurations as cf
from mvrank.proofs.claims import Claim, Size, Statement
from mvrank.proofs.corollary_1 import bilinear, points_all_views, row_group
from mvrank.proofs.kernel import (
    Inverse,
    Kernel,
    Product,
    Ring,
    Search,
    Step,
    Witness,
    camera_names,
    column,
    vector_names,
)
from mvrank.proofs.lemma_1 import free_images
from mvrank.proofs.searches import vanish_search

QUOTE = ("Notice that x̂_iT_i is the normal to the epipolar plane given by frames 1 and i and so is x̂_iR_ix_1. "
         "Therefore the rank-1 condition not only implies that these two normals are parallel (as obvious from the "
         "epipolar constraint) but also that the scale between these two possible normal vectors is the same for "
         "all frame pairs. In fact, if rank(M_p) = 1, its kernel must be [λ_1, 1]ᵀ ∈ ℝ². Hence the depth of the "
         "point p (relative to the reference frame) is encoded in M_p too.")


# --- comment-1/epipolar-normals ------------------------------------------------------------------------------------


def normals_steps(m: int, sign: int = 1) -> list[Step]:
    """Orthogonality for free images (view m), and on the images of a point: (18) = 0, a_i × b_i = 0 and
    a_i + sign·W b_i = 0 for every view (sign = 1: M_p [1, W]ᵀ = 0)."""
    ring, x, motions = free_images(m)
    M = m_p(x, motions)
    a, b = row_group(M, m)
    cam = motions[m - 2]
    e = bilinear(x[0], x[m - 1], cam)
    frame = [list(x[m - 1]), list(cam.T), matvec(cam.R, x[0])]
    steps: list[Step] = [Product(
        f"m = {m}: [x_{m}, T_{m}, R_{m}x_1]ᵀ·[a_{m}, b_{m}] = [[0, 0], [−e, 0], [0, e]], e = x_{m}ᵀT̂_{m}R_{m}x_1 "
        "(18): b ⊥ x_i, T_i and a ⊥ x_i, R_ix_1 for any images; a ⊥ T_i iff (18) holds",
        frame, [[a[r], b[r]] for r in range(3)], [[0, 0], [-e, 0], [0, e]], ring)]
    c = cf.point_config(m)
    Mc = m_p(c.images, c.motions)
    ac, bc = row_group(Mc, m)
    steps.append(Product(f"m = {m}: on the images x_1 = X, x_i = R_iX + WT_i: (18)_{m} = 0 and a_{m} × b_{m} = 0 "
                         "(the two normals are parallel)",
                         [[bilinear(c.images[0], c.images[m - 1], c.motions[m - 2])]] + column(cross(ac, bc)), None,
                         [[0]] * 4, c.ring))
    steps.append(Product(f"m = {m}: M_p [1, {'' if sign > 0 else '−'}W]ᵀ = 0: a_i = {'−' if sign > 0 else ''}W·b_i "
                         "for every row group i with the same W (the same scale for all frame pairs)",
                         Mc, column([c.ring.const(1), sign * c.W]), [[0]] * len(Mc), c.ring))
    return steps


def normals_search(size: Size, sign: int) -> Search:
    def build(m: int):
        c = cf.point_config(m)
        Mc = m_p(c.images, c.motions)
        return c.ring, {f"(a + {sign:+d}·W b)_{r + 1}": row[0] + sign * c.W * row[1] for r, row in enumerate(Mc)}

    return vanish_search(f"random exact points: a_i + ({sign:+d})·W b_i = 0 in every row group", build,
                         list(range(2, size.views("points") + 1)), size.trials, size.seed)


def epipolar_normals(sign: int = 1) -> Claim:
    s = "−" if sign > 0 else "+"

    def proof(size: Size) -> list[Step]:
        return [st for m in range(2, size.views("points") + 1) for st in normals_steps(m, sign)] + [
            points_all_views("every m: M_p is the stack of its row groups", size,
                             "the orthogonality identities are per view (view m is new at m); M_p [1, W]ᵀ = 0 is "
                             "checked for the whole matrix at each m, and row group i involves view i only")]

    return Claim(
        "comment-1/epipolar-normals",
        f"x̂_iT_i and x̂_iR_ix_1 are normals of the epipolar plane, and x̂_iR_ix_1 = {s}W·x̂_iT_i with one W for all i",
        "Notice that x̂_iT_i is the normal to the epipolar plane given by frames 1 and i and so is x̂_iR_ix_1. "
        "Therefore the rank-1 condition not only implies that these two normals are parallel (as obvious from the "
        "epipolar constraint) but also that the scale between these two possible normal vectors is the same for all "
        "frame pairs.",
        "For every m ≥ 2 and every view i: for any images, b_i = x̂_iT_i ⊥ x_i, T_i and a_i = x̂_iR_ix_1 ⊥ x_i, "
        "R_ix_1, with T_iᵀa_i = −x_iᵀT̂_iR_ix_1. On the images x_1 = X, x_i = R_iX + WT_i of a point, (18) = 0, so "
        "both are orthogonal to x_i and T_i, which span the epipolar plane (in frame i) when p is off the line "
        f"o_1o_i: both are its normals, a_i × b_i = 0, and a_i = {s}W·b_i for every i with the same W.",
        ("any field", "free images for the orthogonality; the images of any point of P³ for the rest",
         "generic (symbolic) cameras"),
        proof=proof,
        refute=lambda size: [normals_search(size, sign)],
        note="x̂_iR_ix_1 is a normal of the epipolar plane only on corresponding images: its dot product with T_i "
             "is −(18). The common scale is −W (−1/λ_1 when the images are scaled so that x_1 = X/λ_1, W = 1; see "
             "comment-1/kernel-depth). Where p is on the line o_1o_i both vectors are zero and 'the normal' is "
             "undefined.")


# --- comment-1/kernel-depth ----------------------------------------------------------------------------------------


def depth_config(m: int) -> tuple[Ring, Vector, object, list[Vector], list]:
    """x_1 free, λ_1 = D1, X = λ_1 x_1, x_i = λ_1 R_i x_1 + T_i (W = 1, depths of views ≥ 2 absorbed)."""
    names = vector_names("x1") + ["D1"] + [n for i in range(2, m + 1) for n in camera_names(i)]
    ring = Ring(names)
    x1, lam = ring.vec("x1"), ring("D1")
    motions = [ring.camera(i) for i in range(2, m + 1)]
    images = [list(x1)] + [[lam * v + t for v, t in zip(matvec(cam.R, x1), cam.T, strict=True)] for cam in motions]
    return ring, x1, lam, images, motions


def depth_kernel(ring: Ring, lam: object, sign: int) -> Matrix:
    return column([lam, ring.const(sign)])


def depth_steps(m: int, seed: int, sign: int = 1) -> list[Step]:
    ring, _, lam, images, motions = depth_config(m)
    M = m_p(images, motions)
    K = depth_kernel(ring, lam, sign)
    zero, one = ring.zero(), ring.const(1)
    point = cf.random_point(ring, random.Random(f"comment-1/depth:{seed}:{m}"))
    MK = [[row[0] * K[0][0] + row[1] * K[1][0]] for row in M]
    return [
        Kernel(f"m = {m}: M_p [λ_1, {sign}]ᵀ = 0 for X = λ_1x_1, x_i = λ_1R_ix_1 + T_i", M, K,
               Inverse("the kernel vector is nonzero (its second entry)", K, [[zero, one * sign]], [one], "",
                       ring), ring),
        Witness(f"m = {m}: at a rational point rank M_p = 1 (so the kernel is exactly span{{[λ_1, {sign}]}}) and "
                f"M_p [λ_1, {sign}]ᵀ = 0: any kernel vector k has k_2 ≠ 0 and λ_1 = {sign}·k_1/k_2", ring, point,
                ranks=[("M_p", M, 1)], zero=[(f"(M_p k)_{r + 1}", e[0]) for r, e in enumerate(MK)],
                nonzero=[("λ_1", lam)])]


def infinity_witness(m: int, seed: int) -> Witness:
    c = cf.point_config(m)
    point = cf.random_point(c.ring, random.Random(f"comment-1/infinity:{seed}:{m}"), fixed={"W": 0})
    M = m_p(c.images, c.motions)
    return Witness(f"m = {m}: a point at infinity (W = 0): rank M_p = 1 with kernel [1, 0] (x̂_iR_ix_1 = 0): no "
                   "finite depth", c.ring, point, ranks=[("M_p", M, 1)],
                   zero=[(f"(M_p [1, 0]ᵀ)_{r + 1}", row[0]) for r, row in enumerate(M)],
                   nonzero=[("x_1ᵀx_1", dot(c.X, c.X))])


def depth_search(size: Size, sign: int) -> Search:
    def build(m: int):
        ring, _, lam, images, motions = depth_config(m)
        M = m_p(images, motions)
        return ring, {f"(M_p k)_{r + 1}": row[0] * lam + row[1] * sign for r, row in enumerate(M)}

    return vanish_search(f"random exact depths and cameras: M_p [λ_1, {sign}]ᵀ = 0", build,
                         list(range(2, size.views("points") + 1)), size.trials, size.seed)


def kernel_depth(sign: int = 1) -> Claim:
    def proof(size: Size) -> list[Step]:
        return [st for m in range(2, size.views("points") + 1) for st in depth_steps(m, size.seed, sign)] + [
            points_all_views("every m: M_p is the stack of its row groups", size,
                             "M_p [λ_1, 1]ᵀ = 0 is row group by row group (x̂_i(λ_1R_ix_1 + T_i) = x̂_ix_i = 0), "
                             "so it holds for every m")]

    return Claim(
        "comment-1/kernel-depth",
        f"rank M_p = 1 ⇒ ker M_p = span{{[λ_1, {sign}]ᵀ}}: the depth λ_1 is encoded in M_p",
        "In fact, if rank(M_p) = 1, its kernel must be [λ_1, 1]ᵀ ∈ ℝ². Hence the depth of the point p (relative "
        "to the reference frame) is encoded in M_p too.",
        f"For every m ≥ 2, x_1 free, a depth λ_1, X = λ_1x_1 and x_i = λ_1R_ix_1 + T_i (any scale of x_i, i ≥ 2): "
        f"M_p [λ_1, {sign}]ᵀ = 0 identically; hence where rank M_p = 1 (generic: the witnesses) the kernel is exactly "
        f"span{{[λ_1, {sign}]}} and λ_1 = {sign}·k_1/k_2 for any kernel vector k.",
        ("any field", "the images of a finite point (W = 1), depth relative to the scale of x_1",
         "generic (symbolic) cameras"),
        proof=proof,
        refute=lambda size: [depth_search(size, sign)],
        evidence=lambda size: [infinity_witness(m, size.seed) for m in range(2, size.views("points") + 1)],
        note="The kernel is defined up to scale ('must be [λ_1, 1]ᵀ' means spanned by it), and λ_1 is the depth "
             "relative to the given scale of x_1 (X = λ_1x_1; with x_1 = [x, y, 1] it is the Z-coordinate); the "
             "scales of x_2 … x_m do not matter. For a point at infinity the kernel is [1, 0] (no finite depth): "
             "a non-refuting witness. Where rank M_p = 0 (Corollary 2) the kernel is ℝ² and the depth is not "
             "encoded.")


STATEMENT = Statement("comment-1", "Geometric interpretation of M_p", QUOTE,
                      (epipolar_normals(), kernel_depth()), where="Section 3.1, Comment 1")
