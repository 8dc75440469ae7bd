"""A user's validate target: the normalised 8-point algorithm for E, as one would write it, with its declaration.

This file is what `mvrank validate --callable` loads in tests/test_validate_cli.py (by path, and copied into a
folder as a module of it); its own tests below only check the algorithm on a hand-made scene. It needs NumPy
only, and nothing from mvrank: a user's file does not import the toolkit to be checked by it.

The 8-point algorithm (Longuet-Higgins; Hartley's normalisation: centre each image's points, scale their mean
distance to √2) takes the null vector of the N×9 design matrix of x₂ᵀEx₁ = 0 and projects it onto the essential
matrices (singular values σ, σ, 0). It is linear: below 8 points, or when the null space is not one-dimensional
(coplanar points, pure rotation), it has no unique answer and declines. It has no minimal (5-point) or nonlinear
(6- or 7-point) solver, and declares so.
"""

from __future__ import annotations

import numpy as np

CAPABILITIES = {"minimal": False, "nonlinear": False}
RANK_TOLERANCE = 1e-8  # relative to σ₁: σ₈ of a rank-8 design matrix of well-scaled exact data is far above it


def version() -> str:
    return "8pt-1"


def _normaliser(x: np.ndarray) -> np.ndarray:
    c = x.mean(axis=0)
    s = np.sqrt(2) / np.mean(np.linalg.norm(x - c, axis=1))
    return np.array([[s, 0.0, -s * c[0]], [0.0, s, -s * c[1]], [0.0, 0.0, 1.0]])


def essential(x1, x2) -> list:
    """Essential matrices (a list of one, or none) with x₂ᵀEx₁ = 0 from N ≥ 8 normalised correspondences."""
    x1, x2 = np.asarray(x1, dtype=float), np.asarray(x2, dtype=float)
    if len(x1) < 8 or len(x1) != len(x2):
        return []
    N1, N2 = _normaliser(x1), _normaliser(x2)
    a = np.hstack([x1, np.ones((len(x1), 1))]) @ N1.T
    b = np.hstack([x2, np.ones((len(x2), 1))]) @ N2.T
    A = np.einsum("ni,nj->nij", b, a).reshape(len(a), 9)  # row n: x₂ⁿ ⊗ x₁ⁿ, E flattened by rows
    _, s, vt = np.linalg.svd(A)
    if s[7] <= RANK_TOLERANCE * s[0]:  # a null space of dimension > 1: no unique E
        return []
    E = N2.T @ vt[8].reshape(3, 3) @ N1
    U, d, Vt = np.linalg.svd(E)
    m = (d[0] + d[1]) / 2
    return [U @ np.diag([m, m, 0.0]) @ Vt]  # the nearest essential matrix


# --- the algorithm on a hand-made scene (what a user's own unit test would check) ------------------------------

def _scene(n: int, planar: bool = False, seed: int = 3):
    rng = np.random.default_rng(seed)
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    R = q @ np.diag(np.sign(np.diag(r)))
    R = R if np.linalg.det(R) > 0 else -R
    t = rng.normal(size=3)
    X = np.column_stack([rng.uniform(-1, 1, n), rng.uniform(-1, 1, n), np.full(n, 5.0) if planar else
                         rng.uniform(4, 8, n)])
    X2 = X @ R.T + t
    hat = np.array([[0, -t[2], t[1]], [t[2], 0, -t[0]], [-t[1], t[0], 0]])
    return hat @ R, X[:, :2] / X[:, 2:], X2[:, :2] / X2[:, 2:]


def test_recovers_e_from_eight_or_more_points():
    for n in (8, 12, 30):
        E, x1, x2 = _scene(n)
        (got,) = essential(x1, x2)
        a, b = got.ravel() / np.linalg.norm(got), E.ravel() / np.linalg.norm(E)
        assert min(np.abs(a - b).max(), np.abs(a + b).max()) < 1e-10, n


def test_declines_below_eight_points_and_on_a_plane():
    _, x1, x2 = _scene(7)
    assert essential(x1, x2) == []
    _, x1, x2 = _scene(12, planar=True)
    assert essential(x1, x2) == []
