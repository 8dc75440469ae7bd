"""OpenCV (``cv2``) as a reference target: the protocol's tasks answered by OpenCV's own functions.

The adapter only maps shapes and conventions; it never repairs what OpenCV returns (no re-normalising, no
re-orthogonalising, no filtering of NaNs, no extra refinement, no check of the inlier counts OpenCV reports).
Every array handed to OpenCV is a C-contiguous float64 copy of the protocol's input; every answer is returned as
float64. The camera matrix is the identity and the distortion is empty wherever the protocol's points are
normalised, so OpenCV's "pixels" are the protocol's normalised coordinates.

Conventions: OpenCV's poses are world-to-camera with column vectors (x ∝ R X + t, and "R, t change the basis from
camera 1 to camera 2", X₂ = R X₁ + t) and its essential matrix satisfies x₂ᵀ E x₁ = 0 with E ∝ t̂R, the same as the
protocol's; OpenCV returns t as a 3×1 column (reshaped to (3,)) and rotations of solvePnP / solveP3P as Rodrigues
vectors (turned into 3×3 matrices by ``cv2.Rodrigues``, which is a change of representation, not a repair).
No quaternions are involved.

Per task (RANSAC/LMedS thresholds are chosen for noise-free data):

- ``essential``: ``cv2.findEssentialMat(x1, x2, cameraMatrix=I, method=cv2.RANSAC, prob=0.999, threshold=1e-6,
  maxIters=1000)`` after ``cv2.setRNGSeed(0)``. OpenCV has no non-robust (all-points least-squares) essential
  estimator; RANSAC with a 1e-6 threshold (normalised coordinates, exact data) is used. For N = 5 OpenCV runs the
  five-point solver once and returns all its roots; the 3k×3 stacked answer is split into k 3×3 matrices. ``None``
  (OpenCV's answer for N < 5) becomes ``[]``.
- ``fundamental``: ``cv2.findFundamentalMat(u1, u2, cv2.FM_8POINT)`` for N ≥ 8 (normalised 8-point least squares
  over all points, no RANSAC) and ``cv2.FM_7POINT`` for N = 7 (the 9×3 stack of up to three roots is split);
  ``None`` (N < 7 or degenerate) becomes ``[]``. OpenCV converts the points to float32 internally.
- ``decompose_essential``: ``cv2.decomposeEssentialMat(E)`` → R1, R2, t; answered as
  [(R1, t), (R1, −t), (R2, t), (R2, −t)].
- ``relative_pose``: ``cv2.recoverPose(E, x1, x2, cameraMatrix=I)`` (the ordinary overload, with OpenCV's hidden
  default distance cutoff of 50 baselines); answered as (R, t); the inlier count it returns is ignored, so an
  answer with 0 points passing its cheirality check is returned as it is.
- ``homography``: ``cv2.findHomography(x1, x2, 0)`` (method 0: least squares over all points, followed by
  OpenCV's own Levenberg–Marquardt refinement); ``None`` is passed through. OpenCV converts the points to float32.
- ``triangulate``: ``cv2.triangulatePoints(P1, P2, x1 as 2×1, x2 as 2×1)`` for m = 2 views (DLT/SVD); the 4×1
  homogeneous answer is reshaped to (4,). Other m raise ``NotApplicable``.
- ``absolute_pose``: N = 3: ``cv2.solveP3P(X, x, I, None, cv2.SOLVEPNP_P3P)`` (all solutions, in OpenCV's order);
  N ≥ 4: ``cv2.solvePnP(X, x, I, None)`` (default ``SOLVEPNP_ITERATIVE``: DLT or homography initialisation, then
  Levenberg–Marquardt; no RANSAC), one solution, ``[]`` if OpenCV reports failure. For 4 or 5 non-coplanar points
  OpenCV raises (its DLT needs 6), which propagates.
"""

from __future__ import annotations

from collections.abc import Sequence

import cv2
import numpy as np

from mvrank.reference.protocol import NotApplicable

NAME = "opencv"

NOT_APPLICABLE: dict[str, str] = {
    "fundamental_from_cameras": "OpenCV has no function giving F from two camera matrices.",
    "essential_from_pose": "OpenCV has no function composing E = t̂R from a pose.",
    "trifocal": "OpenCV has no trifocal tensor.",
    "point_track": "OpenCV has no test of whether image points in m views are of one 3-D point.",
    "line_track": "OpenCV has no test of whether image lines in m views are of one 3-D line.",
    "point_on_line_track": "OpenCV has no test of whether image points lie on one 3-D line seen as a given line.",
}

_K = np.eye(3)  # identity camera matrix: OpenCV's pixel coordinates are the protocol's normalised ones
# RANSAC threshold for exact data in normalised coordinates (OpenCV's default of 1 "pixel" is a huge angle here)
_RANSAC_THRESHOLD = 1e-6

Array = np.ndarray


def version() -> str:
    """The version of the OpenCV Python bindings in use."""
    return str(cv2.__version__)


def _f64(a: object) -> Array:
    return np.ascontiguousarray(np.asarray(a, dtype=np.float64))


def _split(stacked: Array | None) -> list[Array]:
    """OpenCV's k solutions stacked as a 3k×3 matrix → k 3×3 matrices (``None``/empty → ``[]``)."""
    if stacked is None or stacked.size == 0:
        return []
    s = np.asarray(stacked, dtype=np.float64)
    return [s[3 * i:3 * i + 3].copy() for i in range(s.shape[0] // 3)]


def _pose(rvec: Array, tvec: Array) -> tuple[Array, Array]:
    R, _ = cv2.Rodrigues(_f64(rvec))
    return np.asarray(R, dtype=np.float64), np.asarray(tvec, dtype=np.float64).reshape(3)


def essential(x1: Array, x2: Array) -> list[Array]:
    """Essential matrices from N ≥ 5 normalised correspondences (``cv2.findEssentialMat``, RANSAC, seed 0)."""
    cv2.setRNGSeed(0)
    E, _ = cv2.findEssentialMat(_f64(x1), _f64(x2), cameraMatrix=_K, method=cv2.RANSAC, prob=0.999,
                                threshold=_RANSAC_THRESHOLD, maxIters=1000)
    return _split(E)


def fundamental(u1: Array, u2: Array) -> list[Array]:
    """Fundamental matrices from pixels (``cv2.findFundamentalMat``: 7-point for N = 7, else 8-point)."""
    u1, u2 = _f64(u1), _f64(u2)
    method = cv2.FM_7POINT if len(u1) == 7 else cv2.FM_8POINT
    F, _ = cv2.findFundamentalMat(u1, u2, method)
    return _split(F)


def decompose_essential(E: Array) -> list[tuple[Array, Array]]:
    """The four (R, t) of ``cv2.decomposeEssentialMat``: (R1, ±t), (R2, ±t)."""
    R1, R2, t = cv2.decomposeEssentialMat(_f64(E))
    R1, R2 = np.asarray(R1, dtype=np.float64), np.asarray(R2, dtype=np.float64)
    t = np.asarray(t, dtype=np.float64).reshape(3)
    return [(R1, t), (R1.copy(), -t), (R2, t.copy()), (R2.copy(), -t)]


def relative_pose(E: Array, x1: Array, x2: Array) -> tuple[Array, Array]:
    """The cheirality-checked (R, t) of ``cv2.recoverPose(E, x1, x2, cameraMatrix=I)``."""
    _, R, t, _ = cv2.recoverPose(_f64(E), _f64(x1), _f64(x2), cameraMatrix=_K)
    return np.asarray(R, dtype=np.float64), np.asarray(t, dtype=np.float64).reshape(3)


def homography(x1: Array, x2: Array) -> Array | None:
    """H with x₂ ∝ H x₁ from ``cv2.findHomography(x1, x2, 0)`` (all points, least squares)."""
    H, _ = cv2.findHomography(_f64(x1), _f64(x2), 0)
    return None if H is None else np.asarray(H, dtype=np.float64)


def triangulate(cameras: Sequence[Array], x: Array) -> Array:
    """The homogeneous point of ``cv2.triangulatePoints`` from two views (points passed as 2×1 columns)."""
    if len(cameras) != 2:
        raise NotApplicable(f"cv2.triangulatePoints takes exactly 2 views, not {len(cameras)}")
    x = _f64(x)
    X = cv2.triangulatePoints(_f64(cameras[0]), _f64(cameras[1]), _f64(x[0].reshape(2, 1)),
                              _f64(x[1].reshape(2, 1)))
    return np.asarray(X, dtype=np.float64).reshape(4)


def absolute_pose(X: Array, x: Array) -> list[tuple[Array, Array]]:
    """World-to-camera poses: ``cv2.solveP3P`` (all roots) for N = 3, ``cv2.solvePnP`` (iterative) for N ≥ 4."""
    X, x = _f64(X), _f64(x)
    if len(X) == 3:
        _, rvecs, tvecs = cv2.solveP3P(X, x, _K, None, cv2.SOLVEPNP_P3P)
        return [_pose(r, t) for r, t in zip(rvecs, tvecs, strict=True)]
    ok, rvec, tvec = cv2.solvePnP(X, x, _K, None)
    return [_pose(rvec, tvec)] if ok else []
