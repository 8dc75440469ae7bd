"""Corollary 4 (degenerate configurations for line features).

    Given m coimages of a line, they correspond to a unique line in 3-D if rank(M_l) = 1. If rank(M_l) = 0, i.e.
    M_l = 0, the line is determined up to a plane on which all the camera centres must lie (Fig. 3).

Main results, each a claim of `STATEMENT`:
- ``corollary-4/rank-one-unique``: rank M_l = 1 ⇒ rank N_l = 2 (Lemma 2) ⇒ ker N_l = span([X; W], [V; 0]): the
  preimage is L itself (possibly a line at infinity, Remark 1); attained generically (witness);
- ``corollary-4/rank-zero-plane``: for the coimages of a line with l_1 ≠ 0 and invertible R_i, M_l = 0 iff every
  centre o_i lies on the plane π = [l_1; 0] through o_1 and L: row_i(M_l) = c_i·[W Vᵀ, 1] with c_i = l_iᵀT_i
  (Comment 2), c_i = l_1ᵀ adj(R_i) T_i (det(Ra, Rb, T) = det(a, b, adj(R)T)), and the centre
  o_i = [−adj(R_i)T_i; det R_i] has π·o_i = −c_i.
"""

from __future__ import annotations

import random
from typing import Any

from mvrank.linalg import Matrix, Vector, cross, dot, matvec
from mvrank.proofs import configurations as cf
from mvrank.proofs.claims import Claim, Size, Statement
from mvrank.proofs.kernel import Product, Ring, Step, Sweep, Uses, Witness
from mvrank.proofs.lemma_2 import config_matrices, kernel_steps
from mvrank.proofs.searches import rank_search

QUOTE = ("Given m vectors in R³ representing coimages of a line with respect to m camera frames, they correspond to a "
         "unique line in the 3-D space if the rank of the matrix M_l relative to any of the camera frames is 1. If "
         "its rank is 0, i.e., M_l = 0, then the line is determined up to a plane on which all the camera centers "
         "must lie, as shown in Fig. 3.")
QUOTE_ONE = ("they correspond to a unique line in the 3-D space if the rank of the matrix M_l relative to any of the "
             "camera frames is 1.")
QUOTE_ZERO = ("If its rank is 0, i.e., M_l = 0, then the line is determined up to a plane on which all the camera "
              "centers must lie")


def adjugate(R: Matrix) -> Matrix:
    """adj(R), rows c_2 × c_3, c_3 × c_1, c_1 × c_2 of R's columns c_k (adj(R) R = det(R) I)."""
    cols = [[R[r][c] for r in range(3)] for c in range(3)]
    return [cross(cols[1], cols[2]), cross(cols[2], cols[0]), cross(cols[0], cols[1])]


def det3(R: Matrix) -> Any:
    cols = [[R[r][c] for r in range(3)] for c in range(3)]
    return dot(cols[0], cross(cols[1], cols[2]))


# --- corollary-4/rank-one-unique ----------------------------------------------------------------------------------


def unique_witness(m: int, seed: int, n_rank: int) -> Witness:
    c, Ml, Nl = config_matrices(m)
    point = cf.random_point(c.ring, random.Random(f"corollary-4/unique:{seed}:{m}"))
    return Witness(f"m = {m}: a rational line and cameras with rank M_l = 1 and rank N_l = {n_rank}", c.ring, point,
                   ranks=[("M_l", Ml, 1), ("N_l", Nl, n_rank)])


def rank_one_unique(n_rank: int = 2) -> Claim:
    def proof(size: Size) -> list[Step]:
        views = range(2, size.views("lines") + 1)
        return [Uses("rank M_l = 1 ⇒ rank N_l = 2 (rank identity, l_1 ≠ 0)", "lemma-2/rank-identity")] + [
            s for m in views for s in kernel_steps(m)[:2]] + [unique_witness(m, size.seed, n_rank) for m in views]

    def refute(size: Size) -> list[Step]:
        def build(m: int):
            c, Ml, Nl = config_matrices(m)
            return c.ring, {"M_l": Ml, "N_l": Nl}

        return [rank_search(f"random exact lines and cameras: rank M_l = 1 ⇒ rank N_l = {n_rank}", build,
                            list(range(2, size.views("lines") + 1)),
                            lambda r, m: r["M_l"] != 1 or r["N_l"] == n_rank, size.trials, size.seed)]

    return Claim(
        "corollary-4/rank-one-unique", f"rank M_l = 1 ⇒ rank N_l = {n_rank}: a unique preimage line", QUOTE_ONE,
        "For every m ≥ 2 and coimages with l_1 ≠ 0: if rank M_l = 1 then rank N_l = 2, so ker N_l ⊂ ℝ⁴ is "
        "two-dimensional, i.e. the points X with N_l X = 0 form one projective line; for the coimages of a line L "
        "through [X, W] with direction [V, 0] that kernel is span([X; W], [V; 0]) = L. Rank 1 is attained "
        "(generic witness).",
        ("field ℝ", "l_1 ≠ 0", "any cameras"), proof=proof, refute=refute,
        note="'Relative to any of the camera frames' needs the reference coimage nonzero (L not through the "
             "reference centre). The unique line may lie at infinity (W = 0 and a kernel of two points at "
             "infinity, Remark 1): 'a unique line in the 3-D space' is a line of P³.")


# --- corollary-4/rank-zero-plane ----------------------------------------------------------------------------------


def centre(cam) -> Vector:
    """o_i = [−adj(R_i) T_i; det R_i] in homogeneous coordinates (= [−R_i⁻¹T_i; 1] up to det R_i)."""
    return [-e for e in matvec(adjugate(cam.R), cam.T)] + [det3(cam.R)]


def plane_steps(m: int) -> list[Step]:
    c, _, _ = config_matrices(m)
    ring = c.ring
    one, zero = ring.const(1), ring.zero()
    l = c.coimages
    l1 = l[0]
    cs = [dot(li, cam.T) for li, cam in zip(l[1:], c.motions, strict=True)]
    pi = [list(l1) + [zero]]
    return [
        Product(f"m = {m}: c_i = l_iᵀT_i = l_1ᵀ adj(R_i) T_i for i = 2 … {m} (det(R a, R b, T) = det(a, b, adj(R) T) "
                "with l_1 = X × V)", [cs], None, [[dot(l1, matvec(adjugate(cam.R), cam.T)) for cam in c.motions]],
                ring),
        *[Product(f"m = {m}, view {i + 2}: Π_{i + 2}·o_{i + 2} = 0 with o_i = [−adj(R_i)T_i; det R_i] "
                  "(R adj(R) = det(R) I): o_i is the centre of camera i (a finite point where det R_i ≠ 0)",
                  cam.P, [[e] for e in centre(cam)], [[zero]] * 3, ring) for i, cam in enumerate(c.motions)],
        Product(f"m = {m}: π = [l_1ᵀ, 0] contains o_1 = [0, 0, 0, 1] and L (X_o = [X; W], v = [V; 0]): the plane "
                "of o_1 and L", pi, [[c.X[r], c.V[r], zero] for r in range(3)] + [[c.W, zero, one]], [[zero] * 3],
                ring),
        Product(f"m = {m}: π·o_i = −c_i for i = 2 … {m}: o_i ∈ π ⇔ l_iᵀT_i = 0 ⇔ row_i(M_l) = c_i·[W V, 1] = 0",
                pi, [[centre(cam)[r] for cam in c.motions] for r in range(4)], [[-ci for ci in cs]], ring),
    ]


def _on_plane_sampler(ring: Ring, rng: random.Random) -> dict[str, Any]:
    """A random line; with probability 1/2 every centre o_i = αX + βV on the plane of o_1 and L (T_i = −R_i o_i)."""
    point = cf.random_point(ring, rng)
    if rng.random() < 0.5:
        X = [point[f"X_{k}"] for k in (1, 2, 3)]
        V = [point[f"V_{k}"] for k in (1, 2, 3)]
        views = sorted({int(n[1:].split("_")[0]) for n in ring.names if n.startswith("T")})
        for i in views:
            a, b = cf.rational(rng), cf.rational(rng)
            o = [a * x + b * v for x, v in zip(X, V, strict=True)]
            R = [[point[f"R{i}_{r}{c}"] for c in (1, 2, 3)] for r in (1, 2, 3)]
            T = [-e for e in matvec(R, o)]
            point.update({f"T{i}_{k}": T[k - 1] for k in (1, 2, 3)})
    return point


def rank_zero_plane() -> Claim:
    def proof(size: Size) -> list[Step]:
        return [Uses("row_i(M_l) = l_iᵀT_i·[σW V, 1] (here σ = 1)", "comment-2/direction"),
                Uses("M_l = 0 ⇒ rank N_l = 1, so ker N_l (dimension 3) is the kernel of its first row [l_1ᵀ, 0]: the "
                     "plane π", "lemma-2/rank-identity")] + [
            s for m in range(2, size.views("lines") + 1) for s in plane_steps(m)]

    def refute(size: Size) -> list[Step]:
        def build(m: int):
            c, Ml, _ = config_matrices(m)
            l1 = c.coimages[0]
            incidence = [[dot(l1, matvec(adjugate(cam.R), cam.T)) for cam in c.motions]]  # −π·o_i
            return c.ring, {"M_l": Ml, "π·o_i": incidence}

        return [rank_search("random exact lines, centres on the plane of o_1 and L half of the time: M_l = 0 ⇔ every "
                            "π·o_i = 0", build, list(range(2, size.views("lines") + 1)),
                            lambda r, m: (r["M_l"] == 0) == (r["π·o_i"] == 0), size.trials, size.seed,
                            _on_plane_sampler)]

    return Claim(
        "corollary-4/rank-zero-plane", "M_l = 0 iff every centre lies on the plane of o_1 and L", QUOTE_ZERO,
        "For every m ≥ 2, the line L through [X, W] with direction [V, 0], l_1 = X × V ≠ 0, coimages "
        "l_i = (R_i X + W T_i) × R_i V, and invertible R_i: M_l = 0 ⇔ l_iᵀT_i = 0 for every i ⇔ every centre o_i "
        "lies on the plane π = [l_1; 0] through o_1 and L; then rank N_l = 1 and ker N_l = π, so every line of π "
        "(through o_1 or not) is a preimage.",
        ("field ℝ", "l_1 ≠ 0 (L not through o_1)", "R_i invertible (finite centres)", "coimages of one line"),
        proof=proof, refute=refute,
        evidence=lambda size: [Sweep("exact scenes: lines, lines with coplanar centres, and lines 10⁻ᵏ off that plane",
                                     ["line-coplanar-centres", "near-line-coplanar-centres", "lines"], size.scenes,
                                     size.seed)],
        note="With det R_i = 0 the centre o_i = [−adj(R_i)T_i; 0] is at infinity and 'lies on π' reads "
             "projectively (π·o_i = −c_i still). The plane is π = [l_1; 0]: it exists because the reference centre "
             "o_1 is on it by construction; 'all the camera centers' therefore means o_2 … o_m.")


STATEMENT = Statement("corollary-4", "Degenerate configurations for line features", QUOTE,
                      (rank_one_unique(), rank_zero_plane()), where="Section 3.2, Corollary 4, Fig. 3")
