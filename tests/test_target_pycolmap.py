"""The pycolmap adapter on a hand-made noise-free two-view scene: every offered task returns the ground truth."""

from __future__ import annotations

import importlib

import numpy as np
import pytest

pytest.importorskip("pycolmap")
adapter = importlib.import_module("mvrank.reference.targets.pycolmap")

from mvrank.reference.protocol import TASKS  # noqa: E402

TOL = 1e-8


def _rotation(rng: np.random.Generator) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q @ np.diag(np.sign(np.diag(r)))
    return q if np.linalg.det(q) > 0 else -q


def _hat(t: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -t[2], t[1]], [t[2], 0.0, -t[0]], [-t[1], t[0], 0.0]])


def _scene(seed: int = 7, n: int = 20):
    rng = np.random.default_rng(seed)
    while True:
        R = _rotation(rng)
        t = rng.normal(size=3)
        t /= np.linalg.norm(t)
        depth = rng.uniform(4.0, 8.0, size=(n, 1))
        X = np.concatenate([rng.uniform(-0.6, 0.6, size=(n, 2)), np.ones((n, 1))], axis=1) * depth
        X2 = X @ R.T + t
        if np.trace(R) > 1.0 and (X2[:, 2] > 2.0).all():
            return R, t, X, X[:, :2] / X[:, 2:], X2[:, :2] / X2[:, 2:]


def _unit(M: np.ndarray) -> np.ndarray:
    M = np.asarray(M, dtype=np.float64) / np.linalg.norm(M)
    return M * np.sign(M.flat[np.argmax(np.abs(M))])


def _same_up_to_scale(A: np.ndarray, B: np.ndarray) -> bool:
    return bool(np.abs(_unit(A) - _unit(B)).max() < TOL)


def _same_pose(pose, R: np.ndarray, t: np.ndarray) -> bool:
    Rh, th = pose
    assert Rh.shape == (3, 3) and th.shape == (3,) and Rh.dtype == np.float64 and th.dtype == np.float64
    return bool(np.abs(Rh - R).max() < TOL and np.abs(th / np.linalg.norm(th) - t / np.linalg.norm(t)).max() < TOL
                and th @ t > 0)


def test_metadata() -> None:
    assert adapter.NAME == "pycolmap"
    assert adapter.version()
    offered = {name for name in TASKS if callable(getattr(adapter, name, None))}
    assert offered | set(adapter.NOT_APPLICABLE) == set(TASKS)
    assert not offered & set(adapter.NOT_APPLICABLE)
    assert all(reason.strip() for reason in adapter.NOT_APPLICABLE.values())


def test_essential() -> None:
    R, t, _, x1, x2 = _scene()
    Es = adapter.essential(x1, x2)
    assert Es and all(E.shape == (3, 3) and E.dtype == np.float64 for E in Es)
    assert any(_same_up_to_scale(E, _hat(t) @ R) for E in Es)


def test_fundamental() -> None:
    R, t, _, x1, x2 = _scene()
    K1 = np.array([[800.0, 0.0, 320.0], [0.0, 780.0, 240.0], [0.0, 0.0, 1.0]])
    K2 = np.array([[700.0, 1.0, 300.0], [0.0, 720.0, 250.0], [0.0, 0.0, 1.0]])
    u1 = x1 @ K1[:2, :2].T + K1[:2, 2]
    u2 = x2 @ K2[:2, :2].T + K2[:2, 2]
    F_true = np.linalg.inv(K2).T @ _hat(t) @ R @ np.linalg.inv(K1)
    Fs = adapter.fundamental(u1, u2)
    assert any(_same_up_to_scale(F, F_true) for F in Fs)


def test_essential_from_pose() -> None:
    R, t, *_ = _scene()
    E = adapter.essential_from_pose(R, 2.5 * t)
    assert E.shape == (3, 3) and E.dtype == np.float64
    assert _same_up_to_scale(E, _hat(t) @ R)


@pytest.mark.parametrize("scale", [1.0, -3.0])
def test_relative_pose(scale: float) -> None:
    R, t, _, x1, x2 = _scene()
    pose = adapter.relative_pose(scale * _hat(t) @ R, x1, x2)
    assert pose is not None and _same_pose(pose, R, t)


def test_homography() -> None:
    R, t, _, _, _ = _scene()
    rng = np.random.default_rng(3)
    normal, d = np.array([0.1, -0.2, 1.0]), 5.0
    XY = rng.uniform(-2.0, 2.0, size=(20, 2))
    P = np.concatenate([XY, ((d - XY @ normal[:2]) / normal[2])[:, None]], axis=1)
    Q = P @ R.T + t
    H = adapter.homography(P[:, :2] / P[:, 2:], Q[:, :2] / Q[:, 2:])
    assert H is not None and H.shape == (3, 3)
    assert _same_up_to_scale(H, R + np.outer(t, normal) / d)


@pytest.mark.parametrize("views", [2, 3])
def test_triangulate(views: int) -> None:
    R, t, X, x1, x2 = _scene()
    cams = [np.concatenate([np.eye(3), np.zeros((3, 1))], axis=1), np.concatenate([R, t[:, None]], axis=1)]
    obs = [x1[0], x2[0]]
    if views == 3:
        R3, t3 = R.T, np.array([0.3, -0.2, 0.1])
        X3 = R3 @ X[0] + t3
        cams.append(np.concatenate([R3, t3[:, None]], axis=1))
        obs.append(X3[:2] / X3[2])
    Xh = adapter.triangulate(cams, np.array(obs))
    assert Xh is not None and Xh.shape == (4,) and Xh.dtype == np.float64
    assert np.abs(Xh[:3] / Xh[3] - X[0]).max() < TOL


def test_absolute_pose() -> None:
    R, t, X, _, x2 = _scene()
    poses = adapter.absolute_pose(X, x2)
    assert poses and any(_same_pose(p, R, t) for p in poses)
    assert np.abs(poses[0][1] - t).max() < TOL  # metric: t is not up to scale here
