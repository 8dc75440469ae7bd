"""Hypothesis strategies (mvrank.numeric.strategies): they draw valid scenes of the asked kind, group, m and k,
and shrink to the first kind, the fewest views and seed 0."""

import pytest
from flint import fmpq
from hypothesis import find, given, settings

from mvrank.linalg import det3, matmul, transpose
from mvrank.numeric.rank import exact_rank
from mvrank.numeric.scenes import KINDS, KINDS_BY_GROUP, MAX_VIEWS, min_views
from mvrank.numeric.strategies import (
    cameras,
    degenerate_scenes,
    generic_scenes,
    mismatched_scenes,
    near_scenes,
    rationals,
    scenes,
)
from mvrank.theorem import theorem_case

few = settings(max_examples=25)


@few
@given(scenes())
def test_any_scene_has_its_expected_rank(scene):
    assert min_views(scene.kind) <= scene.m <= MAX_VIEWS
    assert exact_rank(scene.matrix()) == scene.expected_rank


@few
@given(scenes("points", m=4))
def test_one_kind_fixed_m(scene):
    assert (scene.kind, scene.m) == ("points", 4)
    assert exact_rank(scene.matrix()) == 1


@few
@given(generic_scenes(m=5))
def test_generic_scenes_reach_the_bound(scene):
    assert scene.m == 5 and KINDS[scene.kind].group == "generic"
    assert exact_rank(scene.matrix()) == theorem_case(scene.pattern).upper


@few
@given(degenerate_scenes())
def test_degenerate_scenes(scene):
    assert scene.kind in KINDS_BY_GROUP["degenerate"]
    assert exact_rank(scene.matrix()) == scene.expected_rank <= theorem_case(scene.pattern).upper


@few
@given(mismatched_scenes())
def test_mismatched_scenes_exceed_the_bound(scene):
    assert exact_rank(scene.matrix()) == scene.expected_rank > theorem_case(scene.pattern).upper


@few
@given(near_scenes(k=45))
def test_near_scenes_with_fixed_k(scene):
    assert scene.params == {"k": 45} and scene.truth["distance"] == fmpq(1, 10**45)
    assert exact_rank(scene.matrix()) == scene.expected_rank


@few
@given(near_scenes())
def test_near_scenes_draw_k(scene):
    assert 1 <= scene.params["k"] <= 60 and scene.kind in KINDS_BY_GROUP["near"]


@few
@given(cameras(3))
def test_cameras_are_exact_rotations_after_the_reference(cams):
    assert len(cams) == 3 and cams[0].is_reference()
    for cam in cams:
        assert matmul(transpose(cam.R), cam.R) == [[1 if i == j else 0 for j in range(3)] for i in range(3)]
        assert det3(cam.R) == 1 and all(isinstance(t, fmpq) for t in cam.T)


@few
@given(rationals(max_numerator=5, max_denominator=7))
def test_rationals(q):
    assert isinstance(q, fmpq) and q.q <= 7 and abs(q) <= 5


def test_strategies_shrink_to_the_simplest_scene():
    s = find(scenes(), lambda s: s.m >= 3)
    assert (s.kind, s.m, s.seed) == ("points", 3, 0)
    s = find(degenerate_scenes(), lambda s: s.expected_rank == 0)
    assert (s.kind, s.m, s.seed) == ("point-on-baseline", 2, 0)
    s = find(near_scenes(), lambda s: True)
    assert (s.kind, s.m, s.seed, s.params) == (KINDS_BY_GROUP["near"][0], 2, 0, {"k": 1})
    assert find(cameras(), lambda c: True) == find(cameras(2), lambda c: True)


def test_bad_strategy_arguments():
    with pytest.raises(ValueError, match="unknown scene kind"):
        scenes("no-such-kind")
    with pytest.raises(ValueError, match="allows m = 4"):
        scenes("mixed-55", m=4)


@few
@given(scenes(m=2))
def test_fixed_m_draws_only_kinds_that_allow_it(scene):
    assert scene.m == 2 and min_views(scene.kind) == 2
