"""Exact physical configurations for the reference vectors: rational poses, points in front of the cameras.

Unlike the rank scenes of `mvrank.numeric.scenes` (where a depth may be negative: the rank does not care), the
vectors fed to other libraries must look like real images: every point in front of every camera, image
coordinates of moderate size, rotations of at most ≈ 50°. Rotations are Cayley transforms of small rational
vectors (exact, det 1); every number is a python-flint rational, so the expected answers are exact.
"""

from __future__ import annotations

import random

import flint

from mvrank.geometry import cayley_rotation, hat
from mvrank.linalg import Matrix, Vector, matmul, matvec, transpose

Q = flint.fmpq


def small(rng: random.Random, bound: int, den: int = 8) -> flint.fmpq:
    """A random rational in [−bound, bound] with denominator ≤ den."""
    d = rng.randint(1, den)
    return Q(rng.randint(-bound * d, bound * d), d)


def between(rng: random.Random, lo: int, hi: int, den: int = 8) -> flint.fmpq:
    """A random rational in [lo, hi] with denominator ≤ den."""
    d = rng.randint(1, den)
    return Q(rng.randint(lo * d, hi * d), d)


def rotation(rng: random.Random) -> Matrix:
    """R = cayley(s), s with entries in [−1/2, 1/2]: a rotation of at most ≈ 81°, usually far less."""
    s = [Q(rng.randint(-4, 4), rng.randint(8, 12)) for _ in range(3)]
    return cayley_rotation(s)


def translation(rng: random.Random, bound: int = 1) -> Vector:
    """A nonzero random rational translation."""
    while True:
        t = [small(rng, bound) for _ in range(3)]
        if any(t):
            return t


def apply(R: Matrix, t: Vector, X: Vector) -> Vector:
    """R X + t."""
    return [a + b for a, b in zip(matvec(R, X), t, strict=True)]


def image(X: Vector) -> Vector:
    """The normalised image (x/z, y/z) of a point in camera coordinates (z ≠ 0)."""
    return [X[0] / X[2], X[1] / X[2]]


def homogeneous(x: Vector) -> Vector:
    return [x[0], x[1], Q(1)]


def essential(R: Matrix, t: Vector) -> Matrix:
    """E = t̂R (eq. 18)."""
    return matmul(hat(t), R)


def twisted(R: Matrix, t: Vector) -> Matrix:
    """R_t(π)·R, with R_t(π) = 2ttᵀ/tᵀt − I the half-turn about t: the other rotation with t̂(R_t(π)R) ∝ t̂R."""
    n = sum((a * a for a in t), Q(0))
    turn = [[2 * t[i] * t[j] / n - (1 if i == j else 0) for j in range(3)] for i in range(3)]
    return matmul(turn, R)


def point_in_front(rng: random.Random, poses: list[tuple[Matrix, Vector]], near: int = 4, far: int = 8,
                   spread: int = 2) -> Vector:
    """A world point with depth in [near, far] in view 1 (x, y within ±spread) and positive depth in every pose."""
    while True:
        X = [small(rng, spread), small(rng, spread), between(rng, near, far)]
        if all(apply(R, t, X)[2] > 0 for R, t in poses):
            return X


def camera_matrix(R: Matrix, t: Vector) -> Matrix:
    """P = [R | t] (world to camera)."""
    return [list(R[i]) + [t[i]] for i in range(3)]


def compose(R: Matrix, t: Vector, R0: Matrix, t0: Vector) -> tuple[Matrix, Vector]:
    """The pose X ↦ R(R0 X + t0) + t."""
    return matmul(R, R0), apply(R, t, t0)


def inverse_pose(R: Matrix, t: Vector) -> tuple[Matrix, Vector]:
    """The pose X ↦ Rᵀ(X − t)."""
    Rt = transpose(R)
    return Rt, [-a for a in matvec(Rt, t)]
