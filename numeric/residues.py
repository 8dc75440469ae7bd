"""Array scalars for exact batched ranks: residues modulo a prime, and bounds on integer magnitudes.

The multiple-view matrix M (eq. 50) is written once, in `mvrank.matrix.multiple_view_matrix`, over any scalars
with ``+``, ``-``, ``*`` and unary ``-`` (its zeros are ``a - a``). To decide the exact ranks of N integer
matrices M at once (`mvrank.numeric.batch`), that same function runs over two scalar kinds defined here:

- `Residues`: N integers modulo a prime p < 2³⁰, held as one int64 NumPy array (one entry per track). An entry
  of M over `Residues` is the array of that entry of all N integer matrices, modulo p.
- `Bound`: an upper bound on |x| for an integer x, with the arithmetic of bounds (|a ± b| ≤ |a| + |b|,
  |ab| = |a|·|b|). Over `Bound`, the same function gives a bound on every entry of M from bounds on the data,
  for the Hadamard bound on its minors that says how many primes certify the rank.

Lazy reduction. ``x % p`` on int64 arrays costs several multiplications, so a `Residues` value is *any*
representative of its residue class, not necessarily the one in [0, p), and carries an exact Python-int
`bound` with |values| ≤ bound. Each operation computes the result's bound first (|a ± b| ≤ bound_a + bound_b,
|ab| ≤ bound_a·bound_b) and, only when it could exceed the int64 range (2⁶³ − 1), reduces an operand modulo p
(largest bound first) until it cannot. This is safe because (i) the bounds are exact integers, so int64 never
wraps around, and every int64 result is the exact integer result; (ii) reducing a representative modulo p does
not change its residue class, so the operand can be replaced in place (later uses profit from the reduction);
(iii) after reducing both operands (bounds ≤ p − 1 < 2³⁰) a sum is below 2³¹ and a product below 2⁶⁰, so every
operation can be carried out. Python-int operands are taken modulo p (as the representative of least absolute
value).
"""

from __future__ import annotations

from typing import Any

import numpy as np

INT64_MAX = 2**63 - 1
MAX_PRIME = 2**30


def symmetric(c: int, p: int) -> int:
    """The representative of c mod p of least absolute value (|r| ≤ p // 2)."""
    r = c % p
    return r - p if r > p // 2 else r


class Residues:
    """N integers modulo a prime p (2 ≤ p < 2³⁰) as an int64 array with an exact bound on its magnitudes.

    Supports ``+``, ``-``, ``*`` with another `Residues` modulo the same p or a Python int (either order) and
    unary ``-``, so that `multiple_view_matrix` (eq. 50) runs over it unchanged; operands broadcast as NumPy
    arrays do. Reduction modulo p is lazy (see the module docstring): `values` is some representative with
    |values| ≤ `bound` ≤ 2⁶³ − 1; `reduced()` gives the representatives in [0, p).
    """

    __slots__ = ("bound", "p", "values")
    __array_ufunc__ = None  # NumPy operands defer to the reflected operators below instead of looping over us

    def __init__(self, values: Any, p: int, bound: int | None = None) -> None:
        if isinstance(p, bool) or not isinstance(p, int) or not 2 <= p < MAX_PRIME:
            raise ValueError(f"p: expected a prime 2 <= p < 2**30, got {p!r}")
        arr = np.asarray(values)
        if arr.dtype != np.int64:
            raise ValueError(f"values: expected an int64 array, got dtype {arr.dtype}")
        if bound is None:
            bound = max(-int(arr.min()), int(arr.max()), 0) if arr.size else 0
            if bound > INT64_MAX:  # −2⁶³ is representable but not its negation: take residues
                arr, bound = arr % p, p - 1
        elif isinstance(bound, bool) or not isinstance(bound, int) or not 0 <= bound <= INT64_MAX:
            raise ValueError(f"bound: expected an integer 0 <= bound <= 2**63 - 1, got {bound!r}")
        self.values: np.ndarray | int = arr
        self.p = p
        self.bound = bound

    @classmethod
    def _raw(cls, values: np.ndarray | int, p: int, bound: int) -> Residues:
        """A result of the arithmetic (no checks: the caller's bound is exact)."""
        r = object.__new__(cls)
        r.values, r.p, r.bound = values, p, bound
        return r

    def _operand(self, other: object) -> Residues | None:
        if isinstance(other, Residues):
            if other.p != self.p:
                raise ValueError(f"residues modulo {self.p} and {other.p} do not combine")
            return other
        if isinstance(other, int | np.integer) and not isinstance(other, bool | np.bool_):
            r = symmetric(int(other), self.p)
            return Residues._raw(r, self.p, abs(r))
        return None

    def _reduce(self) -> None:
        """Replace the representatives by those in [0, p) (same residues; in place, so later uses profit)."""
        if self.bound >= self.p:
            self.values = self.values % self.p
            self.bound = self.p - 1

    def reduced(self) -> np.ndarray:
        """The representatives in [0, p), as an int64 array (kept: later uses see reduced values)."""
        self.values = np.asarray(self.values % self.p, dtype=np.int64)
        self.bound = self.p - 1
        return self.values

    @staticmethod
    def _fit(a: Residues, b: Residues, product: bool) -> int:
        """Reduce a and/or b (largest bound first) until the result's bound fits int64; return that bound."""
        while True:
            bound = a.bound * b.bound if product else a.bound + b.bound
            if bound <= INT64_MAX:
                return bound
            (a if a.bound >= b.bound else b)._reduce()

    def __add__(self, other: object) -> Residues:
        o = self._operand(other)
        if o is None:
            return NotImplemented
        bound = self._fit(self, o, False)
        return Residues._raw(self.values + o.values, self.p, bound)

    __radd__ = __add__

    def __sub__(self, other: object) -> Residues:
        if other is self:  # a − a = 0 exactly (this is how eq. 50 writes its zeros)
            return Residues._raw(np.zeros_like(self.values), self.p, 0)
        o = self._operand(other)
        if o is None:
            return NotImplemented
        bound = self._fit(self, o, False)
        return Residues._raw(self.values - o.values, self.p, bound)

    def __rsub__(self, other: object) -> Residues:
        o = self._operand(other)
        if o is None:
            return NotImplemented
        bound = self._fit(o, self, False)
        return Residues._raw(o.values - self.values, self.p, bound)

    def __mul__(self, other: object) -> Residues:
        o = self._operand(other)
        if o is None:
            return NotImplemented
        bound = self._fit(self, o, True)
        return Residues._raw(self.values * o.values, self.p, bound)

    __rmul__ = __mul__

    def __neg__(self) -> Residues:
        return Residues._raw(-self.values, self.p, self.bound)  # |values| ≤ 2⁶³ − 1, so −values cannot wrap

    def __repr__(self) -> str:
        return f"Residues({self.values!r}, p={self.p}, bound={self.bound})"


class Bound:
    """An upper bound on |x| for one integer x, with the arithmetic of bounds.

    ``a ± b`` is bounded by a + b, ``a·b`` by a·b, ``−a`` by a, and ``a − a`` (the same object: the same integer)
    is 0. A Python int operand is bounded by its absolute value. Over `Bound`, `multiple_view_matrix` (eq. 50)
    bounds every entry of the integer M from bounds on the features, cameras and plane.
    """

    __slots__ = ("value",)

    def __init__(self, value: int) -> None:
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            raise ValueError(f"value: expected an integer >= 0, got {value!r}")
        self.value = value

    @staticmethod
    def _of(other: object) -> int | None:
        if isinstance(other, Bound):
            return other.value
        if isinstance(other, int | np.integer) and not isinstance(other, bool | np.bool_):
            return abs(int(other))
        return None

    def __add__(self, other: object) -> Bound:
        o = self._of(other)
        return NotImplemented if o is None else Bound(self.value + o)

    __radd__ = __add__

    def __sub__(self, other: object) -> Bound:
        if other is self:
            return Bound(0)
        return self.__add__(other)

    __rsub__ = __add__

    def __mul__(self, other: object) -> Bound:
        o = self._of(other)
        return NotImplemented if o is None else Bound(self.value * o)

    __rmul__ = __mul__

    def __neg__(self) -> Bound:
        return self

    def __repr__(self) -> str:
        return f"Bound({self.value})"
