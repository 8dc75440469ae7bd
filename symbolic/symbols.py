"""Symbols for a fully (or partly) symbolic M, with the names used everywhere in mvrank.

Names: image point of view i: ``x{i}_1, x{i}_2, x{i}_3``; line coimage: ``l{i}_1 …`` (the k-th extra line of a
view, k ≥ 2, is ``l{i}k{k}_1 …``); camera i ≥ 2: ``R{i}_11 … R{i}_33``, ``T{i}_1 … T{i}_3``; plane:
``pi1_1, pi1_2, pi1_3`` (π¹) and ``pi2`` (π²). View 1 is the reference Π₁ = [I, 0] (eq. 15).

`symbolic_inputs(pattern, make)` returns the features, motions and plane of eq. (50) with each symbol
made by `make(name)`; with `sympy.Symbol` they are sympy expressions, with a python-flint context's
generators they are `fmpq_mpoly`. Either way `mvrank.matrix.multiple_view_matrix` — the one definition
of M — builds the matrix.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import flint

from mvrank.geometry import Camera
from mvrank.linalg import Matrix
from mvrank.matrix import Feature, Pattern, multiple_view_matrix

if TYPE_CHECKING:
    import sympy  # imported where sympy objects are made: the rest runs on python-flint alone


def feature_name(kind: str, view: int, k: int = 1) -> str:
    """Base name of the k-th feature of `kind` in `view` (1-based): ``x2``, ``l3``, ``l3k2``."""
    base = "x" if kind == "point" else "l"
    return f"{base}{view}" if k == 1 else f"{base}{view}k{k}"


def symbol_names(pattern: Pattern) -> list[str]:
    """Every symbol a pattern's M uses, in a fixed order (view by view: features, then R, T; plane last)."""
    names = [f"{feature_name(pattern.d1, 1)}_{c}" for c in (1, 2, 3)]
    for i, kinds in enumerate(pattern.rows, start=2):
        if not kinds:
            continue
        counts: dict[str, int] = {}
        for kind in kinds:
            counts[kind] = counts.get(kind, 0) + 1
            names += [f"{feature_name(kind, i, counts[kind])}_{c}" for c in (1, 2, 3)]
        names += [f"R{i}_{r}{c}" for r in (1, 2, 3) for c in (1, 2, 3)] + [f"T{i}_{r}" for r in (1, 2, 3)]
    if pattern.plane:
        names += ["pi1_1", "pi1_2", "pi1_3", "pi2"]
    return names


def symbolic_camera(view: int, make: Callable[[str], Any]) -> Camera:
    """Π_i = [R_i, T_i] with entries ``R{i}_{rc}`` and ``T{i}_{r}`` made by `make`."""
    R = [[make(f"R{view}_{r}{c}") for c in (1, 2, 3)] for r in (1, 2, 3)]
    return Camera(R, [make(f"T{view}_{r}") for r in (1, 2, 3)])


def camera_values(cameras: list[Camera]) -> dict[str, Any]:
    """{``R{i}_{rc}``: …, ``T{i}_{r}``: …} for cameras[0] = Π_1 = [I, 0], cameras[i−1] = Π_i (i ≥ 2)."""
    values = {}
    for i, cam in enumerate(cameras[1:], start=2):
        for r in range(3):
            values[f"T{i}_{r + 1}"] = cam.T[r]
            for c in range(3):
                values[f"R{i}_{r + 1}{c + 1}"] = cam.R[r][c]
    return values


def symbolic_inputs(pattern: Pattern, make: Callable[[str], Any]):
    """(d1, rows, motions, plane) for `multiple_view_matrix`, every entry a symbol made by `make`."""

    def vec(base: str) -> list:
        return [make(f"{base}_{c}") for c in (1, 2, 3)]

    d1 = Feature(pattern.d1, vec(feature_name(pattern.d1, 1)))
    rows, motions = [], []
    for i, kinds in enumerate(pattern.rows, start=2):
        counts: dict[str, int] = {}
        group = []
        for kind in kinds:
            counts[kind] = counts.get(kind, 0) + 1
            group.append(Feature(kind, vec(feature_name(kind, i, counts[kind]))))
        rows.append(group)
        # an occluded view has no rows, so its camera is unused
        motions.append(symbolic_camera(i, make) if kinds else Camera([[0] * 3] * 3, [0] * 3))
    plane = [make("pi1_1"), make("pi1_2"), make("pi1_3"), make("pi2")] if pattern.plane else None
    return d1, rows, motions, plane


def sympy_matrix(pattern: Pattern) -> sympy.Matrix:
    """M (eq. 50) of `pattern` with every entry of images, cameras and plane a sympy symbol."""
    import sympy

    return sympy.Matrix(multiple_view_matrix(*symbolic_inputs(pattern, sympy.Symbol)))


def polynomial_ring(names: list[str], fixed: dict[str, Any] | None = None):
    """A python-flint ring in the symbols of `names` not in `fixed`, and `make(name)` for `symbolic_inputs`.

    Over ZZ (`fmpz_mpoly`) when every fixed value is an integer (or nothing is fixed), else over QQ
    (`fmpq_mpoly`). `make` returns a generator, or the fixed value for a fixed name.
    """
    fixed = fixed or {}
    free = [n for n in names if n not in fixed]
    integral = all(flint.fmpq(v).q == 1 for v in fixed.values())
    if not free:
        raise ValueError("every symbol is fixed: nothing is symbolic")
    ctx = (flint.fmpz_mpoly_ctx if integral else flint.fmpq_mpoly_ctx).get(tuple(free), "degrevlex")
    gens = dict(zip(free, ctx.gens(), strict=True))
    one = ctx.from_dict({(0,) * len(free): 1})
    consts = {n: one * (flint.fmpz(flint.fmpq(v).p) if integral else flint.fmpq(v)) for n, v in fixed.items()}

    def make(name: str):
        return gens[name] if name in gens else consts[name]

    return ctx, make


def flint_matrix(pattern: Pattern, fixed: dict[str, Any] | None = None) -> tuple[Matrix, Any]:
    """M (eq. 50) of `pattern` over python-flint polynomials, with its context.

    `fixed` gives numeric values to some symbols (for example rational cameras, symbolic images).
    """
    ctx, make = polynomial_ring(symbol_names(pattern), fixed)
    return multiple_view_matrix(*symbolic_inputs(pattern, make)), ctx
