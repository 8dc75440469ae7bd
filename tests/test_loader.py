"""The fast loader gives what the schema-validated one gives: the same scene or the same error, on valid and broken
files alike, and the compiled schema never says yes where jsonschema says no.

`parse_scene(text)` (jsonschema-rs first, jsonschema only to word an error) against the reference
`build_scene(parse_json_text(text))` (jsonschema on every document): ≥ 2,000 valid generated scenes of every kind,
the bundled examples rewritten in every number spelling and camera form, and thousands of seeded random mutations
of them (wrong types, missing and unknown fields, bad numbers and names, NaN/Infinity tokens, huge integers).
"""

from __future__ import annotations

import copy
import json
import random
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given
from hypothesis import strategies as st

from mvrank import schemas
from mvrank.checking import check_scene
from mvrank.errors import InputError
from mvrank.numeric.scenes import MAX_VIEWS, all_kinds, generate, min_views
from mvrank.scene import _nesting_depth, build_scene, parse_json_text, parse_scene

EXAMPLES = sorted((Path(__file__).resolve().parents[1] / "examples").glob("*.json"))
SCHEMA = ("mvrank", "scene.schema.json")


def _outcome(load, text: str) -> tuple[str, Any]:
    """("scene", the Scene) or ("error", its one-line message); a scene compares by its exact repr (floats
    included: NaN never equals itself, its repr does)."""
    try:
        return "scene", load(text)
    except InputError as exc:
        return "error", str(exc)


def _reference(text: str):
    return build_scene(parse_json_text(text))


def _same(text: str) -> tuple[tuple[str, Any], tuple[str, Any]]:
    """The outcomes of the fast and the reference loader, asserted equal."""
    new, ref = _outcome(parse_scene, text), _outcome(_reference, text)
    assert new[0] == ref[0] and repr(new[1]) == repr(ref[1]), text[:300]
    return new, ref


def _generated(count: int) -> list[dict[str, Any]]:
    """`count` generated scene documents cycling through every kind and every m, seeds 0, 1, 2, …"""
    combos = [(k, m) for k in all_kinds() for m in range(min_views(k), MAX_VIEWS + 1)]
    return [generate(kind, i // len(combos), m).to_json() for i, (kind, m) in
            ((i, combos[i % len(combos)]) for i in range(count))]


def test_two_thousand_generated_scenes_load_alike_and_check_alike():
    docs = _generated(2000)
    assert len({d["name"].split(" (")[0] for d in docs}) == len(all_kinds())
    for doc in docs:
        text = json.dumps(doc)
        (kind, scene), (_, ref) = _same(text)
        assert kind == "scene", scene
        assert schemas.known_valid(*SCHEMA, json.loads(text))
        assert json.dumps(check_scene(scene)) == json.dumps(check_scene(ref))  # the verdicts, byte for byte


def _spellings(doc: dict[str, Any]) -> list[dict[str, Any]]:
    """The same scene with its numbers written as JSON integers where whole, as "p/q" strings, as decimals, and
    as JSON floats (an inexact scene)."""
    def walk(v, f):
        if isinstance(v, list):
            return [walk(x, f) for x in v]
        if isinstance(v, dict):
            return {k: (x if k in ("format", "name", "description", "pattern", "expect") else walk(x, f))
                    for k, x in v.items()}
        return f(v)

    def as_float(v):
        if isinstance(v, str) and "/" in v:
            p, q = v.split("/")
            return int(p) / int(q)
        return float(v) if isinstance(v, int | str) else v

    def as_string(v):
        return str(v) if isinstance(v, int) else v

    return [walk(doc, as_float), walk(doc, as_string)]


def test_examples_in_every_spelling_load_alike():
    for path in EXAMPLES:
        doc = json.loads(path.read_text())
        for variant in [doc, *_spellings(doc)]:
            (kind, scene), _ = _same(json.dumps(variant))
            assert kind == "scene", (path.name, scene)


_VALUES = [None, True, False, 0, -3, 2.5, 1e308, "abc", "", "1/0", "1/3", " 2 / 7 ", "0.125", "1e-30", "1e2000",
           "٣/٧", "1\n", [], {}, [1, 2], [1, 2, 3], [1, 2, 3, 4], [[1, 0, 0], [0, 1, 0]], {"x": 1}, "point:p",
           "line:L1", "point:q", "p q", "p\n", "x" * 201, 7**400, "mvrank-scene/2"]
_TOKENS = ["NaN", "Infinity", "-Infinity", "1e999", "7" * 1200, "-" + "3" * 1100]
_HOLE = "@@TOKEN@@"


def _paths(v: Any, here: tuple = ()) -> list[tuple]:
    out = [here]
    if isinstance(v, list):
        for i, x in enumerate(v):
            out += _paths(x, (*here, i))
    elif isinstance(v, dict):
        for k, x in v.items():
            out += _paths(x, (*here, k))
    return out


def _mutate(doc: dict[str, Any], rng: random.Random) -> str:
    """One random change somewhere in `doc`, as JSON text."""
    doc = copy.deepcopy(doc)
    path = rng.choice(_paths(doc)[1:])
    parent = doc
    for part in path[:-1]:
        parent = parent[part]
    key = path[-1]
    how = rng.randrange(6)
    if how == 0:
        del parent[key]
    elif how == 1 and isinstance(parent, dict):
        parent[rng.choice(["colour", "K", "p", "points", "lines", "rank", "verdict", "x y"])] = rng.choice(_VALUES)
    elif how == 2 and isinstance(parent, list):
        parent.insert(key, copy.deepcopy(parent[key]))
    elif how == 3:
        parent[key] = _HOLE
        return json.dumps(doc).replace(json.dumps(_HOLE), rng.choice(_TOKENS))
    else:
        parent[key] = copy.deepcopy(rng.choice(_VALUES))
    return json.dumps(doc)


def test_broken_files_fail_alike_and_the_compiled_schema_never_says_yes_wrongly():
    rng = random.Random(7)
    bases = [json.loads(p.read_text()) for p in EXAMPLES] + _generated(60)
    bases += [v for doc in bases[:len(EXAMPLES)] for v in _spellings(doc)]
    validator = schemas.validator(*SCHEMA)
    errors = scenes = agree = 0
    for _ in range(2500):
        text = _mutate(rng.choice(bases), rng)
        (kind, _), _ = _same(text)
        errors += kind == "error"
        scenes += kind == "scene"
        try:
            obj = parse_json_text(text)
        except InputError:
            continue
        fast = schemas.known_valid(*SCHEMA, obj)
        slow = validator.is_valid(obj)
        assert not (fast and not slow), text[:300]
        agree += fast == slow
    assert errors > 1500 and scenes > 100  # the mutations reach both outcomes
    assert agree > 2000  # and the two validators almost always agree outright (NaN-like tokens aside)


def test_known_valid_refuses_what_it_cannot_take():
    doc = json.loads(EXAMPLES[0].read_text())
    assert schemas.known_valid(*SCHEMA, doc)
    assert not schemas.known_valid(*SCHEMA, {**doc, "views": {1: {}}})  # a non-string key: not for the fast path
    assert not schemas.known_valid(*SCHEMA, {**doc, "name": schemas.Rejected("NaN")})


def _reference_depth(text: str) -> int:
    depth = deepest = 0
    in_string = escaped = False
    for ch in text:
        if in_string:
            if escaped:
                escaped = False
            elif ch == "\\":
                escaped = True
            elif ch == '"':
                in_string = False
        elif ch == '"':
            in_string = True
        elif ch in "[{":
            depth += 1
            deepest = max(deepest, depth)
        elif ch in "]}":
            depth -= 1
    return deepest


@given(st.text(alphabet='[]{}"\\ab\n', max_size=60))
def test_nesting_depth_skips_strings_and_escapes(text: str):
    assert _nesting_depth(text) == _reference_depth(text)


@pytest.mark.parametrize("text", ['"[[[', '"\\"[[[', '["\\\\"[[', '[[["]]]', "]]][[", '{"a\\', "[" * 40])
def test_nesting_depth_edges(text: str):
    assert _nesting_depth(text) == _reference_depth(text)
