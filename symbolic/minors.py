"""Minors of M as polynomials (eqs. 51/52: rank(M) ≤ r ⇔ every (r+1)×(r+1) minor vanishes).

Computed in python-flint (`fmpz_mpoly`/`fmpq_mpoly`), never with `sympy.Matrix.det` + `expand`: a k×k
minor is expanded by Laplace along its first row, reusing the (k−1)×(k−1) minors of the rows below (they
are shared by many minors). Zero minors are dropped and the rest deduplicated up to sign and scalar: each
is stored normalised (primitive, positive leading coefficient in degrevlex) with the scale that gives back
the determinant. Each minor records its rows and columns and the views its rows come from.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from itertools import combinations
from typing import TYPE_CHECKING, Any

import flint

from mvrank.matrix import Pattern, RowLabel

if TYPE_CHECKING:
    import sympy  # imported where sympy objects are made: the rest runs on python-flint alone


@dataclass(frozen=True)
class Minor:
    """det M[rows, cols] = scale · poly, with poly normalised (primitive, positive leading coefficient)."""

    poly: Any
    scale: Any
    rows: tuple[int, ...]
    cols: tuple[int, ...]
    labels: tuple[RowLabel, ...]

    @property
    def det(self) -> Any:
        return self.poly * self.scale

    @property
    def views(self) -> tuple[int, ...]:
        """The views whose rows make the minor (1, the reference, always takes part through D_1; 0 = plane)."""
        return tuple(sorted({lab.view for lab in self.labels}))


@dataclass
class ConstraintSet:
    """The distinct nonzero minors of one selection of M, in a python-flint ring."""

    family: str
    equation: str
    pattern: Pattern
    ctx: Any
    size: int  # k: the minors are k×k
    minors: list[Minor]
    zeros: int = 0  # minors that vanished identically
    duplicates: int = 0  # minors equal to an earlier one up to sign and scalar
    notes: list[str] = field(default_factory=list)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self.ctx.names())

    def symbols(self) -> list[sympy.Symbol]:
        import sympy

        return [sympy.Symbol(n) for n in self.names]

    def to_sympy(self) -> list[sympy.Poly]:
        """The minors as `sympy.Poly` in the named symbols (the edge where sympy objects are handed out)."""
        gens = self.symbols()
        return [to_sympy_poly(m.poly, gens) for m in self.minors]


def to_sympy_poly(p: Any, gens: Sequence[sympy.Symbol]) -> sympy.Poly:
    """A python-flint polynomial as a `sympy.Poly` over ZZ or QQ in `gens`."""
    import sympy

    terms = {monom: sympy.Rational(int(flint.fmpq(c).p), int(flint.fmpq(c).q)) for monom, c in p.to_dict().items()}
    domain = "ZZ" if all(c.q == 1 for c in terms.values()) else "QQ"
    return sympy.Poly.from_dict(terms, *gens, domain=domain) if terms else sympy.Poly(0, *gens, domain=domain)


def _normalise(p: Any) -> tuple[Any, Any]:
    """(q, s) with p = s·q, q primitive (over ZZ) or monic (over QQ) with positive leading coefficient."""
    if not hasattr(p, "leading_coefficient"):  # a number: every nonzero one is proportional to 1
        return p**0, p
    lc = p.leading_coefficient()
    if isinstance(p, flint.fmpz_mpoly):
        c = p.content()
        s = c if lc > 0 else -c
        return p // s, s
    return p / lc, lc


def _bucket(p: Any) -> tuple[int, int]:
    """A cheap key; polynomials with the same key are compared with `==` (in C)."""
    return (len(p), p.total_degree()) if hasattr(p, "total_degree") else (0, 0)


class _Dets:
    """Determinants of square submatrices of M; those smaller than `size` are memoised (Laplace expansion)."""

    def __init__(self, M: Sequence[Sequence[Any]], size: int) -> None:
        self.M = M
        self.size = size
        self.memo: dict[tuple[tuple[int, ...], tuple[int, ...]], Any] = {}

    def det(self, rows: tuple[int, ...], cols: tuple[int, ...]) -> Any:
        if len(rows) == 1:
            return self.M[rows[0]][cols[0]]
        key = (rows, cols)
        if key in self.memo:
            return self.memo[key]
        first, rest = rows[0], rows[1:]
        total = self.M[first][cols[0]] - self.M[first][cols[0]]
        for j, c in enumerate(cols):
            a = self.M[first][c]
            if a == 0:
                continue
            sub = self.det(rest, cols[:j] + cols[j + 1:])
            if sub != 0:
                total = total + a * sub if j % 2 == 0 else total - a * sub
        if len(rows) < self.size:
            self.memo[key] = total
        return total


def minors(M: Sequence[Sequence[Any]], size: int, labels: Sequence[RowLabel],
           keep: Callable[[tuple[RowLabel, ...], tuple[int, ...]], bool] | None = None,
           row_sets: Iterable[tuple[int, ...]] | None = None) -> tuple[list[Minor], int, int]:
    """All nonzero size×size minors of M (those `keep` accepts), deduplicated: (minors, zeros, duplicates)."""
    nrows, ncols = len(M), len(M[0])
    dets = _Dets(M, size)
    seen: dict[tuple[int, int], list[Any]] = {}
    out: list[Minor] = []
    zeros = dups = 0
    for rows in (row_sets if row_sets is not None else combinations(range(nrows), size)):
        labs = tuple(labels[r] for r in rows)
        for cols in combinations(range(ncols), size):
            if keep is not None and not keep(labs, cols):
                continue
            d = dets.det(rows, cols)
            if d == 0:
                zeros += 1
                continue
            poly, scale = _normalise(d)
            bucket = seen.setdefault(_bucket(poly), [])
            if any(poly == q for q in bucket):
                dups += 1
                continue
            bucket.append(poly)
            out.append(Minor(poly, scale, rows, cols, labs))
    return out, zeros, dups
