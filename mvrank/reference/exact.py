"""Exact rational helpers shared by the corpus, the judge and the exact reference target (python-flint).

Every residual of the reference checks is a *sine*: the sine of the angle between two vectors (or matrices,
flattened) that should be parallel, or |aᵀMb| / (‖a‖‖M‖‖b‖) for an incidence that should vanish. Sines are
dimensionless and invariant to the scale of homogeneous quantities, so one tolerance serves every task. They are
computed exactly, as rational squares, from the exact inputs and the returned numbers read as the rationals they
are (a float64 is a dyadic rational); only the final square root is rounded.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

import flint

Q = flint.fmpq


class NonFinite(ValueError):
    """A returned number is NaN or infinite."""


def q(value: Any) -> flint.fmpq:
    """The exact rational value of an int, Fraction, fmpq, fmpz, numpy or Python float (raises `NonFinite`)."""
    if isinstance(value, flint.fmpq):
        return value
    if isinstance(value, (int, flint.fmpz)):
        return Q(int(value))
    if isinstance(value, Fraction):
        return Q(value.numerator, value.denominator)
    f = float(value)
    if not math.isfinite(f):
        raise NonFinite(f"{f!r}")
    fr = Fraction(f)
    return Q(fr.numerator, fr.denominator)


def qarray(value: Any) -> Any:
    """Nested lists of exact rationals from nested sequences / numpy arrays of numbers."""
    if hasattr(value, "tolist") and not isinstance(value, (flint.fmpq, flint.fmpz)):
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        return [qarray(v) for v in value]
    return q(value)


def flat(a: Any) -> list:
    """The entries of a nested list, row by row."""
    if isinstance(a, (list, tuple)):
        return [e for v in a for e in flat(v)]
    return [a]


def sq(v: Sequence[flint.fmpq]) -> flint.fmpq:
    """‖v‖²."""
    return sum((e * e for e in v), Q(0))


def dotq(u: Sequence[flint.fmpq], v: Sequence[flint.fmpq]) -> flint.fmpq:
    return sum((a * b for a, b in zip(u, v, strict=True)), Q(0))


def sine_sq(u: Any, v: Any) -> flint.fmpq:
    """sin² of the angle between u and v (flattened): 1 − ⟨u,v⟩²/(‖u‖²‖v‖²); 1 if either is zero."""
    u, v = flat(u), flat(v)
    nu, nv = sq(u), sq(v)
    if nu == 0 or nv == 0:
        return Q(1)
    return 1 - dotq(u, v) ** 2 / (nu * nv)


def root(x: flint.fmpq) -> float:
    """√x as a float, for a nonnegative rational (the only rounding in a residual)."""
    if x < 0:
        raise ValueError("root of a negative rational")
    return math.sqrt(int(x.p) / int(x.q))


def sine(u: Any, v: Any) -> float:
    return root(sine_sq(u, v))


def bilinear(a: Sequence, M: Sequence[Sequence], b: Sequence) -> flint.fmpq:
    """aᵀ M b."""
    return sum((a[i] * M[i][j] * b[j] for i in range(len(a)) for j in range(len(b))), Q(0))


def incidence_sine(a: Sequence, M: Sequence[Sequence], b: Sequence) -> float:
    """|aᵀMb| / (‖a‖‖M‖‖b‖): the normalised value of a bilinear incidence (1 if M is zero)."""
    den = sq(a) * sq(flat(M)) * sq(b)
    if den == 0:
        return 1.0
    return root(bilinear(a, M, b) ** 2 / den)


def kernel(rows: Sequence[Sequence[flint.fmpq]]) -> list[list[flint.fmpq]]:
    """A basis of the right kernel of a rational matrix (from its reduced row echelon form)."""
    n = len(rows[0])
    R, rank = flint.fmpq_mat([list(r) for r in rows]).rref()
    pivots, r = [], 0
    for c in range(n):
        if r < rank and R[r, c] != 0:
            pivots.append(c)
            r += 1
    free = [c for c in range(n) if c not in pivots]
    basis = []
    for f in free:
        v = [Q(0)] * n
        v[f] = Q(1)
        for i, p in enumerate(pivots):
            v[p] = -R[i, f]
        basis.append(v)
    return basis


def rational_sqrt(x: flint.fmpq) -> flint.fmpq | None:
    """The exact square root of a rational square, else None."""
    if x < 0:
        return None
    p, d = flint.fmpz(x.p), flint.fmpz(x.q)
    sp, sd = p.isqrt(), d.isqrt()
    if sp * sp == p and sd * sd == d:
        return Q(int(sp), int(sd))
    return None


def text(x: flint.fmpq) -> str:
    """``"p/q"`` or ``"p"``."""
    return str(x.p) if x.q == 1 else f"{x.p}/{x.q}"


def texts(a: Any) -> Any:
    """Nested exact strings of a nested list of rationals."""
    if isinstance(a, (list, tuple)):
        return [texts(v) for v in a]
    return text(q(a))


def floats(a: Any) -> Any:
    """Nested float64 renderings (correctly rounded) of a nested list of rationals."""
    if isinstance(a, (list, tuple)):
        return [floats(v) for v in a]
    x = q(a)
    return int(x.p) / int(x.q)


def parse(a: Any) -> Any:
    """Nested rationals from nested exact strings (the corpus's own format: ``"p/q"`` or ``"p"``)."""
    if isinstance(a, list):
        return [parse(v) for v in a]
    if not isinstance(a, str):
        raise ValueError(f"expected an exact number string, got {type(a).__name__}")
    num, _, den = a.partition("/")
    return Q(int(num), int(den) if den else 1)


def fractions(a: Any) -> Any:
    """Nested `fractions.Fraction` of nested rationals (what an exact target receives)."""
    if isinstance(a, list):
        return [fractions(v) for v in a]
    return Fraction(int(a.p), int(a.q))
