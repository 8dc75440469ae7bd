"""Lemma 1 (rank condition for point features), eq. (17).

    0 ≤ rank(M_p) = rank(N_p) − (m + 2) ≤ 1.

Main results, each a claim of `STATEMENT`:
- ``lemma-1/rank-identity``: rank(M_p) = rank(N_p) − (m + 2) for all images with every x_i ≠ 0 over ℝ
  (corresponding or not), by the paper's reduction N_p → [[I, 0], [R, N'_p]] → D_p N'_p → M_p;
- ``lemma-1/upper-bound``: rank(M_p) ≤ 1 for the images of one point (any point of P³), from the kernel vector
  u = [X; −λ] of N_p (eq. 12) and the rank identity, and directly from M_p [1, W]ᵀ = 0;
- ``lemma-1/ideal``: the same reduction as ideals (Singular): equal after saturation by irrelevant ideals, without
  the x_iᵀx_i of the proof;
- ``lemma-1/generic-rank``: rank(M_p) = 1 and rank(N_p) = m + 3 for generic configurations.
"""

from __future__ import annotations

import random
from typing import Any

from mvrank.geometry import Camera, hat
from mvrank.linalg import Matrix, Vector, dot, matvec
from mvrank.matrix import Pattern, m_p, n_p
from mvrank.proofs import configurations as cf
from mvrank.proofs import ideal_steps
from mvrank.proofs.claims import Claim, Size, Statement
from mvrank.proofs.kernel import (
    AllViews,
    BlockRank,
    Inverse,
    Kernel,
    Product,
    Ring,
    Step,
    Uses,
    Witness,
    block_diag,
    column,
)
from mvrank.proofs.searches import rank_search
from mvrank.symbolic.symbols import symbol_names

QUOTE = ("Matrices N_p and M_p satisfy: 0 ≤ rank(M_p) = rank(N_p) − (m+2) ≤ 1. (17) Therefore rank(N_p) is "
         "either m+3 or m+2, depending on whether rank(M_p) is 1 or 0, respectively.")


def points_pattern(m: int) -> Pattern:
    return Pattern("point", tuple(("point",) for _ in range(m - 1)))


def reference(ring: Ring) -> Camera:
    """Π_1 = [I, 0] (eq. 15) over the ring."""
    one, zero = ring.const(1), ring.zero()
    return Camera([[one if r == c else zero for c in range(3)] for r in range(3)], [zero] * 3)


# --- lemma-1/rank-identity: the paper's reduction ---------------------------------------------------------------


def free_images(m: int) -> tuple[Ring, list[Vector], list[Camera]]:
    """Free images x_1 … x_m and generic cameras (names of `mvrank.symbolic.symbols`)."""
    ring = Ring(symbol_names(points_pattern(m)))
    x = [ring.vec(f"x{i}") for i in range(1, m + 1)]
    return ring, x, [ring.camera(i) for i in range(2, m + 1)]


def reduction_steps(m: int, hyp: str = "every x_i ≠ 0 (xᵢᵀxᵢ > 0 over ℝ)") -> list[Step]:
    """N_p → N_p E = [[I, 0], [R, N'_p]] → D_p N'_p → M_p (Section 3.1), for m views; `hyp` is the hypothesis that
    makes the xᵢᵀxᵢ nonzero (empty: not granted, and the inverse steps fail)."""
    ring, x, motions = free_images(m)
    one, zero = ring.const(1), ring.zero()
    cams = [reference(ring)] + motions
    N = n_p(cams, x)  # eq. (11): 3m × (m + 4)
    n = m + 4
    # E: the column operation that clears x_1 from the first block row: col5 ← Σ_k x_1k col_k − col5.
    E = [[one if r == c else zero for c in range(n)] for r in range(n)]
    for k in range(3):
        E[k][4] = x[0][k]
    E[3][4], E[4][4] = zero, -one
    # N'_p = [T_i | R_i x_1 | diag(x_2 … x_m)] ∈ R^{3(m−1) × (m+1)}
    Np = []
    for i, cam in enumerate(motions):
        Rx1 = matvec(cam.R, x[0])
        for r in range(3):
            Np.append([cam.T[r], Rx1[r]] + [x[i + 1][r] if j == i else zero for j in range(m - 1)])
    N1 = [[one if r == c else zero for c in range(3)] + [zero] * (m + 1) for r in range(3)]
    for i, cam in enumerate(motions):
        for r in range(3):
            N1.append(list(cam.R[r]) + Np[3 * i + r])
    # D_p = blockdiag([x_iᵀ; x̂_i]) and its left inverse blockdiag([x_i, x̂_iᵀ]): x xᵀ + x̂ᵀx̂ = ‖x‖² I.
    Dp = block_diag([[list(xi)] + hat(xi) for xi in x[1:]], zero)
    Lp = block_diag([[[xi[r]] + [-h for h in hat(xi)[r]] for r in range(3)] for xi in x[1:]], zero)
    norms = [dot(xi, xi) for xi in x[1:]]
    # D_p N'_p as the paper writes it (rows xᵢᵀ: xᵢᵀTᵢ, xᵢᵀRᵢx₁, xᵢᵀxᵢ; rows x̂ᵢ: x̂ᵢTᵢ, x̂ᵢRᵢx₁, 0)
    DN: Matrix = []
    for i, cam in enumerate(motions):
        xi, Rx1 = x[i + 1], matvec(cam.R, x[0])
        DN.append([dot(xi, cam.T), dot(xi, Rx1)] + [norms[i] if j == i else zero for j in range(m - 1)])
        xT, xR = matvec(hat(xi), cam.T), matvec(hat(xi), Rx1)
        for r in range(3):
            DN.append([xT[r], xR[r]] + [zero] * (m - 1))
    Mp = m_p(x, motions)  # eq. (16), the one M
    rows = [4 * i for i in range(m - 1)] + [4 * i + r for i in range(m - 1) for r in (1, 2, 3)]
    cols = [2 + j for j in range(m - 1)] + [1, 0]  # the diagonal block first, then M_p's columns [R x_1, T]
    return [
        Product(f"m = {m}: E·E = I (E, the column operation that clears x_1, is invertible)", E, E,
                [[one if r == c else zero for c in range(n)] for r in range(n)], ring),
        Product(f"m = {m}: N_p·E = [[I, 0], [R, N'_p]] (Section 3.1)", N, E, N1, ring),
        BlockRank(f"m = {m}: rank N_p = 3 + rank N'_p", N1, list(range(3 * m)), list(range(n)), 3, ring,
                  target=Np),
        Inverse(f"m = {m}: D_p has the left inverse blockdiag([x_i, x̂_iᵀ]) (x xᵀ + x̂ᵀx̂ = ‖x‖² I): "
                "rank D_p N'_p = rank N'_p", Dp, Lp, [norms[i] for i in range(m - 1) for _ in range(3)], hyp, ring),
        Product(f"m = {m}: D_p·N'_p is the matrix of Section 3.1", Dp, Np, DN, ring),
        BlockRank(f"m = {m}: rank D_p N'_p = (m − 1) + rank M_p (the xᵢᵀxᵢ block is diagonal and invertible)",
                  DN, rows, cols, m - 1, ring,
                  Q=[[one if r == c else zero for c in range(m - 1)] for r in range(m - 1)],
                  diagonal=norms, nonzero=hyp, target=Mp),
    ]


def stacked_points(m: int) -> tuple[Matrix, list[Matrix]]:
    """M_p for m views and its row groups built one view at a time (for `AllViews`)."""
    _, x, motions = free_images(m)
    return m_p(x, motions), [m_p([x[0], x[i]], [motions[i - 1]]) for i in range(1, m)]


def all_views(size: Size) -> AllViews:
    return AllViews("every m: the reduction is view by view", stacked_points, 2, size.views("points"),
                    "E acts on the first block row only, D_p and the xᵢᵀxᵢ block are block diagonal with one block "
                    "per view, so each identity above is the same 3-row (4-row) identity repeated for every view "
                    "i ≥ 2: it holds for every m once it holds for one generic view")


def _rank_identity_search(size: Size, allow_zero: bool) -> Step:
    def build(m: int):
        ring, x, motions = free_images(m)
        return ring, {"M_p": m_p(x, motions), "N_p": n_p([reference(ring)] + motions, x)}

    def sampler(ring: Ring, rng: random.Random) -> dict[str, Any]:
        point = cf.random_point(ring, rng)
        if allow_zero and rng.random() < 0.5:  # the hypothesis x_i ≠ 0 dropped: zero out one image
            i = rng.randint(2, max(2, max(int(n[1]) for n in ring.names if n.startswith("x"))))
            point.update({f"x{i}_{c}": 0 for c in (1, 2, 3)})
        return point

    views = list(range(2, size.views("points") + 1))
    return rank_search("random exact images (not corresponding): rank M_p = rank N_p − (m + 2)", build, views,
                       lambda r, m: r["M_p"] == r["N_p"] - (m + 2), size.trials, size.seed, sampler)


def rank_identity(allow_zero: bool = False) -> Claim:
    hyps = ("field ℝ (xᵢᵀxᵢ > 0 for x_i ≠ 0)", "any images, corresponding or not",
            "any cameras Π_i = [R_i, T_i] (R_i need not be invertible)")
    if not allow_zero:
        hyps = ("every image x_i ≠ 0",) + hyps
    return Claim(
        "lemma-1/rank-identity", "rank(M_p) = rank(N_p) − (m + 2)", QUOTE,
        "For every m ≥ 2, images x_1 … x_m ∈ ℝ³ " + ("(zero allowed) " if allow_zero else "with x_i ≠ 0 ")
        + "and cameras Π_1 = [I, 0], Π_i = [R_i, T_i]: rank M_p (16) = rank N_p (11) − (m + 2).",
        hyps,
        proof=lambda size: [s for m in range(2, size.views("points") + 1)
                            for s in reduction_steps(m, "" if allow_zero else "every x_i ≠ 0 (xᵢᵀxᵢ > 0 over ℝ)")]
        + [all_views(size)],
        refute=lambda size: [_rank_identity_search(size, allow_zero)],
        note="The identity needs no correspondence: it holds for any nonzero images. Over ℂ the step "
             "xᵢᵀxᵢ > 0 fails (x = [1, i, 0] has xᵀx = 0); the field is ℝ as in the paper.")


# --- lemma-1/upper-bound ---------------------------------------------------------------------------------------


def kernel_steps(m: int, bound: int = 1) -> list[Step]:
    """N_p u = 0 with u = [X; W; −1 … −1] (eq. 12), and M_p [1, W]ᵀ = 0, for the images of [X, W]."""
    c = cf.point_config(m)
    ring, x = c.ring, c.images
    one, zero = ring.const(1), ring.zero()
    cams = [reference(ring)] + c.motions
    N = n_p(cams, x)
    u = column(list(c.X) + [c.W] + [-one] * m)
    pick = [[zero] * 4 + [-one] + [zero] * (m - 1)]
    Mp = m_p(x, c.motions)
    k = column([one, c.W]) if bound >= 1 else [[one, zero], [c.W, one]]
    pick_k = [[one, zero]] if bound >= 1 else [[one, zero], [-c.W, one]]
    return [
        Kernel(f"m = {m}: N_p u = 0 with u = [X; W; −λ] (eq. 12, λ_i = 1): rank N_p ≤ m + 3", N, u,
               Inverse("u ≠ 0 (its λ_1 entry is −1)", u, pick, [one], "always", ring), ring),
        Kernel(f"m = {m}: M_p [1, W]ᵀ = x̂_i(R_i X + W T_i) = x̂_i x_i = 0: rank M_p ≤ {2 - len(k[0])}", Mp, k,
               Inverse("the kernel vectors are independent", k, pick_k, [one] * len(k[0]), "always", ring), ring),
    ]


def upper_bound(bound: int = 1) -> Claim:
    def search(size: Size) -> list[Step]:
        def build(m: int):
            c = cf.point_config(m)
            return c.ring, {"M_p": m_p(c.images, c.motions)}

        def sampler(ring: Ring, rng: random.Random):
            point = cf.random_point(ring, rng)
            if rng.random() < 0.25:
                point["W"] = 0  # a point at infinity (Remark 1)
            return point

        return [rank_search(f"random exact points and cameras: rank M_p ≤ {bound}", build,
                            list(range(2, size.views("points") + 1)), lambda r, m: r["M_p"] <= bound, size.trials,
                            size.seed, sampler)]

    return Claim(
        "lemma-1/upper-bound", f"rank(M_p) ≤ {bound} for the images of one point", QUOTE,
        f"For every m ≥ 2, every point [X, W] of P³ (W = 0 at infinity) and its images x_1 = X, "
        f"x_i = R_i X + W T_i (eq. 8 up to nonzero depths, which do not change ranks): rank M_p ≤ {bound}, "
        "hence rank N_p ≤ m + 3 (eq. 12).",
        ("field ℝ or ℂ", "any point of P³, at infinity included", "any cameras"),
        proof=lambda size: [s for m in range(2, size.views("points") + 1) for s in kernel_steps(m, bound)] + [
            Uses("the paper's route: rank M_p = rank N_p − (m + 2) ≤ 1 (where every x_i ≠ 0)",
                 "lemma-1/rank-identity"), all_views(size)],
        refute=search,
        note="The direct kernel M_p [1, W]ᵀ = 0 needs no hypothesis: it holds also when p is a camera centre "
             "(x_i = 0), where the paper's route through N_p needs x_i ≠ 0.")


# --- lemma-1/generic-rank ----------------------------------------------------------------------------------------


def generic_steps(m: int, seed: int) -> list[Step]:
    c = cf.point_config(m)
    ring = c.ring
    point = cf.random_point(ring, random.Random(f"lemma-1/generic:{seed}:{m}"))
    N = n_p([reference(ring)] + c.motions, c.images)
    return [Witness(f"m = {m}: at a rational point, rank M_p = 1 and rank N_p = m + 3 (a nonzero minor is a nonzero "
                    "polynomial, so these ranks hold on a dense open set)", ring, point,
                    ranks=[("M_p", m_p(c.images, c.motions), 1), ("N_p", N, m + 3)])]


def generic_rank() -> Claim:
    return Claim(
        "lemma-1/generic-rank", "rank(M_p) = 1, rank(N_p) = m + 3 generically", QUOTE,
        "For every m ≥ 2 the upper bounds are attained: for generic points and cameras rank M_p = 1 and "
        "rank N_p = m + 3; with the rank identity, rank N_p ∈ {m + 2, m + 3} (the value m + 2 is Corollary 2's "
        "rank M_p = 0).",
        ("field ℝ", "generic configurations"),
        proof=lambda size: [s for m in range(2, size.views("points") + 1) for s in generic_steps(m, size.seed)] + [
            Uses("rank N_p ∈ {m + 2, m + 3}: rank identity", "lemma-1/rank-identity"),
            Uses("rank N_p ∈ {m + 2, m + 3}: upper bound", "lemma-1/upper-bound")])



# --- lemma-1/ideal ------------------------------------------------------------------------------------------------


def ideal() -> Claim:
    return Claim(
        "lemma-1/ideal", "the reduction N_p → M_p as ideals: equal after saturation by irrelevant ideals",
        QUOTE,
        "Ideal-theoretic reading of the rank identity for fixed generic cameras and free images: the ideal of the "
        "minors expressing rank(N_p) ≤ m + 3 and the ideal of the 2×2 minors of M_p have the same saturation by "
        "every view's irrelevant ideal; no saturation by the "
        "quadrics x_iᵀx_i (l_iᵀl_i), which the proof's invertible blocks need over ℂ, is required.",
        ("field ℚ (ideals in ℚ[images])", "fixed generic cameras (checked at seeded exact cameras, m = 3, 4)"),
        evidence=lambda size: ideal_steps.asked(
            size, "lemma-1", "I₂(M_p) vs I_{m+4}(N_p)", ("equal-after-saturation by ⟨x1⟩·…",),
            "M_p's and N_p's minors: equal after saturation by every view's irrelevant ideal (Singular)"),
        note="The paper's proof multiplies by blocks such as [x_i, x̂_i] that are invertible over ℝ because "
             "x_iᵀx_i > 0 — false over ℂ, where isotropic vectors exist. As ideals the two rank conditions differ "
             "before saturation (mvrank ideals lemma-1 shows the raw relation and a witness) and agree after "
             "saturating by every view's irrelevant ideal: the quadrics are not needed.")


STATEMENT = Statement("lemma-1", "Rank condition for point features", QUOTE,
                      (rank_identity(), upper_bound(), generic_rank(), ideal()), where="Section 3.1, eq. (17)")
