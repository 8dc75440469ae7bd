"""A small rig in pixels for the noise-model tests: cameras [R|T] around the origin, K, calibrated projections."""

from __future__ import annotations

import numpy as np

K = np.array([[800.0, 0.0, 320.0], [0.0, 790.0, 240.0], [0.0, 0.0, 1.0]])


def rotation(rng: np.random.Generator, angle: float) -> np.ndarray:
    w = rng.normal(size=3)
    w *= angle / np.linalg.norm(w)
    W = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    return np.eye(3) + np.sin(angle) / angle * W + (1 - np.cos(angle)) / angle**2 * W @ W


def rig(seed: int = 5, m: int = 4) -> tuple[list[np.ndarray], list[np.ndarray], np.ndarray, np.ndarray]:
    """m cameras [R|T] looking at the origin from ~5 units, a point X and another point Y (both in front)."""
    rng = np.random.default_rng(seed)
    Rs, Ts = [np.eye(3)], [np.array([0.0, 0.0, 5.0])]
    for _ in range(m - 1):
        R = rotation(rng, 0.25)
        Rs.append(R)
        Ts.append(np.array([0.0, 0.0, 5.0]) + 0.3 * rng.normal(size=3))
    X = np.array([0.2, -0.1, 0.3])
    Y = X + np.array([0.4, 0.3, -0.2])
    return Rs, Ts, X, Y


def calibrated(R: np.ndarray, T: np.ndarray, X: np.ndarray, noise: float = 0.0,
               rng: np.random.Generator | None = None) -> np.ndarray:
    x = R @ X + T
    x = x / x[2]
    if noise:
        x[:2] += noise * rng.normal(size=2) / K[0, 0]  # `noise` pixels, in calibrated units
    return x
