"""Lemma 2 (rank condition for line features), eq. (24).

    0 ≤ rank(M_l) = rank(N_l) − 1 ≤ 1.

Main results, each a claim of `STATEMENT`:
- ``lemma-2/rank-identity``: rank(M_l) = rank(N_l) − 1 for all coimages with l_1 ≠ 0 over ℝ (corresponding or
  not), by the paper's reduction N_l → N_l D_l = N'_l (22) → M_l (23), D_l (21) having the right inverse
  [[l̂_1ᵀ, 0], [l_1ᵀ, 0], [0, 1]] (D_l G = diag(‖l_1‖², ‖l_1‖², ‖l_1‖², 1));
- ``lemma-2/upper-bound``: rank(M_l) ≤ 1 for the coimages of one line (at infinity included), from the kernel
  [X_o, v] of N_l (eq. 14) and the rank identity, and directly from M_l K = 0 with
  K = [(l_1, 0), (X × l_1, W‖l_1‖²), (V × l_1, 0)] of rank 3 wherever l_1 ≠ 0;
- ``lemma-2/ideal``: the same reduction as ideals (Singular): equal after saturation by irrelevant ideals, without
  the l_1ᵀl_1 of the proof;
- ``lemma-2/generic-rank``: rank(M_l) = 1 and rank(N_l) = 2 for generic configurations.

The helpers `free_coimages`, `reduction_steps`, `config_matrices`, `kernel_matrix` and `all_views` are shared
with the other line statements (Comment 2, Corollaries 3, 4 and 6).
"""

from __future__ import annotations

import random
from typing import Any

from mvrank.geometry import Camera, hat
from mvrank.linalg import Matrix, Vector, cross, dot, matvec, transpose
from mvrank.matrix import Pattern, m_l, n_l
from mvrank.proofs import configurations as cf
from mvrank.proofs import ideal_steps
from mvrank.proofs.claims import Claim, Size, Statement
from mvrank.proofs.kernel import (
    AllViews,
    BlockRank,
    IdealAnswer,
    Inverse,
    Kernel,
    Product,
    Ring,
    Step,
    Uses,
    Witness,
    verdict_is,
)
from mvrank.proofs.lemma_1 import reference
from mvrank.proofs.searches import rank_search
from mvrank.symbolic.symbols import symbol_names

QUOTE = ("For the two matrices N_l and M_l, we have: 0 ≤ rank(M_l) = rank(N_l) − 1 ≤ 1. (24) Therefore "
         "rank(N_l) is either 2 or 1, depending on whether rank(M_l) is 1 or 0, respectively.")


def lines_pattern(m: int) -> Pattern:
    return Pattern("line", tuple(("line",) for _ in range(m - 1)))


# --- lemma-2/rank-identity: the paper's reduction ---------------------------------------------------------------


def free_coimages(m: int) -> tuple[Ring, list[Vector], list[Camera]]:
    """Free coimages l_1 … l_m and generic cameras (names of `mvrank.symbolic.symbols`)."""
    ring = Ring(symbol_names(lines_pattern(m)))
    l = [ring.vec(f"l{i}") for i in range(1, m + 1)]
    return ring, l, [ring.camera(i) for i in range(2, m + 1)]


def row_block(li: Vector, cam: Camera, l1: Vector) -> Vector:
    """l_iᵀ R_i l̂_1 written as the vector (R_iᵀ l_i) × l_1 (since (aᵀ l̂)ᵀ = l̂ᵀ a = a × l): the paper's first
    three entries of row i of M_l, computed independently of `mvrank.matrix`."""
    return cross(matvec(transpose(cam.R), li), l1)


def reduction_steps(m: int, l1_zero: bool = False) -> list[Step]:
    """N_l → N_l D_l = N'_l (22) → M_l (23) (Section 3.2), for m views.

    With `l1_zero` the steps are written at l_1 = 0 (the hypothesis dropped): there D_l G = diag(0, 0, 0, 1)
    and the pivot l_1ᵀl_1 vanishes, so the certificate fails, as it must.
    """
    ring, l, motions = free_coimages(m)
    one, zero = ring.const(1), ring.zero()
    if l1_zero:
        l = [[zero] * 3] + l[1:]
    l1 = l[0]
    cams = [reference(ring)] + motions
    N = n_l(cams, l)  # eq. (20): m × 4
    h = hat(l1)
    Dl = [h[r] + [l1[r], zero] for r in range(3)] + [[zero] * 4 + [one]]  # eq. (21): 4 × 5
    # G = [[l̂_1ᵀ, 0], [l_1ᵀ, 0], [0, 1]] (5 × 4): l̂ l̂ᵀ + l lᵀ = ‖l‖² I, so D_l G = diag(‖l‖² × 3, 1)
    G = [[h[c][r] for c in range(3)] + [zero] for r in range(3)] + [list(l1) + [zero], [zero] * 3 + [one]]
    n1 = dot(l1, l1)
    # N'_l as the paper writes it (22): row 1 [0, l_1ᵀl_1, 0]; row i [l_iᵀR_i l̂_1, l_iᵀR_i l_1, l_iᵀT_i]
    Np: Matrix = [[zero] * 3 + [n1, zero]]
    for li, cam in zip(l[1:], motions, strict=True):
        Np.append(row_block(li, cam, l1) + [dot(li, matvec(cam.R, l1)), dot(li, cam.T)])
    Ml = m_l(l, motions)  # eq. (23), the one M
    hyp = "l_1 ≠ 0 (l_1ᵀl_1 > 0 over ℝ)"
    return [
        Inverse(f"m = {m}: D_l (21) has the right inverse [[l̂_1ᵀ, 0], [l_1ᵀ, 0], [0, 1]] (l̂_1 l̂_1ᵀ + l_1 l_1ᵀ = "
                "‖l_1‖² I): D_l has full row rank 4, so rank N_l D_l = rank N_l", Dl, G, [n1, n1, n1, one], hyp, ring,
                side="right"),
        Product(f"m = {m}: N_l·D_l = N'_l (22)", N, Dl, Np, ring),
        BlockRank(f"m = {m}: rank N'_l = 1 + rank M_l (pivot l_1ᵀl_1, the rest of its row zero)", Np,
                  list(range(m)), [3, 0, 1, 2, 4], 1, ring, Q=[[one]], diagonal=[n1], nonzero=hyp, target=Ml),
    ]


def stacked_lines(m: int) -> tuple[Matrix, list[Matrix]]:
    """M_l for m views and its rows built one view at a time (for `AllViews`)."""
    _, l, motions = free_coimages(m)
    return m_l(l, motions), [m_l([l[0], l[i]], [motions[i - 1]]) for i in range(1, m)]


def all_views(size: Size, low: int = 2) -> AllViews:
    return AllViews("every m: the reduction is view by view", stacked_lines, low, size.views("lines"),
                    "D_l acts on the columns only and each row of N_l, N'_l and M_l comes from one view i ≥ 2 "
                    "(row 1 from view 1), so each identity above is the same one-row identity repeated for every "
                    "view: it holds for every m once it holds for one generic view")


def _rank_identity_search(size: Size, allow_zero: bool) -> Step:
    def build(m: int):
        ring, l, motions = free_coimages(m)
        return ring, {"M_l": m_l(l, motions), "N_l": n_l([reference(ring)] + motions, l)}

    def sampler(ring: Ring, rng: random.Random) -> dict[str, Any]:
        point = cf.random_point(ring, rng)
        if allow_zero:  # the hypothesis l_1 ≠ 0 dropped
            point.update({f"l1_{c}": 0 for c in (1, 2, 3)})
        return point

    views = list(range(2, size.views("lines") + 1))
    text = ("random exact coimages (not corresponding)" + (" with l_1 = 0" if allow_zero else "")
            + ": rank M_l = rank N_l − 1")
    return rank_search(text, build, views, lambda r, m: r["M_l"] == r["N_l"] - 1, size.trials, size.seed, sampler)


def rank_identity(allow_zero: bool = False) -> Claim:
    hyps = ("field ℝ (l_1ᵀl_1 > 0 for l_1 ≠ 0)", "any coimages l_2 … l_m, corresponding or not (zero allowed)",
            "any cameras Π_i = [R_i, T_i] (R_i need not be invertible)")
    if not allow_zero:
        hyps = ("l_1 ≠ 0",) + hyps

    def proof(size: Size) -> list[Step]:
        steps = [s for m in range(2, size.views("lines") + 1) for s in reduction_steps(m)]
        if allow_zero:  # the dropped hypothesis: the certificate written at l_1 = 0
            steps += [s for m in range(2, size.views("lines") + 1) for s in reduction_steps(m, l1_zero=True)]
        return steps + [all_views(size)]

    return Claim(
        "lemma-2/rank-identity", "rank(M_l) = rank(N_l) − 1", QUOTE,
        "For every m ≥ 2, coimages l_1 … l_m ∈ ℝ³ " + ("(l_1 = 0 allowed) " if allow_zero else "with l_1 ≠ 0 ")
        + "and cameras Π_1 = [I, 0], Π_i = [R_i, T_i]: rank M_l (23) = rank N_l (20) − 1.",
        hyps, proof=proof, refute=lambda size: [_rank_identity_search(size, allow_zero)],
        note="The identity needs no correspondence and only l_1 ≠ 0 (l_i = 0 for i ≥ 2 is allowed). With l_1 = 0 "
             "it fails: M_l = [0, l_iᵀT_i] while N_l keeps the rows [l_iᵀR_i, l_iᵀT_i] (m = 2: both ranks 1). Over "
             "ℂ the step l_1ᵀl_1 > 0 fails (l_1 = [1, i, 0]); the field is ℝ as in the paper.")


# --- lemma-2/upper-bound ---------------------------------------------------------------------------------------


def config_matrices(m: int) -> tuple[cf.LineConfig, Matrix, Matrix]:
    """The line through [X, W] with direction [V, 0], its coimages (eq. 9), M_l and N_l."""
    c = cf.line_config(m)
    l = c.coimages
    return c, m_l(l, c.motions), n_l([reference(c.ring)] + c.motions, l)


def kernel_matrix(ring: Ring, l1: Vector, X: Vector, W: Any, V: Vector) -> tuple[Matrix, Matrix, list[Any]]:
    """K = [(l_1, 0), (X × l_1, W‖l_1‖²), (V × l_1, 0)] and its left inverse L = [lᵀ; Vᵀ; Xᵀ] (0 last):
    with l_1 = X × V, L·K = diag(‖l‖², −‖l‖², ‖l‖²) (Lagrange: X·(V × (X × V)) = ‖X × V‖²)."""
    zero = ring.zero()
    n = dot(l1, l1)
    xl, vl = cross(X, l1), cross(V, l1)
    K = [[l1[r], xl[r], vl[r]] for r in range(3)] + [[zero, W * n, zero]]
    L = [list(l1) + [zero], list(V) + [zero], list(X) + [zero]]
    return K, L, [n, -n, n]


def kernel_steps(m: int, bound: int = 1) -> list[Step]:
    """N_l [X_o, v] = 0 (eq. 14) and M_l K = 0 for the coimages of one line."""
    c, Ml, Nl = config_matrices(m)
    ring = c.ring
    one, zero = ring.const(1), ring.zero()
    X, W, V = c.X, c.W, c.V
    l1 = c.coimages[0]
    KN = [[X[r], V[r]] for r in range(3)] + [[W, zero]]  # [X_o, v]
    finite = [[zero, zero, zero, one], list(V) + [zero]]  # L·K = [[W, 0], [V·X, ‖V‖²]]
    anywhere = [cross(V, l1) + [zero], list(V) + [zero]]  # L·K = [[‖l_1‖², 0], [V·X, ‖V‖²]]
    nV, n1 = dot(V, V), dot(l1, l1)
    K, L, diag = kernel_matrix(ring, l1, X, W, V)
    if bound < 1:  # claim more: a fourth kernel column e_4 (it is not one: M_l e_4 = l_iᵀT_i)
        K = [row + [one if r == 3 else zero] for r, row in enumerate(K)]
        L = L + [[zero, zero, zero, one]]
        diag = diag + [one]
    return [
        Kernel(f"m = {m}: N_l [X_o, v] = 0 (eq. 9: l_iᵀΠ_i X_o = l_iᵀΠ_i v = 0), X_o = [X; W], v = [V; 0] "
               "independent where W ≠ 0 and V ≠ 0: rank N_l ≤ 2", Nl, KN,
               Inverse("[X_o, v] has full column rank where W ≠ 0, V ≠ 0", KN, finite, [W, nV],
                       "W ≠ 0 and V ≠ 0 (a finite line)", ring), ring),
        Kernel(f"m = {m}: the same kernel, independent wherever l_1 = X × V ≠ 0 (lines at infinity, W = 0, "
               "included): rank N_l ≤ 2", Nl, KN,
               Inverse("[X_o, v] has full column rank where l_1 ≠ 0", KN, anywhere, [n1, nV],
                       "l_1 ≠ 0 (then V ≠ 0)", ring), ring),
        Kernel(f"m = {m}: M_l K = 0 with K = [(l_1, 0), (X × l_1, W‖l_1‖²), (V × l_1, 0)] "
               f"(row i: ‖l_1‖² l_iᵀ(R_i X + W T_i) = 0 and ‖l_1‖² l_iᵀR_i V = 0): rank M_l ≤ {4 - len(K[0])}",
               Ml, K, Inverse("L·K = diag(‖l_1‖², −‖l_1‖², ‖l_1‖²" + (", 1)" if bound < 1 else ")"), K, L, diag,
                              "l_1 ≠ 0", ring), ring),
    ]


def upper_bound(bound: int = 1) -> Claim:
    def search(size: Size) -> list[Step]:
        def build(m: int):
            c, Ml, _ = config_matrices(m)
            return c.ring, {"M_l": Ml}

        def sampler(ring: Ring, rng: random.Random):
            point = cf.random_point(ring, rng)
            if rng.random() < 0.25:
                point["W"] = 0  # a line at infinity (Remark 1)
            return point

        return [rank_search(f"random exact lines and cameras (W = 0 included): rank M_l ≤ {bound}", build,
                            list(range(2, size.views("lines") + 1)), lambda r, m: r["M_l"] <= bound, size.trials,
                            size.seed, sampler)]

    return Claim(
        "lemma-2/upper-bound", f"rank(M_l) ≤ {bound} for the coimages of one line", QUOTE,
        f"For every m ≥ 2, every line through [X, W] with direction [V, 0] (W = 0: a line at infinity) with "
        "l_1 = X × V ≠ 0, and its coimages l_1 = X × V, l_i = (R_i X + W T_i) × R_i V (eq. 9, up to nonzero scales, "
        f"which do not change ranks): rank M_l ≤ {bound}, hence rank N_l ≤ 2 (eq. 14).",
        ("field ℝ", "l_1 ≠ 0 (L does not pass through o_1)", "any line of P³, at infinity included", "any cameras"),
        proof=lambda size: [s for m in range(2, size.views("lines") + 1) for s in kernel_steps(m, bound)] + [
            Uses("the paper's route: rank M_l = rank N_l − 1 ≤ 1 (where l_1 ≠ 0)", "lemma-2/rank-identity"),
            all_views(size)],
        refute=search,
        note="The direct kernel of M_l needs l_1 ≠ 0 only for its rank; where l_1 = 0 (L through o_1) every "
             "coimage plane contains o_1, so l_iᵀT_i = 0 and M_l = 0 anyway.")


# --- lemma-2/generic-rank ----------------------------------------------------------------------------------------


def generic_steps(m: int, seed: int) -> list[Step]:
    c, Ml, Nl = config_matrices(m)
    point = cf.random_point(c.ring, random.Random(f"lemma-2/generic:{seed}:{m}"))
    return [Witness(f"m = {m}: at a rational point, rank M_l = 1 and rank N_l = 2 (a nonzero minor is a nonzero "
                    "polynomial, so these ranks hold on a dense open set)", c.ring, point,
                    ranks=[("M_l", Ml, 1), ("N_l", Nl, 2)])]


def generic_rank() -> Claim:
    return Claim(
        "lemma-2/generic-rank", "rank(M_l) = 1, rank(N_l) = 2 generically", QUOTE,
        "For every m ≥ 2 the upper bounds are attained: for generic lines and cameras rank M_l = 1 and "
        "rank N_l = 2; with the rank identity, rank N_l ∈ {1, 2} (the value 1 is Corollary 4's M_l = 0).",
        ("field ℝ", "generic configurations"),
        proof=lambda size: [s for m in range(2, size.views("lines") + 1) for s in generic_steps(m, size.seed)] + [
            Uses("rank N_l ∈ {1, 2}: rank identity", "lemma-2/rank-identity"),
            Uses("rank N_l ∈ {1, 2}: upper bound", "lemma-2/upper-bound")])



# --- lemma-2/ideal ------------------------------------------------------------------------------------------------


def ideal() -> Claim:
    return Claim(
        "lemma-2/ideal", "the reduction N_l → M_l as ideals: equal after saturation by irrelevant ideals",
        QUOTE,
        "Ideal-theoretic reading of the rank identity for fixed generic cameras and free images: the ideal of the "
        "minors expressing rank(N_l) ≤ 2 and the ideal of the 2×2 minors of M_l have the same saturation by "
        "the irrelevant ideal ⟨l1⟩ of view 1; no saturation by the "
        "quadric l_1ᵀl_1, which the proof's invertible block D_l needs over ℂ, is required. Proved for "
        "m = 3 over ℚ(R, T) (symbolic cameras); m = 4 and rotations checked at seeded exact cameras.",
        ("field ℚ (ideals in ℚ[images])", "m = 3: generic [R_i, T_i], R_i ∈ GL(3) (a Gröbner computation over "
         "ℚ(R, T)); rotations and m = 4: seeded exact Cayley cameras"),
        sense="holds-after-saturation",
        proof=lambda size: [IdealAnswer(
            "over ℚ(R, T): I₂(M_l) : ⟨l1⟩^∞ = I₃(N_l) : ⟨l1⟩^∞ (m = 3, Singular)", "lines-minors", 3,
            verdict_is("I₂(M_l) vs I₃(N_l)", "equal-after-saturation by ⟨l1⟩"), cameras="symbolic",
            certificate=True, role="I₂(M_l) vs I₃(N_l)")],
        evidence=lambda size: ideal_steps.asked(
            size, "lines-minors", "I₂(M_l) vs I₃(N_l)", ("equal-after-saturation by ⟨l1⟩",),
            "M_l's and N_l's minors: equal after saturation by the irrelevant ideal ⟨l1⟩ of view 1 (Singular)"),
        note="The paper's proof multiplies by the block D_l = [[l̂_1ᵀ, 0], [l_1ᵀ, 0], [0, 1]], invertible over "
             "ℝ because l_1ᵀl_1 > 0 — false over ℂ, where isotropic vectors exist. As ideals the two rank "
             "conditions differ before saturation (mvrank ideals lines-minors shows the raw relation and a "
             "witness) and agree after saturating by the irrelevant ideal ⟨l1⟩ of view 1: the quadric is not "
             "needed.")


STATEMENT = Statement("lemma-2", "Rank condition for line features", QUOTE,
                      (rank_identity(), upper_bound(), generic_rank(), ideal()), where="Section 3.2, eq. (24)")

