"""Protocol adapter for PoseLib, checked against poselib 2.0.5.

Conventions. A PoseLib ``CameraPose`` is world-to-camera (X_cam = R X_world + t), the protocol's convention; its
quaternion ``q`` is stored w, x, y, z. The adapter reads the rotation with the matrix accessor ``CameraPose.R``
(never through ``q``) and the translation with ``CameraPose.t``. Normalised image coordinates go to the RANSAC
estimators through the camera dict ``{"model": "PINHOLE", "width": 0, "height": 0, "params": [1, 1, 0, 0]}``
(fx = fy = 1, cx = cy = 0, i.e. K = I), so PoseLib's pixel thresholds are thresholds in normalised units; the
minimal solvers take unit bearing vectors [x, y, 1]/‖[x, y, 1]‖ (``p3p`` returns NaN poses for un-normalised
[x, y, 1]; ``essential_matrix_5pt`` is fed the same unit vectors). Column vectors throughout. Every RANSAC call gets
``ransac_opt["seed"] = 0``; bundle (refinement) options are the library defaults.

Tasks:

- ``essential``: for exactly 5 correspondences the minimal solver ``poselib.essential_matrix_5pt(b1, b2)`` (all its
  solutions, as a list; no RANSAC); for N > 5 ``poselib.estimate_relative_pose(x1, x2, cam, cam,
  {"max_epipolar_error": 1e-6, "seed": 0}, {})`` (5-point LO-RANSAC + the library's own non-linear refinement over
  all inliers), which returns a ``CameraPose`` and no E: the answer is ``[t̂R]`` built from that pose (a
  convention mapping, not a repair). The RANSAC estimator on exactly 5 points returns one arbitrary member of the
  up to 10 solutions, hence the minimal solver there.
- ``fundamental``: ``poselib.estimate_fundamental(u1, u2, {"max_epipolar_error": 1e-4, "seed": 0}, {})``
  (7-point LO-RANSAC + refinement); returns ``[F]``.
- ``homography``: ``poselib.estimate_homography(x1, x2, {"max_reproj_error": 1e-6, "seed": 0}, {})`` (4-point
  LO-RANSAC + refinement); returns H.
- ``absolute_pose``: for exactly 3 pairs the minimal solver ``poselib.p3p(b, X)`` (all its solutions); for N > 3
  ``poselib.estimate_absolute_pose(x, X, cam, {"max_reproj_error": 1e-6, "seed": 0}, {})`` (P3P LO-RANSAC +
  refinement); returns a list of (R, t).

Declining: the RANSAC estimators always return a model; when they found none they say so with
``info["num_inliers"] == 0`` (e.g. fewer points than the minimal sample), and the returned F / H is then
uninitialised memory (denormals, NaN) and the pose the identity. The adapter declines (``[]`` / None) exactly then:
that is the library's own failure report, not a filter on its answers.

Non-RANSAC variants: PoseLib's only all-point non-RANSAC entry is ``essential_matrix_8pt`` (N ≥ 8; on fewer points
it silently returns a wrong E) and it is not used, so that ``essential`` covers N ≥ 5 with one estimator family.
Thresholds: inputs are exact, so 1e-6 in normalised units (essential, homography, absolute pose) and 1e-4 pixels
(fundamental).
"""

from __future__ import annotations

import numpy as np
import poselib

NAME = "poselib"

NOT_APPLICABLE: dict[str, str] = {
    "fundamental_from_cameras": "PoseLib has no function giving F from two camera matrices.",
    "essential_from_pose": "PoseLib does not expose an essential-from-pose function in Python.",
    "decompose_essential": "PoseLib does not expose motion_from_essential (essential decomposition) in Python.",
    "relative_pose": "PoseLib exposes no pose-from-given-E function (only estimators from correspondences).",
    "triangulate": "PoseLib exposes no triangulation.",
    "trifocal": "PoseLib has no trifocal tensor.",
    "point_track": "PoseLib has no rank test for point correspondences.",
    "line_track": "PoseLib has no line-correspondence test.",
    "point_on_line_track": "PoseLib has no point-on-line correspondence test.",
}

# exact inputs: thresholds far below any real noise, far above float64 round-off
_NORMALISED_THRESHOLD = 1e-6
_PIXEL_THRESHOLD = 1e-4
_SEED = 0
_CAMERA = {"model": "PINHOLE", "width": 0, "height": 0, "params": [1.0, 1.0, 0.0, 0.0]}


def version() -> str:
    """The installed PoseLib version."""
    return str(poselib.__version__)


def _points(x: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(np.asarray(x, dtype=np.float64).reshape(-1, 2))


def _bearings(x: np.ndarray) -> np.ndarray:
    h = np.concatenate([_points(x), np.ones((len(_points(x)), 1))], axis=1)
    return h / np.linalg.norm(h, axis=1, keepdims=True)


def _hat(t: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -t[2], t[1]], [t[2], 0.0, -t[0]], [-t[1], t[0], 0.0]])


def _pose(pose: poselib.CameraPose) -> tuple[np.ndarray, np.ndarray]:
    return (np.asarray(pose.R, dtype=np.float64).reshape(3, 3), np.asarray(pose.t, dtype=np.float64).reshape(3))


def _failed(info: dict) -> bool:
    """PoseLib's own failure report: no model found (its returned matrix is then uninitialised memory)."""
    return int(info["num_inliers"]) == 0


def essential(x1: np.ndarray, x2: np.ndarray) -> list[np.ndarray]:
    """E: all 5-point solutions for N = 5, else [t̂R] of the LO-RANSAC relative pose."""
    p1, p2 = _points(x1), _points(x2)
    if len(p1) == 5:
        return [np.asarray(E, dtype=np.float64).reshape(3, 3)
                for E in poselib.essential_matrix_5pt(_bearings(p1), _bearings(p2))]
    pose, info = poselib.estimate_relative_pose(p1, p2, _CAMERA, _CAMERA,
                                                {"max_epipolar_error": _NORMALISED_THRESHOLD, "seed": _SEED}, {})
    if _failed(info):
        return []
    R, t = _pose(pose)
    return [_hat(t) @ R]


def fundamental(u1: np.ndarray, u2: np.ndarray) -> list[np.ndarray]:
    """F from pixel correspondences by PoseLib's 7-point LO-RANSAC + refinement."""
    F, info = poselib.estimate_fundamental(_points(u1), _points(u2),
                                           {"max_epipolar_error": _PIXEL_THRESHOLD, "seed": _SEED}, {})
    if _failed(info):
        return []
    return [np.asarray(F, dtype=np.float64).reshape(3, 3)]


def homography(x1: np.ndarray, x2: np.ndarray) -> np.ndarray | None:
    """H with x₂ ∝ H x₁ by PoseLib's 4-point LO-RANSAC + refinement."""
    H, info = poselib.estimate_homography(_points(x1), _points(x2),
                                          {"max_reproj_error": _NORMALISED_THRESHOLD, "seed": _SEED}, {})
    if _failed(info):
        return None
    return np.asarray(H, dtype=np.float64).reshape(3, 3)


def absolute_pose(X: np.ndarray, x: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """World-to-camera (R, t): all P3P solutions for N = 3, else PoseLib's LO-RANSAC + refinement."""
    points3d = np.ascontiguousarray(np.asarray(X, dtype=np.float64).reshape(-1, 3))
    pts = _points(x)
    if len(pts) == 3:
        return [_pose(p) for p in poselib.p3p(_bearings(pts), points3d)]
    pose, info = poselib.estimate_absolute_pose(pts, points3d, _CAMERA,
                                                {"max_reproj_error": _NORMALISED_THRESHOLD, "seed": _SEED}, {})
    if _failed(info):
        return []
    return [_pose(pose)]
