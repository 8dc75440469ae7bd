"""Bundle adjustment over points and lines: the nonlinear baseline Section 7's methods are compared with.

Not in the paper; it is what a practitioner would run on the same features. The unknowns are the motions
(R_i, T_i), i = 2 … m (R_i = exp(ω̂_i) R_i⁰, ω_i the update of the starting rotation), and the points X^j in the
frame of view 1 (Π_1 = [I, 0] is held fixed). The residuals, in calibrated image units (× f for pixels), are

- for every observed point: the reprojection error π(R_i X^j + T_i) − x_i^j (two coordinates);
- for every observed line l_i^k and every point j on it (the edge's corners): the distance of the projected point
  to the line, l_i^{kT} π(R_i X^j + T_i) / ‖(l_1, l_2)‖,

minimised by `scipy.optimize.least_squares` (trust-region reflective) with the sparse Jacobian pattern given
(each residual depends on one camera and one point). The global scale is fixed by ‖T_2‖; the answer is reported in
the scale λ_1^1 = 1 of Algorithm 1.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from mvrank.errors import InputError
from mvrank.numeric.eightpoint import hat
from mvrank.numeric.reconstruct import Features


@dataclass(frozen=True)
class Adjusted:
    """Motions of views 2 … m and depths λ_1^j / λ_1^1 after adjustment; `points` in the frame of view 1 (same
    scale); `rms` of the residuals in image units; `converged` when a tolerance (not the evaluation cap) stopped it."""

    rotations: list[np.ndarray]
    translations: list[np.ndarray]
    depths: np.ndarray
    points: np.ndarray
    rms: float
    evaluations: int
    converged: bool

    @property
    def motions(self) -> list[tuple[np.ndarray, np.ndarray]]:
        return list(zip(self.rotations, self.translations, strict=True))


def rodrigues(w: np.ndarray) -> np.ndarray:
    """exp(ŵ) for a stack of rotation vectors (k × 3) → (k × 3 × 3)."""
    theta = np.linalg.norm(w, axis=-1)[..., None, None]
    K = hat(w)
    small = theta < 1e-8
    t = np.where(small, 1.0, theta)
    a = np.where(small, 1.0 - theta**2 / 6.0, np.sin(t) / t)
    b = np.where(small, 0.5 - theta**2 / 24.0, (1.0 - np.cos(t)) / t**2)
    return np.eye(3) + a * K + b * (K @ K)


def _observations(f: Features) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    vis = f.visible()
    pv, pj = np.nonzero(vis)
    uv = f.points[pv, pj, :2] / f.points[pv, pj, 2:3]
    on_line: list[tuple[int, int]] = [(k, j) for j, ks in enumerate(f.incidence) for k in ks]
    lk = np.array([k for k, _ in on_line], dtype=int)
    lj = np.array([j for _, j in on_line], dtype=int)
    lv = np.repeat(np.arange(f.views), len(on_line))
    lk, lj = np.tile(lk, f.views), np.tile(lj, f.views)
    coef = f.lines[lv, lk] if len(lk) else np.zeros((0, 3))
    coef = coef / np.linalg.norm(coef[:, :2], axis=1, keepdims=True) if len(coef) else coef
    return pv, pj, uv, lv, lj, coef


def _left_jacobian(w: np.ndarray) -> np.ndarray:
    """J_l(ω) with d/dω exp(ω̂)v = −(exp(ω̂)v)^ J_l(ω), for a stack of ω (k × 3)."""
    theta = np.linalg.norm(w, axis=-1)[..., None, None]
    K = hat(w)
    small = theta < 1e-6
    t = np.where(small, 1.0, theta)
    a = np.where(small, 0.5 - theta**2 / 24.0, (1.0 - np.cos(t)) / t**2)
    b = np.where(small, 1.0 / 6.0 - theta**2 / 120.0, (t - np.sin(t)) / t**3)
    return np.eye(3) + a * K + b * (K @ K)


def bundle_adjust(f: Features, motions: Sequence[tuple[np.ndarray, np.ndarray]], depths: np.ndarray,
                  max_evaluations: int = 100, tolerance: float = 1e-10, solver: str = "normal") -> Adjusted:
    """Adjust motions (R_i, T_i), i = 2 … m, and the points λ_1^j x_1^j (from `depths`) to the features `f`.

    The global scale is fixed by ‖T_2‖ (held at its starting length: T_2 moves on that sphere, two tangent
    parameters), not by one point's depth: with λ_1^1 held, the far points can run off to infinity while the
    translations shrink towards a pure rotation, a degenerate minimum for short baselines. The answer is reported in
    the scale λ_1^1 = 1. The Jacobian is analytic and sparse (each residual row: one camera's five or six columns,
    one point's three). ``solver="normal"`` (default) runs `levenberg_marquardt` on the normal equations;
    ``solver="scipy"`` hands the same residuals and Jacobian to `scipy.optimize.least_squares` (trust-region
    reflective, LSMR), which reaches the same minimum (the tests compare them) several times slower at this size.
    """
    from scipy.optimize import least_squares
    from scipy.sparse import csr_matrix

    m, n = f.views, f.n
    R0 = np.stack([np.asarray(R, float) for R, _ in motions])
    T0 = np.stack([np.asarray(T, float) for _, T in motions])
    X0 = f.points[0] * np.asarray(depths, float)[:, None]
    radius = float(np.linalg.norm(T0[0]))
    if not radius > 0:
        raise InputError("motions", "T_2 of the start is zero: the scale of the adjustment is fixed by ‖T_2‖")
    t2 = T0[0] / radius
    basis = np.linalg.svd(t2[None])[2][1:].T  # 3 × 2, orthonormal, ⊥ T_2
    pv, pj, uv, lv, lj, coef = _observations(f)
    # parameters: view 2 (ω, δ) = 5, views 3 … m (ω, T) = 6 each, then every point's X
    width = np.array([5] + [6] * (m - 2))
    offset = np.concatenate([[0], np.cumsum(width)])
    nc = int(offset[-1])
    npar = nc + 3 * n

    def translation_2(delta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """T_2 = r u/‖u‖ with u = t̂_2 + B δ, and dT_2/dδ = r (I − ûûᵀ) B / ‖u‖."""
        u = t2 + basis @ delta
        nu = np.linalg.norm(u)
        uh = u / nu
        return radius * uh, radius * (np.eye(3) - np.outer(uh, uh)) @ basis / nu

    def unpack(p: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        w = np.stack([p[offset[v]:offset[v] + 3] for v in range(m - 1)])
        T2, dT2 = translation_2(p[3:5])
        T = np.concatenate([np.zeros((1, 3)), T2[None]] + [p[offset[v] + 3:offset[v] + 6][None]
                                                          for v in range(1, m - 1)])
        R = np.concatenate([np.eye(3)[None], rodrigues(w) @ R0])
        return R, T, p[nc:].reshape(n, 3), w, dT2

    # every residual row: its view, its point, and d r / d Y (Y = R_v X^j + T_v) through the projection
    view = np.concatenate([np.repeat(pv, 2), lv])
    pnt = np.concatenate([np.repeat(pj, 2), lj])
    rows = np.arange(len(view))

    def project(p: np.ndarray):
        R, T, X, w, dT2 = unpack(p)
        Y = np.einsum("rab,rb->ra", R[view], X[pnt]) + T[view]
        return R, T, X, w, dT2, Y

    def residuals(p: np.ndarray) -> np.ndarray:
        Y = project(p)[-1]
        proj = Y[:, :2] / Y[:, 2:3]
        npnt = 2 * len(pv)
        rp = (proj[:npnt:2] - uv).ravel() if npnt else np.zeros(0)
        hp = proj[npnt:]
        rl = coef[:, 0] * hp[:, 0] + coef[:, 1] * hp[:, 1] + coef[:, 2]
        return np.concatenate([rp, rl])

    # the column pattern: view 2's five columns, another view's six, then the point's three
    second, other = view == 1, view >= 2
    coord = np.concatenate([np.tile([0, 1], len(pv)), np.full(len(lv), -1)])
    r_index = np.concatenate([np.repeat(rows[second], 5), np.repeat(rows[other], 6), np.repeat(rows, 3)])
    c_index = np.concatenate([np.tile(np.arange(5), int(second.sum())),
                              (offset[view[other] - 1][:, None] + np.arange(6)).ravel(),
                              (nc + 3 * pnt[:, None] + np.arange(3)).ravel()])
    # the CSR layout is the same at every evaluation: find once where each entry goes
    layout = csr_matrix((np.arange(1, len(r_index) + 1, dtype=float), (r_index, c_index)), shape=(len(view), npar))
    order = layout.data.astype(np.int64) - 1
    pt = coord >= 0
    ln = ~pt
    c_pt = coord[pt]

    def jacobian_values(p: np.ndarray) -> np.ndarray:
        """The nonzero entries of the Jacobian, in the order of (r_index, c_index)."""
        R, T, _, w, dT2, Y = project(p)
        iz = 1.0 / Y[:, 2]
        d = np.empty((len(view), 3))  # d r / d Y
        d[pt] = 0.0
        d[pt, c_pt] = iz[pt]
        d[pt, 2] = -Y[pt, c_pt] * iz[pt] ** 2
        d[ln, 0] = coef[:, 0] * iz[ln]
        d[ln, 1] = coef[:, 1] * iz[ln]
        d[ln, 2] = -(coef[:, 0] * Y[ln, 0] + coef[:, 1] * Y[ln, 1]) * iz[ln] ** 2
        dX = np.einsum("ra,rab->rb", d, R[view])
        # rotation: Y = exp(ω̂)R0 X + T, d/dω = −dᵀ(exp(ω̂) R0 X)^ J_l(ω) = (RX × d)ᵀ J_l(ω)
        Jl = _left_jacobian(np.concatenate([np.zeros((1, 3)), w]))[view]
        dw = np.einsum("rb,rbc->rc", np.cross(Y - T[view], d), Jl)
        return np.concatenate([np.concatenate([dw[second], d[second] @ dT2], axis=1).ravel(),
                               np.concatenate([dw[other], d[other]], axis=1).ravel(), dX.ravel()])

    def jacobian(p: np.ndarray) -> csr_matrix:
        J = layout.copy()
        J.data = jacobian_values(p)[order]
        return J

    def dense_jacobian(p: np.ndarray) -> np.ndarray:
        J = np.zeros((len(view), npar))
        J[r_index, c_index] = jacobian_values(p)
        return J

    cams = [np.zeros(5)] + [np.concatenate([np.zeros(3), T0[v]]) for v in range(1, m - 1)]
    p0 = np.concatenate(cams + [X0.ravel()])
    if solver == "scipy":
        res = least_squares(residuals, p0, jac=jacobian, method="trf", x_scale="jac", ftol=tolerance,
                            xtol=tolerance, gtol=tolerance, max_nfev=max_evaluations, tr_solver="lsmr")
        x, fun, evaluations, converged = res.x, res.fun, int(res.nfev), bool(res.status > 0)
    elif solver == "normal":
        x, fun, evaluations, converged = levenberg_marquardt(residuals, dense_jacobian, p0, max_evaluations,
                                                             tolerance)
    else:
        raise ValueError(f"solver must be 'normal' or 'scipy', got {solver!r}")
    R, T, X, _, _ = unpack(x)
    lam = X[:, 2] / f.points[0, :, 2]
    k = lam[0]
    if not (np.isfinite(k) and k != 0):
        raise InputError("points", f"the adjusted depth of the first point is {k:.3g}: λ_1^1 = 1 cannot be imposed")
    rms = float(np.sqrt(np.mean(fun**2))) if fun.size else 0.0
    return Adjusted(list(R[1:]), [t / k for t in T[1:]], lam / k, X / k, rms, evaluations, converged)


def levenberg_marquardt(fun, jac, x0: np.ndarray, max_evaluations: int, tolerance: float
                        ) -> tuple[np.ndarray, np.ndarray, int, bool]:
    """Levenberg–Marquardt on the normal equations (JᵀJ + μ diag(JᵀJ)) h = −Jᵀr (J dense: at this size a dense
    JᵀJ is cheaper than a sparse product) with Nielsen's damping update
    (Madsen, Nielsen, Tingleff, "Methods for non-linear least squares problems", 2004, Alg. 3.16). Stops when the
    gradient, the step or the relative decrease of ‖r‖² is below `tolerance` (converged), or after
    `max_evaluations` residual evaluations (not converged). Returns x, r(x), evaluations, converged."""
    from scipy.linalg import LinAlgError, cho_factor, cho_solve

    x = np.asarray(x0, float)
    r = fun(x)
    evaluations = 1
    J = jac(x)
    A, g = J.T @ J, J.T @ r
    mu, nu = 1e-3, 2.0
    cost = float(r @ r)
    for _ in range(4 * max_evaluations):  # a failed factorisation raises μ without an evaluation: bounded too
        if evaluations >= max_evaluations:
            break
        if np.max(np.abs(g)) <= tolerance * max(1.0, np.sqrt(cost)):
            return x, r, evaluations, True
        D = np.diag(np.maximum(np.diag(A), 1e-12))
        try:
            h = cho_solve(cho_factor(A + mu * D), -g)
        except LinAlgError:
            mu, nu = mu * nu, nu * 2
            continue
        if np.linalg.norm(h) <= tolerance * (np.linalg.norm(x) + tolerance):
            return x, r, evaluations, True
        x_new = x + h
        r_new = fun(x_new)
        evaluations += 1
        new_cost = float(r_new @ r_new)
        predicted = float(h @ (mu * (D @ h) - g))
        rho = (cost - new_cost) / predicted if predicted > 0 else -1.0
        if rho > 0:
            done = cost - new_cost <= tolerance * cost
            x, r, cost = x_new, r_new, new_cost
            J = jac(x)
            A, g = J.T @ J, J.T @ r
            mu *= max(1.0 / 3.0, 1.0 - (2.0 * rho - 1.0) ** 3)
            nu = 2.0
            if done:
                return x, r, evaluations, True
        else:
            mu, nu = mu * nu, nu * 2
    return x, r, evaluations, False
