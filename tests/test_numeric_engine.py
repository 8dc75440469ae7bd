"""The numeric engine: certified high precision, the float tolerance model, the batched track verdicts."""

import random
from math import lcm

import mpmath
import numpy as np
import pytest
from flint import fmpq

from mvrank.geometry import Camera
from mvrank.matrix import m_lp, m_p
from mvrank.numbers import to_float
from mvrank.numeric import scenes
from mvrank.numeric.batch import exact_point_ranks, float_point_verdicts
from mvrank.numeric.floatrank import data_scale
from mvrank.numeric.highprec import hp_rank
from mvrank.numeric.rank import exact_rank, float_evidence, mpmath_singular_values
from mvrank.numeric.verdict import rank_verdict


def _points(seed, m, moved=None):
    rng = random.Random(seed)
    cams = scenes.cameras(rng, m)
    xs = scenes.images(cams, scenes.point(rng))
    if moved is not None:
        xs[-1] = [xs[-1][0] + fmpq(1, 10**moved), *xs[-1][1:]]
    return cams, xs


@pytest.mark.parametrize("seed", range(6))
def test_hp_singular_values_agree_with_mpmath_svd(seed):
    rng = random.Random(seed)
    cams = scenes.cameras(rng, 10)
    L = scenes.line(rng)
    X = L.point(fmpq(2, 7), fmpq(1))
    for M in (m_p(scenes.images(cams, X), cams[1:]),
              m_lp(scenes.coimages(cams[:1], L)[0], scenes.images(cams, X)[1:], cams[1:])):
        h = hp_rank(M, 50)
        ref = mpmath_singular_values(M, 50)
        s1 = float(ref[0])
        for ball, r in zip(h.singular_values, ref, strict=True):
            assert abs(float(ball.mid()) - float(r)) <= 1e-40 * s1
        assert h.rank == exact_rank(M) and h.certified


@pytest.mark.parametrize("k", [1, 10, 20, 30, 40, 45, 50, 55, 60, 80, 99])
def test_hp_on_moved_images_is_never_wrong(k):
    """One image moved by exactly 10⁻ᵏ: the true rank is 2. dps 50 must say 2 (k ≤ 40) or 2/undecided (k > 40)."""
    for seed in range(4):
        cams, xs = _points(seed, 4, moved=k)
        M = m_p(xs, cams[1:])
        assert exact_rank(M) == 2
        h = hp_rank(M, 50)
        assert h.rank in ((2,) if k <= 40 else (2, None)), (k, seed, h)


def test_hp_on_exact_correspondence_is_certified_and_sees_what_floats_cannot():
    cams, xs = _points(3, 6)
    M = m_p(xs, cams[1:])
    h = hp_rank(M, 50)
    assert (h.rank, h.certified) == (1, True)
    cams, xs = _points(3, 6, moved=14)
    M = m_p(xs, cams[1:])
    fl = [[to_float(e) for e in row] for row in M]
    scale = data_scale(*_inputs(cams, xs))
    assert np.linalg.matrix_rank(np.array(fl)) == 1  # numpy's default tolerance: rank 1, wrong
    assert float_evidence(fl, scale).rank in (1, None)  # below float64's resolution: no float rule can see it
    h = hp_rank(M, 50)
    assert (h.rank, h.certified) == (2, True)


def _inputs(cams, xs):
    from mvrank.matrix import point

    return point(xs[0]), [[point(x)] for x in xs[1:]], cams[1:], None


def test_float_model_uses_the_data_scale_near_a_degeneracy():
    """Near the baseline M is tiny; a threshold relative to ‖M‖ would call rounding noise a violation."""
    from mvrank.geometry import cayley_rotation
    from mvrank.linalg import matvec

    d = [fmpq(1), fmpq(2), fmpq(-1)]

    def centred(s, c):
        R = cayley_rotation(s)
        return Camera(R, [-t for t in matvec(R, c)])

    cams = [scenes.reference()] + [centred([fmpq(1, 3), fmpq(0), fmpq(1, 5)], [fmpq(j + 1) * c for c in d])
                                   for j in range(3)]
    X = [fmpq(5) * c for c in d] + [fmpq(1)]
    X[1] += fmpq(1, 10**6)
    xs = scenes.images(cams, X)
    M = m_p(xs, cams[1:])
    assert exact_rank(M) == 1
    fx = [[to_float(c) for c in x] for x in xs]
    fcams = [Camera([[to_float(e) for e in r] for r in c.R], [to_float(t) for t in c.T]) for c in cams]
    Mf = m_p(fx, fcams[1:])
    ev = float_evidence(Mf, data_scale(*_inputs(fcams, fx)))
    assert ev.rank == 1, ev
    assert np.linalg.matrix_rank(np.array(Mf)) == 2  # numpy's tolerance, relative to ‖M‖, calls noise a mismatch


def test_rank_verdict_json_has_the_check_keys():
    cams, xs = _points(1, 4)
    from mvrank.matrix import pattern_of, point

    pat = pattern_of(point(xs[0]), [[point(x)] for x in xs[1:]])
    for precision in ("exact", 50, "float"):
        M = m_p(xs, cams[1:]) if precision != "float" else [[to_float(e) for e in r] for r in m_p(xs, cams[1:])]
        v = rank_verdict(M, pat, precision).to_json()
        assert {"instance", "case", "shape", "rank", "bounds", "verdict", "exact", "evidence"} <= set(v)
        assert v["rank"] == 1 and v["verdict"] == "holds"
    with pytest.raises(ValueError, match="precision"):
        rank_verdict(m_p(xs, cams[1:]), pat, 3)


def _integer(v):
    d = lcm(*(int(c.q) for c in v))
    return [int(c.p) * (d // int(c.q)) for c in v]


def test_batched_exact_and_float_agree_with_one_at_a_time():
    rng = random.Random(5)
    cams = scenes.cameras(rng, 7)
    tracks, truth = [], []
    for n in range(300):
        X = scenes.point(rng, at_infinity=(n % 7 == 3))
        xs = scenes.images(cams, X)
        if n % 3 == 1:
            xs[rng.randrange(7)] = scenes.mismatch(rng, xs[0])
        tracks.append([_integer(x) for x in xs])
        truth.append(exact_rank(m_p(xs, cams[1:])))
    T = np.array(tracks, dtype=np.int64)
    assert (exact_point_ranks(cams, T) == np.array(truth)).all()
    fcams = [Camera([[to_float(e) for e in r] for r in c.R], [to_float(t) for t in c.T]) for c in cams]
    got = float_point_verdicts(fcams, T.astype(float))["rank"]
    assert ((got == np.array(truth)) | (got == -1)).all() and (got == np.array(truth)).mean() > 0.99


def test_batched_exact_zero_rank_and_bad_input():
    rng = random.Random(2)
    cams = scenes.cameras(rng, 3)
    zeros = np.zeros((2, 3, 3), dtype=np.int64)
    assert (exact_point_ranks(cams, zeros) == 0).all()
    with pytest.raises(ValueError, match="integer array"):
        exact_point_ranks(cams, zeros.astype(float))
    with pytest.raises(ValueError, match="views"):
        exact_point_ranks(cams[:2], zeros)


def test_mpmath_reference_is_slow_but_agrees():
    cams, xs = _points(0, 3)
    ref = mpmath_singular_values(m_p(xs, cams[1:]), 30)
    assert float(ref[1]) < 1e-25 * float(ref[0])
    assert isinstance(ref[0], mpmath.mpf)


def test_clustered_singular_values_keep_enclosures():
    """Equal singular values (a squareful characteristic polynomial) and the mpmath fallback both enclose the truth."""
    import flint

    from mvrank.numeric.highprec import _approximate_eigenvalues

    M = [[fmpq(int(i == j)) for j in range(4)] for i in range(4)] + [[fmpq(0)] * 4]
    h = hp_rank(M, 30)
    assert (h.rank, h.certified) == (4, True)
    assert all(s.contains(1) for s in h.singular_values)
    old = flint.ctx.prec
    try:
        flint.ctx.prec = 300
        G = flint.arb_mat([[2, 1, 0], [1, 2, 0], [0, 0, 0]]) * flint.arb(1, 1e-60)
        balls = sorted(_approximate_eigenvalues(G), key=lambda b: b.mid())
        assert [b.contains(v) for b, v in zip(balls, (0, 1, 3), strict=True)] == [True, True, True]
        assert all(b.rad() < 1e-50 for b in balls)
    finally:
        flint.ctx.prec = old
