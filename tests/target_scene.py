"""The noise-free two-view scene and the comparisons shared by the pycolmap and PoseLib adapter tests."""

from __future__ import annotations

import numpy as np

from mvrank.reference.protocol import TASKS

TOL = 1e-8


def rotation(rng: np.random.Generator) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q @ np.diag(np.sign(np.diag(r)))
    return q if np.linalg.det(q) > 0 else -q


def hat(t: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -t[2], t[1]], [t[2], 0.0, -t[0]], [-t[1], t[0], 0.0]])


def scene(seed: int = 7, n: int = 20):
    rng = np.random.default_rng(seed)
    while True:
        R = rotation(rng)
        t = rng.normal(size=3)
        t /= np.linalg.norm(t)
        depth = rng.uniform(4.0, 8.0, size=(n, 1))
        X = np.concatenate([rng.uniform(-0.6, 0.6, size=(n, 2)), np.ones((n, 1))], axis=1) * depth
        X2 = X @ R.T + t
        if np.trace(R) > 1.0 and (X2[:, 2] > 2.0).all():
            return R, t, X, X[:, :2] / X[:, 2:], X2[:, :2] / X2[:, 2:]


def unit(M: np.ndarray) -> np.ndarray:
    M = np.asarray(M, dtype=np.float64) / np.linalg.norm(M)
    return M * np.sign(M.flat[np.argmax(np.abs(M))])


def same_up_to_scale(A: np.ndarray, B: np.ndarray) -> bool:
    return bool(np.abs(unit(A) - unit(B)).max() < TOL)


def same_pose(pose, R: np.ndarray, t: np.ndarray) -> bool:
    Rh, th = pose
    assert Rh.shape == (3, 3) and th.shape == (3,) and Rh.dtype == np.float64 and th.dtype == np.float64
    return bool(np.abs(Rh - R).max() < TOL and np.abs(th / np.linalg.norm(th) - t / np.linalg.norm(t)).max() < TOL
                and th @ t > 0)


def check_metadata(adapter, name: str) -> None:
    """NAME, version(), and NOT_APPLICABLE covering exactly the tasks the adapter does not offer, with reasons."""
    assert adapter.NAME == name
    assert adapter.version()
    offered = {t for t in TASKS if callable(getattr(adapter, t, None))}
    assert offered | set(adapter.NOT_APPLICABLE) == set(TASKS)
    assert not offered & set(adapter.NOT_APPLICABLE)
    assert all(reason.strip() for reason in adapter.NOT_APPLICABLE.values())
