"""Exact points of the varieties of `mvrank.symbolic.multiview`, built directly from world points (not through the
elimination), and evaluation of {exponents: Fraction} polynomials there: shared by test_ideals and test_ideals_m2."""

from __future__ import annotations

import random
from collections.abc import Sequence

import flint

from mvrank.linalg import cross, dot, matvec

KINDS = ("points", "lines", "line-point", "point-line")


def rq(rng: random.Random) -> flint.fmpq:
    return flint.fmpq(rng.randint(-9, 9), rng.randint(1, 5))


def world_point(rng: random.Random, at_infinity: bool = False, plane: Sequence | None = None) -> list:
    """A random rational point of P³: [X, 1], [X, 0] with `at_infinity`, or a point of `plane` (π¹, π²)."""
    if plane is not None:
        from mvrank.symbolic.multiview import plane_basis

        X = matvec(plane_basis(plane), [rq(rng) for _ in range(3)])
        assert dot(plane, X) == 0
        return X
    return [rq(rng) for _ in range(3)] + [flint.fmpq(0 if at_infinity else 1)]


def variety_point(kind: str, cams: Sequence, X: list, Y: list, rng: random.Random) -> dict:
    """{image variable: value}: images Π_iX ("points"), coimages (Π_iX) × (Π_iY) ("lines"), a line through Π_1X and
    the images Π_iX, i ≥ 2 ("line-point", Lemma 3), or Π_1X and lines through the Π_iX ("point-line", eq. 41)."""
    if kind not in KINDS:
        raise ValueError(kind)
    values: dict = {}
    for i, cam in enumerate(cams, start=1):
        x = matvec(cam.P, X)
        if kind == "lines":
            f, base = cross(x, matvec(cam.P, Y)), "l"
        elif (kind == "line-point" and i == 1) or (kind == "point-line" and i > 1):
            f, base = cross(x, [rq(rng) for _ in range(3)]), "l"
        else:
            f, base = x, "x"
        for c in range(3):
            values[f"{base}{i}_{c + 1}"] = flint.fmpq(f[c])
    return values


def value(g: dict, ring: Sequence[str], point: dict) -> flint.fmpq:
    """The polynomial g ({exponents: Fraction} over `ring`) at `point` ({name: value})."""
    total = flint.fmpq(0)
    for e, c in g.items():
        term = flint.fmpq(c.numerator, c.denominator)
        for k, a in enumerate(e):
            if a:
                term *= flint.fmpq(point[ring[k]]) ** a
        total += term
    return total
