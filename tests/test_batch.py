"""Batched verdicts (mvrank.numeric.batch): M (eq. 50) built by the one `multiple_view_matrix` over array scalars.

For every generated kind, a group of tracks sharing the scene's cameras (the scene, rescaled copies, copies with
mismatched or zero features, per-track planes) gets, track by track, exactly the verdict of the one-at-a-time
path: `rank_verdict(M, pattern, "exact")` and `rank_verdict(*float_matrix(...), "float")` (σ and δ bitwise).
The residue scalar is checked against Python integer arithmetic, with operands up to the int64 limit.
"""

from __future__ import annotations

import random

import numpy as np
import pytest
from flint import fmpq
from hypothesis import given, settings
from hypothesis import strategies as st

from mvrank.features import Line3, plane_through
from mvrank.geometry import Camera
from mvrank.matrix import Feature, Pattern, multiple_view_matrix
from mvrank.numbers import to_float
from mvrank.numeric import scenes
from mvrank.numeric.batch import (
    PRIMES,
    exact_point_ranks,
    exact_ranks,
    float_point_verdicts,
    float_verdicts,
    integer_camera,
)
from mvrank.numeric.floatrank import GAMMA, UNIT, InexactOverflow, float_matrix, float_singular_values
from mvrank.numeric.residues import INT64_MAX, Bound, Residues
from mvrank.numeric.scenes import KINDS, all_kinds, generate, mismatch, primitive
from mvrank.numeric.verdict import rank_verdict


def _slot_vectors(scene) -> list[list[fmpq]]:
    """D_1 and every stacked feature, each as coprime integers (homogeneous: the rank is unchanged)."""
    return [primitive(scene.d1.vector)] + [primitive(f.vector) for stack in scene.rows for f in stack]


def _variants(scene, rng: random.Random) -> list[list[list[fmpq]]]:
    """The scene's track, a rescaled copy (same rank), copies with one or two mismatched features (Remark 2) and
    one with a zero feature: tracks for the same cameras whose ranks differ."""
    base = _slot_vectors(scene)
    scales = [rng.choice((-5, -3, -1, 2, 7)) for _ in base]
    out = [base, [[c * k for c in v] for v, k in zip(base, scales, strict=True)]]
    for n_moved in (1, 1, 1, 2):
        track = [list(v) for v in base]
        for s in rng.sample(range(len(base)), min(n_moved, len(base))):
            track[s] = primitive(mismatch(rng, track[s]))
        out.append(track)
    zero = [list(v) for v in base]
    zero[rng.randrange(len(base))] = [fmpq(0)] * 3
    out.append(zero)
    return out


def _array(tracks) -> np.ndarray:
    return np.array([[[int(c) for c in v] for v in track] for track in tracks], dtype=np.int64)


def _split(pattern: Pattern, track) -> tuple[Feature, list[list[Feature]]]:
    """D_1 and the stacks of one track (slot 0, then each view's stack in order)."""
    d1 = Feature(pattern.d1, list(track[0]))
    rows, s = [], 1
    for kinds in pattern.rows:
        rows.append([Feature(k, list(track[s + j])) for j, k in enumerate(kinds)])
        s += len(kinds)
    return d1, rows


def _one_at_a_time(pattern: Pattern, track, motions, plane):
    """(exact rank, float rank or None, σ, δ) from the single paths, for one track."""
    d1, rows = _split(pattern, track)
    exact = rank_verdict(multiple_view_matrix(d1, rows, motions, plane), pattern, "exact").rank
    M_float, scale = float_matrix(d1, rows, motions, plane)
    v = rank_verdict(M_float, pattern, "float", scale)
    return exact, v.rank, float_singular_values(M_float), GAMMA * UNIT * scale


def _check_batch(pattern: Pattern, motions, tracks, plane=None, planes=None) -> np.ndarray:
    """Batched exact and float verdicts equal the one-at-a-time verdicts, track by track (σ and δ bitwise)."""
    F = _array(tracks)
    P = None if planes is None else np.array([[int(c) for c in pi] for pi in planes], dtype=np.int64)
    shared = plane if planes is None else P
    exact = exact_ranks(pattern, motions, F, shared)
    fl = float_verdicts(pattern, motions, F, shared)
    for i, track in enumerate(tracks):
        pi = plane if planes is None else [fmpq(int(c)) for c in planes[i]]
        r_exact, r_float, sigma, delta = _one_at_a_time(pattern, track, motions, pi)
        assert exact[i] == r_exact, (pattern.text(), i, exact[i], r_exact)
        assert fl["rank"][i] == (-1 if r_float is None else r_float), (pattern.text(), i)
        assert np.array_equal(fl["sigma"][i], sigma), (pattern.text(), i)
        assert fl["delta"][i] == delta, (pattern.text(), i)
    return exact


def _small_k(kind: str) -> dict:
    return {"k": 3} if "k" in KINDS[kind].params else {}


@pytest.mark.parametrize("kind", all_kinds())
def test_every_kind_batched_equals_one_at_a_time(kind):
    spec = KINDS[kind]
    ranks = set()
    for seed in (0, 1, 2):
        for m in sorted({spec.min_m, min(spec.min_m + 2, scenes.MAX_VIEWS)}):
            scene = generate(kind, seed, m, **_small_k(kind))
            rng = random.Random(f"batch:{kind}:{seed}:{m}")
            tracks = _variants(scene, rng)
            got = _check_batch(scene.pattern, scene.motions, tracks, plane=scene.plane)
            assert got[0] == got[1] == scene.expected_rank  # the scene itself, and rescaled
            ranks |= set(got.tolist())
            if scene.plane is not None:  # the same tracks with a plane per track, some moved off π
                planes = [primitive(scene.plane)] * 3 + [primitive(mismatch(rng, scene.plane))
                                                         for _ in tracks[3:]]
                _check_batch(scene.pattern, scene.motions, tracks, planes=planes)
    assert len(ranks) >= 2  # the batch is not uniform: mismatched and zero features change the rank


def _cams(seed: int, m: int):
    return scenes.cameras(random.Random(seed), m)


def test_line_tracks_mismatched_get_the_higher_rank():
    """M_l (eq. 23): coimages of lines have rank 1; a coimage plane missing the line gives rank 2."""
    rng = random.Random(11)
    cams = _cams(11, 5)
    tracks, mismatched = [], []
    for n in range(40):
        ls = [primitive(l) for l in scenes.coimages(cams, scenes.line(rng))]
        if n % 3 == 1:
            j = rng.randrange(1, 5)
            ls[j] = primitive(mismatch(rng, ls[j]))
        tracks.append(ls)
        mismatched.append(n % 3 == 1)
    pattern = Pattern.parse("l/l/l/l/l")
    got = _check_batch(pattern, cams[1:], tracks)
    assert (got == np.where(mismatched, 2, 1)).all()
    assert (exact_ranks("l/l/l/l/l", cams[1:], _array(tracks)) == got).all()  # the pattern as text


def test_point_on_line_tracks():
    """M_lp (eq. 33): a point on the line has rank 2; its image moved off the line's preimage plane, rank 3."""
    rng = random.Random(12)
    cams = _cams(12, 4)
    tracks, mismatched = [], []
    for n in range(30):
        L = scenes.line(rng)
        X = L.point(scenes.rational(rng), fmpq(1))
        xs = [primitive(x) for x in scenes.images(cams, X)]
        track = [primitive(scenes.coimages(cams[:1], L)[0])] + xs[1:]
        if n % 2:
            track[2] = primitive(mismatch(rng, track[2]))
        tracks.append(track)
        mismatched.append(n % 2 == 1)
    got = _check_batch(Pattern.parse("l/x/x/x"), cams[1:], tracks)
    assert (got == np.where(mismatched, 3, 2)).all()


def test_planar_points_shared_and_per_track_plane():
    """M_p with the plane row (44, 53): points on π have rank 1; with the plane row, a point off π has rank 2."""
    rng = random.Random(13)
    cams = _cams(13, 4)
    A, B, C = (scenes.point(rng) for _ in range(3))
    pi = plane_through(A, B, C)
    tracks, off = [], []
    for n in range(24):
        a, b = scenes.rational(rng), scenes.rational(rng)
        X = [a * p + b * q + r for p, q, r in zip(A, B, C, strict=True)]
        if n % 4 == 3:
            X[0] += fmpq(1, 3)
        tracks.append([primitive(x) for x in scenes.images(cams, X)])
        off.append(n % 4 == 3)
    pattern = Pattern.parse("x/x/x/x", plane=True)
    got = _check_batch(pattern, cams[1:], tracks, plane=pi)
    assert (got == np.where(off, 2, 1)).all()
    planes = [primitive(pi)] * 12 + [primitive(mismatch(rng, pi)) for _ in range(12)]
    got = _check_batch(pattern, cams[1:], tracks, planes=planes)
    assert (got[:12] == np.where(off[:12], 2, 1)).all() and (got[12:] == 2).all()


def test_occluded_views_and_several_features_per_view():
    """Empty stacks add no rows (Remark 2); several lines through the point stack in one view (M_pl, eq. 39)."""
    rng = random.Random(14)
    cams = _cams(14, 5)
    tracks = []
    for n in range(12):
        X = scenes.point(rng)
        xs = [primitive(x) for x in scenes.images(cams, X)]
        through = [Line3(X, scenes.point(rng)) for _ in range(2)]
        l3 = [primitive(scenes.coimages(cams, L)[2]) for L in through]
        track = [xs[0], xs[1], *l3, xs[4]]
        if n % 3 == 2:
            track[2] = primitive(mismatch(rng, track[2]))
        tracks.append(track)
    got = _check_batch(Pattern.parse("x/x/l+l/-/x"), cams[1:], tracks)
    assert (got == np.array([2 if n % 3 == 2 else 1 for n in range(12)])).all()


def test_point_tracks_large_integers_need_lazy_reduction():
    """Integers near the int64 limit: the residues reduce lazily and more primes are used; ranks stay exact."""
    rng = random.Random(15)
    cams = _cams(15, 4)
    tracks = []
    for n in range(10):
        xs = [primitive(x) for x in scenes.images(cams, scenes.point(rng))]
        big = fmpq(rng.randrange(2**50, 2**61))
        xs = [[c * big for c in x] if max(abs(int(c)) for c in x) * big < 2**62 else x for x in xs]
        if n % 2:
            xs[3] = [xs[3][0] + 1, *xs[3][1:]]
        tracks.append(xs)
    assert np.abs(_array(tracks)).max() > 2**55
    got = _check_batch(Pattern.parse("x/x/x/x"), cams[1:], tracks)
    assert (got == np.array([2 if n % 2 else 1 for n in range(10)])).all()
    assert (exact_point_ranks(cams, _array(tracks)) == got).all()


def test_zero_tracks_empty_batch_and_int_extremes():
    cams = _cams(2, 3)
    assert exact_ranks("x/x/x", cams[1:], np.zeros((0, 3, 3), dtype=np.int64)).shape == (0,)
    assert float_verdicts("x/x/x", cams[1:], np.zeros((0, 3, 3)))["rank"].shape == (0,)
    F = np.zeros((2, 3, 3), dtype=np.int64)
    F[1] = [[-(2**63), 1, 0], [0, 1, 0], [1, 0, 0]]  # −2⁶³ has no int64 negation: taken modulo p
    tracks = [[[fmpq(int(c)) for c in v] for v in t] for t in F]
    pattern = Pattern.parse("x/x/x")
    want = [rank_verdict(multiple_view_matrix(*_split(pattern, t), cams[1:]), pattern, "exact").rank for t in tracks]
    assert exact_ranks(pattern, cams[1:], F).tolist() == want


def test_float_point_verdicts_equal_the_single_path_bitwise():
    rng = random.Random(16)
    cams = _cams(16, 6)
    fcams = [Camera([[to_float(e) for e in r] for r in c.R], [to_float(t) for t in c.T]) for c in cams]
    tracks = [[primitive(x) for x in scenes.images(cams, scenes.point(rng))] for _ in range(20)]
    F = _array(tracks).astype(float) * 1e-3  # not integers: float data of another implementation
    got = float_point_verdicts(fcams, F)
    pattern = Pattern.parse("x/x/x/x/x/x")
    for i in range(20):
        d1, rows = _split(pattern, F[i])
        M, scale = float_matrix(d1, rows, fcams[1:])
        assert np.array_equal(got["sigma"][i], float_singular_values(M))
        assert got["delta"][i] == GAMMA * UNIT * scale
        r = rank_verdict(M, pattern, "float", scale).rank
        assert got["rank"][i] == (-1 if r is None else r) == 1


def test_float_overflow_names_the_track():
    cams = _cams(3, 3)
    F = np.ones((3, 3, 3))
    F[2, 1] = [1e200, 1e200, 1]
    with pytest.raises(InexactOverflow, match=r"features\[2\]"):
        float_verdicts("x/x/x", cams[1:], F)


def test_bad_arguments_raise_value_errors_naming_them():
    cams = _cams(4, 3)
    F = np.ones((2, 3, 3), dtype=np.int64)
    huge = Camera([[2**200 + i + 3 * j for j in range(3)] for i in range(3)], [2**200, 1, 2])
    cases = [
        (lambda: exact_ranks("x/x/x", cams[1:], F.astype(float)), "features: expected an integer array"),
        (lambda: exact_ranks("x/x/x", cams[1:], F[:, :, :2]), "features: expected an integer array"),
        (lambda: exact_ranks("x/x/x", cams[1:], F[:, :2]), "features: the pattern 'x/x/x' has 3 feature slots"),
        (lambda: exact_ranks("x/x+l/x", cams[1:], F), "features: the pattern 'x/x\\+l/x' has 4 feature slots"),
        (lambda: exact_ranks("x/x/x", cams[1:2], F), "motions: the pattern 'x/x/x' has 2 views"),
        (lambda: exact_ranks("x/x", [object()], F[:, :2]), "motions\\[0\\]: expected a mvrank.geometry.Camera"),
        (lambda: exact_ranks("x/q/x", cams[1:], F), "pattern 'x/q/x'"),
        (lambda: exact_ranks(3, cams[1:], F), "pattern: expected a Pattern"),
        (lambda: exact_ranks(Pattern.parse("x/x/x", plane=True), cams[1:], F), "plane: the pattern"),
        (lambda: exact_ranks(Pattern.parse("x/x/x"), cams[1:], F, [1, 0, 0, 1]), "plane: the pattern"),
        (lambda: exact_ranks("x/x/x", cams[1:], F, np.ones((3, 4), dtype=np.int64)), "plane: expected"),
        (lambda: exact_ranks("x/x/x", cams[1:], F, [1, 2, 3]), "plane: expected"),
        (lambda: exact_ranks("x/x/x", cams[1:], F, [1, 2, 3, 0.5]), "plane\\[3\\]: expected an exact rational"),
        (lambda: exact_ranks("x/x/x", [Camera(c.R, [0.5, 0, 0]) for c in cams[1:]], F),
         "motions\\[0\\].T\\[0\\]: expected an exact rational"),
        (lambda: exact_ranks("l/l/l/l/l", [huge] * 4, np.full((2, 5, 3), 2**62, dtype=np.int64)),
         "features: the integers are too large for the built-in primes"),
        (lambda: exact_ranks("x/x/x", cams[1:], np.full((2, 3, 3), 2**63 + 5, dtype=np.uint64)),
         "features: integers beyond the int64 range"),
        (lambda: float_verdicts("x/x/x", cams[1:], F.astype(complex)), "features: expected a real array"),
        (lambda: float_verdicts("x/x/x", cams[1:], F[:, :2]), "features: the pattern"),
        (lambda: float_verdicts("x/x/x", cams[1:], F.astype(float), np.ones((2, 3))), "plane: expected"),
        (lambda: exact_point_ranks([cams[1], *cams[1:]], F), "cameras\\[0\\]: expected \\[I, 0\\]"),
        (lambda: float_point_verdicts(cams, F[:, :2]), "tracks: 2 views but 3 cameras"),
    ]
    for call, message in cases:
        with pytest.raises(ValueError, match=message):
            call()


def test_the_prime_list_is_large_enough_and_prime():
    import flint

    assert all(flint.fmpz(p).is_prime() and p < 2**30 for p in PRIMES) and len(set(PRIMES)) == len(PRIMES)


# --- the residue scalar ---------------------------------------------------------------------------------

P = st.sampled_from([PRIMES[0], PRIMES[-1], 1_000_003, 2, 3])
INT64 = st.integers(-(2**63) + 1, 2**63 - 1)
EXPONENTS = st.sampled_from([0, 1, 20, 31, 32, 40, 61, 62, 63])


@st.composite
def residue_arrays(draw, p):
    """Values with |v| ≤ 2^e − 1 for a drawn e (up to the int64 limit), and a bound at or above their maximum."""
    e = draw(EXPONENTS)
    top = min(2**e - 1, INT64_MAX) if e else 0
    values = draw(st.lists(st.integers(-top, top), min_size=4, max_size=4))
    slack = draw(st.integers(0, INT64_MAX - top))
    bound = max(abs(v) for v in values) if draw(st.booleans()) else top + slack
    return Residues(np.array(values, dtype=np.int64), p, bound), values


OPS = st.lists(st.tuples(st.sampled_from(["+", "-", "*", "r+", "r-", "r*", "neg", "sub-self"]),
                         st.integers(0, 2), INT64 | st.integers(-(2**70), 2**70)), min_size=1, max_size=12)


@settings(max_examples=300)
@given(P.flatmap(lambda p: st.tuples(st.just(p), residue_arrays(p), residue_arrays(p), residue_arrays(p), OPS)))
def test_residues_agree_with_python_integers(case):
    p, *arrays, ops = case
    held = [r for r, _ in arrays]
    exact = [list(v) for _, v in arrays]
    for op, j, c in ops:
        a, x = held[j], exact[j]
        b, y = held[(j + 1) % 3], exact[(j + 1) % 3]
        if op == "+":
            r, z = a + b, [u + v for u, v in zip(x, y, strict=True)]
        elif op == "-":
            r, z = a - b, [u - v for u, v in zip(x, y, strict=True)]
        elif op == "*":
            r, z = a * b, [u * v for u, v in zip(x, y, strict=True)]
        elif op == "r+":
            r, z = (c + a, [c + u for u in x]) if j else (a + c, [u + c for u in x])
        elif op == "r-":
            r, z = (c - a, [c - u for u in x]) if j else (a - c, [u - c for u in x])
        elif op == "r*":
            r, z = (c * a, [c * u for u in x]) if j else (a * c, [u * c for u in x])
        elif op == "neg":
            r, z = -a, [-u for u in x]
        else:
            r, z = a - a, [0] * len(x)
        assert isinstance(r, Residues) and r.bound <= INT64_MAX
        assert all(abs(int(v)) <= r.bound for v in np.broadcast_to(r.values, (4,)))
        assert [int(v) % p for v in np.broadcast_to(r.values, (4,))] == [v % p for v in z]
        held[j], exact[j] = r, z
    for r, z in zip(held, exact, strict=True):  # operands reduced in place kept their residues
        assert r.reduced().tolist() == [v % p for v in z]


def test_residues_reduce_only_when_int64_could_overflow():
    p = PRIMES[0]
    a = Residues(np.array([2**31, -(2**31)], dtype=np.int64), p)
    b = a * a  # 2⁶² fits: no reduction
    assert a.bound == 2**31 and b.bound == 2**62 and b.values.tolist() == [2**62, 2**62]
    c = b + b  # 2⁶³ does not fit: one operand (the same object here) is reduced first
    assert c.bound <= INT64_MAX and [v % p for v in c.values.tolist()] == [(2**63) % p] * 2
    assert b.bound == p - 1  # reduced in place, same residues
    with pytest.raises(ValueError, match="do not combine"):
        a + Residues(np.array([1, 2], dtype=np.int64), PRIMES[1])
    with pytest.raises(ValueError, match="int64"):
        Residues(np.array([1.0]), p)
    with pytest.raises(ValueError, match="p: expected a prime"):
        Residues(np.array([1], dtype=np.int64), 2**31)
    with pytest.raises(ValueError, match="bound"):
        Residues(np.array([1], dtype=np.int64), p, 2**63)
    with pytest.raises(TypeError):
        a * 0.5


def test_bound_arithmetic_bounds_every_entry():
    """`Bound` over eq. (50): every entry of the integer M is within the bound from the data's magnitudes."""
    rng = random.Random(17)
    scene = generate("mixed-random", 3, 5)
    cams = [Camera(*integer_camera(c)) for c in scene.motions]
    vectors = _slot_vectors(scene)
    vectors = [[c * rng.randint(1, 9) for c in v] for v in vectors]
    M = multiple_view_matrix(*_split(scene.pattern, vectors), cams)
    Mb = multiple_view_matrix(*_split(scene.pattern, [[Bound(abs(int(c))) for c in v] for v in vectors]), cams)
    assert all(abs(int(e)) <= b.value for row, brow in zip(M, Mb, strict=True) for e, b in zip(row, brow,
                                                                                             strict=True))
    assert (Bound(3) - Bound(3)).value == 6 and (lambda z: (z - z).value)(Bound(3)) == 0
    assert (2 * Bound(3) - 5).value == 11 and (-Bound(4)).value == 4


def test_minors_divisible_by_the_first_primes_need_more_primes():
    """rank 2 over Q whose only 2×2 minor is p₁p₂: rank 1 modulo the first two primes, so the certificate (the
    primes' product above the Hadamard bound) must go on to the third."""
    one, zero = fmpq(1), fmpq(0)
    cam = Camera([[one if i == j else zero for j in range(3)] for i in range(3)], [one, zero, zero])
    x1 = [0, 1, 0]
    for minor in (PRIMES[0], PRIMES[0] * PRIMES[1]):  # p₁p₂ < 2⁶⁰ fits int64
        F = np.array([[x1, [1, minor, 0], [1, 0, 0]], [x1, [1, minor, 0], [2, 2 * minor, 0]]], dtype=np.int64)
        # M = [[l·x1, l·T], [l'·x1, l'·T]] = [[minor, 1], [0, 1]] (rank 2) and [[minor, 1], [2·minor, 2]] (rank 1)
        assert exact_ranks("x/l+l", [cam], F).tolist() == [2, 1]
