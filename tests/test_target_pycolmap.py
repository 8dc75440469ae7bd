"""The pycolmap adapter on a hand-made noise-free two-view scene: every offered task returns the ground truth."""

from __future__ import annotations

import importlib

import numpy as np
import pytest
from target_scene import TOL, check_metadata, hat, same_pose, same_up_to_scale, scene

pytest.importorskip("pycolmap")
adapter = importlib.import_module("mvrank.reference.targets.pycolmap")
_hat, _same_pose, _same_up_to_scale, _scene = hat, same_pose, same_up_to_scale, scene


def test_metadata() -> None:
    check_metadata(adapter, "pycolmap")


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
