"""Algorithm 1 (Section 6, eqs. 60–64): motion and structure from mixed features.

    α^j = [λ_1^j, 1]ᵀ is in the kernel of M^j (61); given the α^j, P_i [R⃗_i; T⃗_i] = 0 (62) with rank P_i = 11 "if we
    have more than 6 feature points … or equivalently 12 feature lines"; (63)/(64) project the solution onto
    SO(3) × ℝ³; iterating recovers the motion and the depths.

Main results, each a claim of `STATEMENT`:
- ``algorithm-1/kernel`` (proved): the cube-corner matrix M^j of eq. (60) (x_1, and x̂_i with three lines l_i^{kj}
  through the point in every view) has [λ_1^j, 1]ᵀ in its kernel, for m = 2 … 5 and, row group by row group, every m;
- ``algorithm-1/p-rank`` (holds generically): P_i [R⃗_i; T⃗_i] stacks the rows M^j α^j (eq. 62, checked as a
  polynomial identity), so rank P_i ≤ 11; it is 11 at exact witnesses with six points, and with eleven lines
  through points (fewer than the text's "more than 6" and "12"); it drops for eight coplanar points (rank 8) and
  for five points (rank 10);
- ``algorithm-1/recovery`` (verified): `mvrank.numeric.reconstruct.algorithm_1` on noise-free float scenes recovers
  R_i, T_i (scale λ_1^1 = 1) and α to 1e-9, points only and mixed, m = 3 … 5; it refuses, naming the cause, a pure
  rotation, five points, and coplanar points.
"""

from __future__ import annotations

import random
from fractions import Fraction
from typing import Any

import flint

from mvrank.geometry import Camera, cayley_rotation
from mvrank.linalg import Matrix, cross, matvec
from mvrank.matrix import Feature, line, multiple_view_matrix, point
from mvrank.proofs import theorem_1 as t1
from mvrank.proofs.claims import Claim, Size, Statement
from mvrank.proofs.kernel import AllViews, Product, Ring, Search, Step, Uses, Witness

QUOTE = ("Given m(=3) images x_1^j, …, x_m^j of n(=8) points p^j, j = 1, 2, …, n (as the corners of a cube), and "
         "the images l_i^{kj}, k = 1, 2, 3 of the three edges intersecting at p^j, estimate the motions (R_i, T_i), "
         "i = 2, 3, …, m as follows: 1. Initialization: s = 0 (a) Compute (R_2, T_2) using the 8-point algorithm "
         "for the first two views … (b) Compute α_s^j = [λ_1^j/λ_1^1, 1]^T … 2. Compute (R⃗_i, T⃗_i) as the "
         "eigenvector associated to the smallest singular value of P_i … 3. Compute (R_i, T_i) from (63) and (64) … "
         "4. Compute new α_{s+1}^j = α^j from (61). Normalize so that λ_{1,s+1}^1 = 1. 5. If ‖α_s − α_{s+1}‖ > ε … "
         "goto 2. Else stop.")


def corner_pattern(m: int) -> str:
    """M^j of eq. (60) as a pattern: D_1 = x_1, and x̂_i with three lines through the point in views 2 … m."""
    return "/".join(["x"] + ["x+l+l+l"] * (m - 1))


# --- algorithm-1/kernel -----------------------------------------------------------------------------------------


def kernel_steps(size: Size) -> list[Step]:
    steps: list[Step] = []
    for m in range(2, size.views("mixed") + 1):
        steps.append(t1.kernel_step(t1.config(m, per_view=3), corner_pattern(m), 1))
    steps.append(AllViews("every m: the kernel certificate is row group by row group",
                          t1.stacked(corner_pattern, per_view=3), 2, size.views("mixed"), t1.ROW_BY_ROW))
    steps.append(Uses("every pattern with D_1 = x_1 has rank ≤ 1 (Theorem 1, case (52))", "theorem-1/case-52-upper"))
    return steps


def kernel() -> Claim:
    return Claim(
        "algorithm-1/kernel", "α^j = [λ_1^j, 1]ᵀ spans the kernel of the cube-corner M^j (61)",
        "First note that α^j = [λ_1^j, 1]^T ∈ ℝ² is in the kernel of M^j, where λ_1^j is the depth of p^j with "
        "respect to the reference frame.",
        "For every m ≥ 2, M^j of eq. (60) — D_1 = x_1 and, in each view i ≥ 2, x̂_i and three coimages l_i^{kj} of "
        "lines through the point — satisfies M^j [1, W]ᵀ = 0 for the point X = [X, W] (so [λ, 1]ᵀ with λ = 1/W is "
        "in its kernel) and has rank ≤ 1.",
        ("field ℝ", "x_i^j and l_i^{kj} images of one point p^j and of lines through it", "W ≠ 0"),
        proof=kernel_steps)


# --- algorithm-1/p-rank -------------------------------------------------------------------------------------------


def p_matrix(x1: list[Any], view: list[Feature], depth: Any, one: Any, zero: Any) -> Matrix:
    """P_i of eq. (62) for one point (rows of one view i): M^j at the cameras (E_ab, 0) gives the coefficients of
    r_ab (times λ_1^j), at (0, e_c) those of t_c — the one M of eq. (50), evaluated twelve times."""
    cams = [Camera([[one if (r, c) == (a, b) else zero for c in range(3)] for r in range(3)], [zero] * 3)
            for a in range(3) for b in range(3)]
    cams += [Camera([[zero] * 3 for _ in range(3)], [one if r == c else zero for r in range(3)]) for c in range(3)]
    Ms = [multiple_view_matrix(point(x1), [view], [cam]) for cam in cams]
    return [[depth * Ms[e][r][0] for e in range(9)] + [Ms[9 + c][r][1] for c in range(3)] for r in range(len(Ms[0]))]


def identity_step() -> Product:
    """P_i [R⃗_i; T⃗_i] = M^j [λ; 1] as polynomials in x_1, λ, x_i, three lines and a generic camera (R_i, T_i)."""
    names = (["x_1", "x_2", "x_3", "lam", "y_1", "y_2", "y_3"] + [f"l{k}_{c}" for k in range(1, 4) for c in (1, 2, 3)]
             + [f"R2_{r}{c}" for r in (1, 2, 3) for c in (1, 2, 3)] + ["T2_1", "T2_2", "T2_3"])
    ring = Ring(names)
    x1, lam, y = ring.vec("x"), ring("lam"), ring.vec("y")
    view = [point(y)] + [line(ring.vec(f"l{k}")) for k in range(1, 4)]
    cam = ring.camera(2)
    P = p_matrix(x1, view, lam, ring.const(1), ring.zero())
    unknowns = [[e] for row in cam.R for e in row] + [[t] for t in cam.T]
    M = multiple_view_matrix(point(x1), [view], [cam])
    return Product("eq. (62): P_i [R⃗_i; T⃗_i] = M^j [λ_1^j, 1]ᵀ, row by row (x̂_i and three lines, generic camera)",
                   P, unknowns, [[lam * r[0] + r[1]] for r in M], ring)


def _q(rng: random.Random, lo: int, hi: int, den: int = 4) -> Fraction:
    return Fraction(rng.randint(lo * den, hi * den), den)


def exact_scene(rng: random.Random, n: int, plane: bool = False) -> tuple[list[list[Fraction]], Camera]:
    """n rational points in front of view 1 (on the plane z = 3 + x/2 − y/3 with `plane`) and a rational camera."""
    X = []
    for _ in range(n):
        x, y = _q(rng, -2, 2), _q(rng, -2, 2)
        z = Fraction(3) + x / 2 - y / 3 if plane else _q(rng, 2, 6)
        X.append([x, y, z])
    R = cayley_rotation([_q(rng, -1, 1, 5) for _ in range(3)])
    T = [_q(rng, -2, 2) for _ in range(3)]
    return X, Camera(R, T)


def p_of_scene(X: list[list[Fraction]], cam: Camera, rng: random.Random, use_point: bool, lines: int) -> Matrix:
    """P_i stacked over the points X (x_1 = X, so λ_1^j = 1), each with x̂_i (if `use_point`) and `lines` lines."""
    P: Matrix = []
    for Xj in X:
        xi = [a + b for a, b in zip(matvec(cam.R, Xj), cam.T, strict=True)]
        view: list[Feature] = [point(xi)] if use_point else []
        view += [line(cross(xi, [_q(rng, -3, 3) for _ in range(3)])) for _ in range(lines)]
        P += p_matrix(list(Xj), view, Fraction(1), Fraction(1), Fraction(0))
    return P


def _rank_witness(text: str, P: Matrix, rank: int) -> Witness:
    ring = Ring(["s"])
    return Witness(text, ring, {"s": 0}, ranks=[("P_i", ring.lift([[flint.fmpq(e.numerator, e.denominator)
                                                                   for e in row] for row in P]), rank)])


def p_rank_steps(size: Size) -> list[Step]:
    rng = random.Random(f"algorithm-1/p-rank:{size.seed}")
    return [identity_step(),
            _rank_witness("six points, x̂_i rows only: rank P_i = 11 (a nonzero 11 × 11 minor: generic rank 11)",
                          p_of_scene(*exact_scene(rng, 6), rng, True, 0), 11),
            _rank_witness("six points with two lines each, line rows only (the text's 12 lines): rank P_i = 11",
                          p_of_scene(*exact_scene(rng, 6), rng, False, 2), 11),
            _rank_witness("eleven points with one line each, line rows only: rank P_i = 11",
                          p_of_scene(*exact_scene(rng, 11), rng, False, 1), 11)]


def p_rank_special(size: Size) -> list[Step]:
    rng = random.Random(f"algorithm-1/p-rank/special:{size.seed}")
    return [_rank_witness("eight coplanar points (more than 6): rank P_i = 8 — the paper's count is not sufficient",
                          p_of_scene(*exact_scene(rng, 8, plane=True), rng, True, 0), 8),
            _rank_witness("five points: rank P_i = 10", p_of_scene(*exact_scene(rng, 5), rng, True, 0), 10),
            _rank_witness("four points with three lines each (12 lines): rank P_i = 8 — lines through one point add "
                          "two constraints at most", p_of_scene(*exact_scene(rng, 4), rng, False, 3), 8)]


def p_rank() -> Claim:
    return Claim(
        "algorithm-1/p-rank", "rank P_i = 11 for more than six points, generically",
        "In general, if we have more than 6 feature points (here we have 8) or equivalently 12 feature lines, the "
        "rank of the matrix P_i is 11 and there is a unique solution to (R⃗_i, T⃗_i).",
        "P_i [R⃗_i; T⃗_i] is the stack of the rows M^j α^j (a polynomial identity), so rank P_i ≤ 11 whenever the "
        "features correspond; for generic points it is 11 from six points (x̂_i rows), from six points with two "
        "lines each (the text's 12 lines) and from eleven points with one line each. Not for every configuration: "
        "eight coplanar points give rank 8, and twelve lines through four points give rank 8.",
        ("field ℝ", "corresponding features", "generic points (not coplanar)"),
        sense="holds-generically",
        proof=p_rank_steps,
        evidence=p_rank_special,
        note="'More than 6 points' is more than needed (six generic points give rank 11), and '12 lines' holds only "
             "for lines through enough distinct points: the lines through one point span the same two constraints as "
             "x̂_i, so twelve lines through four points give rank 8 (the cube's three edges per corner add nothing "
             "to the count beyond x̂_i, only redundancy). Neither count is sufficient: coplanar points leave a "
             "family of solutions (rank 8 for eight points on a plane); the cube's corners are not coplanar.")


# --- algorithm-1/recovery ---------------------------------------------------------------------------------------


def _float_scene(rng: random.Random, m: int, n: int) -> tuple[Any, Any, list[tuple[Any, Any]]]:
    import numpy as np

    from mvrank.numeric.section7 import rotation

    X = np.array([[rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(4, 9)] for _ in range(n)])
    motions = []
    for _ in range(m - 1):
        R = (rotation("X", rng.uniform(-15, 15)) @ rotation("Y", rng.uniform(-15, 15))
             @ rotation("Z", rng.uniform(-15, 15)))
        motions.append((R, np.array([rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-0.5, 0.5)])))
    return X, np.array(X[:, 2] / X[0, 2]), motions


def recovery_instance(rng: random.Random) -> tuple[bool, dict[str, Any]]:
    import numpy as np

    from mvrank.numeric.reconstruct import algorithm_1, features

    m, n = rng.randint(3, 5), rng.randint(8, 16)
    X, alpha, motions = _float_scene(rng, m, n)
    images = [X / X[:, 2:3]] + [(Y := X @ R.T + T) / Y[:, 2:3] for R, T in motions]
    pts = np.stack(images)
    # two lines through every point, in every view: x × w for a random w
    lines, incidence = [], []
    for j in range(n):
        ws = [np.array([rng.uniform(-1, 1) for _ in range(3)]) for _ in range(2)]
        incidence.append([2 * j, 2 * j + 1])
        lines.append([[np.cross(pts[i, j], w) for w in ws] for i in range(m)])
    L = np.array(lines).transpose(1, 0, 2, 3).reshape(m, 2 * n, 3)
    f = features(pts, L, incidence)
    worst = 0.0
    for mixed in (False, True):
        r = algorithm_1(f, lines=mixed)
        for (R, T), (Rh, Th) in zip(motions, r.motions, strict=True):
            worst = max(worst, float(np.abs(R - Rh).max()), float(np.abs(T / X[0, 2] - Th).max()))
        worst = max(worst, float(np.abs(alpha - r.depths).max()))
    return worst <= 1e-9, {"m": m, "n": n, "max_error": worst}


def degenerate_instance(rng: random.Random) -> tuple[bool, dict[str, Any]]:
    """Each degenerate input is refused with an error that names the cause."""
    import numpy as np

    from mvrank.errors import InputError
    from mvrank.numeric.reconstruct import algorithm_1, features

    kind = rng.choice(["pure-rotation", "five-points", "coplanar"])
    n = 5 if kind == "five-points" else 10
    X, _, motions = _float_scene(rng, 3, n)
    if kind == "pure-rotation":
        motions = [(R, np.zeros(3)) for R, _ in motions]
    if kind == "coplanar":
        X[:, 2] = 6.0 + 0.3 * X[:, 0] - 0.2 * X[:, 1]
    pts = np.stack([X / X[:, 2:3]] + [(Y := X @ R.T + T) / Y[:, 2:3] for R, T in motions])
    want = {"pure-rotation": "pure rotation", "five-points": "at least 8", "coplanar": "rank"}[kind]
    try:
        algorithm_1(features(pts))
    except InputError as exc:
        return want in str(exc), {"kind": kind, "error": str(exc)}
    return False, {"kind": kind, "error": None}


def recovery() -> Claim:
    return Claim(
        "algorithm-1/recovery", "Algorithm 1 recovers motion and structure from noise-free features",
        "The camera motion is then the converged (R_i, T_i), i = 2, 3, …, m and the structure of the points (with "
        "respect to the first camera frame) is the converged depth scalar λ_1^j, j = 1, 2, …, n.",
        "On noise-free float64 scenes (m = 3 … 5 views, 8 … 16 points with two lines through each), "
        "mvrank.numeric.reconstruct.algorithm_1 — eight-point initialisation, P_i from the one M, (63)/(64), the "
        "stopping rule — returns R_i, T_i / λ_1^1 and α^j = λ_1^j / λ_1^1 within 1e-9, points only and mixed; and "
        "it refuses a pure rotation, five points and coplanar points with an error naming the cause.",
        ("float64 arithmetic", "noise-free images of points in front of both cameras", "at least 8 points"),
        refute=lambda size: [Search("noise-free scenes: R, T and α within 1e-9 (points only and mixed)",
                                    recovery_instance, max(size.trials // 4, 4), size.seed),
                             Search("degenerate inputs are refused with the cause (pure rotation, 5 points, coplanar)",
                                    degenerate_instance, max(size.trials // 4, 6), size.seed)],
        note="Numeric evidence in float64, not a certificate: the tolerance 1e-9 is the issue's. The coplanar refusal "
             "comes from the eight-point step (a planar scene does not determine E) or from rank P_i < 11.")


STATEMENT = Statement("algorithm-1", "Motion and structure from mixed features", QUOTE,
                      (kernel(), p_rank(), recovery()), where="Section 6, eqs. (60)–(64)")
