"""Hypothesis strategies for exact multiple-view scenes, for mvrank's tests and for other projects' tests.

Scenes are drawn as (kind, m, seed[, k]) and built by `mvrank.numeric.scenes.generate`, so a failing example
shrinks to the first kind of its group, the fewest views and seed 0, and is reproduced by one call::

    from hypothesis import given
    from mvrank.numeric.rank import exact_rank
    from mvrank.numeric.strategies import degenerate_scenes, near_scenes, scenes

    @given(scenes("points", m=4))
    def test_my_triangulator(scene):
        ...  # scene.cameras, scene.d1, scene.rows, scene.to_json(); the rank of M is scene.expected_rank

    @given(degenerate_scenes())
    def test_rank_drops(scene):
        assert exact_rank(scene.matrix()) == scene.expected_rank

    @given(near_scenes(k=40))  # moved by exactly 1e-40: exact rationals see it, float64 cannot
    def test_my_float_check_is_undecided_or_right(scene):
        ...

`rationals()` and `cameras(m)` give the raw numbers: small rationals, and cameras [I, 0], [R_2, T_2], … with R_i
the Cayley transform of a rational vector (exactly orthogonal, det 1).
"""

from __future__ import annotations

from collections.abc import Sequence

from flint import fmpq
from hypothesis import strategies as st

from mvrank.geometry import Camera, cayley_rotation
from mvrank.numeric.near import MAX_K
from mvrank.numeric.scenes import KINDS_BY_GROUP, MAX_VIEWS, GeneratedScene, all_kinds, generate, min_views, reference

SEEDS = st.integers(min_value=0, max_value=2**32 - 1)


def rationals(max_numerator: int = 20, max_denominator: int = 20) -> st.SearchStrategy[fmpq]:
    """p/q with |p| ≤ `max_numerator`, 1 ≤ q ≤ `max_denominator` (shrinks towards 0, then small denominators)."""
    return st.builds(fmpq, st.integers(-max_numerator, max_numerator), st.integers(1, max_denominator))


def cameras(m: int | None = None) -> st.SearchStrategy[list[Camera]]:
    """m cameras (m drawn from 2..8 when None): Π₁ = [I, 0] (eq. 15), then [cayley(s_i), T_i] with rational s_i,
    T_i (shrinks towards R_i = I, T_i = 0)."""
    views = st.just(m) if m is not None else st.integers(2, MAX_VIEWS)

    def build(n: int) -> st.SearchStrategy[list[Camera]]:
        vec = st.lists(rationals(), min_size=3, max_size=3)
        motion = st.builds(lambda s, T: Camera(cayley_rotation(s), T), vec, vec)
        return st.lists(motion, min_size=n - 1, max_size=n - 1).map(lambda ms: [reference(), *ms])

    return views.flatmap(build)


@st.composite
def _scenes(draw, kinds: Sequence[str], m: int | None, k: int | None) -> GeneratedScene:
    kind = draw(st.sampled_from(list(kinds)))
    views = m if m is not None else draw(st.integers(min_views(kind), MAX_VIEWS))
    seed = draw(SEEDS)
    params = {}
    if kind in KINDS_BY_GROUP["near"]:
        params["k"] = k if k is not None else draw(st.integers(1, MAX_K))
    return generate(kind, seed, views, **params)


def scenes(kind: str | Sequence[str] | None = None, m: int | None = None, k: int | None = None
           ) -> st.SearchStrategy[GeneratedScene]:
    """Scenes of `kind` (a kind, a list of kinds, or None for every kind) with `m` views (None: drawn from the
    kind's minimum to 8) and, for the near kinds, distance 10⁻ᵏ (None: k drawn from 1 to 60).

    With a fixed `m`, only kinds whose minimum is at most m are drawn (ValueError if there is none).
    """
    kinds = all_kinds() if kind is None else [kind] if isinstance(kind, str) else list(kind)
    for name in kinds:
        min_views(name)  # raises ValueError for an unknown kind
    if m is not None:
        kinds = [name for name in kinds if min_views(name) <= m]
        if not kinds:
            raise ValueError(f"no kind of {kind!r} allows m = {m}")
    return _scenes(kinds, m, k)


def generic_scenes(m: int | None = None) -> st.SearchStrategy[GeneratedScene]:
    """Exact images of one configuration: rank = Theorem 1's upper bound."""
    return scenes(KINDS_BY_GROUP["generic"], m)


def degenerate_scenes(m: int | None = None) -> st.SearchStrategy[GeneratedScene]:
    """The degenerate configurations the paper names (rank at or below the bound, see each note)."""
    return scenes(KINDS_BY_GROUP["degenerate"], m)


def mismatched_scenes(m: int | None = None) -> st.SearchStrategy[GeneratedScene]:
    """One feature of one view perturbed: rank above the bound (Remark 2)."""
    return scenes(KINDS_BY_GROUP["mismatch"], m)


def near_scenes(k: int | None = None, m: int | None = None) -> st.SearchStrategy[GeneratedScene]:
    """Configurations moved by exactly 10⁻ᵏ off a degeneracy (``near-*``) or off correspondence (``moved-*``)."""
    return scenes(KINDS_BY_GROUP["near"], m, k)
