"""Small dense matrices as lists of rows, over whatever scalars they hold.

Entries may be python-flint rationals or polynomials, sympy expressions, mpmath numbers, Fractions or
floats: only ``+``, ``-``, ``*`` (and ``/`` with `abs` for `inverse`) are used, so one definition of M
(eq. 50) serves every backend. Vectors are flat lists; a matrix is a list of equal-length rows.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

Scalar = Any
Vector = list[Scalar]
Matrix = list[list[Scalar]]


def zero_like(a: Scalar) -> Scalar:
    """The zero of `a`'s ring (keeps flint/sympy/mpmath types instead of a bare int)."""
    return a - a


def matmul(a: Sequence[Sequence[Scalar]], b: Sequence[Sequence[Scalar]]) -> Matrix:
    """Matrix product; `a` is p×q, `b` is q×r."""
    cols = list(zip(*b, strict=True))
    out = []
    for row in a:
        out.append([_dot(row, col) for col in cols])
    return out


def matvec(a: Sequence[Sequence[Scalar]], v: Sequence[Scalar]) -> Vector:
    """`a` @ `v` for a flat vector `v` (unrolled for length 3, the hot path of eq. 50)."""
    if len(v) == 3:
        v0, v1, v2 = v
        return [r[0] * v0 + r[1] * v1 + r[2] * v2 for r in a]
    return [_dot(row, v) for row in a]


def _dot(u: Sequence[Scalar], v: Sequence[Scalar]) -> Scalar:
    total = u[0] * v[0]
    for x, y in zip(u[1:], v[1:], strict=True):
        total = total + x * y
    return total


def dot(u: Sequence[Scalar], v: Sequence[Scalar]) -> Scalar:
    """Inner product uᵀv."""
    if len(u) != len(v):
        raise ValueError("dot: length mismatch")
    return _dot(u, v)


def cross(u: Sequence[Scalar], v: Sequence[Scalar]) -> Vector:
    """u × v = û v for 3-vectors."""
    return [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]


def transpose(a: Sequence[Sequence[Scalar]]) -> Matrix:
    return [list(col) for col in zip(*a, strict=True)]


def identity(n: int, one: Scalar = 1) -> Matrix:
    zero = zero_like(one)
    return [[one if i == j else zero for j in range(n)] for i in range(n)]


def det3(a: Sequence[Sequence[Scalar]]) -> Scalar:
    """Determinant of a 3×3 matrix (cofactor expansion; exact over exact scalars)."""
    return (a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]))


def inverse(a: Sequence[Sequence[Scalar]]) -> Matrix:
    """Inverse of a square matrix over a field, by Gauss–Jordan with largest-|pivot| choice.

    Raises `ZeroDivisionError` when `a` is singular (exactly, for exact scalars).
    """
    n = len(a)
    one = a[0][0] ** 0 if not isinstance(a[0][0], int) else 1
    work = [list(row) + ident for row, ident in zip(a, identity(n, one), strict=True)]
    for col in range(n):
        pivot = max(range(col, n), key=lambda r: abs(work[r][col]))
        if work[pivot][col] == 0:
            raise ZeroDivisionError("singular matrix")
        work[col], work[pivot] = work[pivot], work[col]
        p = work[col][col]
        work[col] = [x / p for x in work[col]]
        for r in range(n):
            if r != col and work[r][col] != 0:
                f = work[r][col]
                work[r] = [x - f * y for x, y in zip(work[r], work[col], strict=True)]
    return [row[n:] for row in work]

