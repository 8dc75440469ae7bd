"""Protocol adapter for pycolmap (COLMAP's Python bindings), checked against pycolmap 4.2.1.

Conventions. COLMAP poses are ``Rigid3d`` ``cam_from_world`` / ``cam2_from_cam1`` transforms, i.e. world-to-camera
(X_cam = R X_world + t), the protocol's convention; no inversion is needed. Rotations are read with the
rotation-matrix accessor ``Rigid3d.rotation.matrix()`` (never through the quaternion, which pycolmap stores as an
Eigen quaternion in x, y, z, w order: ``Rotation3d.quat`` is xyzw) and translations with ``Rigid3d.translation``.
Poses are built with ``Rigid3d(Rotation3d(R), t)`` (COLMAP converts R to a quaternion internally) and cameras with
``Rigid3d(P)`` from the 3×4 matrix. Normalised image coordinates are passed through a ``PINHOLE`` camera with
fx = fy = 1, cx = cy = 0 (calibration matrix = I), so COLMAP's pixel thresholds are thresholds in normalised units.
Column vectors throughout, as in the protocol. Every RANSAC call gets ``RANSACOptions.random_seed = 0`` and is
preceded by ``pycolmap.set_random_seed(0)``.

Tasks:

- ``essential``: ``pycolmap.estimate_essential_matrix(x1, x2, cam, cam, RANSACOptions(max_error=1e-6))`` (5-point
  LO-RANSAC); returns ``[result["E"]]``, the library's own E, or ``[]`` when it returns None.
- ``fundamental``: ``pycolmap.estimate_fundamental_matrix(u1, u2, RANSACOptions(max_error=1e-4),
  use_sampson_refinement=True)`` (7/8-point LO-RANSAC, the library default refinement); returns ``[result["F"]]``.
- ``essential_from_pose``: ``pycolmap.essential_matrix_from_pose(Rigid3d(Rotation3d(R), t))``.
- ``relative_pose``: ``pycolmap.estimate_two_view_geometry_pose(cam, x1, cam, x2, geometry)`` on a
  ``TwoViewGeometry`` with ``config = CALIBRATED``, ``E = E`` and all correspondences as inlier matches: this runs
  COLMAP's ``PoseFromEssentialMatrix`` (decomposition + cheirality count) on the given E, no estimation. Returns
  ``geometry.cam2_from_cam1`` as (R, t); None when the library returns False.
- ``homography``: ``pycolmap.estimate_homography_matrix(x1, x2, RANSACOptions(max_error=1e-6))`` (4-point
  LO-RANSAC); returns ``result["H"]``.
- ``triangulate``: ``pycolmap.triangulate_multi_view_point(cameras, rays)`` (linear, all views, no RANSAC) with
  rays the *unit* bearing vectors [x, y, 1]/‖[x, y, 1]‖ (the function silently assumes unit rays: with [x, y, 1] it
  returns a wrong point); the inhomogeneous answer X is returned as [X, 1], None when the library returns None.
- ``absolute_pose``: ``pycolmap.estimate_absolute_pose(x, X, cam, AbsolutePoseEstimationOptions(ransac.max_error=
  1e-6))`` (P3P LO-RANSAC, no non-linear refinement); returns ``[(R, t)]`` of ``cam_from_world``, ``[]`` on None.

Non-RANSAC variants: pycolmap exposes none for E, F, H or absolute pose (only the RANSAC estimators above);
triangulation uses the linear multi-view triangulator rather than ``estimate_triangulation`` (RANSAC). Thresholds:
inputs are exact, so 1e-6 in normalised units (E, H, absolute pose) and 1e-4 pixels (F).
"""

from __future__ import annotations

import numpy as np
import pycolmap

from mvrank.reference.protocol import NotApplicable

NAME = "pycolmap"

NOT_APPLICABLE: dict[str, str] = {
    "fundamental_from_cameras": "pycolmap exposes no function giving F from two camera matrices.",
    "decompose_essential": "pycolmap does not expose COLMAP's DecomposeEssentialMatrix (only the cheirality-selected "
                           "pose, offered as relative_pose).",
    "trifocal": "pycolmap has no trifocal tensor.",
    "point_track": "pycolmap has no rank test for point correspondences.",
    "line_track": "pycolmap has no line-correspondence test (COLMAP has no 3-D line geometry).",
    "point_on_line_track": "pycolmap has no point-on-line correspondence test.",
}

# exact inputs: thresholds far below any real noise, far above float64 round-off
_NORMALISED_THRESHOLD = 1e-6
_PIXEL_THRESHOLD = 1e-4
_SEED = 0


def version() -> str:
    """The installed pycolmap version."""
    return str(pycolmap.__version__)


def _camera() -> pycolmap.Camera:
    """A pinhole camera with K = I: its pixels are normalised coordinates."""
    return pycolmap.Camera(model="PINHOLE", width=2, height=2, params=[1.0, 1.0, 0.0, 0.0])


def _ransac(max_error: float) -> pycolmap.RANSACOptions:
    pycolmap.set_random_seed(_SEED)
    return pycolmap.RANSACOptions(max_error=max_error, random_seed=_SEED)


def _points(x: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(np.asarray(x, dtype=np.float64).reshape(-1, 2))


def _pose(rigid: pycolmap.Rigid3d) -> tuple[np.ndarray, np.ndarray]:
    return (np.asarray(rigid.rotation.matrix(), dtype=np.float64).reshape(3, 3),
            np.asarray(rigid.translation, dtype=np.float64).reshape(3))


def essential(x1: np.ndarray, x2: np.ndarray) -> list[np.ndarray]:
    """E from normalised correspondences by COLMAP's 5-point LO-RANSAC."""
    cam = _camera()
    result = pycolmap.estimate_essential_matrix(_points(x1), _points(x2), cam, cam, _ransac(_NORMALISED_THRESHOLD))
    if result is None:
        return []
    return [np.asarray(result["E"], dtype=np.float64).reshape(3, 3)]


def fundamental(u1: np.ndarray, u2: np.ndarray) -> list[np.ndarray]:
    """F from pixel correspondences by COLMAP's LO-RANSAC with Sampson refinement (library default)."""
    result = pycolmap.estimate_fundamental_matrix(_points(u1), _points(u2), _ransac(_PIXEL_THRESHOLD),
                                                  use_sampson_refinement=True)
    if result is None:
        return []
    return [np.asarray(result["F"], dtype=np.float64).reshape(3, 3)]


def essential_from_pose(R: np.ndarray, t: np.ndarray) -> np.ndarray:
    """E = t̂R by COLMAP's EssentialMatrixFromPose."""
    rigid = pycolmap.Rigid3d(pycolmap.Rotation3d(np.asarray(R, dtype=np.float64).reshape(3, 3)),
                             np.asarray(t, dtype=np.float64).reshape(3))
    return np.asarray(pycolmap.essential_matrix_from_pose(rigid), dtype=np.float64).reshape(3, 3)


def relative_pose(E: np.ndarray, x1: np.ndarray, x2: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """The cheirality-selected (R, t) of the given E, by COLMAP's PoseFromEssentialMatrix."""
    p1, p2 = _points(x1), _points(x2)
    if len(p1) != len(p2):
        raise NotApplicable("x1 and x2 must have the same number of points")
    geometry = pycolmap.TwoViewGeometry()
    geometry.config = pycolmap.TwoViewGeometryConfiguration.CALIBRATED
    geometry.E = np.asarray(E, dtype=np.float64).reshape(3, 3)
    index = np.arange(len(p1), dtype=np.uint32)
    geometry.inlier_matches = np.stack([index, index], axis=1)
    cam = _camera()
    if not pycolmap.estimate_two_view_geometry_pose(cam, p1, cam, p2, geometry):
        return None
    if geometry.cam2_from_cam1 is None:
        return None
    return _pose(geometry.cam2_from_cam1)


def homography(x1: np.ndarray, x2: np.ndarray) -> np.ndarray | None:
    """H with x₂ ∝ H x₁ by COLMAP's 4-point LO-RANSAC."""
    result = pycolmap.estimate_homography_matrix(_points(x1), _points(x2), _ransac(_NORMALISED_THRESHOLD))
    if result is None:
        return None
    return np.asarray(result["H"], dtype=np.float64).reshape(3, 3)


def triangulate(cameras: list[np.ndarray], x: np.ndarray) -> np.ndarray | None:
    """Homogeneous X by COLMAP's linear multi-view triangulation from unit bearing vectors."""
    mats = [np.asarray(P, dtype=np.float64).reshape(3, 4) for P in cameras]
    pts = _points(x)
    if len(mats) != len(pts):
        raise NotApplicable("one image point per camera is required")
    rays = np.concatenate([pts, np.ones((len(pts), 1))], axis=1)
    rays /= np.linalg.norm(rays, axis=1, keepdims=True)  # bearing vectors: a convention of the function's input
    X = pycolmap.triangulate_multi_view_point(mats, rays)
    if X is None:
        return None
    return np.append(np.asarray(X, dtype=np.float64).reshape(3), 1.0)


def absolute_pose(X: np.ndarray, x: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """World-to-camera (R, t) by COLMAP's P3P LO-RANSAC (no refinement)."""
    options = pycolmap.AbsolutePoseEstimationOptions()
    options.ransac = _ransac(_NORMALISED_THRESHOLD)
    points3d = np.ascontiguousarray(np.asarray(X, dtype=np.float64).reshape(-1, 3))
    result = pycolmap.estimate_absolute_pose(_points(x), points3d, _camera(), options)
    if result is None:
        return []
    return [_pose(result["cam_from_world"])]
