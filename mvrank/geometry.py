"""Geometry primitives: hat, Cayley rotations, cameras, and the change of frame to Π₁ = [I, 0].

- `hat(u)` is û with û w = u × w (Section 2); `unhat` inverts it.
- `cayley_rotation(s)` is R = (I − ŝ)⁻¹(I + ŝ): exactly orthogonal with det 1 over the rationals.
- A camera is Π_i = [R_i, T_i] (eq. 15); R_i may be any invertible 3×3 (footnote 6: (KR, KT)).
- `normalize_cameras` finds a 4×4 H with Π₁H = [I, 0] (eq. 15) and returns Π_iH for every camera,
  with G = H⁻¹ to carry points (X ↦ GX) and H to carry planes (π ↦ πH) consistently; images and
  coimages do not change, since Π_iH · GX = Π_iX.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from mvrank.linalg import Matrix, Scalar, Vector, identity, inverse, matmul, transpose, zero_like


def hat(u: Sequence[Scalar]) -> Matrix:
    """û ∈ R^{3×3}, the skew-symmetric matrix with û w = u × w (Section 2)."""
    if len(u) != 3:
        raise ValueError("hat: expected a 3-vector")
    z = zero_like(u[0])
    return [[z, -u[2], u[1]], [u[2], z, -u[0]], [-u[1], u[0], z]]


def unhat(s: Sequence[Sequence[Scalar]]) -> Vector:
    """The vector u of a skew-symmetric û (raises `ValueError` if `s` is not skew-symmetric)."""
    for i in range(3):
        for j in range(3):
            if s[i][j] != -s[j][i]:
                raise ValueError("unhat: matrix is not skew-symmetric")
    return [s[2][1], s[0][2], s[1][0]]


def cayley_rotation(s: Sequence[Scalar]) -> Matrix:
    """R = (I − ŝ)⁻¹(I + ŝ), a rotation; rational when `s` is (DESIGN.md, "Numbers").

    Closed form: R = ((1 − sᵀs) I + 2 s sᵀ + 2 ŝ) / (1 + sᵀs), which avoids a matrix inverse.
    """
    n = s[0] * s[0] + s[1] * s[1] + s[2] * s[2]
    one = n ** 0 if not isinstance(n, int) else 1
    d = one + n
    sh = hat(s)
    return [[((one - n) * (one if i == j else zero_like(n)) + 2 * s[i] * s[j] + 2 * sh[i][j]) / d
             for j in range(3)] for i in range(3)]


@dataclass(frozen=True)
class Camera:
    """Π = [R, T] ∈ R^{3×4} (eqs. 3, 15)."""

    R: Matrix
    T: Vector

    @property
    def P(self) -> Matrix:
        return [list(self.R[i]) + [self.T[i]] for i in range(3)]

    @classmethod
    def from_P(cls, P: Sequence[Sequence[Scalar]]) -> Camera:
        return cls([list(P[i][:3]) for i in range(3)], [P[i][3] for i in range(3)])

    def is_reference(self) -> bool:
        """True when Π = [I, 0] exactly."""
        return all(self.R[i][j] == (1 if i == j else 0) for i in range(3) for j in range(3)) and all(
            t == 0 for t in self.T)


@dataclass(frozen=True)
class Frame:
    """A change of coordinates: cameras Π ↦ ΠH, points X ↦ GX, planes π ↦ πH, with GH = I."""

    H: Matrix
    G: Matrix

    def point(self, X: Sequence[Scalar]) -> Vector:
        return [sum((self.G[i][k] * X[k] for k in range(1, 4)), self.G[i][0] * X[0]) for i in range(4)]

    def plane(self, pi: Sequence[Scalar]) -> Vector:
        return [sum((pi[k] * self.H[k][j] for k in range(1, 4)), pi[0] * self.H[0][j]) for j in range(4)]

    def camera(self, cam: Camera) -> Camera:
        return Camera.from_P(matmul(cam.P, self.H))


class NormalizationError(ValueError):
    """The first camera cannot be brought to [I, 0] (its 3×4 matrix has rank < 3)."""


def reference_frame(first: Camera) -> Frame:
    """A frame in which `first` becomes [I, 0] (eq. 15).

    H = G⁻¹ where G stacks Π₁ over a unit row e_k (k = 4 first, so that a finite camera
    [A, a] gives the affine H = [[A⁻¹, −A⁻¹a], [0, 1]]); then Π₁H = [I, 0].
    """
    P = first.P
    one = _one(P[0][0])
    zero = zero_like(one)
    for k in (3, 0, 1, 2):
        G = [list(row) for row in P] + [[one if j == k else zero for j in range(4)]]
        try:
            H = inverse(G)
        except ZeroDivisionError:
            continue
        return Frame(H=H, G=G)
    raise NormalizationError("the first camera's 3×4 matrix has rank < 3")


def normalize_cameras(cameras: Sequence[Camera]) -> tuple[list[Camera], Frame]:
    """Cameras in the frame of the first (eq. 15): returns ([I,0], [R_2,T_2], …) and the `Frame` used.

    When the first camera already is [I, 0], the frame is the identity and nothing changes.
    """
    first = cameras[0]
    if first.is_reference():
        one = _one(first.R[0][0])
        eye = identity(4, one)
        frame = Frame(H=eye, G=eye)
        return list(cameras), frame
    frame = reference_frame(first)
    return [frame.camera(c) for c in cameras], frame


def intrinsics(block: Sequence[Sequence[Scalar]]) -> tuple[float, float, float, float, float] | None:
    """(f_x, f_y, s, c_x, c_y): the intrinsics K = [[f_x, s, c_x], [0, f_y, c_y], [0, 0, 1]] of a camera whose first
    3×3 block is A = c·K·R (R a rotation, any scale c and sign), in the camera's image units; None when A is singular.

    From A·Aᵀ ∝ K·Kᵀ: with B = A·Aᵀ/(A·Aᵀ)₃₃, c_y = B₂₃, f_y² = B₂₂ − c_y², c_x = B₁₃, s = (B₁₂ − c_x·c_y)/f_y,
    f_x² = B₁₁ − c_x² − s². A rotation (a calibrated camera) gives K = I; a camera in pixels its focal length in
    pixels (hundreds to thousands). In a projective frame (A = K·R·G for a non-Euclidean G) the numbers are those
    of the frame, not of the camera.
    """
    rows = [[float(e) for e in row] for row in block]
    big = max(abs(e) for row in rows for e in row)
    if not math.isfinite(big) or big == 0:
        return None
    rows = [[e / big for e in row] for row in rows]
    B = matmul(rows, transpose(rows))
    if B[2][2] <= 0:
        return None
    B = [[e / B[2][2] for e in row] for row in B]
    cx, cy = B[0][2], B[1][2]
    fy2 = B[1][1] - cy * cy
    if fy2 <= 1e-24 * max(1.0, B[1][1]):
        return None
    fy = math.sqrt(fy2)
    skew = (B[0][1] - cx * cy) / fy
    fx2 = B[0][0] - cx * cx - skew * skew
    if fx2 <= 1e-24 * max(1.0, B[0][0]):
        return None
    return math.sqrt(fx2), fy, skew, cx, cy


def _one(x: Scalar) -> Scalar:
    return 1 if isinstance(x, int) else x**0
