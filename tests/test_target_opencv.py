"""The OpenCV adapter (`mvrank.reference.targets.opencv`) on a hand-made noise-free two-view configuration."""

from __future__ import annotations

import numpy as np
import pytest

cv2 = pytest.importorskip("cv2")

from mvrank.reference import protocol  # noqa: E402
from mvrank.reference.targets import opencv as target  # noqa: E402

TOL = 1e-8


def _hat(t: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -t[2], t[1]], [t[2], 0.0, -t[0]], [-t[1], t[0], 0.0]])


def _rotation(rng: np.random.Generator) -> np.ndarray:
    w, x, y, z = (q := rng.normal(size=4)) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


class Scene:
    """A random rotation, a unit translation, 20 points at depth 4–8 in front of both cameras (seed 0)."""

    def __init__(self, seed: int = 0, n: int = 20) -> None:
        rng = np.random.default_rng(seed)
        while True:
            R, t = _rotation(rng), rng.normal(size=3)
            t /= np.linalg.norm(t)
            X1 = np.column_stack([rng.uniform(-1, 1, n), rng.uniform(-1, 1, n), rng.uniform(4, 8, n)])
            X2 = X1 @ R.T + t
            if (X2[:, 2] > 1.0).all():
                break
        self.R, self.t, self.X1, self.X2 = R, t, X1, X2
        self.x1, self.x2 = X1[:, :2] / X1[:, 2:], X2[:, :2] / X2[:, 2:]
        self.E = _hat(t) @ R
        self.K = np.array([[800.0, 0.0, 320.0], [0.0, 780.0, 240.0], [0.0, 0.0, 1.0]])
        Ki = np.linalg.inv(self.K)
        self.F = Ki.T @ self.E @ Ki
        self.u1, self.u2 = (x @ self.K[:2, :2].T + self.K[:2, 2] for x in (self.x1, self.x2))


S = Scene()


def _up_to_scale(A: np.ndarray, B: np.ndarray) -> float:
    a, b = np.asarray(A, float).ravel(), np.asarray(B, float).ravel()
    a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
    return float(min(np.abs(a - b).max(), np.abs(a + b).max()))


def _is_f64(a: object, shape: tuple[int, ...]) -> bool:
    return isinstance(a, np.ndarray) and a.dtype == np.float64 and a.shape == shape


def _pose_close(R: np.ndarray, t: np.ndarray, R0: np.ndarray, t0: np.ndarray, tol: float = TOL) -> bool:
    """R equal, t equal up to a positive scale."""
    assert _is_f64(R, (3, 3)) and _is_f64(t, (3,))
    return bool(np.abs(R - R0).max() < tol and np.abs(t / np.linalg.norm(t) - t0 / np.linalg.norm(t0)).max() < tol)


def test_module_surface() -> None:
    assert target.NAME == "opencv"
    assert target.version() == cv2.__version__
    offered = {name for name in protocol.TASKS if callable(getattr(target, name, None))}
    assert set(target.NOT_APPLICABLE) == set(protocol.TASKS) - offered
    assert offered == {"essential", "fundamental", "decompose_essential", "relative_pose", "homography",
                       "triangulate", "absolute_pose"}
    assert all(isinstance(r, str) and r for r in target.NOT_APPLICABLE.values())


@pytest.mark.parametrize("n", [20, 6, 5])
def test_essential(n: int) -> None:
    Es = target.essential(S.x1[:n], S.x2[:n])
    assert Es and all(_is_f64(E, (3, 3)) for E in Es)
    assert min(_up_to_scale(E, S.E) for E in Es) < TOL
    if n > 5:
        assert len(Es) == 1


def test_essential_declines_below_five() -> None:
    assert target.essential(S.x1[:4], S.x2[:4]) == []


def test_essential_deterministic() -> None:
    a, b = target.essential(S.x1, S.x2), target.essential(S.x1, S.x2)
    assert all(np.array_equal(p, q) for p, q in zip(a, b, strict=True))


# OpenCV's findFundamentalMat converts the points to float32 (see test_fundamental_is_float32_inside): on exact
# float64 pixels its F is only float32-accurate, so the ground-truth check uses 1e-6 instead of 1e-8.
F_TOL = 1e-6


@pytest.mark.parametrize("n", [20, 8, 7])
def test_fundamental(n: int) -> None:
    Fs = target.fundamental(S.u1[:n], S.u2[:n])
    assert Fs and all(_is_f64(F, (3, 3)) for F in Fs)
    assert min(_up_to_scale(F, S.F) for F in Fs) < F_TOL
    assert len(Fs) == 1 if n >= 8 else 1 <= len(Fs) <= 3


def test_fundamental_is_float32_inside() -> None:
    a = target.fundamental(S.u1, S.u2)[0]
    b = target.fundamental(S.u1.astype(np.float32), S.u2.astype(np.float32))[0]
    assert np.array_equal(a, b)


def test_decompose_essential() -> None:
    sols = target.decompose_essential(S.E)
    assert len(sols) == 4
    assert sum(_pose_close(R, t, S.R, S.t) for R, t in sols) == 1
    for R, t in sols:
        assert _up_to_scale(_hat(t) @ R, S.E) < TOL


def test_relative_pose() -> None:
    R, t = target.relative_pose(S.E, S.x1, S.x2)
    assert _pose_close(R, t, S.R, S.t)
    R, t = target.relative_pose(-3.0 * S.E, S.x1, S.x2)
    assert _pose_close(R, t, S.R, S.t)


def test_homography() -> None:
    rng = np.random.default_rng(1)
    xy = rng.uniform(-1, 1, (20, 2))
    n, d = np.array([-0.3, 0.2, 1.0]), 5.0  # the plane n·X₁ = d in camera 1
    P1 = np.column_stack([xy, d - n[0] * xy[:, 0] - n[1] * xy[:, 1]])
    P2 = P1 @ S.R.T + S.t
    assert (P1[:, 2] > 0).all() and (P2[:, 2] > 0).all()
    H0 = S.R + np.outer(S.t, n) / d
    H = target.homography(P1[:, :2] / P1[:, 2:], P2[:, :2] / P2[:, 2:])
    assert _is_f64(H, (3, 3))
    # findHomography also works in float32: ~1e-7 on normalised coordinates, hence 1e-6
    assert _up_to_scale(H, H0) < 1e-6


def test_triangulate() -> None:
    cams = [np.hstack([np.eye(3), np.zeros((3, 1))]), np.hstack([S.R, S.t[:, None]])]
    for i in range(len(S.X1)):
        X = target.triangulate(cams, np.array([S.x1[i], S.x2[i]]))
        assert _is_f64(X, (4,))
        assert np.abs(X[:3] / X[3] - S.X1[i]).max() < TOL
    with pytest.raises(protocol.NotApplicable):
        target.triangulate(cams + cams[1:], np.array([S.x1[0], S.x2[0], S.x2[0]]))


@pytest.mark.parametrize("n", [20, 6, 3])
def test_absolute_pose(n: int) -> None:
    sols = target.absolute_pose(S.X1[:n], S.x2[:n])
    assert sols
    assert any(_pose_close(R, t, S.R, S.t) and np.abs(t - S.t).max() < TOL for R, t in sols)


def test_absolute_pose_four_coplanar() -> None:
    # four points on the world plane z = 0, in front of the camera: solvePnP's homography start plus LM
    rng = np.random.default_rng(2)
    X = np.column_stack([rng.uniform(-1, 1, (4, 2)), np.zeros(4)])
    t0 = np.array([0.1, -0.2, 6.0])
    Xc = X @ S.R.T + t0
    sols = target.absolute_pose(X, Xc[:, :2] / Xc[:, 2:])
    assert len(sols) == 1
    R, t = sols[0]
    # OpenCV's iterative solver stops at ~1e-8 here (not 1e-15): the LM termination, not the data
    assert np.abs(R - S.R).max() < 1e-6 and np.abs(t - t0).max() < 1e-6


def test_absolute_pose_four_non_coplanar_raises() -> None:
    with pytest.raises(cv2.error):
        target.absolute_pose(S.X1[:4], S.x2[:4])
