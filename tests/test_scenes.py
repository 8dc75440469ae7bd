"""Scene generators (mvrank.numeric.scenes): for every kind, every m and many seeds the exact rank of M is the
rank the construction promises; the features are exact images of the stated 3-D configuration; each degenerate
configuration is the one its note names; the near families are at distance exactly 10⁻ᵏ; scenes are deterministic
across processes and survive the round trip through the ``mvrank-scene/1`` format."""

import json
import os
import subprocess
import sys

import pytest
from flint import fmpq

from mvrank.features import project_point
from mvrank.linalg import cross, dot, matvec, transpose
from mvrank.numeric import near, scenes
from mvrank.numeric.rank import exact_rank
from mvrank.numeric.scenes import GENERATORS, KINDS_BY_GROUP, MAX_VIEWS, centre_of, generate, min_views
from mvrank.scene import build_scene, parse_json_text
from mvrank.theorem import theorem_case

ALL = scenes.all_kinds()
NEAR = KINDS_BY_GROUP["near"]
KS = (1, 10, 30, 60)


def _flat(rows) -> list:
    return [c for row in rows for c in row]


def _zero(v) -> bool:
    return all(c == 0 for c in v)


def _parallel(u, v) -> bool:
    return _zero(cross(u, v))


def _features(scene):
    """(view index 0..m-1, feature) for D_1 and every stacked feature."""
    yield 0, scene.d1
    for i, stack in enumerate(scene.rows, start=1):
        for f in stack:
            yield i, f


def _view_rows(scene, view: int) -> list[list]:
    """The rows of M that come from `view` (2..m)."""
    M = scene.matrix()
    return [row for row, label in zip(M, scene.pattern.row_labels(), strict=True) if label.view == view]


# --- the registry ----------------------------------------------------------------------------------------


REQUIRED = {
    "generic": ["points", "lines", "point-on-line", "lines-through-point", "planar-points", "planar-lines",
                "mixed-55", "mixed-59", "occluded-points", "occluded-lines", "points-at-infinity",
                "lines-at-infinity", "mixed-random"],
    "degenerate": ["point-on-baseline", "line-coplanar-centres", "baseline-two-views", "line-parallel-translation",
                   "plane-through-o1", "m-lp-rank-one", "m-lp-paper-reading", "coincident-centres", "pure-rotation",
                   "eq55-degenerate", "eq59-degenerate"],
    "mismatch": ["mismatched-points", "mismatched-lines", "mismatched-point-on-line"],
    "near": ["near-point-on-baseline", "near-line-coplanar-centres", "near-coincident-centres", "near-m-lp-rank-one",
             "moved-points", "moved-lines", "moved-point-on-line"],
}


def test_groups_cover_the_registry_once_and_hold_every_required_kind():
    listed = [k for g in scenes.GROUPS for k in KINDS_BY_GROUP[g]]
    assert sorted(listed) == sorted(GENERATORS) and len(set(listed)) == len(listed)
    for group, kinds in REQUIRED.items():
        assert set(kinds) <= set(KINDS_BY_GROUP[group]), group
    assert all(k.startswith(("near-", "moved-")) for k in NEAR)
    assert all(k[len("near-"):] in KINDS_BY_GROUP["degenerate"] for k in NEAR if k.startswith("near-"))


def test_the_docstring_table_matches_the_registry():
    documented = {}
    for line in scenes.__doc__.splitlines():
        parts = line.split()
        if len(parts) >= 4 and parts[0] in GENERATORS:
            documented[parts[0]] = (parts[1], int(parts[2]), parts[3])
    assert documented == {kind: (group, m, rank) for kind, group, m, rank in scenes.table()}


def test_bad_arguments_are_refused_with_a_reason():
    with pytest.raises(ValueError, match="unknown scene kind"):
        generate("no-such-kind", 0)
    with pytest.raises(ValueError, match="m must be an integer from 6 to 8"):
        generate("mixed-55", 0, 5)
    with pytest.raises(ValueError, match="from 2 to 8"):
        generate("points", 0, 9)
    with pytest.raises(ValueError, match="unknown parameter"):
        generate("points", 0, 3, k=3)
    for k in (0, 61, "3", True):
        with pytest.raises(ValueError, match="k must be an integer from 1 to 60"):
            generate("moved-points", 0, 3, k=k)
    with pytest.raises(ValueError, match="seed must be an integer"):
        generate("points", "0")
    with pytest.raises(ValueError, match="not a near kind"):
        near.unperturbed("points", 0)


# --- ranks ----------------------------------------------------------------------------------------------


@pytest.mark.parametrize("kind", ALL)
def test_rank_is_the_expected_one_for_every_m(kind):
    for m in range(min_views(kind), MAX_VIEWS + 1):
        for seed in range(5):
            scene = generate(kind, seed, m)
            assert (scene.kind, scene.seed, scene.m, len(scene.rows), len(scene.motions)) == (kind, seed, m, m - 1,
                                                                                            m - 1)
            assert exact_rank(scene.matrix()) == scene.expected_rank, (kind, m, seed, scene.note)


@pytest.mark.parametrize("kind", ALL)
def test_rank_is_the_expected_one_for_many_seeds(kind):
    for seed in range(1000, 1060):
        scene = generate(kind, seed)
        assert exact_rank(scene.matrix()) == scene.expected_rank, (kind, seed, scene.note)


@pytest.mark.parametrize("kind", ALL)
def test_expected_rank_against_theorem_1(kind):
    group = scenes.KINDS[kind].group
    for seed in range(8):
        scene = generate(kind, seed)
        upper = theorem_case(scene.pattern).upper
        if group == "generic":
            assert scene.expected_rank == upper
        elif group == "mismatch":
            assert scene.expected_rank == upper + 1
        elif group == "degenerate":
            assert scene.expected_rank <= upper
        else:
            assert scene.expected_rank == (upper + 1 if kind.startswith("moved-") else upper)
        assert scene.note and "\n" not in scene.note
        assert all(isinstance(c, fmpq) for cam in scene.motions for c in [*_flat(cam.R), *cam.T])
        assert all(isinstance(c, fmpq) for _, f in _features(scene) for c in f.vector)


# --- the features are images of the stated configuration -------------------------------------------------


def _check_images(scene):
    """Point features ∥ Π_i X; line features through the image of p, and (one-line kinds) coimages of L."""
    X = scene.truth.get("points", {}).get("p")
    lines = scene.truth.get("lines", {})
    L = lines.get("L")
    only_L = L is not None and set(lines) == {"L"}
    for i, f in _features(scene):
        cam = scene.cameras[i]
        if f.kind == "point":
            assert _parallel(f.vector, project_point(cam, X))
        else:
            if X is not None:
                assert dot(f.vector, project_point(cam, X)) == 0
            if only_L:
                assert dot(f.vector, project_point(cam, L.A)) == 0 and dot(f.vector, project_point(cam, L.B)) == 0


@pytest.mark.parametrize("kind", KINDS_BY_GROUP["generic"] + KINDS_BY_GROUP["degenerate"])
def test_features_are_exact_images_of_the_ground_truth(kind):
    for seed in range(6):
        for m in {min_views(kind), MAX_VIEWS}:
            _check_images(generate(kind, seed, m))


@pytest.mark.parametrize("kind", NEAR)
def test_near_scenes_are_images_of_their_truth_and_unmoved_twins_too(kind):
    for seed in range(4):
        scene = generate(kind, seed, 6 if "eq55" in kind else 3, k=10)
        twin = near.unperturbed(kind, seed, scene.m)
        _check_images(twin)
        if kind.startswith("near-"):
            _check_images(scene)


def test_generic_patterns():
    assert generate("mixed-55", 0, 6).pattern.text() == "x/l/l/l/x/x"
    assert generate("mixed-55", 0, 8).pattern.text() == "x/l/l/l/x/x/x/x"
    assert generate("mixed-59", 0, 5).pattern.text() == "l/x/x/x/l"
    assert generate("eq55-degenerate", 0, 6).pattern.text() == "x/l/l/l/x/x"
    for seed in range(10):
        assert all(1 <= len(s) <= 3 for s in generate("lines-through-point", seed).rows)
        for kind in ("occluded-points", "occluded-lines"):
            rows = generate(kind, seed, 5).rows
            assert any(not s for s in rows) and any(rows)
        assert generate("planar-points", seed).plane[3] != 0
        assert generate("points-at-infinity", seed).truth["points"]["p"][3] == 0
        assert all(A[3] == 0 for L in generate("lines-at-infinity", seed).truth["lines"].values() for A in (L.A, L.B))
    patterns = {generate("mixed-random", seed, 4).pattern.text() for seed in range(40)}
    assert len(patterns) > 20 and any(p.startswith("x") for p in patterns) and any(p.startswith("l") for p in patterns)


# --- the degenerate configurations are the ones their notes name --------------------------------------------


def _centres(scene):
    return [centre_of(c) for c in scene.motions]


@pytest.mark.parametrize("seed", range(6))
def test_degenerate_configurations(seed):
    s = generate("point-on-baseline", seed, 5)
    d = s.truth["line"]
    assert all(_parallel(c, d) for c in _centres(s)) and _parallel(s.truth["points"]["p"][:3], d)
    assert _zero(_flat(s.matrix()))

    s = generate("line-coplanar-centres", seed, 5)
    n, L = s.truth["plane"], s.truth["lines"]["L"]
    assert all(dot(c, n) == 0 for c in _centres(s)) and dot(L.A[:3], n) == 0 == dot(L.B[:3], n)
    assert _zero(_flat(s.matrix()))

    s = generate("baseline-two-views", seed, 4)
    d = s.truth["line"]
    assert _parallel(_centres(s)[0], d) and _parallel(s.truth["points"]["p"][:3], d)
    assert _zero(_flat(_view_rows(s, 2))) and not _zero(_flat(s.matrix()))

    s = generate("line-parallel-translation", seed, 4)
    L, c2 = s.truth["lines"]["L"], _centres(s)[0]
    assert L.B[3] == 0 and _parallel(L.B[:3], c2)
    assert dot(s.rows[0][0].vector, s.motions[0].T) == 0 and _zero(_view_rows(s, 2)[0])

    s = generate("plane-through-o1", seed, 4)
    assert s.plane[3] == 0 and _zero(s.matrix()[-1])

    for kind, constant in (("m-lp-rank-one", True), ("m-lp-paper-reading", False)):
        s = generate(kind, seed, 5)
        l1, n = s.truth["l1"], s.truth["n"]
        assert _parallel(s.d1.vector, l1)
        rays = [matvec(transpose(c.R), f[0].vector) for c, f in zip(s.motions, s.rows, strict=True)]
        # the paper's conditions: R_i⁻¹x_i parallel to each other and ⊥ l_1, R_i⁻¹T_i ⊥ l_1
        assert all(_parallel(r, rays[0]) and dot(r, l1) == 0 for r in rays)
        assert all(dot(matvec(transpose(c.R), c.T), l1) == 0 for c in s.motions)
        assert (len({dot(n, c) for c in _centres(s)}) == 1) is constant

    s = generate("coincident-centres", seed, 4)
    assert all(_zero(c.T) for c in s.motions) and _zero(_flat(s.matrix()))

    s = generate("pure-rotation", seed, 5)
    still = [i for i, c in enumerate(s.motions, start=2) if _zero(c.T)]
    assert len(still) == 1 and _zero(_flat(_view_rows(s, still[0])))

    for m in (6, 8):
        s = generate("eq55-degenerate", seed, m)
        u, n, L = s.truth["line"], s.truth["plane"], s.truth["lines"]["L"]
        cs = _centres(s)
        assert all(_parallel(c, u) for c in cs[3:]) and _parallel(s.truth["points"]["p"][:3], u)
        assert all(dot(c, n) == 0 for c in cs[:3]) and dot(L.A[:3], n) == 0 == dot(L.B[:3], n)
        assert _zero(_flat(s.matrix()))

    assert _zero(_flat(generate("m-pl-rank-zero", seed, 4).matrix()))

    for m in (5, 7):
        s = generate("eq59-degenerate", seed, m)
        t, cs = s.truth, _centres(s)
        l1, d, X, L = t["l1"], t["direction"], t["points"]["p"], t["lines"]["L"]
        K = [[a - b for a, b in zip(c, X[:3], strict=True)] for c in cs[:3]]
        assert all(_parallel(v, d) for v in K) and dot(l1, X[:3]) == 0 and dot(l1, d) == 0  # K ⊂ P_1
        if t["K_is_L"]:
            assert L.B[:3] != X[:3] and _parallel([a - b for a, b in zip(L.B[:3], X[:3], strict=True)], d)
        else:
            assert all(dot(l1, c) == 0 for c in cs[3:])


# --- near families: distance exactly 10⁻ᵏ -----------------------------------------------------------------


def _differences(a, b):
    """(view, place, coordinate, difference) of every coordinate in which two scenes' features differ."""
    out = []
    for (i, f), (_, g) in zip(_features(a), _features(b), strict=True):
        out += [(i, f.kind, r, x - y) for r, (x, y) in enumerate(zip(f.vector, g.vector, strict=True)) if x != y]
    return out


def _check_distance(scene, twin, k):
    delta = fmpq(1, 10**k)
    t = scene.truth
    assert t["distance"] == delta and twin.truth["distance"] == 0
    assert [c.R for c in scene.motions] == [c.R for c in twin.motions]  # one draw, moved
    if scene.kind.startswith("moved-"):
        assert scene.motions == twin.motions
        (diff,) = _differences(scene, twin)
        view, kind, r, amount = diff
        assert amount == delta and (view + 1, kind, r) == tuple(t["moved"][key] for key in ("view", "feature",
                                                                                            "coordinate"))
        return
    u = t["unit"] if "unit" in t else None
    if u is not None:
        assert dot(u, u) == 1
    cs = _centres(scene)
    if scene.kind == "near-point-on-baseline":
        d, X0, X = t["line"], t["before"], t["points"]["p"]
        assert all(_parallel(c, d) for c in cs) and _parallel(X0, d) and dot(u, d) == 0
        assert [x - y for x, y in zip(X[:3], X0, strict=True)] == [delta * c for c in u]
    elif scene.kind == "near-line-coplanar-centres":
        L = t["lines"]["L"]
        assert all(dot(c, u) == 0 for c in cs) and dot(L.A[:3], u) == delta == dot(L.B[:3], u)
    elif scene.kind == "near-coincident-centres":
        assert cs == [[delta * c for c in v] for v in t["units"]] and all(dot(v, v) == 1 for v in t["units"])
    elif scene.kind == "near-m-lp-rank-one":
        assert _parallel(u, scene.d1.vector) and dot(u, t["points"]["p"][:3]) == 0
        assert dot(u, cs[0]) == delta and all(dot(u, c) == 0 for c in cs[1:])
    elif scene.kind == "near-eq55-degenerate":
        line, X0, X, L = t["line"], t["before"], t["points"]["p"], t["lines"]["L"]
        assert _parallel(X0, line) and dot(u, line) == 0 and all(_parallel(c, line) for c in cs[3:])
        assert all(dot(c, u) == 0 for c in cs[:3]) and dot(L.B[:3], u) == delta
        assert [x - y for x, y in zip(X[:3], X0, strict=True)] == [delta * c for c in u]
    else:  # pragma: no cover
        raise AssertionError(f"no distance check for {scene.kind}")


@pytest.mark.parametrize("kind", NEAR)
def test_near_families_are_at_distance_exactly_ten_to_minus_k(kind):
    for seed in range(3):
        for m in (min_views(kind), MAX_VIEWS):
            twin = near.unperturbed(kind, seed, m)
            assert twin.params == {"k": None} and exact_rank(twin.matrix()) == twin.expected_rank
            for k in KS:
                scene = generate(kind, seed, m, k=k)
                assert scene.params == {"k": k} and f"10^-{k}" in scene.note
                assert exact_rank(scene.matrix()) == scene.expected_rank
                assert scene.expected_rank == twin.expected_rank + 1
                _check_distance(scene, twin, k)


@pytest.mark.parametrize("kind", NEAR)
def test_near_families_keep_the_other_numbers_small(kind):
    for seed in range(4):
        twin = near.unperturbed(kind, seed, min_views(kind))
        numbers = [c for cam in twin.motions for c in [*_flat(cam.R), *cam.T]] + list(twin.plane or [])
        assert max(int(c.q) for c in numbers) <= 20
        assert all(c.q == 1 for _, f in _features(twin) for c in f.vector)  # images: primitive integer vectors
        far = generate(kind, seed, min_views(kind), k=60)
        if kind.startswith("moved-"):
            assert max(int(c.q) for _, f in _features(far) for c in f.vector) == 10**60


# --- determinism and the scene format -------------------------------------------------------------------


def test_same_arguments_same_scene_and_other_seeds_other_scenes():
    for kind in ALL:
        m = min_views(kind) + 1 if min_views(kind) < MAX_VIEWS else MAX_VIEWS
        params = {"k": 7} if kind in NEAR else {}
        a, b = generate(kind, 11, m, **params), generate(kind, 11, m, **params)
        assert a == b and a.to_json() == b.to_json()
        assert generate(kind, 12, m, **params) != a
    assert generate("points", 3) == generate("points", 3, 4)  # the default m is max(minimum, 4)
    assert generate("moved-points", 3) == generate("moved-points", 3, k=30)


_DUMP = """
import json
from mvrank.numeric.scenes import all_kinds, generate, KINDS_BY_GROUP, min_views
out = [generate(kind, 5, min_views(kind), **({"k": 13} if kind in KINDS_BY_GROUP["near"] else {})).to_json()
       for kind in all_kinds()]
print(json.dumps(out, sort_keys=True))
"""


def test_scenes_are_the_same_in_another_process():
    local = [generate(kind, 5, min_views(kind), **({"k": 13} if kind in NEAR else {})).to_json() for kind in ALL]
    env = {**os.environ, "PYTHONHASHSEED": "4321"}
    run = subprocess.run([sys.executable, "-c", _DUMP], capture_output=True, text=True, env=env, check=True)
    assert json.loads(run.stdout) == json.loads(json.dumps(local, sort_keys=True))


@pytest.mark.parametrize("kind", ALL)
def test_to_json_round_trip_through_the_scene_format(kind):
    for seed, m in ((0, min_views(kind)), (1, MAX_VIEWS)):
        scene = generate(kind, seed, m, **({"k": 60} if kind in NEAR else {}))
        doc = scene.to_json()
        loaded = build_scene(parse_json_text(json.dumps(doc)))
        assert loaded.exact and loaded.m == m and loaded.pattern == scene.pattern
        assert loaded.matrix() == scene.matrix()
        assert exact_rank(loaded.matrix()) == scene.expected_rank
        assert loaded.expect == {"rank": scene.expected_rank, "verdict": scene.expected_verdict}
        assert doc["description"] == scene.note
        assert all(isinstance(x, str) for cam in doc["cameras"] for x in [*_flat(cam["R"]), *cam["T"]])


def test_expected_verdicts():
    assert generate("points", 0).expected_verdict == "holds"
    assert generate("point-on-baseline", 0).expected_verdict == "degenerate"
    assert generate("m-lp-paper-reading", 0).expected_verdict == "holds"
    assert generate("mismatched-point-on-line", 0).expected_verdict == "violated"
    assert generate("moved-lines", 0, k=3).expected_verdict == "violated"
    assert generate("near-m-lp-rank-one", 0, k=3).expected_verdict == "holds"
    assert near.unperturbed("near-m-lp-rank-one", 0).expected_verdict == "degenerate"
