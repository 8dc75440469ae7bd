"""A plain float64 NumPy target: the textbook linear algorithms, as a user's own code would have them.

It exists to substantiate the corpus's tolerance model (a correct, backward-stable float64 implementation meets
the 1e-9 tolerance on every vector it answers) and as the worked example of a ``--callable`` target:
``mvrank validate --callable mvrank.reference.numpy_reference``. It declines (returns ``[]`` / ``None``) where its
linear algorithm has no unique answer. It has no minimal solvers (5-point E, 7-point F, P3P) and no nonlinear ones
(E from 6 points), and says so in ``CAPABILITIES`` (`mvrank.reference.protocol`): its declines of those vectors
are reported as *declined as declared*, not as failures, and every other vector passes.

- essential / fundamental: the normalised 8-point algorithm (Hartley: centre, scale to √2), the null vector of
  the design matrix, no projection to rank 2 (exact data need none);
- homography: the normalised DLT; triangulate: the DLT over all views (SVD null vector of the stacked x̂_iP_i);
- decompose_essential: E = U diag(1,1,0) Vᵀ, R = UWVᵀ, UWᵀVᵀ (det +1), t = ±u₃; relative_pose: the member with
  every point in front (two-view DLT triangulation);
- absolute_pose: the DLT of P = s[R | t] (N ≥ 6, not coplanar; R from the SVD of the 3×3 part), or the homography
  of the plane Z = 0; trifocal: T_i = a_ib₄ᵀ − a₄b_iᵀ after bringing P₁ to [I, 0];
- the tracks: the rank of M_p / M_l / M_lp (eq. 50, built by `mvrank.matrix` over floats), σ_{r+1} ≤ 1e-9·max(σ₁, 1).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mvrank.geometry import Camera, normalize_cameras
from mvrank.matrix import m_l, m_lp, m_p

NAME = "numpy-reference"
NOT_APPLICABLE: dict[str, str] = {}
# linear algorithms only: the minimal-sample and nonlinear-sample vectors are declined, as declared
CAPABILITIES: dict[str, bool] = {"minimal": False, "nonlinear": False}
RANK_TOLERANCE = 1e-9


def version() -> str:
    return np.__version__


def hat(t: Any) -> np.ndarray:
    t = np.asarray(t, dtype=float).reshape(3)
    return np.array([[0, -t[2], t[1]], [t[2], 0, -t[0]], [-t[1], t[0], 0]])


def _h(x: Any) -> np.ndarray:
    x = np.asarray(x, dtype=float)
    return np.hstack([x, np.ones((len(x), 1))])


def _normaliser(x: np.ndarray) -> np.ndarray:
    c = x.mean(axis=0)
    s = np.sqrt(2) / np.mean(np.linalg.norm(x - c, axis=1))
    return np.array([[s, 0, -s * c[0]], [0, s, -s * c[1]], [0, 0, 1]])


def _null(A: np.ndarray, dims: int = 1) -> np.ndarray | None:
    """The null vector of A, or None when the null space (at 1e-9 relative) is not `dims`-dimensional."""
    _, s, vt = np.linalg.svd(A)
    full = np.zeros(vt.shape[0])
    full[: len(s)] = s
    small = np.sum(full <= 1e-9 * full[0])
    return vt[-1] if small == dims else None


def essential(x1: Any, x2: Any) -> list:
    x1, x2 = np.asarray(x1, float), np.asarray(x2, float)
    if len(x1) < 8:
        return []
    N1, N2 = _normaliser(x1), _normaliser(x2)
    a, b = _h(x1) @ N1.T, _h(x2) @ N2.T
    v = _null(np.einsum("ni,nj->nij", b, a).reshape(len(a), 9))
    if v is None:
        return []
    return [N2.T @ v.reshape(3, 3) @ N1]


def fundamental(u1: Any, u2: Any) -> list:
    return essential(u1, u2)


def essential_from_pose(R: Any, t: Any) -> np.ndarray:
    return hat(t) @ np.asarray(R, float)


def fundamental_from_cameras(P1: Any, P2: Any) -> np.ndarray:
    H = np.linalg.inv(np.vstack([np.asarray(P1, float), [0, 0, 0, 1]]))
    B = np.asarray(P2, float) @ H  # [A | a] with P₁H = [I | 0]
    return hat(B[:, 3]) @ B[:, :3]


def decompose_essential(E: Any) -> list:
    U, _, Vt = np.linalg.svd(np.asarray(E, float))
    U, Vt = U * np.sign(np.linalg.det(U)), Vt * np.sign(np.linalg.det(Vt))
    W = np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1]])
    t = U[:, 2]
    out = []
    for R in (U @ W @ Vt, U @ W.T @ Vt):
        out += [(R, t), (R, -t)]
    return out


def _depths(R: np.ndarray, t: np.ndarray, a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    X = triangulate([np.hstack([np.eye(3), np.zeros((3, 1))]), np.hstack([R, t[:, None]])], [a, b])
    X = X[:3] / X[3]
    return X[2], (R @ X + t)[2]


def relative_pose(E: Any, x1: Any, x2: Any) -> tuple | None:
    x1, x2 = np.asarray(x1, float), np.asarray(x2, float)
    for R, t in decompose_essential(E):
        if all(min(_depths(R, t, a, b)) > 0 for a, b in zip(x1, x2, strict=True)):
            return R, t
    return None


def homography(x1: Any, x2: Any) -> np.ndarray | None:
    x1, x2 = np.asarray(x1, float), np.asarray(x2, float)
    N1, N2 = _normaliser(x1), _normaliser(x2)
    a, b = _h(x1) @ N1.T, _h(x2) @ N2.T
    rows = np.vstack([np.kron(hat(v), u[None, :]) for u, v in zip(a, b, strict=True)])  # x̂₂Hx₁ = 0 (46)
    v = _null(rows)
    if v is None:
        return None
    H = np.linalg.inv(N2) @ v.reshape(3, 3) @ N1
    return H if abs(np.linalg.det(H)) > 1e-9 * np.linalg.norm(H) ** 3 else None


def triangulate(cameras: Any, x: Any) -> np.ndarray | None:
    rows = np.vstack([hat(np.append(np.asarray(xi, float), 1.0)) @ np.asarray(P, float)
                      for P, xi in zip(cameras, x, strict=True)])
    return _null(rows)


def absolute_pose(X: Any, x: Any) -> list:
    X, x = np.asarray(X, float), np.asarray(x, float)
    if np.all(X[:, 2] == 0):
        H = homography(X[:, :2], x)
        if H is None:
            return []
        H = H / np.linalg.norm(H[:, 0])
        if (H @ np.append(X[0, :2], 1))[2] < 0:
            H = -H
        r1, r2 = H[:, 0], H[:, 1]
        U, _, Vt = np.linalg.svd(np.column_stack([r1, r2, np.cross(r1, r2)]))
        return [(U @ Vt, H[:, 2])]
    if len(X) < 6:
        return []
    rows = np.vstack([np.kron(hat(np.append(v, 1.0)), np.append(P, 1.0)[None, :]) for P, v in zip(X, x,
                                                                                                     strict=True)])
    p = _null(rows)
    if p is None:
        return []
    P = p.reshape(3, 4)
    U, s, Vt = np.linalg.svd(P[:, :3])
    scale = s.mean() * np.sign(np.linalg.det(P[:, :3]))
    return [(np.sign(scale) * (U @ Vt), P[:, 3] / scale)]


def trifocal(P1: Any, P2: Any, P3: Any) -> np.ndarray:
    P1, P2, P3 = (np.asarray(P, float) for P in (P1, P2, P3))
    H = np.linalg.inv(np.vstack([P1, [0, 0, 0, 1]]))
    A, B = P2 @ H, P3 @ H
    return np.array([np.outer(A[:, i], B[:, 3]) - np.outer(A[:, 3], B[:, i]) for i in range(3)])


def _rank(M: list, bound: int) -> bool:
    s = np.linalg.svd(np.array(M, dtype=float), compute_uv=False)
    # relative to max(σ₁, 1): the inputs are of order 1, and a zero M (rank 0, Corollaries 2 and 4) has σ₁ ≈ 0
    return bool(len(s) <= bound or s[bound] <= RANK_TOLERANCE * max(s[0], 1.0))


def _motions(cameras: Any) -> list[Camera]:
    cams = [Camera.from_P(np.asarray(P, float).tolist()) for P in cameras]
    return normalize_cameras(cams)[0][1:]


def point_track(cameras: Any, x: Any) -> bool:
    return _rank(m_p([list(v) + [1.0] for v in np.asarray(x, float)], _motions(cameras)), 1)


def line_track(cameras: Any, l: Any) -> bool:
    return _rank(m_l([list(v) for v in np.asarray(l, float)], _motions(cameras)), 1)


def point_on_line_track(cameras: Any, l1: Any, x: Any) -> bool:
    return _rank(m_lp(list(np.asarray(l1, float)), [list(v) + [1.0] for v in np.asarray(x, float)],
                      _motions(cameras)), 2)
