"""Conventions of a user's callable, mapped to the protocol's (never assumed): how poses and rotations are written.

The protocol (`mvrank.reference.protocol`) speaks world-to-camera poses X_cam = R X + t with 3×3 rotation matrices
acting on column vectors. A callable written otherwise declares it (``mvrank validate --poses … --rotation …``,
or `Conventions` in Python), and the runner converts what it passes in (the R of ``essential_from_pose``) and what
comes back (the poses of ``decompose_essential``, ``relative_pose``, ``absolute_pose``):

- ``poses``: ``world-to-camera`` (OpenCV, COLMAP's cam_from_world, PoseLib) or ``camera-to-world`` (the camera's
  orientation and centre: R_c = Rᵀ, t_c = −Rᵀt);
- ``rotation``: ``matrix`` (column vectors), ``matrix-rows`` (the transpose: row vectors, x_cam = x R), ``wxyz``
  or ``xyzw`` (unit quaternions; Eigen and pycolmap store xyzw, PoseLib wxyz), ``rotvec`` (axis·angle, OpenCV's
  Rodrigues vector).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from mvrank.reference.protocol import POSES, ROTATIONS

POSE_TASKS = frozenset({"decompose_essential", "relative_pose", "absolute_pose"})


def quaternion_to_matrix(w: float, x: float, y: float, z: float) -> np.ndarray:
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def matrix_to_quaternion(R: np.ndarray) -> tuple[float, float, float, float]:
    """(w, x, y, z) with w ≥ 0 (Shepperd's method: the largest of the four squares first)."""
    R = np.asarray(R, dtype=float)
    tr = R[0, 0] + R[1, 1] + R[2, 2]
    cands = [1 + tr, 1 + R[0, 0] - R[1, 1] - R[2, 2], 1 - R[0, 0] + R[1, 1] - R[2, 2],
             1 - R[0, 0] - R[1, 1] + R[2, 2]]
    k = int(np.argmax(cands))
    s = 2 * math.sqrt(cands[k])
    if k == 0:
        q = (s / 4, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s)
    elif k == 1:
        q = ((R[2, 1] - R[1, 2]) / s, s / 4, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s)
    elif k == 2:
        q = ((R[0, 2] - R[2, 0]) / s, (R[0, 1] + R[1, 0]) / s, s / 4, (R[1, 2] + R[2, 1]) / s)
    else:
        q = ((R[1, 0] - R[0, 1]) / s, (R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, s / 4)
    return q if q[0] >= 0 else tuple(-c for c in q)  # type: ignore[return-value]


def rotvec_to_matrix(v: Any) -> np.ndarray:
    v = np.asarray(v, dtype=float).reshape(3)
    theta = float(np.linalg.norm(v))
    if theta == 0:
        return np.eye(3)
    k = v / theta
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(theta) * K + (1 - math.cos(theta)) * K @ K


def matrix_to_rotvec(R: np.ndarray) -> np.ndarray:
    w, x, y, z = matrix_to_quaternion(R)
    s = math.sqrt(x * x + y * y + z * z)
    if s == 0:
        return np.zeros(3)
    return 2 * math.atan2(s, w) * np.array([x, y, z]) / s


@dataclass(frozen=True)
class Conventions:
    """How a callable writes poses and rotations (the default is the protocol's own)."""

    poses: str = "world-to-camera"
    rotation: str = "matrix"

    def __post_init__(self) -> None:
        if self.poses not in POSES:
            raise ValueError(f"poses must be one of {', '.join(POSES)}, got {self.poses!r}")
        if self.rotation not in ROTATIONS:
            raise ValueError(f"rotation must be one of {', '.join(ROTATIONS)}, got {self.rotation!r}")

    @property
    def is_protocol(self) -> bool:
        return self.poses == "world-to-camera" and self.rotation == "matrix"

    def rotation_in(self, R: Any) -> Any:
        """A protocol rotation matrix written the callable's way."""
        R = np.asarray(R, dtype=float)
        if self.rotation == "matrix-rows":
            return R.T
        if self.rotation in ("wxyz", "xyzw"):
            w, x, y, z = matrix_to_quaternion(R)
            return np.array([w, x, y, z] if self.rotation == "wxyz" else [x, y, z, w])
        if self.rotation == "rotvec":
            return matrix_to_rotvec(R)
        return R

    def rotation_out(self, r: Any) -> np.ndarray:
        """The callable's rotation as a protocol matrix."""
        r = np.asarray(r, dtype=float)
        if self.rotation == "matrix-rows":
            return r.T
        if self.rotation == "wxyz":
            return quaternion_to_matrix(*r.reshape(4))
        if self.rotation == "xyzw":
            x, y, z, w = r.reshape(4)
            return quaternion_to_matrix(w, x, y, z)
        if self.rotation == "rotvec":
            return rotvec_to_matrix(r)
        return r

    def pose_out(self, pose: Any) -> tuple[np.ndarray, np.ndarray]:
        """The callable's (rotation, translation) as a protocol world-to-camera (R, t)."""
        R = self.rotation_out(pose[0])
        t = np.asarray(pose[1], dtype=float).reshape(3)
        if self.poses == "camera-to-world":  # (R_c, c) with X_world = R_c X_cam + c
            return R.T, -R.T @ t
        return R, t

    def pose_in(self, R: Any, t: Any) -> tuple[Any, np.ndarray]:
        """A protocol world-to-camera (R, t) written the callable's way."""
        R, t = np.asarray(R, dtype=float), np.asarray(t, dtype=float).reshape(3)
        if self.poses == "camera-to-world":
            R, t = R.T, -R.T @ t
        return self.rotation_in(R), t

    def wrap(self, task: str, f: Any) -> Any:
        """`f` seen through these conventions: its inputs and answers converted to and from the protocol's."""
        if self.is_protocol:
            return f
        if task == "essential_from_pose":
            return lambda R, t: f(*self.pose_in(R, t))
        if task == "relative_pose":
            def relative(*args: Any) -> Any:
                out = f(*args)
                return None if out is None else self.pose_out(out)
            return relative
        if task in POSE_TASKS:
            def poses(*args: Any) -> Any:
                out = f(*args)
                return None if out is None else [self.pose_out(p) for p in out]
            return poses
        return f
