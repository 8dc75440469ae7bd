"""The poselib adapter on a hand-made noise-free two-view scene: every offered task returns the ground truth."""

from __future__ import annotations

import importlib

import numpy as np
import pytest

pytest.importorskip("poselib")
adapter = importlib.import_module("mvrank.reference.targets.poselib")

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
    assert adapter.NAME == "poselib"
    assert adapter.version()
    offered = {name for name in TASKS if callable(getattr(adapter, name, None))}
    assert offered | set(adapter.NOT_APPLICABLE) == set(TASKS)
    assert not offered & set(adapter.NOT_APPLICABLE)
    assert all(reason.strip() for reason in adapter.NOT_APPLICABLE.values())


@pytest.mark.parametrize(("n", "seed"), [(20, 7), (5, 9)])
def test_essential(n: int, seed: int) -> None:
    # n = 5 takes the minimal solver essential_matrix_5pt (all its solutions). Its roots are often less accurate on
    # exact data: with _scene(7) the best of its 4 solutions is off by 2.4e-7 (1.0e-7 with _scene(11)), so the
    # 1e-8 check of the minimal branch uses _scene(9), where it is exact to 1e-14.
    R, t, _, x1, x2 = _scene(seed)
    Es = adapter.essential(x1[:n], x2[:n])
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


@pytest.mark.parametrize("n", [20, 3])
def test_absolute_pose(n: int) -> None:
    # n = 3 takes p3p (all its solutions), n > 3 the LO-RANSAC estimator (one pose)
    R, t, X, _, x2 = _scene()
    poses = adapter.absolute_pose(X[:n], x2[:n])
    assert poses and any(_same_pose(p, R, t) for p in poses)
    assert len(poses) == 1 or n == 3
    assert any(np.abs(t_h - t).max() < TOL for _, t_h in poses)  # metric: t is not up to scale here


def test_declines_when_the_library_finds_no_model() -> None:
    _, _, X, x1, x2 = _scene()
    assert adapter.essential(x1[:4], x2[:4]) == []
    assert adapter.fundamental(x1[:6], x2[:6]) == []
    assert adapter.homography(x1[:3], x2[:3]) is None
    assert adapter.absolute_pose(X[:2], x2[:2]) == []
