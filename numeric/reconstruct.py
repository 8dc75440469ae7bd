"""Algorithm 1 (Section 6): motion and structure from mixed features by factoring the rank condition of M^j.

For each point p^j seen in view 1 (D_1 = x_1^j) with images x_i^j and the coimages l_i^{kj} of lines through it,
M^j (eq. 60, any number of views and lines, built by the one `mvrank.matrix.multiple_view_matrix` of eq. 50) has
α^j = [λ_1^j, 1]ᵀ in its kernel (eq. 61). Algorithm 1 alternates:

1. initialisation: (R_2, T_2) by the eight-point algorithm on views 1, 2 (`mvrank.numeric.eightpoint`) and
   α_0^j = [λ_1^j / λ_1^1, 1]ᵀ from them (two-view triangulation);
2. for i = 2 … m, [R⃗_i; T⃗_i] as the right singular vector of the smallest singular value of P_i (eq. 62);
3. (R_i, T_i) by the projection (63)/(64) onto SO(3) × ℝ³;
4. α_{s+1}^j from M^j α^j = 0 (61), normalised so that λ_1^1 = 1 (Comment 1: the global scale);
5. repeat from 2 while ‖α_s − α_{s+1}‖ > ε.

P_i is not a second writing of M: M^j is linear in (R_i, T_i), so the rows of view i of M^j evaluated at the
camera (E_ab, 0) (E_ab the matrix unit) are the coefficients of r_ab, and at (0, e_c) those of t_c; P_i's rows are
λ_1^j times the former beside the latter (`rank_condition_rows`). The same coefficients give M^j at the current
motion in step 4. The points-only variant (``lines=False``) drops the line rows, as the paper's "Point feature only"
algorithm does. (62) prints the first block of a point row as λ_1^j x̂_1^j ∗ x_1^{jT}; it is x̂_i^j (the image in
view i), as (61) and the row "λ_1^j x̂_2^j R_2 x_1^j + x̂_2^j T_2 = 0" before it say.

Readings where the text is not explicit:
- step 4 solves M^j α^j = 0 in least squares with α^j's second entry 1, the form in which the paper writes α^j
  (λ_1^j = −aᵀb / aᵀa for M^j = [a b]); the total-least-squares kernel (smallest right singular vector) was tried
  and loses the scale more often in the Section 7 scene;
- "normalize so that λ_1^1 = 1" divides α by its first depth whatever its sign (a negative λ_1^1 is corrected at the
  next round, see `Factorization.normalised`); only λ_1^1 = 0 stops the iteration;
- the normalisation of image coordinates "recommended" after (64) is taken as scaling every x_i^j and l_i^{kj} to
  unit length (``normalize=True``: a row scaling of M^j and P_i that leaves their exact kernels alone, weights the
  rows evenly and keeps calibrated coordinates, which the SO(3) projection (64) needs); the eight-point step uses
  Hartley's normalisation;
- ε is absolute on the normalised α, with at most `max_iterations` rounds; a run stopped at the cap says so
  (`converged` False), it is never reported as converged.

Steps 2–3 are solved from PᵢᵀPᵢ assembled from per-point Gram blocks (a 12 × 12 eigenproblem per view, batched
over many problems in `algorithm_1_batch`); the final round is redone from the SVD of P_i itself, so the answer has
the precision of P_i. A problem's numbers do not depend on the batch it runs in (the tests compare).

Lines enter through the points they pass through (the rows l_i^{kj T} of M^j); a line with no point on it would need
D_1 = l̂_1 (the paper refers to Ma et al. 2001 for that case) and is not used here.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from mvrank.errors import InputError
from mvrank.geometry import Camera
from mvrank.matrix import Feature, line, multiple_view_matrix, point
from mvrank.numeric.eightpoint import TwoViewMotion, eight_point, triangulate_depths


@dataclass(frozen=True)
class Features:
    """The input of Algorithm 1 for m views of n points and L lines, in calibrated image coordinates.

    `points[i, j]` is x_{i+1}^j (homogeneous, any nonzero scale); `lines[i, k]` is the coimage of line k in view i+1;
    `incidence[j]` lists the lines through point j; `seen[i, j]` is False where point j is occluded in view i+1
    (Remark 2: its x̂ rows are omitted, its lines still count). View 1 must see every point (D_1 = x_1^j).
    """

    points: np.ndarray
    lines: np.ndarray
    incidence: tuple[tuple[int, ...], ...]
    seen: np.ndarray | None = None

    @property
    def views(self) -> int:
        return self.points.shape[0]

    @property
    def n(self) -> int:
        return self.points.shape[1]

    def visible(self) -> np.ndarray:
        return np.ones(self.points.shape[:2], bool) if self.seen is None else self.seen


def features(points: Sequence | np.ndarray, lines: Sequence | np.ndarray | None = None,
             incidence: Sequence[Sequence[int]] | None = None, seen: Sequence | np.ndarray | None = None) -> Features:
    """Checked `Features`: shapes, finite numbers, incidence indices in range, view 1 sees every point.

    Raises `InputError` naming the field (``points``, ``lines``, ``incidence[3]``, ``seen``) and what was wrong.
    """
    P = np.asarray(points, dtype=float)
    if P.ndim != 3 or P.shape[2] != 3:
        raise InputError("points", f"expected an m × n × 3 array (views, points, homogeneous coordinates), got shape "
                                   f"{P.shape}")
    m, n, _ = P.shape
    if m < 2:
        raise InputError("points", f"Algorithm 1 needs at least two views, got {m}")
    L = np.zeros((m, 0, 3)) if lines is None else np.asarray(lines, dtype=float)
    if L.ndim != 3 or L.shape[0] != m or L.shape[2] != 3:
        raise InputError("lines", f"expected an m × L × 3 array with m = {m}, got shape {L.shape}")
    inc = tuple(() for _ in range(n)) if incidence is None else tuple(tuple(int(k) for k in ks) for ks in incidence)
    if len(inc) != n:
        raise InputError("incidence", f"one list of lines per point: {n} points, {len(inc)} lists")
    for j, ks in enumerate(inc):
        bad = [k for k in ks if not 0 <= k < L.shape[1]]
        if bad:
            raise InputError(f"incidence[{j}]", f"line {bad[0]} does not exist ({L.shape[1]} lines)")
        if len(set(ks)) != len(ks):
            raise InputError(f"incidence[{j}]", "a line is listed twice")
    S = None if seen is None else np.asarray(seen, dtype=bool)
    if S is not None and S.shape != (m, n):
        raise InputError("seen", f"expected shape {(m, n)}, got {S.shape}")
    vis = np.ones((m, n), bool) if S is None else S
    if not vis[0].all():
        raise InputError("seen", f"view 1 must see every point (D_1 = x_1^j); point {int(np.argmin(vis[0]))} is "
                                 "not seen there")
    if not np.all(np.isfinite(P[vis])):
        raise InputError("points", "an observed point has NaN or infinite coordinates")
    if not np.all(np.isfinite(L)):
        raise InputError("lines", "a coimage has NaN or infinite coordinates")
    if np.any(np.linalg.norm(P[vis], axis=-1) == 0) or np.any(np.linalg.norm(L, axis=-1) == 0):
        raise InputError("points" if np.any(np.linalg.norm(P[vis], axis=-1) == 0) else "lines",
                         "a zero vector is not an image")
    return Features(P, L, inc, S)


@dataclass(frozen=True)
class Rows:
    """The rows of every M^j, as linear forms in the motion: row r belongs to view `view[r]` (2 … m) and point
    `point[r]`, and equals a[r] · R⃗ (first column of M^j) and b[r] · T (second column)."""

    view: np.ndarray
    point: np.ndarray
    a: np.ndarray  # (rows, 9): coefficients of r_11 … r_33 (row-major R⃗ of eq. 62)
    b: np.ndarray  # (rows, 3)
    scale: np.ndarray  # ‖x_1^j‖ of the input: depths along unit rays are λ_1^j ‖x_1^j‖


def _basis_camera() -> Camera:
    """The camera whose entries are the unit vectors of ℝ¹²: r_ab = e_{3a+b}, t_c = e_{9+c} (as NumPy arrays).

    M is linear in (R_i, T_i), so M evaluated at this camera holds, along its last axis, the coefficient of every
    r_ab and t_c in every entry: one evaluation of eq. (50) instead of twelve."""
    e = np.eye(12)
    return Camera([[e[3 * a + b] for b in range(3)] for a in range(3)], [e[9 + c] for c in range(3)])


def rank_condition_rows(f: Features, lines: bool = True, normalize: bool = True) -> Rows:
    """The rows of M^j (eq. 60) for every point j, from the one M of eq. (50), as coefficients of (R⃗_i, T_i).

    Points with the same pattern (which views see them, how many lines pass through them) are evaluated together:
    the scalars handed to `multiple_view_matrix` are NumPy arrays over those points.
    """
    m, n = f.views, f.n
    vis = f.visible()
    unit_p = f.points / np.linalg.norm(f.points, axis=-1, keepdims=True) if normalize else f.points
    unit_l = f.lines / np.linalg.norm(f.lines, axis=-1, keepdims=True) if normalize and f.lines.size else f.lines
    groups: dict[tuple, list[int]] = {}
    for j in range(n):
        key = (tuple(bool(v) for v in vis[1:, j]), len(f.incidence[j]) if lines else 0)
        groups.setdefault(key, []).append(j)
    basis = _basis_camera()
    views, pts, coef = [], [], []
    for (seen_in, k), js in groups.items():
        idx = np.array(js)
        col = (slice(None), None)  # a point's scalar is an array over the group's points, times the 12 unknowns
        d1 = point([unit_p[0, idx, c][col] for c in range(3)])
        rows: list[list[Feature]] = []
        labels: list[int] = []
        for i in range(1, m):
            view: list[Feature] = []
            if seen_in[i - 1]:
                view.append(point([unit_p[i, idx, c][col] for c in range(3)]))
            if k:
                lines_j = np.array([f.incidence[j] for j in js])  # (points, k)
                view += [line([unit_l[i, lines_j[:, q], c][col] for c in range(3)]) for q in range(k)]
            rows.append(view)
            labels += [i + 1] * sum(3 if v.kind == "point" else 1 for v in view)
        if not labels:
            continue
        M = multiple_view_matrix(d1, rows, [basis] * (m - 1))
        shape = (len(idx), 12)
        # column 1 of M^j holds the r_ab coefficients (first 9), column 2 the t_c ones (last 3)
        block = np.stack([np.concatenate([np.broadcast_to(r[0], shape)[:, :9], np.broadcast_to(r[1], shape)[:, 9:]],
                                         axis=1) for r in M])  # (rows of the pattern, points of the group, 12)
        nr = block.shape[0]
        views.append(np.repeat(np.array(labels), len(idx)))
        pts.append(np.tile(idx, nr))
        coef.append(block.reshape(nr * len(idx), 12))
    if not coef:
        raise InputError("points", "no rows: no view 2 … m sees a point or a line through one")
    C = np.concatenate(coef)
    scale = np.linalg.norm(f.points[0], axis=-1) if normalize else np.ones(n)
    return Rows(np.concatenate(views), np.concatenate(pts), C[:, :9], C[:, 9:], scale)


def project_motions(v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eqs. (63)/(64) for a stack of [R⃗; T⃗] ∈ ℝ¹² (k × 12, any scale and sign): with R⃗ = U S Vᵀ,
    R = sign(det(UVᵀ)) UVᵀ ∈ SO(3) and T = sign(det(UVᵀ)) / ∛det(S) · T⃗. Returns the stacks (R, T).

    det R⃗ = det(UVᵀ) det(S) with det(S) > 0, so the factor of T is 1/∛det R⃗ (the real, signed cube root)."""
    Rv = v[:, :9].reshape(-1, 3, 3)
    U, _, Vt = np.linalg.svd(Rv)
    d = np.linalg.det(Rv)
    return np.sign(d)[:, None, None] * (U @ Vt), v[:, 9:] / np.cbrt(d)[:, None]


@dataclass(frozen=True)
class Reconstruction:
    """Motions (R_i, T_i), i = 2 … m, in the frame of view 1 and the scale λ_1^1 = 1; `depths` λ_1^j / λ_1^1 (the
    α^j of Algorithm 1); `history` is ‖α_s − α_{s+1}‖ per round; `p_sigma[i]` the two smallest singular values
    of P_i at the last round (σ_12 ≈ 0 and σ_11 ≫ 0 is the uniqueness the paper states after (62))."""

    rotations: list[np.ndarray]
    translations: list[np.ndarray]
    depths: np.ndarray
    iterations: int
    converged: bool
    history: list[float] = field(default_factory=list)
    p_sigma: list[tuple[float, float]] = field(default_factory=list)

    @property
    def motions(self) -> list[tuple[np.ndarray, np.ndarray]]:
        return list(zip(self.rotations, self.translations, strict=True))


#: P_i must have rank 11 (the paper, after eq. 62); σ_11 ≤ RANK_TOL · σ_1 means the features do not fix (R_i, T_i)
RANK_TOL = 1e-7


class Factorization:
    """Steps 2–4 of Algorithm 1 for a batch of problems with the same m and n (one problem, or many trials at once),
    on the rows of every M^j laid out per (problem, view) and padded with zero rows (which change neither a
    least-squares solution nor right singular vectors). Depths are a (problems × n) array.

    - `p_matrices(λ)`: P_i of eq. (62), rows [λ_1^j (D_i^⊥ ⊗ x_1^{jT}), D_i^⊥] (problems·views × rows × 12);
    - `motions(λ)`: steps 2–3, the eigenvector of the smallest eigenvalue of PᵢᵀPᵢ, assembled from per-point Gram
      blocks (Σ_j λ_j² AᵀA + λ_j (AᵀB + BᵀA) + BᵀB: a 12 × 12 problem per view), projected by (63)/(64);
    - `exact_motions(λ)`: the same from the SVD of P_i itself (the precision of P_i, not of PᵢᵀPᵢ);
    - `depths(R, T)`: step 4, λ_1^j with M^j [λ_1^j, 1]ᵀ = 0 in least squares (eq. 61): λ = −aᵀb / aᵀa for the
      columns a, b of M^j.

    A problem whose P_i loses rank or whose depth is undetermined is reported in `errors` (its index → the
    `InputError`), the others go on.
    """

    def __init__(self, rows: Sequence[Rows], m: int, n: int) -> None:
        self.P, self.m, self.n = len(rows), m, n
        views = range(2, m + 1)
        sel = [np.flatnonzero(r.view == i) for r in rows for i in views]
        owner = np.repeat(np.arange(self.P), m - 1)
        k = max(len(x) for x in sel)
        Q = len(sel)
        self.owner = owner
        self.sizes = [len(x) for x in sel]
        self.a, self.b = np.zeros((Q, k, 9)), np.zeros((Q, k, 3))
        self.point = np.full((Q, k), n)  # padding rows belong to a dummy point n
        for q, x in enumerate(sel):
            r = rows[owner[q]]
            self.a[q, :len(x)], self.b[q, :len(x)], self.point[q, :len(x)] = r.a[x], r.b[x], r.point[x]
        per_point = np.zeros((Q, n, 12, 12))
        for q, x in enumerate(sel):  # unpadded, so that a problem's numbers do not depend on the batch around it
            ab = np.concatenate([self.a[q, :len(x)], self.b[q, :len(x)]], axis=1)
            one_hot = np.zeros((n, len(x)))
            one_hot[self.point[q, :len(x)], np.arange(len(x))] = 1.0
            per_point[q] = (one_hot @ np.einsum("ra,rb->rab", ab, ab).reshape(len(x), 144)).reshape(n, 12, 12)
        # G_q = Σ_j λ_j² A_jᵀA_j + λ_j (A_jᵀB_j + B_jᵀA_j) + Σ_j B_jᵀB_j: the Gram matrix of P_i is linear in
        # (λ_j², λ_j, 1); kept as the 9 × 9 block per λ_j², the 9 × 3 block per λ_j, and the 3 × 3 constant
        self.quadratic = np.ascontiguousarray(per_point[:, :, :9, :9].reshape(Q, n, 81).transpose(0, 2, 1))
        self.linear = np.ascontiguousarray(per_point[:, :, :9, 9:].reshape(Q, n, 27).transpose(0, 2, 1))
        self.constant = per_point[:, :, 9:, 9:].sum(axis=1)
        self.errors: dict[int, InputError] = {}

    def _fail(self, p: int, error: InputError) -> None:
        self.errors.setdefault(int(p), error)

    def _rank(self, weak: np.ndarray, ratio: np.ndarray, rows: np.ndarray) -> None:
        for w in np.flatnonzero(weak):
            q = rows[w]
            i = q % (self.m - 1) + 2
            self._fail(self.owner[q], InputError("points", f"P_{i} has rank < 11 (σ_11/σ_1 = {ratio[w]:.1e}): the "
                                                           f"features of view {i} do not determine (R_{i}, T_{i})"))

    def p_matrices(self, depths: np.ndarray) -> np.ndarray:
        lam = np.concatenate([depths, np.zeros((self.P, 1))], axis=1)[self.owner[:, None], self.point]
        return np.concatenate([self.a * lam[..., None], self.b], axis=2)

    def rows_of(self, problems: np.ndarray) -> np.ndarray:
        """The (problem, view) matrices of `problems`, in order."""
        return (problems[:, None] * (self.m - 1) + np.arange(self.m - 1)).ravel()

    def motions(self, depths: np.ndarray, problems: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Steps 2–3 for `problems` (indices), from their depths (len(problems) × n)."""
        q = self.rows_of(problems)
        lam = np.repeat(depths, self.m - 1, axis=0)
        G = np.zeros((len(q), 12, 12))
        everyone = len(q) == len(self.owner)  # then no fancy-indexed copy of the (large) Gram blocks
        quadratic = self.quadratic if everyone else self.quadratic[q]
        linear = self.linear if everyone else self.linear[q]
        G[:, :9, :9] = (quadratic @ (lam * lam)[:, :, None]).reshape(-1, 9, 9)
        G[:, :9, 9:] = (linear @ lam[:, :, None]).reshape(-1, 9, 3)
        G[:, 9:, :9] = G[:, :9, 9:].transpose(0, 2, 1)
        G[:, 9:, 9:] = self.constant[q]
        w, V = np.linalg.eigh(G)
        weak = w[:, 1] <= RANK_TOL**2 * w[:, -1]  # σ_11 ≤ RANK_TOL σ_1, on the squares
        if weak.any():
            self._rank(weak, np.sqrt(np.maximum(w[:, 1], 0.0) / w[:, -1]), q)
        return project_motions(V[:, :, 0])

    def exact_motions(self, depths: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        P = self.p_matrices(depths)
        s, v = np.zeros((len(P), 12)), np.zeros((len(P), 12))
        for q, rows in enumerate(self.sizes):  # each P_i without its padding: the same SVD as for it alone
            _, s[q], Vt = np.linalg.svd(P[q, :rows], full_matrices=False)
            v[q] = Vt[-1]
        weak = s[:, 10] <= RANK_TOL * s[:, 0]
        if weak.any():
            self._rank(weak, s[:, 10] / s[:, 0], np.arange(len(s)))
        return (*project_motions(v), s)

    def depths(self, R: np.ndarray, T: np.ndarray, problems: np.ndarray) -> np.ndarray:
        """Step 4 for `problems` at their motions (R, T stacked per (problem, view))."""
        q = self.rows_of(problems)
        # elementwise products summed along the short axis: each row's sum in the same order whatever the padding
        # (a BLAS matrix-vector product may block differently for a different number of rows)
        a = (self.a[q] * R.reshape(-1, 1, 9)).sum(axis=2).ravel()
        b = (self.b[q] * T[:, None, :]).sum(axis=2).ravel()
        local = (self.point[q] + (self.n + 1) * np.repeat(np.arange(len(problems)), self.m - 1)[:, None]).ravel()
        size = len(problems) * (self.n + 1)
        num = np.bincount(local, weights=a * b, minlength=size).reshape(len(problems), -1)[:, :self.n]
        den = np.bincount(local, weights=a * a, minlength=size).reshape(len(problems), -1)[:, :self.n]
        for k, j in zip(*np.nonzero(den <= 0), strict=True):
            p = problems[k]
            self._fail(p, InputError("points", f"point {j}: M^j has a zero first column at the current motion (the "
                                               "point is on the baseline or unseen in views 2 … m): its depth is not "
                                               "determined"))
        return -num / np.where(den > 0, den, 1.0)

    def normalised(self, depths: np.ndarray, problems: np.ndarray) -> np.ndarray:
        """Step 4's normalisation λ_1^1 = 1 (Comment 1): α divided by its first depth, whatever its sign (a
        negative λ_1^1 flips every depth and, at the next round, the sign of every T_i, which the round after
        corrects); a problem whose λ_1^1 is 0 or whose depths are not finite fails."""
        first = depths[:, :1]
        bad = ~(np.isfinite(first[:, 0]) & (np.abs(first[:, 0]) > 1e-300)) | ~np.all(np.isfinite(depths), axis=1)
        for k in np.flatnonzero(bad):
            self._fail(problems[k], InputError("points", f"the first point's depth became {first[k, 0]:.3g}: "
                                                         "λ_1^1 = 1 cannot be imposed"))
        return depths / np.where(bad[:, None], 1.0, first)


def initial_depths(f: Features, init: TwoViewMotion | None = None) -> np.ndarray:
    """Step 1: α_0^j = λ_1^j / λ_1^1 from the eight-point motion of views 1 and 2 (the points both see)."""
    vis = f.visible()
    if not vis[1].all():
        raise InputError("seen", "view 2 must see every point for the two-view initialisation of α (step 1)")
    if init is None:
        init = eight_point(f.points[0], f.points[1])
    lam = triangulate_depths(f.points[0], f.points[1], init.R, init.T)
    if not (np.isfinite(lam[0]) and lam[0] != 0 and np.all(np.isfinite(lam))):
        raise InputError("points", f"the first point's depth from views 1, 2 is {lam[0]}: λ_1^1 = 1 cannot be "
                                   "imposed")
    return lam / lam[0]


def algorithm_1(f: Features, lines: bool = True, *, init: TwoViewMotion | None = None,
                depths: np.ndarray | None = None, epsilon: float = 1e-10, max_iterations: int = 500,
                normalize: bool = True) -> Reconstruction:
    """Algorithm 1 on `f`: mixed features (``lines=True``) or points only (``lines=False``).

    `init` replaces the eight-point motion of step 1(a); `depths` replaces α_0 altogether. Raises `InputError` when
    the input cannot determine the motion: fewer than 8 points for the initialisation, a pure rotation between
    views 1 and 2, or a P_i of rank < 11 (too few features in view i, or features in a degenerate position).
    """
    alpha0 = initial_depths(f, init) if depths is None else np.asarray(depths, float)
    out = algorithm_1_batch([(f, lines, alpha0)], epsilon=epsilon, max_iterations=max_iterations,
                            normalize=normalize)[0]
    if isinstance(out, InputError):
        raise out
    return out


def algorithm_1_batch(problems: Sequence[tuple[Features, bool, np.ndarray]], *, epsilon: float = 1e-10,
                      max_iterations: int = 500, normalize: bool = True) -> list[Reconstruction | InputError]:
    """Algorithm 1 (steps 2–5) on many problems at once — (features, lines, α_0) each, all with the same m and n
    — iterated in lockstep, each stopping by its own rule. The result of each is what `algorithm_1` returns for
    it alone (the batching only shares the linear-algebra calls), or the `InputError` it would raise."""
    if not problems:
        return []
    m, n = problems[0][0].views, problems[0][0].n
    results: list[Reconstruction | InputError | None] = [None] * len(problems)
    rows: list[Rows] = []
    for k, (f, lines, _) in enumerate(problems):
        if (f.views, f.n) != (m, n):
            raise ValueError("algorithm_1_batch: every problem must have the same number of views and points")
        r = rank_condition_rows(f, lines, normalize)
        for i in range(2, m + 1):
            count = int(np.sum(r.view == i))
            if count < 11:
                results[k] = InputError("points", f"view {i} gives {count} rows of P_{i}; (R_{i}, T_{i}) needs rank "
                                                  "11 (six points, or eleven lines through points, in general "
                                                  "position)")
        rows.append(r)
    work = Factorization(rows, m, n)
    for k, res in enumerate(results):
        if res is not None:
            work._fail(k, res)
    scale = np.stack([r.scale for r in rows])
    start = np.stack([np.asarray(a, float) for _, _, a in problems])
    if start.shape != (len(problems), n):
        raise InputError("depths", f"expected {n} initial depths per problem")
    everyone = np.arange(len(problems))
    lam = work.normalised(start * scale, everyone)  # along unit rays when normalised
    used = lam.copy()
    history: list[list[float]] = [[] for _ in problems]
    active = np.ones(len(problems), bool)
    for _ in range(max_iterations):
        active &= ~np.isin(everyone, list(work.errors))
        live = np.flatnonzero(active)
        if not live.size:
            break
        new = work.normalised(work.depths(*work.motions(lam[live], live), live), live)
        delta = np.linalg.norm(new - lam[live], axis=1)
        ok = ~np.isin(live, list(work.errors))
        for k, d in zip(live, delta, strict=True):
            history[k].append(float(d))
        used[live[ok]], lam[live[ok]] = lam[live[ok]], new[ok]
        active[live] = ok & (delta > epsilon)
    for k in work.errors:  # a failed problem keeps harmless numbers, so that the batched calls below stay finite
        used[k] = lam[k] = 1.0
    # the last round's steps 2–4 again with the SVD of P_i itself: the rounds above use PᵢᵀPᵢ (a 12 × 12 problem,
    # faster, but it squares the condition number), the answer is given to the precision of P_i
    R, T, s = work.exact_motions(used)
    final = work.normalised(work.depths(R, T, everyone), everyone)
    for k in range(len(problems)):
        if k in work.errors:
            results[k] = results[k] or work.errors[k]
            continue
        views = slice(k * (m - 1), (k + 1) * (m - 1))
        true_depths = final[k] / scale[k]  # back from unit rays to the depths of the given x_1^j
        c = true_depths[0]
        results[k] = Reconstruction(list(R[views]), [t / c for t in T[views]], true_depths / c, len(history[k]),
                                    bool(history[k]) and history[k][-1] <= epsilon, history[k],
                                    [(float(a), float(b)) for a, b in s[views, 10:12]])
    return results  # type: ignore[return-value]
