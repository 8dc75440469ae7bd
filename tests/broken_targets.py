"""Deliberately broken targets for the reference checks: each must be caught by at least one flag
(tests/test_reference.py). Each wraps a correct implementation (the NumPy or the exact reference) and adds one
classic mistake."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from mvrank.reference import numpy_reference as good
from mvrank.reference import reference as exact


def _with(**tasks):
    """A target of `tasks` that declares what the NumPy reference it wraps lacks (no minimal or nonlinear
    solvers): its failures are then its mistake, not a declined minimal sample."""
    return SimpleNamespace(NAME="broken", version=lambda: "0", **{"CAPABILITIES": dict(good.CAPABILITIES), **tasks})


# E transposed: x₁ᵀEx₂ instead of x₂ᵀEx₁ (the views swapped)
transposed_essential = _with(
    essential=lambda x1, x2: [E.T for E in good.essential(x1, x2)],
    essential_from_pose=lambda R, t: good.essential_from_pose(R, t).T)


def _f32(a):
    return np.asarray(a, dtype=np.float32).astype(np.float64)


# every input rounded to float32 before the (otherwise correct) float64 algorithm
float32_inputs = _with(**{name: (lambda f: lambda *args: f(*(_f32(a) for a in args)))(getattr(good, name))
                          for name in ("essential", "fundamental", "homography", "triangulate", "absolute_pose",
                                       "relative_pose", "decompose_essential")})

# the sign of T flipped in the returned poses
sign_flipped_t = _with(
    relative_pose=lambda E, x1, x2: (lambda p: None if p is None else (p[0], -p[1]))(good.relative_pose(E, x1, x2)),
    absolute_pose=lambda X, x: [(R, -t) for R, t in good.absolute_pose(X, x)])


def _drop_last(cameras, x):
    cameras, x = list(cameras), list(x)
    return good.triangulate(cameras[:-1], x[:-1]) if len(cameras) > 2 else good.triangulate(cameras, x)


# a triangulation that drops the last view
drops_a_view = _with(triangulate=_drop_last)


def _h33(x1, x2):
    H = exact.homography(x1, x2)
    if H is None:
        return None
    h33 = float(H[2][2])
    return [[float(e) / h33 for e in row] for row in H]  # ZeroDivisionError when H₃₃ = 0


# the homography normalised by H₃₃ (the wrong entry where H₃₃ = 0)
h33_normalised = _with(homography=_h33, MVRANK_EXACT=True)

# yes/no tasks that always say yes / always say no
always_true = _with(point_track=lambda c, x: True, line_track=lambda c, l: True,
                    point_on_line_track=lambda c, l1, x: True)
always_false = _with(point_track=lambda c, x: False, line_track=lambda c, l: False,
                     point_on_line_track=lambda c, l1, x: False)

# a trifocal tensor with views 2 and 3 swapped (T[i][k][j])
swapped_trifocal = _with(trifocal=lambda P1, P2, P3: np.transpose(good.trifocal(P1, P2, P3), (0, 2, 1)))

# decomposition that returns only two of the four members
two_of_four = _with(decompose_essential=lambda E: good.decompose_essential(E)[:2])

BROKEN = {"transposed_essential": transposed_essential, "float32_inputs": float32_inputs,
          "sign_flipped_t": sign_flipped_t, "drops_a_view": drops_a_view, "h33_normalised": h33_normalised,
          "always_true": always_true, "always_false": always_false, "swapped_trifocal": swapped_trifocal,
          "two_of_four": two_of_four}


def _c2w_xyzw(R, t):
    from mvrank.reference.conventions import Conventions

    return Conventions("camera-to-world", "xyzw").pose_in(R, t)


# a correct implementation that speaks camera-to-world poses with xyzw quaternions (not broken: mapped)
camera_to_world_xyzw = SimpleNamespace(
    NAME="c2w", version=lambda: "0", CAPABILITIES=dict(good.CAPABILITIES),
    relative_pose=lambda E, x1, x2: (lambda p: None if p is None else _c2w_xyzw(*p))(good.relative_pose(E, x1, x2)),
    absolute_pose=lambda X, x: [_c2w_xyzw(R, t) for R, t in good.absolute_pose(X, x)],
    decompose_essential=lambda E: [_c2w_xyzw(R, t) for R, t in good.decompose_essential(E)],
    essential_from_pose=lambda q, c: good.essential_from_pose(
        *(lambda Rc: (Rc.T, -Rc.T @ np.asarray(c, float)))(
            __import__("mvrank.reference.conventions", fromlist=["x"]).quaternion_to_matrix(q[3], q[0], q[1], q[2]))))
