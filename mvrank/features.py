"""3-D features and their images (Section 2).

- A 3-D point is homogeneous X ∈ R⁴, X ≠ 0; X₄ = 0 is a point at infinity (Remark 1).
- A 3-D line is given by two distinct homogeneous points (eq. 4 with X_o and the direction [v, 0]ᵀ
  is the special case `Line3.from_point_direction`).
- A plane is π = [π¹, π²] ∈ R⁴ with πX = 0 for its points (eq. 42).
- The image of a point is x_i with λ_i x_i = Π_i X (eq. 8); we return x_i = Π_i X (λ_i = 1; the
  rank conditions do not depend on the scale of x_i).
- The coimage of a line is l_i with l_iᵀ Π_i X = 0 for all points X of the line (eq. 9): the cross
  product of the images of two of its points.
- Incidence of a point and a line in an image is l_iᵀ x_i = 0 (eq. 10).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from mvrank.geometry import Camera
from mvrank.linalg import Scalar, Vector, cross, det3, dot, matvec, zero_like


@dataclass(frozen=True)
class Line3:
    """A 3-D line spanned by two homogeneous points (eq. 4)."""

    A: Vector
    B: Vector

    @classmethod
    def from_point_direction(cls, X: Sequence[Scalar], v: Sequence[Scalar]) -> Line3:
        """L = {X_o + μ v} with base point X_o = [X, Y, Z, 1] and direction [v₁, v₂, v₃, 0] (eq. 4)."""
        return cls(list(X), [v[0], v[1], v[2], zero_like(v[0])])

    def point(self, a: Scalar, b: Scalar) -> Vector:
        """The point a·A + b·B of the line."""
        return [a * p + b * q for p, q in zip(self.A, self.B, strict=True)]


def project_point(camera: Camera, X: Sequence[Scalar]) -> Vector:
    """x = Π X (eq. 8, with λ = 1)."""
    return matvec(camera.P, X)


def project_line(camera: Camera, line: Line3) -> Vector:
    """l = (Π A) × (Π B): the coimage of the line (eq. 9). Zero when the camera centre is on the line."""
    return cross(project_point(camera, line.A), project_point(camera, line.B))


def line_through(x: Sequence[Scalar], y: Sequence[Scalar]) -> Vector:
    """Coimage of the image line through image points x, y: l = x̂ y (eq. 48)."""
    return cross(x, y)


def meet(l1: Sequence[Scalar], l2: Sequence[Scalar]) -> Vector:
    """Image of the intersection of two image lines: x = l̂¹ l² (eq. 48)."""
    return cross(l1, l2)


def incidence(line: Sequence[Scalar], x: Sequence[Scalar]) -> Scalar:
    """l ᵀ x, zero when the image point lies on the image line (eq. 10)."""
    return dot(line, x)


def plane_through(X1: Sequence[Scalar], X2: Sequence[Scalar], X3: Sequence[Scalar]) -> Vector:
    """π with π Xₖ = 0 for three homogeneous points (the signed 3×3 minors; zero if they are collinear)."""
    rows = [X1, X2, X3]

    def minor(skip: int) -> Scalar:
        c = [j for j in range(4) if j != skip]
        return det3([[r[j] for j in c] for r in rows])

    return [minor(0), -minor(1), minor(2), -minor(3)]


def on_plane(plane: Sequence[Scalar], X: Sequence[Scalar]) -> Scalar:
    """π X (eq. 42)."""
    return dot(plane, X)
