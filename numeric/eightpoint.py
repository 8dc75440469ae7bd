"""The linear eight-point algorithm for calibrated images (Longuet-Higgins 1981), with Hartley's normalisation.

Algorithm 1's step 1(a) (Section 6): from n ≥ 8 correspondences x_1^j ↔ x_2^j in calibrated (focal-length)
coordinates, the essential matrix E = T̂R of the bilinear constraint x_2ᵀ T̂ R x_1 = 0 (eq. 18, the 2 × 2 minors of
M_p for m = 2) is the least-squares null vector of the n × 9 matrix with rows x_2ᵀ ⊗ x_1ᵀ, computed after each
image's points are moved to centroid 0 and mean distance √2 (Hartley 1997, "In defense of the eight-point
algorithm"; the normalisation the paper recommends), projected onto the essential manifold (singular values
(1, 1, 0)) and decomposed into the four (R, T) of T̂R, of which the one that puts the points in front of both
cameras is kept (the chirality test of Longuet-Higgins' paper). T is returned with ‖T‖ = 1: two views fix the
translation up to scale only.

Written here from the references rather than taken from a library, so that it can be read beside the paper; the
tests cross-check it against OpenCV's ``findFundamentalMat(FM_8POINT)`` and ``recoverPose`` on exact data.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mvrank.errors import InputError


@dataclass(frozen=True)
class TwoViewMotion:
    """(R, T) with x_2 λ_2 = R x_1 λ_1 + T and ‖T‖ = 1; `E` = T̂R before its projection; `depths` are λ_1^j for
    ‖T‖ = 1 (two-view triangulation); `in_front` counts the points with positive depth in both views."""

    R: np.ndarray
    T: np.ndarray
    E: np.ndarray
    depths: np.ndarray
    in_front: int


def hat(v: np.ndarray) -> np.ndarray:
    """v̂ for a 3-vector, or a stack (…, 3) → (…, 3, 3) (eq. 5's skew matrix, batched)."""
    v = np.asarray(v, dtype=float)
    z = np.zeros(v.shape[:-1])
    return np.stack([np.stack([z, -v[..., 2], v[..., 1]], -1),
                     np.stack([v[..., 2], z, -v[..., 0]], -1),
                     np.stack([-v[..., 1], v[..., 0], z], -1)], -2)


def hartley_transform(x: np.ndarray) -> np.ndarray:
    """The similarity H with H x^j at centroid 0 and mean distance √2 from it (x: n × 3, third coordinate 1)."""
    p = x[:, :2] / x[:, 2:3]
    c = p.mean(axis=0)
    d = np.linalg.norm(p - c, axis=1).mean()
    if not d > 0:
        raise InputError("points", "all image points coincide: the eight-point algorithm needs spread points")
    s = np.sqrt(2.0) / d
    return np.array([[s, 0.0, -s * c[0]], [0.0, s, -s * c[1]], [0.0, 0.0, 1.0]])


def essential_matrix(x1: np.ndarray, x2: np.ndarray, normalize: bool = True) -> np.ndarray:
    """E (‖E‖_F = 1, not yet projected) with x_2ᵀ E x_1 ≈ 0 for n ≥ 8 correspondences (rows of x1, x2: n × 3).

    Raises `InputError` for fewer than 8 points or a system of rank < 8 (a degenerate configuration: the
    correspondences do not determine E, e.g. all points and both centres on a quadric, or too few distinct points).
    """
    x1, x2 = _check_pair(x1, x2)
    H1 = hartley_transform(x1) if normalize else np.eye(3)
    H2 = hartley_transform(x2) if normalize else np.eye(3)
    y1, y2 = x1 @ H1.T, x2 @ H2.T
    A = (y2[:, :, None] * y1[:, None, :]).reshape(len(y1), 9)  # rows x_2ᵀ ⊗ x_1ᵀ: A vec(E) = [x_2ᵀ E x_1]
    _, s, Vt = np.linalg.svd(A)
    if len(s) < 8 or s[7] <= 1e-12 * s[0]:
        raise InputError("points", f"the eight-point system has rank {int(np.sum(s > 1e-12 * s[0]))} < 8: the "
                                   "correspondences do not determine E (degenerate configuration)")
    E = H2.T @ Vt[-1].reshape(3, 3) @ H1
    return E / np.linalg.norm(E)


def project_essential(E: np.ndarray) -> np.ndarray:
    """The nearest essential matrix (singular values (1, 1, 0)) in the Frobenius norm (Hartley–Zisserman 9.6.1)."""
    U, _, Vt = np.linalg.svd(E)
    return U @ np.diag([1.0, 1.0, 0.0]) @ Vt


def decompose(E: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """The four (R, T) with T̂R ∝ ±E, R ∈ SO(3), ‖T‖ = 1."""
    U, _, Vt = np.linalg.svd(E)
    if np.linalg.det(U) < 0:
        U = -U
    if np.linalg.det(Vt) < 0:
        Vt = -Vt
    W = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    out = []
    for R in (U @ W @ Vt, U @ W.T @ Vt):
        for T in (U[:, 2], -U[:, 2]):
            out.append((R, T.copy()))
    return out


def triangulate_depths(x1: np.ndarray, x2: np.ndarray, R: np.ndarray, T: np.ndarray) -> np.ndarray:
    """λ_1^j from x_2 λ_2 = R x_1 λ_1 + T: the least-squares λ_1 of x̂_2 (λ_1 R x_1 + T) = 0, i.e. the kernel
    [λ_1, 1]ᵀ of the two-view M_p (eq. 16): λ_1 = −(x̂_2 R x_1)ᵀ(x̂_2 T) / ‖x̂_2 R x_1‖²."""
    a = np.cross(x2, x1 @ R.T)
    b = np.cross(x2, np.broadcast_to(T, x2.shape))
    den = np.einsum("ij,ij->i", a, a)
    return -np.einsum("ij,ij->i", a, b) / np.where(den > 0, den, np.nan)


def eight_point(x1: np.ndarray, x2: np.ndarray, normalize: bool = True) -> TwoViewMotion:
    """(R_2, T_2), ‖T_2‖ = 1, from n ≥ 8 calibrated correspondences: Algorithm 1, step 1(a).

    Raises `InputError` on fewer than 8 points, a degenerate system, or a pure rotation (T = 0: the points do not
    determine E — every x_2 ∝ R x_1 — which shows as an essential matrix with two unequal nonzero singular values
    of very different size, or as chirality that no decomposition satisfies).
    """
    x1, x2 = _check_pair(x1, x2)
    _pure_rotation_check(x1, x2)
    E = essential_matrix(x1, x2, normalize)
    Ep = project_essential(E)
    best = None
    for R, T in decompose(Ep):
        lam1 = triangulate_depths(x1, x2, R, T)
        X2 = (x1 * lam1[:, None]) @ R.T + T  # λ_2 x_2 in view 2
        front = int(np.sum((lam1 > 0) & (X2[:, 2] > 0)))
        if best is None or front > best[0]:
            best = (front, R, T, lam1)
    assert best is not None
    front, R, T, lam1 = best
    if front < (len(x1) + 1) // 2:
        raise InputError("points", f"no decomposition of E puts more than {front} of {len(x1)} points in front of "
                                   "both cameras: the correspondences are inconsistent or degenerate")
    return TwoViewMotion(R, T, E, lam1, front)


def _pure_rotation_check(x1: np.ndarray, x2: np.ndarray) -> None:
    """A pure rotation (T = 0) makes x_2 ∝ R x_1 for one rotation R: then E is not determined (every T̂R fits).
    Detected by fitting x_2 ∝ H x_1 linearly (the homography of a rotation, 8 dof): if it fits to rounding, the
    two views have no baseline the points can reveal."""
    A = np.einsum("jab,jc->jabc", hat(x2), x1).reshape(3 * len(x1), 9)  # rows of x̂_2 ⊗ x_1ᵀ: x̂_2 H x_1 = 0
    s = np.linalg.svd(A, compute_uv=False)
    if s[-1] <= 1e-10 * s[0] * np.sqrt(len(x1)):
        h = np.linalg.svd(A)[2][-1].reshape(3, 3)
        sv = np.linalg.svd(h, compute_uv=False)
        if sv[2] > 1e-6 * sv[0] and sv[0] - sv[2] <= 1e-6 * sv[0]:
            raise InputError("points", "the two views are related by a pure rotation (x_2 ∝ R x_1 for every point): "
                                       "the translation, hence E and the depths, cannot be recovered")


def _check_pair(x1: np.ndarray, x2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    x1 = np.asarray(x1, dtype=float)
    x2 = np.asarray(x2, dtype=float)
    for name, x in (("x1", x1), ("x2", x2)):
        if x.ndim != 2 or x.shape[1] != 3:
            raise InputError(name, f"expected an n × 3 array of homogeneous image points, got shape {x.shape}")
        if not np.all(np.isfinite(x)):
            raise InputError(name, "contains NaN or infinity")
    if len(x1) != len(x2):
        raise InputError("x2", f"{len(x2)} points, but x1 has {len(x1)}")
    if len(x1) < 8:
        raise InputError("points", f"the eight-point algorithm needs at least 8 correspondences, got {len(x1)}")
    return x1, x2
