"""Corollary 2 (degenerate configurations for point features), Fig. 2.

    rank M_p = 1 ⇒ a unique preimage;    M_p = 0 ⟺ p and every camera centre lie on one line through o_1.

Main results, each a claim of `STATEMENT`:
- ``corollary-2/rank-one-unique``: for images with every x_i ≠ 0, rank M_p = 1 ⇒ rank N_p = m + 3 (Lemma 1), so
  the solutions of N_p u = 0 form the line spanned by u = [X; W; −λ] (eq. 12): one preimage up to scale. The case
  p = o_2 (x_2 any image, not the image of p) still has rank M_p = 1 and the unique solution o_2 with λ_2 = 0;
- ``corollary-2/rank-zero-line``: for the images x_1 = X, x_i = R_iX + WT_i of a point and R_i invertible, row
  group i of M_p is [W·(T_i × R_iX), R_iX × T_i] = [−W c_i, c_i], and det(R_i)·c_i = cof(R_i)(X × adj(R_i)T_i)
  with cof(R_i) invertible, so M_p = 0 ⟺ X ∥ adj(R_i)T_i for every i ⟺ o_1, p, o_i are collinear for every i.
  Without invertible R_i the claim fails only for Π_i of rank 2 (a line of centres): a witness.
"""

from __future__ import annotations

import random
from typing import Any

import flint

from mvrank.geometry import Camera
from mvrank.linalg import Matrix, cross, det3, matmul, matvec, transpose
from mvrank.matrix import m_p, n_p
from mvrank.proofs import configurations as cf
from mvrank.proofs.claims import Claim, Size, Statement
from mvrank.proofs.corollary_1 import cofactor, points_all_views
from mvrank.proofs.kernel import BlockRank, Inverse, Kernel, Product, Ring, Step, Sweep, Uses, Witness, column
from mvrank.proofs.lemma_1 import free_images, reference

QUOTE = ("Given m images corresponding to a point p ∈ ℝ³ relative to m camera frames, they correspond to images of "
         "a unique point in the 3-D space if the rank of the M_p matrix (relative to any of the camera frames) is 1. "
         "If its rank is 0, i.e. M_p = 0, the point p is determined up to a line where all the camera centers must "
         "lie on, as shown in Fig. 2.")


def rotation_values(point: dict[str, Any], i: int) -> Matrix:
    return [[point[f"R{i}_{r}{c}"] for c in (1, 2, 3)] for r in (1, 2, 3)]


def baseline_point(ring: Ring, m: int, seed: int) -> dict[str, Any]:
    """A rational point of `point_config(m)`: p = t·d and every centre o_i = s_i·d on one line through o_1."""
    rng = random.Random(f"corollary-2/baseline:{seed}:{m}")
    point = cf.random_point(ring, rng)
    d = [flint.fmpq(rng.randint(1, 5)), flint.fmpq(rng.randint(-5, -1)), flint.fmpq(rng.randint(1, 5))]
    for i in range(2, m + 1):
        o = [flint.fmpq(i) * c for c in d]  # s_i = i
        T = [-v for v in matvec(rotation_values(point, i), o)]  # Π_i [o; 1] = 0
        point.update({f"T{i}_{r + 1}": T[r] for r in range(3)})
    point.update({f"X_{c + 1}": flint.fmpq(1, 2) * d[c] for c in range(3)})  # t = 1/2, not a centre
    point["W"] = flint.fmpq(1)
    return point


# --- corollary-2/rank-one-unique ---------------------------------------------------------------------------------


def kernel_vector(c: cf.PointConfig) -> Matrix:
    one = c.ring.const(1)
    return column(list(c.X) + [c.W] + [-one] * c.m)


def generic_witness(m: int, seed: int, rank: int) -> Witness:
    c = cf.point_config(m)
    point = cf.random_point(c.ring, random.Random(f"corollary-2/generic:{seed}:{m}"))
    N = n_p([reference(c.ring)] + c.motions, c.images)
    Nu = matmul(N, kernel_vector(c))
    return Witness(f"m = {m}: at a rational point, rank M_p = {rank} and rank N_p = m + {2 + rank}: the solutions of "
                   f"N_p u = 0 form a space of dimension {2 - rank}, which contains u = [X; W; −1 … −1]",
                   c.ring, point, ranks=[("M_p", m_p(c.images, c.motions), rank), ("N_p", N, m + 2 + rank)],
                   zero=[(f"(N_p u)_{r + 1}", row[0]) for r, row in enumerate(Nu)],
                   nonzero=[(f"x_{i + 1}ᵀx_{i + 1}", sum(v * v for v in x)) for i, x in enumerate(c.images)])


def baseline_witness(m: int, seed: int, refutes: bool) -> Witness:
    """p and every centre on one line through o_1: M_p = 0 and a 2-dimensional space of solutions of N_p u = 0."""
    c = cf.point_config(m)
    point = baseline_point(c.ring, m, seed)
    N = n_p([reference(c.ring)] + c.motions, c.images)
    return Witness(f"m = {m}: p = d/2 and the centres o_i = i·d on one line through o_1 (Fig. 2): rank M_p = 0, "
                   f"rank N_p = m + 2, so N_p u = 0 has a 2-dimensional solution space: "
                   + ("the preimage is not unique" if refutes else "p is determined only up to the line"),
                   c.ring, point, ranks=[("M_p", m_p(c.images, c.motions), 0), ("N_p", N, m + 2)],
                   nonzero=[(f"x_{i + 1}ᵀx_{i + 1}", sum(v * v for v in x)) for i, x in enumerate(c.images)],
                   refutes=refutes)


def centre_witness(seed: int) -> Witness:
    """p = o_2, x_1 and x_3 its images, x_2 any image: rank M_p = 1, the unique solution is o_2 with λ_2 = 0."""
    ring, x, motions = free_images(3)
    rng = random.Random(f"corollary-2/centre:{seed}")
    point = cf.random_point(ring, rng)
    R2, R3 = rotation_values(point, 2), rotation_values(point, 3)
    T2, T3 = ([point[f"T{i}_{r}"] for r in (1, 2, 3)] for i in (2, 3))
    o2 = [-v for v in matvec(transpose(R2), T2)]  # R_2 rotation: o_2 = −R_2ᵀT_2
    x3 = [a + b for a, b in zip(matvec(R3, o2), T3, strict=True)]
    point.update({f"x1_{c + 1}": o2[c] for c in range(3)})
    point.update({f"x3_{c + 1}": x3[c] for c in range(3)})
    N = n_p([reference(ring)] + motions, x)
    u = column(o2 + [1, -1, 0, -1])  # λ_1 = 1, λ_2 = 0, λ_3 = 1
    Nu = matmul(N, ring.lift(u))
    image2 = [a + b for a, b in zip(matvec(motions[0].R, o2), motions[0].T, strict=True)]
    return Witness("p = o_2 (the centre of camera 2), x_1, x_3 its images and x_2 an arbitrary image: rank M_p = 1 "
                   "and rank N_p = m + 3; the unique solution u = [o_2; 1; −1, 0, −1] has λ_2 = 0 and Π_2[o_2; 1] = 0 "
                   "(p has no image in view 2): x_2 is not an image of the preimage", ring, point,
                   ranks=[("M_p", m_p(x, motions), 1), ("N_p", N, 6)],
                   zero=[(f"(N_p u)_{r + 1}", row[0]) for r, row in enumerate(Nu)]
                   + [(f"(Π_2[o_2; 1])_{r + 1}", v) for r, v in enumerate(image2)],
                   nonzero=[(f"x_{i + 1}ᵀx_{i + 1}", sum(v * v for v in xi)) for i, xi in enumerate(x)])


def rank_one_unique(rank: int = 1) -> Claim:
    def proof(size: Size) -> list[Step]:
        return [Uses(f"rank M_p = {rank} ⇒ rank N_p = m + {2 + rank} (every x_i ≠ 0, over ℝ)", "lemma-1/rank-identity"),
                Uses("u = [X; W; −λ] ≠ 0 solves N_p u = 0 (eq. 12)", "lemma-1/upper-bound")] + [
            generic_witness(m, size.seed, rank) for m in range(2, size.views("points") + 1)]

    return Claim(
        "corollary-2/rank-one-unique",
        f"rank M_p = {rank} ⇒ the preimage is unique (N_p u = 0 has a 1-dimensional solution space)",
        "Given m images corresponding to a point p ∈ ℝ³ relative to m camera frames, they correspond to images of "
        "a unique point in the 3-D space if the rank of the M_p matrix (relative to any of the camera frames) is 1.",
        f"For every m ≥ 2, the images x_1 = X, x_i = R_iX + WT_i of a point of P³ with every x_i ≠ 0 (over ℝ), frame 1 "
        f"the reference: if rank M_p = {rank} then rank N_p = m + {2 + rank} (Lemma 1), so the solutions of N_p u = 0 "
        f"form a space of dimension {2 - rank}; it contains u = [X; W; −λ] ≠ 0 (eq. 12), so when the dimension is 1 "
        "every solution is a multiple of u and [X; W] is the only preimage up to scale. The witnesses show that "
        f"rank M_p = {rank} occurs for every m (the hypothesis is not vacuous).",
        ("field ℝ", "every image x_i ≠ 0", "frame 1 the reference (Π_1 = [I, 0]); other frames by renaming",
         "any cameras"),
        proof=proof,
        refute=(lambda size: [baseline_witness(3, size.seed, True)]) if rank != 1 else None,
        evidence=(lambda size: [centre_witness(size.seed)]) if rank == 1 else None,
        note="'Unique' means unique up to scale, as a point of P³ (a point at infinity included). 'Images "
             "corresponding to a point' excludes p = o_i (no image in view i), but the rank test does not see it: "
             "for p = o_2 with x_2 any nonzero vector, rank M_p = 1 and the unique preimage is o_2, with depth "
             "λ_2 = 0 in view 2, so x_2 is not its image (a non-refuting witness). 'Relative to any of the camera "
             "frames' is read as: with any frame as the reference, by renaming the views; the certificates use "
             "frame 1.")


# --- corollary-2/rank-zero-line ------------------------------------------------------------------------------------


def singular_config(m: int) -> cf.PointConfig:
    """`point_config(m)` with R_2 = [r_1, r_2, r_1 + r_2] (columns): the hypothesis 'R_i invertible' dropped."""
    c = cf.point_config(m)
    R = c.motions[0].R
    Rs = [[R[r][0], R[r][1], R[r][0] + R[r][1]] for r in range(3)]
    return cf.PointConfig(c.ring, m, c.X, c.W, [Camera(Rs, c.motions[0].T)] + c.motions[1:])


def line_steps(m: int, invertible: bool = True) -> list[Step]:
    c = cf.point_config(m) if invertible else singular_config(m)
    ring, X, W = c.ring, c.X, c.W
    one, zero = ring.const(1), ring.zero()
    M = m_p(c.images, c.motions)
    target = []
    for cam in c.motions:
        RX = matvec(cam.R, X)
        ci = cross(RX, cam.T)
        TR = cross(cam.T, RX)
        target += [[W * TR[r], ci[r]] for r in range(3)]
    steps: list[Step] = [Product(f"m = {m}: row group i of M_p is [W·(T_i × R_iX), R_iX × T_i] = [−W c_i, c_i]: "
                                 "M_p = 0 ⟺ every c_i = R_iX × T_i = 0", M, None, target, ring)]
    views = range(2, m + 1) if not invertible else [m]
    for i in views:
        cam = c.motions[i - 2]
        R, T = cam.R, cam.T
        cof = cofactor(R)
        adj = transpose(cof)
        d = det3(R)
        v = matvec(adj, T)
        ci = cross(matvec(R, X), T)
        steps.append(Product(f"m = {m}, i = {i}: det(R_i)·c_i = cof(R_i)(X × adj(R_i)T_i) "
                             "((Ra) × (Rb) = cof(R)(a × b) with b = adj(R)T, Rb = det(R)T)",
                             column([d * e for e in ci]), None, column(matvec(cof, cross(X, v))), ring))
        steps.append(Inverse(f"m = {m}, i = {i}: R_iᵀ·cof(R_i) = det(R_i)·I: cof(R_i) is invertible, so c_i = 0 ⟺ "
                             "X × adj(R_i)T_i = 0", cof, transpose(R), [d] * 3, "det R_i ≠ 0", ring))
        o = column([-e for e in v] + [d])
        steps.append(Kernel(f"m = {m}, i = {i}: Π_i o_i = 0 with o_i = [−adj(R_i)T_i; det R_i] ≠ 0 (the centre; "
                            "rank Π_i = 3 as R_i is invertible)", cam.P, o,
                            Inverse("o_i ≠ 0 (its last entry is det R_i)", o, [[zero, zero, zero, one]], [d],
                                    "det R_i ≠ 0", ring), ring))
        P = [[zero, X[r], -v[r]] for r in range(3)] + [[one, W, d]]
        steps.append(BlockRank(f"m = {m}, i = {i}: rank [o_1, p, o_i] = 1 + rank [X, −adj(R_i)T_i]: o_1, p, o_i are "
                               "collinear ⟺ X × adj(R_i)T_i = 0", P, [3, 0, 1, 2], [0, 1, 2], 1, ring,
                               target=[[X[r], -v[r]] for r in range(3)]))
    return steps


def singular_witness(seed: int) -> Witness:
    """R_2 singular with T_2 = R_2y (rank Π_2 = 2, a line of centres) and X = k + y (R_2k = 0): M_p = 0, yet o_1, p
    and the centres of Π_2 span a plane."""
    c = cf.point_config(2)
    rng = random.Random(f"corollary-2/singular:{seed}")
    point = cf.random_point(c.ring, rng, rotations=False)
    R = rotation_values(point, 2)
    for r in range(3):
        R[r][2] = R[r][0] + R[r][1]
        point[f"R2_{r + 1}3"] = R[r][2]
    k = [flint.fmpq(1), flint.fmpq(1), flint.fmpq(-1)]
    y = [cf.rational(rng) for _ in range(3)]
    T = matvec(R, y)
    point.update({f"T2_{r + 1}": T[r] for r in range(3)})
    point.update({f"X_{r + 1}": k[r] + y[r] for r in range(3)})
    point["W"] = flint.fmpq(1)
    P = c.motions[0].P
    centres = [list(k) + [0], list(y) + [-1]]
    span = [[0, 0, 0, 1], [point[f"X_{r}"] for r in (1, 2, 3)] + [1]] + centres
    return Witness("R_2 singular, T_2 = R_2y: Π_2 has rank 2 and the line of centres [k; 0], [y; −1]; p = [k + y; 1]: "
                   "M_p = 0 but o_1, p and the centres span a plane, not a line (o_1 is not a centre of Π_2)",
                   c.ring, point,
                   ranks=[("M_p", m_p(c.images, c.motions), 0), ("Π_2", P, 2),
                          ("[o_1, p, centres of Π_2]", transpose(c.ring.lift(span)), 3)],
                   zero=[(f"(Π_2·centre {n + 1})_{r + 1}", e[0]) for n, o in enumerate(centres)
                         for r, e in enumerate(matmul(P, c.ring.lift(column(o))))],
                   nonzero=[("x_1ᵀx_1", sum(v * v for v in c.images[0])),
                            ("T_2ᵀT_2 (Π_2 o_1 ≠ 0)", sum(t * t for t in c.motions[0].T))],
                   refutes=True)


def rank_zero_line(invertible: bool = True) -> Claim:
    def proof(size: Size) -> list[Step]:
        return [s for m in range(2, size.views("points") + 1) for s in line_steps(m, invertible)] + [
            points_all_views("every m: M_p is the stack of its row groups", size,
                             "M_p = 0 ⟺ every row group is zero, and row group i is [−W c_i, c_i] with c_i = 0 ⟺ "
                             "o_1, p, o_i collinear, an identity in view i alone: it holds for every view of every m")]

    def evidence(size: Size) -> list[Step]:
        return [Sweep("exact scenes: p on the line of the centres and coincident centres give rank 0, the same "
                      "moved off the line (near) and generic points give rank 1",
                      ["point-on-baseline", "coincident-centres", "near-point-on-baseline",
                       "near-coincident-centres", "points"], size.scenes, size.seed),
                baseline_witness(3, size.seed, False)]

    return Claim(
        "corollary-2/rank-zero-line",
        "M_p = 0 ⟺ o_1, p, o_i collinear for every i" + ("" if invertible else " (R_i any, possibly singular)"),
        "If its rank is 0, i.e. M_p = 0, the point p is determined up to a line where all the camera centers must "
        "lie on, as shown in Fig. 2.",
        "For every m ≥ 2, a point p = [X; W] of P³ with X ≠ 0 and its images x_1 = X, x_i = R_iX + WT_i, with "
        + ("every R_i invertible" if invertible else "R_i arbitrary (possibly singular)")
        + ": M_p = 0 iff for every i the points o_1 = [0; 1], p and the centre o_i of Π_i are collinear, i.e. p and "
        "every centre lie on one line through o_1 (Fig. 2); there rank N_p = m + 2 (Lemma 1), so p is determined "
        "only up to that line (the evidence witness).",
        ("any field", "the images of one point, X ≠ 0 (x_1 ≠ 0)", "every R_i invertible" if invertible else
         "R_i arbitrary", "generic (symbolic) cameras"),
        proof=proof,
        refute=None if invertible else (lambda size: [singular_witness(size.seed)]),
        evidence=evidence if invertible else None,
        note="Row group i is [−W c_i, c_i] with c_i = R_iX × T_i, so M_p = 0 exactly when every c_i = 0. The "
             "hypothesis 'R_i invertible' can be weakened to rank Π_i = 3 (a genuine camera): with R_i singular the "
             "centre is [k; 0] at infinity (R_ik = 0, T_i ∉ range R_i) and c_i = 0 ⟺ R_iX ∈ span T_i ⟺ X ∥ k, still "
             "collinear; so no counterexample exists with rank Π_i = 3. Dropping it altogether fails only for rank "
             "Π_i = 2 (T_i ∈ range R_i, a line of centres), where M_p = 0 on a whole plane through o_1 (the witness "
             "of the variant without the hypothesis). When all T_i = 0 every centre is o_1 and the line is o_1p.")


STATEMENT = Statement("corollary-2", "Degenerate configurations for point features", QUOTE,
                      (rank_one_unique(), rank_zero_line()), where="Section 3.1, Fig. 2")
