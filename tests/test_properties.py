"""Hypothesis properties of M on exact random scenes (seeds drawn by hypothesis, scenes by mvrank.numeric.scenes).

- rank(M) is invariant under a 4×4 change of world frame (cameras Π ↦ ΠW⁻¹, points X ↦ WX, then eq. 15);
- rank(M) is invariant under rescaling each x_i and each l_i;
- a random exact scene built from a ground-truth point satisfies Lemma 1 (rank(M_p) = 1, rank(N_p) = m + 3);
- a random mismatch violates it (rank(M_p) = 2);
- the same for lines (Lemma 2) and for a point on a line (Lemma 3, rank(M_lp) = 2).
"""

import random

from flint import fmpq
from hypothesis import given
from hypothesis import strategies as st

from mvrank.geometry import Camera, normalize_cameras
from mvrank.linalg import inverse, matmul
from mvrank.matrix import Feature, m_l, m_lp, m_p, multiple_view_matrix, n_p
from mvrank.numeric import scenes
from mvrank.numeric.rank import exact_rank

seeds = st.integers(min_value=0, max_value=2**32 - 1)
views = st.integers(min_value=2, max_value=8)


def _invertible4(rng):
    while True:
        W = [[scenes.rational(rng) for _ in range(4)] for _ in range(4)]
        try:
            inverse(W)
            return W
        except ZeroDivisionError:
            continue


@given(seeds, views, st.booleans())
def test_rank_invariant_under_change_of_frame(seed, m, mismatch):
    rng = random.Random(seed)
    cams = scenes.cameras(rng, m)
    xs = scenes.images(cams, scenes.point(rng))
    if mismatch:
        xs[-1] = scenes.mismatch(rng, xs[-1])
    base = exact_rank(m_p(xs, cams[1:]))
    W = _invertible4(rng)
    Winv = inverse(W)
    moved = [Camera.from_P(matmul(c.P, Winv)) for c in cams]  # same images: (ΠW⁻¹)(WX) = ΠX
    normalized, _ = normalize_cameras(moved)  # Π₁W⁻¹ has rank 3, so this always succeeds
    assert all(n.R[i][j] == (1 if i == j else 0) for n in normalized[:1] for i in range(3) for j in range(3))
    assert exact_rank(m_p(xs, normalized[1:])) == base


@given(seeds, views, st.sampled_from(["point", "line"]))
def test_rank_invariant_under_rescaling_features(seed, m, kind):
    rng = random.Random(seed)
    cams = scenes.cameras(rng, m)
    if kind == "point":
        feats = scenes.images(cams, scenes.point(rng))
    else:
        feats = scenes.coimages(cams, scenes.line(rng))
    if rng.random() < 0.5:
        feats[-1] = scenes.mismatch(rng, feats[-1])
    build = m_p if kind == "point" else m_l
    base = exact_rank(build(feats, cams[1:]))
    scaled = []
    for f in feats:
        s = scenes.rational(rng)
        while s == 0:
            s = scenes.rational(rng)
        scaled.append([s * c for c in f])
    assert exact_rank(build(scaled, cams[1:])) == base


@given(seeds, views, st.booleans())
def test_random_exact_point_scene_satisfies_lemma_1(seed, m, at_infinity):
    rng = random.Random(seed)
    cams = scenes.cameras(rng, m)
    xs = scenes.images(cams, scenes.point(rng, at_infinity=at_infinity))
    if any(all(c == 0 for c in x) for x in xs):
        return  # the point is a camera centre: no image (never happens with these generators)
    assert exact_rank(m_p(xs, cams[1:])) == 1
    assert exact_rank(n_p(cams, xs)) == m + 3


@given(seeds, views)
def test_random_mismatch_violates_lemma_1(seed, m):
    rng = random.Random(seed)
    cams = scenes.cameras(rng, m)
    xs = scenes.images(cams, scenes.point(rng))
    xs[rng.randrange(m)] = scenes.mismatch(rng, xs[0])
    assert exact_rank(m_p(xs, cams[1:])) == 2


@given(seeds, st.integers(min_value=3, max_value=8))
def test_lines_satisfy_lemma_2_and_mismatch_violates(seed, m):
    rng = random.Random(seed)
    cams = scenes.cameras(rng, m)
    ls = scenes.coimages(cams, scenes.line(rng))
    assert exact_rank(m_l(ls, cams[1:])) == 1
    ls[rng.randrange(m)] = scenes.mismatch(rng, ls[1])
    assert exact_rank(m_l(ls, cams[1:])) == 2


@given(seeds, st.integers(min_value=3, max_value=8))
def test_point_on_line_satisfies_lemma_3(seed, m):
    rng = random.Random(seed)
    cams = scenes.cameras(rng, m)
    L = scenes.line(rng)
    X = L.point(scenes.rational(rng), fmpq(1))
    l1 = scenes.coimages(cams[:1], L)[0]
    xs = scenes.images(cams, X)
    assert exact_rank(m_lp(l1, xs[1:], cams[1:])) == 2
    # a point off the line: the x_i still correspond, but l_1 no longer contains the point → rank 3
    Y = scenes.point(rng)
    ys = scenes.images(cams, Y)
    assert exact_rank(multiple_view_matrix(Feature("line", l1), [[Feature("point", y)] for y in ys[1:]],
                                           cams[1:])) == 3
