"""Symbolic configurations for the certificates, and exact random points of them for searches and witnesses.

Every matrix here is built by `mvrank.matrix` (the one M of eq. 50, N_p of eq. 11, N_l of eq. 13) from
polynomial entries in a `Ring`. Cameras are generic: Π_1 = [I, 0] and Π_i = [R_i, T_i] with nine free entries
R{i}_{rc} (not orthogonal: the paper needs only R_i invertible) and three free T{i}_r.

- `Free`: free images/coimages (names of `mvrank.symbolic.symbols`: ``x{i}_c``, ``l{i}_c``) — for statements
  about all images, corresponding or not (the rank identities of Lemmas 1–2);
- `PointConfig`: a point X = [X_1, X_2, X_3, W] (homogeneous: W = 0 is a point at infinity, Remark 1) and its
  images x_1 = X, x_i = R_i X + W T_i (eq. 8 with the depths absorbed: rank is blind to nonzero scales);
- `LineConfig`: the line through X in direction V = [V_1, V_2, V_3, 0]: coimages l_1 = X × V,
  l_i = (R_i X + W T_i) × R_i V (eq. 9);
- lines through the point: l_i = x_i × S{i}k{k} with free S (any line through x_i).
"""

from __future__ import annotations

import random
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import flint

from mvrank.geometry import Camera, cayley_rotation
from mvrank.linalg import Matrix, Vector, cross, matvec
from mvrank.proofs.kernel import Ring, camera_names, vector_names

POINT = vector_names("X") + ["W"]
DIRECTION = vector_names("V")
PLANE = vector_names("pi1") + ["pi2"]


def cameras_names(m: int) -> list[str]:
    return [n for i in range(2, m + 1) for n in camera_names(i)]


def motions(ring: Ring, m: int) -> list[Camera]:
    """(R_i, T_i) for i = 2 … m (view 1 is the reference Π_1 = [I, 0], eq. 15)."""
    return [ring.camera(i) for i in range(2, m + 1)]


def image(cam: Camera, X: Vector, W: Any) -> Vector:
    """R X + W T: the image of the homogeneous point [X, W] (eq. 8, up to the depth)."""
    RX = matvec(cam.R, X)
    return [RX[r] + W * cam.T[r] for r in range(3)]


@dataclass(frozen=True)
class PointConfig:
    ring: Ring
    m: int
    X: Vector
    W: Any
    motions: list[Camera]

    @property
    def images(self) -> list[Vector]:
        """x_1 = X, x_i = R_i X + W T_i."""
        return [list(self.X)] + [image(c, self.X, self.W) for c in self.motions]


def point_config(m: int, extra: Sequence[str] = (), homogeneous: bool = True) -> PointConfig:
    """A symbolic point seen by m generic cameras (W free when `homogeneous`, else W = 1)."""
    names = vector_names("X") + (["W"] if homogeneous else []) + cameras_names(m) + list(extra)
    ring = Ring(names)
    W = ring("W") if homogeneous else ring.const(1)
    return PointConfig(ring, m, ring.vec("X"), W, motions(ring, m))


@dataclass(frozen=True)
class LineConfig:
    ring: Ring
    m: int
    X: Vector
    W: Any
    V: Vector
    motions: list[Camera]

    @property
    def coimages(self) -> list[Vector]:
        """l_1 = X × V, l_i = (R_i X + W T_i) × R_i V (the plane through o_i and the line, eq. 9)."""
        return [cross(self.X, self.V)] + [cross(image(c, self.X, self.W), matvec(c.R, self.V))
                                          for c in self.motions]

    @property
    def images(self) -> list[Vector]:
        """The images of the point X on the line."""
        return [list(self.X)] + [image(c, self.X, self.W) for c in self.motions]


def line_config(m: int, extra: Sequence[str] = (), homogeneous: bool = True) -> LineConfig:
    names = vector_names("X") + (["W"] if homogeneous else []) + DIRECTION + cameras_names(m) + list(extra)
    ring = Ring(names)
    W = ring("W") if homogeneous else ring.const(1)
    return LineConfig(ring, m, ring.vec("X"), W, ring.vec("V"), motions(ring, m))


def through_names(m: int, per_view: int = 1) -> list[str]:
    """Free vectors S{i}k{k}: l_i^k = x_i × S{i}k{k} is any line through x_i."""
    return [n for i in range(2, m + 1) for k in range(1, per_view + 1) for n in vector_names(f"S{i}k{k}")]


def lines_through(ring: Ring, x: Vector, view: int, per_view: int = 1) -> list[Vector]:
    return [cross(x, ring.vec(f"S{view}k{k}")) for k in range(1, per_view + 1)]


# --- exact random points ------------------------------------------------------------------------------------


def rational(rng: random.Random, bound: int = 5, den: int = 7) -> flint.fmpq:
    q = rng.randint(1, den)
    return flint.fmpq(rng.randint(-bound * q, bound * q), q)


def random_point(ring: Ring, rng: random.Random, fixed: dict[str, Any] | None = None,
                 rotations: bool = True) -> dict[str, flint.fmpq]:
    """Rational values for every variable of `ring`: R{i} a Cayley rotation (or random when not `rotations`),
    the rest random rationals; `fixed` overrides."""
    point: dict[str, flint.fmpq] = {}
    views = sorted({int(n[1:].split("_")[0]) for n in ring.names if n.startswith("R") and "_" in n})
    for i in views:
        R = cayley_rotation([rational(rng) for _ in range(3)]) if rotations else [
            [rational(rng) for _ in range(3)] for _ in range(3)]
        for r in range(3):
            for c in range(3):
                point[f"R{i}_{r + 1}{c + 1}"] = flint.fmpq(R[r][c])
    for n in ring.names:
        if n not in point:
            point[n] = rational(rng)
    point.update({k: flint.fmpq(v) for k, v in (fixed or {}).items()})
    return point


def values(M: Matrix) -> list[list[str]]:
    """An exact matrix as strings (for JSON evidence)."""
    return [[str(flint.fmpq(e)) for e in row] for row in M]
