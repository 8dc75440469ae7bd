"""One table of scenes run against every scalar backend of the same M (the SymPy test_determinant.py way).

Backends: python-flint rationals (exact), sympy (exact), mpmath at 50 digits, NumPy float64, and python-flint
polynomials (M built over fmpq_mpoly, then evaluated at the scene) — all through the one definition, eq. (50).
"""

import flint
import pytest
import sympy
from scene_table import TABLE, build

from mvrank.matrix import multiple_view_matrix, pattern_of
from mvrank.numbers import to_float
from mvrank.numeric.rank import exact_rank, float_rank, mpmath_rank, sympy_rank
from mvrank.symbolic.symbols import flint_matrix, symbol_names, symbolic_inputs

SEEDS = (0, 1, 2)


def _values(d1, rows, motions, plane):
    """Scene values keyed by the symbol names of mvrank.symbolic.symbols (same traversal order)."""
    pat = pattern_of(d1, rows, plane is not None)
    flat = list(d1.vector)
    for group, cam in zip(rows, motions, strict=True):
        if group:
            for f in group:
                flat += f.vector
            flat += [e for r in cam.R for e in r] + list(cam.T)
    if plane is not None:
        flat += list(plane)
    names = symbol_names(pat)
    assert len(names) == len(flat)
    return pat, dict(zip(names, flat, strict=True))


BACKENDS = {
    "flint": lambda M: exact_rank(M),
    "sympy": lambda M: sympy_rank([[sympy.Rational(int(e.p), int(e.q)) for e in row] for row in M]),
    "mpmath-50": lambda M: mpmath_rank(M, dps=50).rank,
    "float64": lambda M: float_rank([[to_float(e) for e in row] for row in M]).rank,
}


@pytest.mark.parametrize("backend", sorted(BACKENDS))
@pytest.mark.parametrize("name", sorted(TABLE))
def test_every_backend_gives_the_paper_rank(name, backend):
    for seed in SEEDS:
        d1, rows, motions, plane, expected = build(name, seed)
        M = multiple_view_matrix(d1, rows, motions, plane)
        assert BACKENDS[backend](M) == expected, (name, seed, backend)


@pytest.mark.parametrize("name", sorted(TABLE))
def test_polynomial_backend_evaluates_to_the_same_matrix(name):
    """M over python-flint polynomials, evaluated at the scene, is entry for entry the exact M."""
    d1, rows, motions, plane, expected = build(name, 0)
    pat, values = _values(d1, rows, motions, plane)
    Mpoly, ctx = flint_matrix(pat)  # over ZZ: fmpz_mpoly
    qq = flint.fmpq_mpoly_ctx.get(ctx.names(), "degrevlex")
    point = [values[n] for n in symbol_names(pat)]
    evaluated = [[qq.from_dict(e.to_dict())(*point) for e in row] for row in Mpoly]
    assert evaluated == multiple_view_matrix(d1, rows, motions, plane)
    assert exact_rank(evaluated) == expected
    # and over sympy symbols, substituted
    Msym = sympy.Matrix(multiple_view_matrix(*symbolic_inputs(pat, sympy.Symbol)))
    subs = {sympy.Symbol(k): sympy.Rational(int(v.p), int(v.q)) for k, v in values.items()}
    assert Msym.xreplace(subs).rank() == expected


def test_float_backend_misses_a_1e_30_mismatch_that_exact_backends_see():
    """Why exact first: moving one image by 1e-30 raises the exact rank to 2; float64 cannot see it."""
    from flint import fmpq

    d1, rows, motions, plane, _ = build("generic_points", 0)
    x = list(rows[-1][0].vector)
    x[0] += fmpq(1, 10**30)
    rows[-1] = [type(rows[-1][0])("point", x)]
    M = multiple_view_matrix(d1, rows, motions, plane)
    assert exact_rank(M) == 2
    assert mpmath_rank(M, dps=50).rank == 2
    assert float_rank([[to_float(e) for e in row] for row in M]).rank == 1
