"""Random exact scenes: rational cameras (Cayley rotations), points and lines, from a seeded RNG.

Every function takes a `random.Random` so that the same seed gives the same scene. Images are exact
projections of the ground truth (eqs. 8, 9), so every rank is known; `mismatch` perturbs one image to
make the features stop corresponding (Remark 2). The adversarial and near-degenerate families come
with the numeric engine (issue 4).
"""

from __future__ import annotations

import random

from flint import fmpq

from mvrank.features import Line3, project_line, project_point
from mvrank.geometry import Camera, cayley_rotation
from mvrank.linalg import Vector


def rational(rng: random.Random, bound: int = 5, den: int = 7) -> fmpq:
    """A random rational p/q with |p| ≤ bound·q, 1 ≤ q ≤ den."""
    q = rng.randint(1, den)
    return fmpq(rng.randint(-bound * q, bound * q), q)


def vector(rng: random.Random, n: int, nonzero: bool = True) -> Vector:
    while True:
        v = [rational(rng) for _ in range(n)]
        if not nonzero or any(c != 0 for c in v):
            return v


def camera(rng: random.Random) -> Camera:
    """[R, T] with R = cayley(s) for a random rational s (an exact rotation) and a random T."""
    return Camera(cayley_rotation(vector(rng, 3, nonzero=False)), vector(rng, 3, nonzero=False))


def reference() -> Camera:
    """Π₁ = [I, 0] (eq. 15)."""
    one, zero = fmpq(1), fmpq(0)
    return Camera([[one if i == j else zero for j in range(3)] for i in range(3)], [zero] * 3)


def cameras(rng: random.Random, m: int) -> list[Camera]:
    """Π₁ = [I, 0] and m − 1 random cameras."""
    return [reference()] + [camera(rng) for _ in range(m - 1)]


def point(rng: random.Random, at_infinity: bool = False) -> Vector:
    """A homogeneous 3-D point [X, Y, Z, 1], or [v, 0] at infinity (Remark 1)."""
    return vector(rng, 3) + [fmpq(0) if at_infinity else fmpq(1)]


def line(rng: random.Random) -> Line3:
    """The line through two random finite points."""
    while True:
        A, B = point(rng), point(rng)
        if A != B:
            return Line3(A, B)


def images(cams: list[Camera], X: Vector) -> list[Vector]:
    """x_i = Π_i X for every camera (eq. 8)."""
    return [project_point(c, X) for c in cams]


def coimages(cams: list[Camera], L: Line3) -> list[Vector]:
    """l_i = (Π_i A) × (Π_i B) for every camera (eq. 9)."""
    return [project_line(c, L) for c in cams]


def mismatch(rng: random.Random, v: Vector) -> Vector:
    """`v` plus a random nonzero rational perturbation (a feature of some other point or line)."""
    while True:
        w = [a + rational(rng) for a in v]
        if any(c != 0 for c in w):
            return w
