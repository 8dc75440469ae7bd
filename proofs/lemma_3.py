"""Lemma 3 (rank condition for inclusion), eq. (35).

    1 ≤ rank(M_lp) ≤ rank(N_p) − (m + 1) ≤ 2.

Main results, each a claim of `STATEMENT`:
- ``lemma-3/upper-bound``: rank(M_lp) ≤ 2 for the images x_i = R_iX + WT_i of a point [X, W] on a line with
  coimage l_1 = X × V (any point of P³), from the kernel vectors w_l = (l_1, 0), w_X = (X × l_1, W‖l_1‖²);
- ``lemma-3/lower-bound``: rank(M_lp) ≥ 1 whenever l_1 ≠ 0 and some x_i ≠ 0 has R_i invertible, from the identity
  det(R_i)·l_1x_iᵀ = R_iᵀAR_iᵀ − ½tr(AR_iᵀ)R_iᵀ with A = x̂_iR_il̂_1 (any images, corresponding or not);
- ``lemma-3/rank-relation``: rank(M_lp) ≤ rank(N_p) − (m + 1) for any x_1 ≠ 0 on l_1 and any x_i ≠ 0, by the
  paper's chain (27)–(32), with a block lower bound for (29) (`BlockLowerBound`);
- ``lemma-3/generic-rank``: rank(M_lp) = 2 (and rank N_p = m + 3) for generic configurations;
- ``lemma-3/degree-five``: the nonzero 3×3 minors of (36) take two rows of one view and two l̂_1 columns, and those
  with two rows of view 2 have degrees (2, 2, 1) in (l_1, x_2, x_3);
- ``lemma-3/not-multilinear`` (false as stated): every such minor is ± l_{1c}·x_{it}·F with F trilinear, and
  det(R_i)·F is ± the classical point–line–line trifocal incidence (point x_i, lines l_1 and a line through x_j);
- ``lemma-3/four-view``: the minors with rows from three views are ± l_{1c}·(quadrifocal form).

The module also holds the helpers the other mixed/planar modules share: `adjugate`, `det`, `import_poly`,
`kernel_inclusion` (the kernel certificate of M_lp) and the step kinds `BlockLowerBound` and `Factorisation`.
"""

from __future__ import annotations

import random
from collections import Counter
from collections.abc import Sequence
from typing import Any

import flint

from mvrank.geometry import hat
from mvrank.linalg import Matrix, Vector, cross, dot, matmul, matvec, transpose
from mvrank.matrix import Pattern, m_lp, n_p
from mvrank.proofs import configurations as cf
from mvrank.proofs import ideal_steps
from mvrank.proofs.claims import Claim, Size, Statement
from mvrank.proofs.kernel import (
    AllViews,
    BlockLowerBound,
    BlockRank,
    Degrees,
    Factorisation,
    Inverse,
    Kernel,
    Product,
    RankAtMost,
    Ring,
    Step,
    Uses,
    Witness,
    block_diag,
    column,
)
from mvrank.proofs.lemma_1 import reference
from mvrank.proofs.searches import rank_search
from mvrank.symbolic import classical
from mvrank.symbolic.families import derive
from mvrank.symbolic.structure import is_image_group, multidegree
from mvrank.symbolic.symbols import symbol_names

QUOTE = ("For multiple images of a point p on a line L, the multiple-view matrix M_lp defined above satisfies "
         "1 ≤ rank(M_lp) ≤ rank(N_p) − (m + 1) ≤ 2. (35)")

# --- shared helpers --------------------------------------------------------------------------------------------


def det(M: Sequence[Sequence[Any]]) -> Any:
    """Determinant of a small square matrix by Laplace expansion along the first row."""
    n = len(M)
    if n == 1:
        return M[0][0]
    total = None
    for j in range(n):
        if M[0][j] == 0:
            continue
        sub = det([[row[c] for c in range(n) if c != j] for row in M[1:]])
        term = M[0][j] * sub
        total = term if total is None else (total + term if j % 2 == 0 else total - term)
    return M[0][0] * 0 if total is None else total


def adjugate(R: Matrix) -> Matrix:
    """adj(R) = cof(R)ᵀ, so R·adj(R) = adj(R)·R = det(R)·I."""
    cof = [[None] * 3 for _ in range(3)]
    for r in range(3):
        for c in range(3):
            rr = [i for i in range(3) if i != r]
            cc = [j for j in range(3) if j != c]
            d = R[rr[0]][cc[0]] * R[rr[1]][cc[1]] - R[rr[0]][cc[1]] * R[rr[1]][cc[0]]
            cof[r][c] = d if (r + c) % 2 == 0 else -d
    return transpose(cof)


def import_poly(ring: Ring, p: Any) -> Any:
    """A python-flint polynomial of another context (e.g. a `ConstraintSet`'s ZZ ring) as an element of `ring`,
    matching variables by name."""
    if not hasattr(p, "context"):
        return ring.const(p)
    names = p.context().names()
    index = [ring.names.index(n) for n in names]
    terms = {}
    for monom, coeff in p.to_dict().items():
        exps = [0] * len(ring.names)
        for k, e in zip(index, monom, strict=True):
            exps[k] = e
        terms[tuple(exps)] = flint.fmpq(coeff)
    return ring.ctx.from_dict(terms) if terms else ring.zero()


def outer(u: Vector, v: Vector) -> Matrix:
    return [[a * b for b in v] for a in u]


def identity(ring: Ring, n: int) -> Matrix:
    one, zero = ring.const(1), ring.zero()
    return [[one if r == c else zero for c in range(n)] for r in range(n)]


def line_pattern(m: int) -> Pattern:
    """D_1 = l̂_1 and one point in every view i ≥ 2: M_lp (33)."""
    return Pattern("line", tuple(("point",) for _ in range(m - 1)))


def inclusion_kernel(ring: Ring, X: Vector, W: Any, l1: Vector) -> Matrix:
    """K = [w_l, w_X]: w_l = (l_1, 0), w_X = (X × l_1, W‖l_1‖²) (l̂_1(X × l_1) = ‖l_1‖²X when l_1ᵀX = 0)."""
    zero = ring.zero()
    wl = list(l1) + [zero]
    wX = cross(X, l1) + [W * dot(l1, l1)]
    return [[wl[r], wX[r]] for r in range(4)]


def inclusion_inverses(ring: Ring, K: Matrix, X: Vector, W: Any, l1: Vector) -> list[Inverse]:
    """Two left inverses of K: [[l_1ᵀ, 0], [0, 0, 0, 1]] (where W ≠ 0) and [[l_1ᵀ, 0], [(X × l_1)ᵀ, W]],
    diagonal (‖l_1‖², ‖X × l_1‖² + W²‖l_1‖²), nonzero over ℝ for every point of P³ once l_1 ≠ 0."""
    zero, one = ring.zero(), ring.const(1)
    n = dot(l1, l1)
    Xl = cross(X, l1)
    first = Inverse("L = [[l_1ᵀ, 0], [0, 0, 0, 1]]: L·K = diag(‖l_1‖², W‖l_1‖²)", K,
                    [list(l1) + [zero], [zero, zero, zero, one]], [n, W * n], "l_1 ≠ 0 and W ≠ 0", ring)
    second = Inverse("L = [[l_1ᵀ, 0], [(X × l_1)ᵀ, W]]: L·K = diag(‖l_1‖², ‖X × l_1‖² + W²‖l_1‖²)", K,
                     [list(l1) + [zero], Xl + [W]], [n, dot(Xl, Xl) + W * W * n],
                     "l_1 ≠ 0 over ℝ (W = 0 included: X ⊥ l_1 and X ≠ 0 give X × l_1 ≠ 0)", ring)
    return [first, second]


def kernel_inclusion(ring: Ring, M: Matrix, X: Vector, W: Any, l1: Vector, what: str, extra: Vector | None = None
                     ) -> list[Kernel]:
    """Kernel steps M·[w_l, w_X] = 0 (with `extra`, a third column that is then claimed as well)."""
    K = inclusion_kernel(ring, X, W, l1)
    if extra is None:
        return [Kernel(f"{what}: M·[w_l, w_X] = 0, {inv.text}: rank ≤ {len(M[0]) - 2}", M, K, inv, ring)
                for inv in inclusion_inverses(ring, K, X, W, l1)]
    zero, one = ring.zero(), ring.const(1)
    K3 = [K[r] + [extra[r]] for r in range(4)]
    e = extra[:3]
    L = [list(l1) + [zero], [zero, zero, zero, one], list(e) + [extra[3]]]
    inv = Inverse("L = [[l_1ᵀ, 0], [0, 0, 0, 1], [w₃ᵀ]]", K3, L,
                  [dot(l1, l1), W * dot(l1, l1), dot(e, e) + extra[3] * extra[3]],
                  "l_1 ≠ 0, W ≠ 0 and w₃ ≠ 0 (over ℝ; w_V = (V × l_1, 0) ≠ 0 as V ≠ 0 is ⊥ l_1)", ring)
    return [Kernel(f"{what}: M·[w_l, w_X, w₃] = 0: rank ≤ {len(M[0]) - 3}", M, K3, inv, ring)]


def views_of(m: int) -> list[int]:
    return list(range(2, m + 1))


# --- lemma-3/upper-bound -----------------------------------------------------------------------------------------


def point_on_line(m: int):
    """The line through [X, W] with direction V: l_1 = X × V, images x_i = R_iX + WT_i (configurations)."""
    c = cf.line_config(m)
    return c, c.coimages[0], c.images


def upper_steps(m: int, bound: int = 2) -> list[Step]:
    c, l1, x = point_on_line(m)
    ring = c.ring
    M = m_lp(l1, x[1:], c.motions)
    if bound >= 2:
        steps: list[Step] = kernel_inclusion(ring, M, c.X, c.W, l1, f"m = {m}")
    else:  # a third kernel vector would be needed: w_V = (V × l_1, 0), as for M_l (it is not one for M_lp)
        steps = kernel_inclusion(ring, M, c.X, c.W, l1, f"m = {m}", extra=cross(c.V, l1) + [ring.zero()])
    zero = [ring.zero()] * 3
    M0 = m_lp(zero, x[1:], c.motions)
    steps.append(RankAtMost(f"m = {m}: l_1 = 0 (L through o_1): the l̂_1 columns vanish, rank M_lp ≤ 1", M0, 1, ring))
    return steps


def stacked_inclusion(m: int) -> tuple[Matrix, list[Matrix]]:
    c, l1, x = point_on_line(m)
    return m_lp(l1, x[1:], c.motions), [m_lp(l1, [x[i]], [c.motions[i - 1]]) for i in range(1, m)]


def all_views(size: Size) -> AllViews:
    return AllViews("every m: M_lp is the stack of one 3×4 block per view", stacked_inclusion, 2, size.views("mixed"),
                    "M_lp·K is computed block by block and each block x̂_i[R_i l̂_1, T_i]·K is the same polynomial "
                    "identity in (X, W, V, R_i, T_i) for every view i, so M_lp·K = 0 for every m; the inverse of K "
                    "does not depend on m")


def _line_sampler(ring: Ring, rng: random.Random) -> dict[str, Any]:
    point = cf.random_point(ring, rng)
    u = rng.random()
    if u < 0.25:
        point["W"] = 0  # the point at infinity of the line (Remark 1)
    elif u < 0.4:
        point.update({f"V_{k}": point[f"X_{k}"] for k in (1, 2, 3)})  # V ∥ X: L through o_1, l_1 = 0
    return point


def upper_bound(bound: int = 2) -> Claim:
    def search(size: Size) -> list[Step]:
        def build(m: int):
            c, l1, x = point_on_line(m)
            return c.ring, {"M_lp": m_lp(l1, x[1:], c.motions)}

        return [rank_search(f"random exact points on lines (W = 0 and l_1 = 0 included): rank M_lp ≤ {bound}", build,
                            views_of(size.views("mixed")), lambda r, m: r["M_lp"] <= bound, size.trials, size.seed,
                            _line_sampler)]

    return Claim(
        "lemma-3/upper-bound", f"rank(M_lp) ≤ {bound} for a point on a line", QUOTE,
        f"For every m ≥ 2, every line through a point [X, W] of P³ with direction V (coimage l_1 = X × V in view 1) "
        f"and the images x_i = R_iX + WT_i of the point (eq. 8 up to nonzero depths): rank M_lp (33) ≤ {bound}.",
        ("field ℝ (for the inverse that covers W = 0; the W ≠ 0 inverse works over any field)",
         "any point of P³ on the line, at infinity included", "any cameras"),
        proof=lambda size: [s for m in views_of(size.views("mixed")) for s in upper_steps(m, bound)] + [
            all_views(size)],
        refute=search,
        note="The kernel needs no hypothesis beyond l_1 ≠ 0, and l_1 = 0 (L through o_1) kills the l̂_1 columns, so the "
             "bound holds for every configuration; the paper's route through N_p (rank N_p ≤ m + 3) is the claim "
             "lemma-3/rank-relation.")


# --- lemma-3/lower-bound -----------------------------------------------------------------------------------------


def free_inclusion(m: int) -> tuple[Ring, Vector, list[Vector], list]:
    """Free l_1, x_2 … x_m and generic cameras (names of `mvrank.symbolic.symbols`)."""
    ring = Ring(symbol_names(line_pattern(m)))
    return ring, ring.vec("l1"), [ring.vec(f"x{i}") for i in range(2, m + 1)], cf.motions(ring, m)


def lower_steps(m: int, invertible: bool = True) -> list[Step]:
    ring, l1, xs, motions = free_inclusion(m)
    M = m_lp(l1, xs, motions)
    steps: list[Step] = []
    for k, (x, cam) in enumerate(zip(xs, motions, strict=True)):
        i = k + 2
        A = [row[:3] for row in M[3 * k:3 * k + 3]]  # the block x̂_iR_il̂_1 of (56), taken from the one M
        Rt = transpose(cam.R)
        ARt = matmul(A, Rt)
        half = flint.fmpq(1, 2) * (ARt[0][0] + ARt[1][1] + ARt[2][2])
        B = [[ARt[r][c] - (half if r == c else 0) for c in range(3)] for r in range(3)]
        d = det(cam.R) if invertible else ring.const(1)
        C = [[d * e for e in row] for row in outer(l1, x)]
        steps.append(Product(f"m = {m}, view {i}: R_iᵀ(AR_iᵀ − ½tr(AR_iᵀ)I) = {'det(R_i)·' if invertible else ''}"
                             f"l_1x_iᵀ with A = x̂_iR_il̂_1 (R l̂ Rᵀ = hat(cof(R) l), x̂ĉ = c xᵀ − (xᵀc)I): A = 0 "
                             "would force det(R_i) l_1 x_iᵀ = 0, so A ≠ 0 when R_i is invertible and l_1, x_i ≠ 0",
                             Rt, B, C, ring))
    return steps


def singular_witness(refutes: bool) -> Witness:
    """R_2 = x_2 aᵀ (rank 1) and T_2 = 2x_2: x̂_2R_2 = 0 and x̂_2T_2 = 0, so the block (56) and M_lp (m = 2) vanish."""
    ring, l1, xs, motions = free_inclusion(2)
    x2, a = [1, 2, 3], [2, -1, 1]
    point: dict[str, Any] = {"l1_1": 1, "l1_2": -1, "l1_3": 2, "x2_1": 1, "x2_2": 2, "x2_3": 3}
    for r in range(3):
        point[f"T2_{r + 1}"] = 2 * x2[r]
        for c in range(3):
            point[f"R2_{r + 1}{c + 1}"] = x2[r] * a[c]
    M = m_lp(l1, xs, motions)
    return Witness("R_2 = x_2aᵀ singular, T_2 = 2x_2, l_1 ≠ 0, x_2 ≠ 0: the block [x̂_2R_2l̂_1, x̂_2T_2] (56) is zero, "
                   "rank M_lp = 0", ring, point, ranks=[("M_lp (m = 2)", M, 0)],
                   nonzero=[("l_1₁", l1[0]), ("x_2₁", xs[0][0])], zero=[("det R_2", det(motions[0].R))],
                   refutes=refutes)


def stacked_free(m: int) -> tuple[Matrix, list[Matrix]]:
    _, l1, xs, motions = free_inclusion(m)
    return m_lp(l1, xs, motions), [m_lp(l1, [xs[k]], [motions[k]]) for k in range(m - 1)]


def lower_bound(invertible: bool = True) -> Claim:
    def search(size: Size) -> list[Step]:
        def build(m: int):
            ring, l1, xs, motions = free_inclusion(m)
            return ring, {"M_lp": m_lp(l1, xs, motions)}

        def sampler(ring: Ring, rng: random.Random) -> dict[str, Any]:
            point = cf.random_point(ring, rng, rotations=invertible)
            i = rng.randint(2, max(int(n[1]) for n in ring.names if n.startswith("x")))
            u = rng.random()
            if u < 0.3:  # x_i on the baseline: x̂_iT_i = 0
                point.update({f"T{i}_{c}": 3 * point[f"x{i}_{c}"] for c in (1, 2, 3)})
            elif u < 0.5:  # the ray of x_i parallel to the plane of l_1: l_1ᵀR_i⁻¹x_i = 0 (rank of (56) drops to 1)
                R = [[point[f"R{i}_{r}{c}"] for c in (1, 2, 3)] for r in (1, 2, 3)]
                w = cross([point[f"l1_{c}"] for c in (1, 2, 3)], [cf.rational(rng) for _ in range(3)])
                point.update({f"x{i}_{c + 1}": v for c, v in enumerate(matvec(R, w))})
            return point

        what = "invertible (Cayley) R_i" if invertible else "random (possibly singular) R_i"
        return [rank_search(f"random exact l_1, x_i ≠ 0 and {what}, degenerate placements included: rank M_lp ≥ 1",
                            build, views_of(size.views("mixed")), lambda r, m: r["M_lp"] >= 1, size.trials, size.seed,
                            sampler)]

    hyps = ("field ℝ or ℂ", "l_1 ≠ 0", "some x_i ≠ 0", "any images, corresponding or not")
    if invertible:
        hyps = ("R_i invertible",) + hyps
    return Claim(
        "lemma-3/lower-bound", "rank(M_lp) ≥ 1", QUOTE,
        "For every m ≥ 2, every l_1 ≠ 0 and every view i with x_i ≠ 0" + (" and R_i invertible" if invertible else "")
        + ": the block x̂_iR_il̂_1 of M_lp is nonzero, so rank M_lp ≥ 1 (no correspondence needed).",
        hyps,
        proof=lambda size: [s for m in views_of(size.views("mixed")) for s in lower_steps(m, invertible)] + [
            AllViews("every m: the block of view i is M_lp's rows of view i", stacked_free, 2, size.views("mixed"),
                     "the identity involves the block of one view only (x_i, R_i, l_1), so it holds in every view of "
                     "every m")],
        refute=lambda size: [search(size)[0]] + ([] if invertible else [singular_witness(True)]),
        note="The paper argues by Sylvester's inequality rank(x̂_iR_il̂_1) ≥ 2 + 2 − 3 = 1, which needs R_i invertible; "
             "the certificate is the explicit identity det(R_i)·l_1x_iᵀ = R_iᵀAR_iᵀ − ½tr(AR_iᵀ)R_iᵀ (from "
             "R l̂ Rᵀ = hat(cof(R) l) and x̂ĉ = c xᵀ − (xᵀc)I; signs and factors as checked). Without invertibility "
             "the bound fails: R_i = x_iaᵀ, T_i ∥ x_i make the whole row group zero (section-5.2/never-zero).")


# --- lemma-3/rank-relation: the paper's chain (27)–(32) ----------------------------------------------------------


def relation_ring(m: int) -> tuple[Ring, list[Vector], Vector, list]:
    """Free x_1 … x_m, Y and cameras; l_1 = x_1 × Y is any coimage through x_1 (l_1ᵀx_1 = 0 identically)."""
    names = [f"x1_{c}" for c in (1, 2, 3)] + [f"Y_{c}" for c in (1, 2, 3)]
    for i in range(2, m + 1):
        names += [f"x{i}_{c}" for c in (1, 2, 3)] + cf.camera_names(i)
    ring = Ring(names)
    x = [ring.vec(f"x{i}") for i in range(1, m + 1)]
    return ring, x, cross(x[0], ring.vec("Y")), cf.motions(ring, m)


def relation_steps(m: int, offset: int = 1) -> list[Step]:
    ring, x, l1, motions = relation_ring(m)
    one, zero = ring.const(1), ring.zero()
    N = n_p([reference(ring)] + motions, x)  # (11): 3m × (m + 4)
    n3 = 3 * (m - 1)
    lh = hat(l1)
    # D'_l (27) and its left inverse [[l_1, l̂_1ᵀ, 0], [0, 0, I]]  (l_1l_1ᵀ + l̂_1ᵀl̂_1 = ‖l_1‖²I)
    Dl = [list(l1) + [zero] * n3] + [list(lh[r]) + [zero] * n3 for r in range(3)] + [
        [zero] * 3 + [one if c == r else zero for c in range(n3)] for r in range(n3)]
    Ll = [[l1[r]] + [lh[c][r] for c in range(3)] + [zero] * n3 for r in range(3)] + [
        [zero] * 4 + [one if c == r else zero for c in range(n3)] for r in range(n3)]
    nl = dot(l1, l1)
    # (28), written from the paper: rows l_1ᵀ, l̂_1, then [R_i, T_i | x_i in column 4 + i]
    lx = cross(l1, x[0])
    E28 = [list(l1) + [zero] * (m + 1)]
    E28 += [list(lh[r]) + [zero, lx[r]] + [zero] * (m - 1) for r in range(3)]
    for k, cam in enumerate(motions):
        for r in range(3):
            E28.append(list(cam.R[r]) + [cam.T[r]] + [x[k + 1][r] if j == k + 1 else zero for j in range(m)])
    # D'_p (29), 4m × (3m + 1), and its left inverse blockdiag(I_4, [x̂_iᵀ, x_i])
    Dp = block_diag([identity(ring, 4)] + [hat(xi) + [list(xi)] for xi in x[1:]], zero)
    Lp = block_diag([identity(ring, 4)] + [[[-h for h in hat(xi)[r]] + [xi[r]] for r in range(3)] for xi in x[1:]],
                    zero)
    # D'_pD'_lN_p written out: rows l_1ᵀ; l̂_1 | l̂_1x_1; per view x̂_iR_i, x̂_iT_i; x_iᵀR_i, x_iᵀT_i | x_iᵀx_i
    E29 = [row[:] for row in E28[:4]]
    for k, cam in enumerate(motions):
        xi = x[k + 1]
        cols = [cross(xi, [cam.R[r][c] for r in range(3)]) for c in range(3)] + [cross(xi, cam.T)]
        for r in range(3):
            E29.append([cols[c][r] for c in range(4)] + [zero] * m)
        E29.append([dot(xi, [cam.R[r][c] for r in range(3)]) for c in range(3)] + [dot(xi, cam.T)] + [
            dot(xi, xi) if j == k + 1 else zero for j in range(m)])
    top = [1, 2, 3] + [4 + 4 * k + 3 for k in range(m - 1)]
    bottom = [0] + [4 + 4 * k + r for k in range(m - 1) for r in range(3)]
    C = [[E29[r][c] for c in range(4, 4 + m)] for r in top]
    LC = block_diag([[list(lx)], identity(ring, m - 1)], zero)
    invC = Inverse("C = [[l̂_1x_1, 0], [0, diag(x_iᵀx_i)]] has the left inverse [[(l̂_1x_1)ᵀ, 0], [0, I]]", C, LC,
                   [dot(lx, lx)] + [dot(xi, xi) for xi in x[1:]],
                   "x_1 ≠ 0 and l_1 ≠ 0 (l_1 ⊥ x_1, so l̂_1x_1 ≠ 0 over ℝ) and every x_i ≠ 0", ring)
    # N''_p (30) from the paper
    Npp = [list(l1) + [zero]]
    for cam, xi in zip(motions, x[1:], strict=True):
        cols = [cross(xi, [cam.R[r][c] for r in range(3)]) for c in range(3)] + [cross(xi, cam.T)]
        Npp += [[cols[c][r] for c in range(4)] for r in range(3)]
    # (31) and its right inverse [[l_1ᵀ, 0], [l̂_1ᵀ, 0], [0, 1]]
    G = [[l1[r]] + list(lh[r]) + [zero] for r in range(3)] + [[zero] * 4 + [one]]
    H = [list(l1) + [zero]] + [[lh[c][r] for c in range(3)] + [zero] for r in range(3)] + [[zero] * 3 + [one]]
    Mlp = m_lp(l1, x[1:], motions)  # (33), the one M
    E32 = [[nl] + [zero] * 4]
    for k, (cam, xi) in enumerate(zip(motions, x[1:], strict=True)):
        Rl = cross(xi, matvec(cam.R, l1))
        E32 += [[Rl[r]] + Mlp[3 * k + r] for r in range(3)]
    k = offset
    hyp = "l_1 ≠ 0 (‖l_1‖² > 0 over ℝ)"
    return [
        Inverse(f"m = {m}: D'_l (27) has the left inverse [[l_1, l̂_1ᵀ, 0], [0, 0, I]]: rank D'_lN_p = rank N_p",
                Dl, Ll, [nl] * 3 + [one] * n3, hyp, ring),
        Product(f"m = {m}: D'_l·N_p = (28) (l_1ᵀx_1 = 0 gives the zero entry)", Dl, N, E28, ring),
        Inverse(f"m = {m}: D'_p (29) has the left inverse blockdiag(I_4, [x̂_iᵀ, x_i]): rank D'_pD'_lN_p = rank N_p",
                Dp, Lp, [one] * 4 + [dot(xi, xi) for xi in x[1:] for _ in range(3)], "every x_i ≠ 0 (i ≥ 2)", ring),
        Product(f"m = {m}: D'_p·(28) written out (x̂_ix_i = 0)", Dp, E28, E29, ring),
        BlockLowerBound(f"m = {m}: D'_pD'_lN_p = [[B, C], [N''_p, 0]] up to row order: rank N_p ≥ m + rank N''_p",
                        E29, top, bottom, [0, 1, 2, 3], list(range(4, 4 + m)), invC, Npp, ring),
        Inverse(f"m = {m}: (31) has the right inverse [[l_1ᵀ, 0], [l̂_1ᵀ, 0], [0, 1]]: rank N''_p·(31) = rank N''_p",
                G, H, [nl] * 3 + [one], hyp, ring, side="right"),
        Product(f"m = {m}: N''_p·(31) = (32)", Npp, G, E32, ring),
        BlockRank(f"m = {m}: rank (32) = {k} + rank M_lp (the l_1ᵀl_1 entry is a pivot with zeros beside it)", E32,
                  list(range(len(E32))), list(range(5)), k, ring, Q=identity(ring, k),
                  diagonal=[nl] + [one] * (k - 1), nonzero=hyp, target=[row[k:] for row in E32[k:]] if k != 1
                  else Mlp),
    ]


def relation(offset: int = 1) -> Claim:
    bound = f"rank N_p − (m + {offset})"

    def search(size: Size) -> list[Step]:
        def build(m: int):
            ring, x, l1, motions = relation_ring(m)
            return ring, {"M_lp": m_lp(l1, x[1:], motions), "N_p": n_p([reference(ring)] + motions, x)}

        def sampler(ring: Ring, rng: random.Random) -> dict[str, Any]:
            point = cf.random_point(ring, rng)
            m = max(int(n[1]) for n in ring.names if n.startswith("x"))
            if rng.random() < 0.5:  # corresponding: x_1 = X on l_1 = X × Y, x_i = R_iX + T_i
                for i in range(2, m + 1):
                    R = [[point[f"R{i}_{r}{c}"] for c in (1, 2, 3)] for r in (1, 2, 3)]
                    X = [point[f"x1_{c}"] for c in (1, 2, 3)]
                    RX = matvec(R, X)
                    point.update({f"x{i}_{r + 1}": RX[r] + point[f"T{i}_{r + 1}"] for r in range(3)})
            if rng.random() < 0.3:  # a degenerate view: x_i on the baseline
                i = rng.randint(2, m)
                point.update({f"x{i}_{c}": 2 * point[f"T{i}_{c}"] for c in (1, 2, 3)})
            return point

        return [rank_search(f"exact x_1 on l_1, corresponding and random x_i: rank M_lp ≤ {bound}", build,
                            views_of(size.views("mixed")), lambda r, m: r["M_lp"] <= r["N_p"] - (m + offset),
                            size.trials, size.seed, sampler)]

    return Claim(
        "lemma-3/rank-relation", f"rank(M_lp) ≤ {bound}", QUOTE,
        f"For every m ≥ 2, every x_1 ≠ 0 and l_1 ≠ 0 with l_1ᵀx_1 = 0 (parametrised as l_1 = x_1 × Y), any "
        f"x_2 … x_m ≠ 0 (corresponding or not) and any cameras: rank M_lp (33) ≤ {bound} (eq. 34), by the chain "
        "(27)–(32); with rank N_p ≤ m + 3 for the images of one point (eq. 12) this gives the ≤ 2 of (35).",
        ("field ℝ (‖l_1‖², ‖x_i‖², ‖l̂_1x_1‖² > 0)", "x_1 on l_1, l_1 ≠ 0, every x_i ≠ 0",
         "any images x_2 … x_m, corresponding or not", "any cameras"),
        proof=lambda size: [s for m in views_of(size.views("mixed")) for s in relation_steps(m, offset)] + [
            AllViews("every m: the chain is view by view", stacked_free, 2, size.views("mixed"),
                     "D'_l acts on view 1's rows only, D'_p and every inverse are block diagonal with one block per "
                     "view i ≥ 2, C has one column per view, and (31) acts on columns: each identity is the same "
                     "per-view identity repeated, so the chain holds for every m"),
            Uses("rank N_p ≤ m + 3 for the images of one point (eq. 12), hence rank M_lp ≤ 2", "lemma-1/upper-bound")],
        refute=search,
        note="The paper's text has three misprints in the chain: the product (28) is D'_lN_p (printed D'_pN_p), the "
             "rank statement after (30) is about D'_pD'_lN_p (printed D'_pD'_pN_p), and D'_p (29) is 4m × (3m + 1) "
             "(printed (4m + 1) × (3m + 1)). The step 'rank(N''_p) + m ≤ rank(D'_pD'_lN_p)' is a block lower "
             "bound ([[B, C], [N''_p, 0]] with C of full column rank m), checked by `BlockLowerBound`. The relation "
             "needs no correspondence of x_2 … x_m.")


# --- lemma-3/generic-rank ---------------------------------------------------------------------------------------


def generic_steps(m: int, seed: int) -> list[Step]:
    c, l1, x = point_on_line(m)
    ring = c.ring
    point = cf.random_point(ring, random.Random(f"lemma-3/generic:{seed}:{m}"))
    return [Witness(f"m = {m}: at a rational point on a line, rank M_lp = 2 and rank N_p = m + 3 (a nonzero 3×3 minor "
                    "is a nonzero polynomial: rank 2 on a dense open set)", ring, point,
                    ranks=[("M_lp", m_lp(l1, x[1:], c.motions), 2),
                           ("N_p", n_p([reference(ring)] + c.motions, x), m + 3)])]


def generic_rank() -> Claim:
    return Claim(
        "lemma-3/generic-rank", "rank(M_lp) = 2 generically", QUOTE,
        "For every m ≥ 2 the upper bound is attained: for a generic point on a generic line and generic cameras "
        "rank M_lp = 2 (and rank N_p = m + 3, so (34) is an equality there).",
        ("field ℝ", "generic configurations"),
        proof=lambda size: [s for m in views_of(size.views("mixed")) for s in generic_steps(m, size.seed)])


# --- lemma-3/degree-five ----------------------------------------------------------------------------------------


def _two_rows(mn) -> tuple[int, int] | None:
    """(i, j) when the minor takes two rows of view i and one of view j."""
    views = Counter(lab.view for lab in mn.labels)
    if sorted(views.values()) != [1, 2]:
        return None
    i = next(v for v, n in views.items() if n == 2)
    return i, next(v for v in views if v != i)


def degree_five(degrees: tuple[int, int, int] = (2, 2, 1)) -> Claim:
    want = {"l1": degrees[0], "x2": degrees[1], "x3": degrees[2]}

    def steps(size: Size) -> list[Step]:
        cs = derive("inclusion", 3)

        def shape(polys: Sequence[Any]) -> tuple[bool, str]:
            bad = [mn for mn in cs.minors
                   if _two_rows(mn) is None or 3 not in mn.cols]
            expected = 2 * (3 * 3) * 3  # two rows of one view, one of the other; two of the l̂_1 columns and T
            ok = not bad and len(cs.minors) == expected and cs.duplicates == 0
            return ok, (f"{len(cs.minors)} nonzero 3×3 minors of (36) (of 80; {cs.zeros} vanish identically, "
                        f"{cs.duplicates} duplicates): {'all' if not bad else f'{len(bad)} not'} with two rows of one "
                        f"view, one of the other, two l̂_1 columns and the T column; expected {expected}")

        def degs(polys: Sequence[Any]) -> tuple[bool, str]:
            chosen = [mn for mn in cs.minors if _two_rows(mn) == (2, 3)]
            table = Counter()
            for mn in chosen:
                md = multidegree(mn.poly, cs.names)
                image = tuple(sorted((g, d) for g, d in md.items() if is_image_group(g)))
                table[image] += 1
            target = tuple(sorted(want.items()))
            ok = bool(chosen) and set(table) == {target} and sum(want.values()) == 5
            shown = "; ".join(f"{dict(k)} × {n}" for k, n in table.items())
            return ok, (f"{len(chosen)} minors with two rows of view 2: image multidegrees {shown}; expected {want} "
                        f"(total {sum(want.values())})")

        return [Degrees("the nonzero 3×3 minors of (36) are exactly those with two rows from one view and two of the "
                        "first three columns (footnote 10: each x̂_i and l̂_1 has rank 2)", [m.poly for m in cs.minors],
                        shape),
                Degrees(f"the minors with two rows from view 2 have degree {want['l1']} in l_1, {want['x2']} in x_2, "
                        f"{want['x3']} in x_3", [m.poly for m in cs.minors], degs)]

    return Claim(
        "lemma-3/degree-five", "the minors of (36) have degree 5, quadratic in l_1 and x_2",
        "if we choose two rows from the first three, it is direct to see that such a determinant is a polynomial of "
        "degree 5 on (the entries of) l_1, x_2 and x_3 which is quadratic in both l_1 and x_2",
        "For m = 3 (eq. 36) with free l_1, x_2, x_3 and generic cameras: the nonzero 3×3 minors of M_lp are exactly "
        "the 54 with two rows from one view and two of the first three columns (with the T column); those with two "
        f"rows of view 2 have degrees ({degrees[0]}, {degrees[1]}, {degrees[2]}) in (l_1, x_2, x_3).",
        ("field ℚ (polynomial identities)", "free images and cameras"),
        proof=steps,
        note="The degrees are those of the minors as polynomials; lemma-3/not-multilinear shows what they factor into.")


# --- lemma-3/not-multilinear ------------------------------------------------------------------------------------


def plane_det(ring: Ring, l1: Vector, planes: Sequence[tuple[Vector, Matrix, Vector]]) -> Any:
    """det[l_1ᵀΠ_1; aᵀΠ_a; …]: four back-projected planes [aᵀR, aᵀT] (Π_1 = [I, 0]) meet in a point."""
    rows = [list(l1) + [ring.zero()]]
    for a, R, T in planes:
        rows.append(matvec(transpose(R), a) + [dot(a, T)])
    return det(rows)


def point_line_line(i_R: Matrix, i_T: Vector, l1: Vector, xi: Vector, j_R: Matrix, j_T: Vector, lj: Vector) -> Any:
    """Hartley–Zisserman's point–line–line incidence lᵀ(Σ_k x_k T_k)l'' with the POINT x_i in view i as reference:
    the cameras moved by H = [[adj R_i, −adj(R_i)T_i], [0, det R_i]] (Π_iH = det(R_i)[I, 0]), then view 1 is
    [adj R_i | −adj(R_i)T_i] and view j is [R_j adj R_i | −R_j adj(R_i) T_i + det(R_i) T_j]."""
    A = adjugate(i_R)
    d = det(i_R)
    a4 = [-e for e in matvec(A, i_T)]
    B = matmul(j_R, A)
    b4 = [p + d * q for p, q in zip(matvec(j_R, a4), j_T, strict=True)]
    Ts = classical.trifocal(A, a4, B, b4)
    return dot(l1, matvec(classical.contract(Ts, xi), lj))


def trilinear_factors() -> tuple[bool, str, dict[str, Any]]:
    """Every nonzero 3×3 minor of (36) (two rows r, s of view i, row k of view j, l̂_1 columns a, b and T) satisfies
    (1) minor = σ·l_{1c}·Q with Q = det[l_1ᵀΠ_1; x̂_i[r]Π_i; x̂_i[s]Π_i; x̂_j[k]Π_j], σ = ±1, c ∉ {a, b};
    (2) Q = x_{it}·F, t ∉ {r, s}, with F of degree ≤ 1 in every image (trilinear in l_1, x_i, x_j);
    (3) det(R_i)·F = ±(point–line–line of HZ: point x_i, lines l_1 and x̂_j[k], a line through x_j)."""
    cs = derive("inclusion", 3)
    ring = Ring(cs.names)
    l1 = ring.vec("l1")
    x = {i: ring.vec(f"x{i}") for i in (2, 3)}
    cams = {i: ring.camera(i) for i in (2, 3)}
    signs: Counter = Counter()
    failures = []
    for mn in cs.minors:
        pair = _two_rows(mn)
        if pair is None:
            failures.append((mn.rows, mn.cols, "row split"))
            continue
        i, j = pair
        rs = [lab.row for lab in mn.labels if lab.view == i]
        k = next(lab.row for lab in mn.labels if lab.view == j)
        t = 3 - sum(rs)
        c = 3 - sum(col for col in mn.cols if col < 3)
        planes = [(hat(x[i])[r], cams[i].R, cams[i].T) for r in rs] + [(hat(x[j])[k], cams[j].R, cams[j].T)]
        Q = plane_det(ring, l1, planes)
        minor = import_poly(ring, mn.det)
        sigma = None
        for s in (1, -1):
            if minor == s * l1[c] * Q:
                sigma = s
        F, rem = divmod(Q, x[i][t])
        md = multidegree(F, ring.names)
        trilinear = rem == 0 and all(d <= 1 for g, d in md.items() if is_image_group(g)) and all(
            md.get(g, 0) == 1 for g in ("l1", f"x{i}", f"x{j}"))
        pll = point_line_line(cams[i].R, cams[i].T, l1, x[i], cams[j].R, cams[j].T, hat(x[j])[k])
        tau = next((s for s in (1, -1) if det(cams[i].R) * F == s * pll), None)
        if sigma is None or not trilinear or tau is None:
            failures.append((mn.rows, mn.cols, f"σ={sigma}, trilinear={trilinear}, τ={tau}"))
            continue
        signs[(sigma, tau)] += 1
    holds = not failures and bool(cs.minors)
    data = {"minors": len(cs.minors), "failures": [str(f) for f in failures[:5]],
            "signs (σ, τ)": {str(k): v for k, v in signs.items()},
            "form": "minor = σ·l_{1c}·x_{it}·F,  det(R_i)·F = τ·l_1ᵀ(Σ_k x_{ik}T_k^{(i)})x̂_j[k]"}
    detail = (f"all {len(cs.minors)} nonzero 3×3 minors of (36) are ± l_1c · x_it · F with F trilinear in "
              "(l_1, x_i, x_j) and det(R_i)·F = ± the point–line–line trifocal incidence (point x_i, lines l_1 and a "
              "row of x̂_j)" if holds else
              f"{len(failures)} of {len(cs.minors)} minors do not factor so: {failures[:2]}")
    return holds, detail, data


def not_multilinear() -> Claim:
    return Claim(
        "lemma-3/not-multilinear", "the degree-5 constraints are new (not multilinear)",
        "The resulting equation is not multilinear in these vectors at all, but it indeed imposes nontrivial "
        "constraints among these images (or coimages). … Hence it is a constraint that is not in any of the "
        "multilinear (or multifocal) constraint lists previously studied in the computer vision literature.",
        "The constraint imposed by a nonzero 3×3 minor of (36) (m = 3: the minor's zero set where the coordinates "
        "of l_1 and x_i do not vanish) is not a multilinear one from the classical lists. Refuted if every such minor "
        "is (a coordinate of l_1)·(a coordinate of x_i)·F with F multilinear and a classical trifocal incidence.",
        ("field ℚ (polynomial identities)", "free images and generic cameras", "R_i invertible (for det(R_i)·F)"),
        refute=lambda size: [Factorisation(
            "every nonzero 3×3 minor of (36) = σ·l_1c·x_it·F, F trilinear, det(R_i)·F = ±(HZ point–line–line with the "
            "point x_i in the reference view)", trilinear_factors, refutes=True)],
        evidence=lambda size: ideal_steps.fact(
            size, "inclusion", "minimal_generators_after_saturation/all_multilinear", True,
            "the ideal of the 3×3 minors of M_lp, saturated by the irrelevant ideals, has multilinear minimal "
            "generators (Singular)"),
        note="As polynomials the minors are indeed not multilinear (degree 2 in l_1 and in x_i, lemma-3/degree-five). "
             "But each factors as σ·l_1c·x_it·F (c the l̂_1 column not used, t the row of x̂_i not used, σ = ±1) with "
             "F trilinear in (l_1, x_i, x_j), and det(R_i)·F is ± Hartley–Zisserman's point–line–line incidence with "
             "the point x_i in view i and the lines l_1 (view 1) and a row of x̂_j (a line through x_j, view j). Off "
             "the coordinate hyperplanes l_1c = 0, x_it = 0 the constraint is that classical trilinear one, so "
             "footnote 11's 'not in any of the multilinear constraint lists' is false; 'not multilinear' holds only "
             "for the minor as a polynomial. (The README's 'coordinate·coordinate·trilinear' is confirmed and the "
             "trilinear factor identified.)")


# --- lemma-3/four-view -----------------------------------------------------------------------------------------


def four_view_steps() -> list[Step]:
    cs = derive("four-view", 4)
    ids = classical.match(cs)
    ring = Ring(cs.names)
    l1 = ring.vec("l1")
    forms, minors, factors = [], [], []
    for ident in ids:
        mn = cs.minors[ident.minor]
        planes = []
        for lab in mn.labels:
            coimage = hat(ring.vec(f"x{lab.view}"))[lab.row] if lab.kind == "point" else ring.vec(f"l{lab.view}")
            cam = ring.camera(lab.view)
            planes.append((coimage, cam.R, cam.T))
        forms.append(plane_det(ring, l1, planes))
        minors.append(import_poly(ring, mn.det))
        factors.append(import_poly(ring, ident.factor))
    named = sorted({str(f) for f in factors})
    D = [[factors[r] if r == c else ring.zero() for c in range(len(ids))] for r in range(len(ids))]
    return [Product(f"the {len(ids)} 3×3 minors of M_lp (m = 4) with one row from each of views 2, 3, 4 are "
                    f"(factor)·det[l_1ᵀΠ_1; a_2ᵀΠ_2; a_3ᵀΠ_3; a_4ᵀΠ_4] (a_i the row of x̂_i: a line through x_i), the "
                    f"quadrifocal form; factors (from classical.match): {', '.join(named)}", D, column(forms),
                    column(minors), ring)]


def four_view() -> Claim:
    return Claim(
        "lemma-3/four-view", "four-view minors of M_lp are the quadrilinear constraints",
        "If we have four images (in M_lp), one may take one row from the 2nd, 3rd and 4th images. The resulting "
        "equation would involve all four images. … Hence this type of constraint imposes the incidence relations that "
        "the associated lines in space all pass through the same point, as shown in Fig. 4, which is exactly "
        "equivalent to the conventional quadrilinear constraints (Triggs, 1995).",
        "For m = 4, free l_1, x_2, x_3, x_4 and generic cameras: every nonzero 3×3 minor of M_lp with one row from "
        "each of views 2, 3, 4 equals ± l_1c (c the l̂_1 column not used) times the quadrifocal form "
        "det[l_1ᵀΠ_1; a_2ᵀΠ_2; a_3ᵀΠ_3; a_4ᵀΠ_4] of four lines (a_i the chosen row of x̂_i, a line through x_i); so off "
        "l_1c = 0 the minor and the quadrilinear constraint have the same zero set.",
        ("field ℚ (polynomial identities)", "free images and generic cameras"),
        proof=lambda size: four_view_steps(),
        note="'Exactly equivalent' holds up to the factor ± l_1c, a coordinate of l_1: each minor is a coordinate of "
             "l_1 times a quadrilinear form, so the two agree where that coordinate is nonzero (every minor with the "
             "same rows but a different pair of l̂_1 columns carries another coordinate, so together they agree "
             "wherever l_1 ≠ 0).")


STATEMENT = Statement("lemma-3", "Rank condition for inclusion", QUOTE,
                      (upper_bound(), lower_bound(), relation(), generic_rank(), degree_five(), not_multilinear(),
                       four_view()), where="Section 3.3.1, eq. (35)")
