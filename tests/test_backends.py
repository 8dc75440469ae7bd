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
from mvrank.numeric.floatrank import data_scale
from mvrank.numeric.rank import exact_rank, float_evidence, hp_evidence, mpmath_evidence, sympy_rank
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


def _convert(d1, rows, motions, plane, f):
    """The scene's inputs in another number type: the same eq. (50) then builds M over those numbers."""
    from mvrank.geometry import Camera
    from mvrank.matrix import Feature

    feat = lambda x: Feature(x.kind, [f(c) for c in x.vector])  # noqa: E731
    return (feat(d1), [[feat(x) for x in group] for group in rows],
            [Camera([[f(e) for e in r] for r in c.R], [f(t) for t in c.T]) for c in motions],
            None if plane is None else [f(c) for c in plane])


def _mpf(q):
    import mpmath

    with mpmath.workdps(50):
        return mpmath.mpf(int(q.p)) / int(q.q)


def _sym(q):
    return sympy.Rational(int(q.p), int(q.q))


def _rank_with(backend, inputs):
    if backend == "flint":
        return exact_rank(multiple_view_matrix(*inputs))
    if backend == "arb-50":  # certified ball arithmetic on the exact M
        return hp_evidence(multiple_view_matrix(*inputs), 50).rank
    if backend == "sympy":
        return sympy_rank(multiple_view_matrix(*_convert(*inputs, _sym)))
    scale = data_scale(*inputs)
    if backend == "mpmath-50":  # M over mpmath numbers of 50 digits, the tolerance model at u = 1e-50
        import mpmath

        with mpmath.workdps(50):
            return mpmath_evidence(multiple_view_matrix(*_convert(*inputs, _mpf)), 50, scale).rank
    return float_evidence(multiple_view_matrix(*_convert(*inputs, to_float)), scale).rank


BACKENDS = ("arb-50", "flint", "float64", "mpmath-50", "sympy")


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("name", sorted(TABLE))
def test_every_backend_gives_the_paper_rank(name, backend):
    for seed in SEEDS:
        d1, rows, motions, plane, expected = build(name, seed)
        assert _rank_with(backend, (d1, rows, motions, plane)) == expected, (name, seed, backend)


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
    """Why exact first: moving one image by 1e-30 raises the exact rank to 2; float64 cannot see it (it calls the
    rank 1, as the tolerance model must: the move is far below the rounding of the data); 50 digits certify 2."""
    from flint import fmpq

    d1, rows, motions, plane, _ = build("generic_points", 0)
    x = list(rows[-1][0].vector)
    x[0] += fmpq(1, 10**30)
    rows[-1] = [type(rows[-1][0])("point", x)]
    M = multiple_view_matrix(d1, rows, motions, plane)
    assert exact_rank(M) == 2
    assert hp_evidence(M, 50).rank == 2
    assert float_evidence([[to_float(e) for e in row] for row in M], data_scale(d1, rows, motions, plane)).rank == 1
