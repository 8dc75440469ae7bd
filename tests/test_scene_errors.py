"""Bad scene files: every one gives exactly one line ``PATH: FIELD: message`` on stderr and exit status 2.

One table of cases drives the in-process test. Each case starts from a valid example scene (deep-copied),
breaks one thing and names the field path `mvrank check` must report and what its message must say.
A few cases are run again as a real subprocess; several files with one bad among them must print nothing
on stdout; and the number-string pattern of the schema must agree with `mvrank.numbers.parse_number`.
"""

from __future__ import annotations

import copy
import functools
import json
import re
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any, NamedTuple

import jsonschema
import pytest
from hypothesis import given
from hypothesis import strategies as st

from mvrank import cli
from mvrank.numbers import MAX_DIGITS, NUMBER_STRING_PATTERN, NumberError, parse_number
from mvrank.scene import schema

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
_EXAMPLE_CACHE: dict[str, dict[str, Any]] = {}

# A case's `make` returns the scene to write: a dict/list (written as JSON), raw str/bytes (written as
# they are), or None (no file is written at all).
Made = dict[str, Any] | list[Any] | str | bytes | None


class Case(NamedTuple):
    id: str
    make: Callable[[dict[str, Any]], Made]
    field: str
    message: str | re.Pattern[str]  # a substring, or a regex searched for in the message
    example: str = "points-4view"


def example(name: str) -> dict[str, Any]:
    if name not in _EXAMPLE_CACHE:
        _EXAMPLE_CACHE[name] = json.loads((EXAMPLES / f"{name}.json").read_text("utf-8"))
    return copy.deepcopy(_EXAMPLE_CACHE[name])


# --- small helpers to break a scene ------------------------------------------------------------------

_HOLE = "@@TOKEN@@"


def _set(d: Any, path: tuple[str | int, ...], value: Any) -> Any:
    target = d
    for part in path[:-1]:
        target = target[part]
    target[path[-1]] = value
    return d


def setting(path: tuple[str | int, ...], value: Any) -> Callable[[dict[str, Any]], Made]:
    """A case that puts `value` at `path` (deep-copied, so cases never share lists)."""
    return lambda d: _set(d, path, copy.deepcopy(value))


def token(path: tuple[str | int, ...], text: str) -> Callable[[dict[str, Any]], Made]:
    """A case that writes the raw JSON token `text` (NaN, 1e999, ...) at `path`."""
    return lambda d: json.dumps(_set(d, path, _HOLE), indent=2).replace(json.dumps(_HOLE), text)


def deleting(path: tuple[str | int, ...]) -> Callable[[dict[str, Any]], Made]:
    def make(d: dict[str, Any]) -> Made:
        target = d
        for part in path[:-1]:
            target = target[part]
        del target[path[-1]]
        return d

    return make


def _truncated(d: dict[str, Any]) -> Made:
    text = json.dumps(d, indent=2)
    return text[: len(text) // 2]


def _nested(depth: int) -> Callable[[dict[str, Any]], Made]:
    return token(("name",), "[" * depth + "]" * depth)


def _both_R_and_P(d: dict[str, Any]) -> Made:
    d["cameras"][0]["P"] = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]
    return d


def _drop_last_view(d: dict[str, Any]) -> Made:
    d["views"].pop()
    return d


def _add_zero_plane(d: dict[str, Any]) -> Made:
    d["plane"] = [0, 0, 0, 0]
    return d


def _unwrap(entry: Any) -> Case:
    return entry if isinstance(entry, Case) else entry.values[0]


NUMBER_EXPECTED = 'expected a number (an integer, or a string like "-3/7", "0.125", "1e-30"), got '

CASES: list[Any] = [
    # --- the file itself ---
    Case("truncated-json", _truncated, "file", re.compile(r"^invalid JSON at line \d+ column \d+: ")),
    Case("empty-file", lambda d: b"", "file", "empty file, expected a JSON object"),
    Case("whitespace-only", lambda d: " \n\t\r\n  ", "file", "empty file, expected a JSON object"),
    Case("not-utf8", lambda d: b'{"format": "mvrank-scene/1", "name": "\xff\xfe"}', "file",
         re.compile(r"^not UTF-8 text \(byte \d+\)$")),
    Case("missing-file", lambda d: None, "file", re.compile(r"^cannot read '.*missing-file\.json': No such file")),
    Case("deep-nesting", _nested(100), "file", "JSON nested 101 levels deep, more than the limit of 32"),
    Case("utf8-bom", lambda d: b"\xef\xbb\xbf" + json.dumps(d).encode(), "file",
         "invalid JSON at line 1 column 1: Unexpected UTF-8 BOM"),
    Case("oversize-file", lambda d: b" " * (50 * 2**20 + 1), "file",
         f"{50 * 2**20 + 1} bytes, more than the limit of {50 * 2**20}"),
    # --- top level ---
    Case("top-level-array", lambda d: [d], "scene", "expected a JSON object, got an array"),
    Case("top-level-string", lambda d: '"mvrank-scene/1"', "scene", "expected a JSON object, got a string"),
    Case("top-level-null", lambda d: "null", "scene", "expected a JSON object, got null"),
    Case("missing-format", deleting(("format",)), "format", 'missing; expected "mvrank-scene/1"'),
    Case("wrong-format-version", setting(("format",), "mvrank-scene/2"), "format",
         'expected "mvrank-scene/1", got "mvrank-scene/2"'),
    Case("unknown-top-level-field", setting(("colour",), "blue"), "scene", 'unknown field "colour"'),
    Case("unknown-field-with-newline", setting(("colour\nred",), "blue"), "scene",
                   'unknown field "colour\\nred"'),
    Case("missing-pattern", deleting(("pattern",)), "scene", 'missing required field "pattern"'),
    # --- shapes ---
    Case("R-two-rows", setting(("cameras", 0, "R"), [[1, 0, 0], [0, 1, 0]]), "cameras[0].R",
         "expected 3 entries, got 2"),
    Case("T-four-entries", setting(("cameras", 1, "T"), [1, 0, 0, 0]), "cameras[1].T",
         "expected 3 entries, got 4"),
    # --- numbers ---
    Case("string-abc", setting(("cameras", 1, "T", 0), "abc"), "cameras[1].T[0]", NUMBER_EXPECTED + '"abc"'),
    Case("code-like-string", setting(("cameras", 1, "T", 0), "__import__('os')"), "cameras[1].T[0]",
         NUMBER_EXPECTED + "\"__import__('os')\""),
    Case("division-by-zero", setting(("cameras", 1, "T", 0), "1/0"), "cameras[1].T[0]",
         'division by zero in "1/0"'),
    Case("nan-literal", token(("cameras", 1, "T", 0), "NaN"), "cameras[1].T[0]", "NaN is not a finite number"),
    Case("infinity-literal", token(("cameras", 1, "T", 0), "Infinity"), "cameras[1].T[0]",
         re.compile(r"^Infinity is not a finite number$")),
    Case("minus-infinity-literal", token(("cameras", 1, "T", 0), "-Infinity"), "cameras[1].T[0]",
         "-Infinity is not a finite number"),
    Case("float-overflow", token(("cameras", 1, "T", 0), "1e999"), "cameras[1].T[0]",
         re.compile(r"^the float 1e999 overflows float64; write it as an exact number string$")),
    Case("huge-integer", token(("cameras", 1, "T", 0), "7" * 2000), "cameras[1].T[0]",
         f"integer has 2000 digits, more than {MAX_DIGITS}"),
    Case("exponent-too-large", setting(("cameras", 1, "T", 0), "1e100000"), "cameras[1].T[0]",
         "exponent 100000 outside ±1000"),
    Case("boolean-as-number", setting(("cameras", 1, "T", 0), True), "cameras[1].T[0]", NUMBER_EXPECTED + "true"),
    Case("null-as-number", setting(("cameras", 2, "cayley", 1), None), "cameras[2].cayley[1]",
                   NUMBER_EXPECTED + "null"),
    Case("number-in-R", setting(("cameras", 0, "R", 1, 0), "abc"), "cameras[0].R[1][0]", NUMBER_EXPECTED + '"abc"'),
    Case("long-number-string", setting(("cameras", 1, "T", 0), "1" * 1100), "cameras[1].T[0]",
                   "number string has a part of 1100 digits, more than 1000"),
    Case("number-string-1010-digits", setting(("cameras", 1, "T", 0), "1" * 1010), "cameras[1].T[0]",
                   "digits"),
    Case("float-overflow-long-literal", token(("cameras", 1, "T", 0), "1" * 2000 + ".5"), "cameras[1].T[0]",
                   re.compile(r"^(?=.{0,200}$).*overflows float64")),
    Case("exact-too-big-for-float", setting(("cameras", 1, "T"), [1.0, 0, "1e400"]), "cameras[1].T[2]",
                   "float"),
    # --- geometry ---
    Case("zero-image-point", setting(("views", 2, "points", "p"), [0, 0, "0/5"]), "views[2].points.p",
         "zero vector: an image point x must be nonzero (eq. 8)"),
    Case("zero-line-coimage", setting(("views", 1, "lines", "L"), [0, "0.0", "0e5"]), "views[1].lines.L",
         "zero vector: a coimage l must be nonzero (eq. 9)", "line-4view"),
    Case("singular-R", setting(("cameras", 0, "R"), [[1, 0, 0], [0, 1, 0], [0, 0, 0]]), "cameras[0].R",
         "singular matrix; R_i must be invertible (footnote 6)"),
    Case("first-R-float-near-singular",
                   setting(("cameras", 0, "R"), [[0.1, 0.2, 0.3], [0.4, 0.5, 0.6], [0.7, 0.8, 0.9]]),
                   "cameras[0].R", "singular"),
    Case("zero-plane", _add_zero_plane, "plane", "zero vector: a plane π must be nonzero (eq. 42)"),
    Case("first-P-all-zero", setting(("cameras", 0), {"P": [[0] * 4] * 3}), "cameras[0]",
         "the first camera's 3×4 matrix has rank < 3, so it cannot be brought to [I, 0] (eq. 15)"),
    Case("first-P-rank-2", setting(("cameras", 0), {"P": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 0, 0]]}),
         "cameras[0]", "the first camera's 3×4 matrix has rank < 3"),
    # --- cameras ---
    Case("camera-R-and-P", _both_R_and_P, "cameras[0]",
         "give exactly one of {R, T}, {P} or {cayley, T} (the first and the last may add K, the intrinsics); "
         "got P, R, T"),
    Case("camera-only-T", setting(("cameras", 1), {"T": [1, 0, 0]}), "cameras[1]",
         "give exactly one of {R, T}, {P} or {cayley, T} (the first and the last may add K, the intrinsics); "
         "got T"),
    Case("camera-empty", setting(("cameras", 1), {}), "cameras[1]",
         "give exactly one of {R, T}, {P} or {cayley, T} (the first and the last may add K, the intrinsics); "
         "got nothing"),
    # --- pattern and views ---
    Case("pattern-missing-feature", setting(("pattern", "rows", 1), ["point:q"]), "pattern.rows[1][0]",
         '"point:q" is not a feature of view 3 (views[2] has point:p)'),
    Case("pattern-bad-syntax", setting(("pattern", "rows", 1, 0), "pt:p"), "pattern.rows[1][0]",
         'expected a feature reference like "point:p" or "line:L", got "pt:p"'),
    Case("pattern-D1-bad-syntax", setting(("pattern", "D1"), "point"), "pattern.D1",
         'expected a feature reference like "point:p" or "line:L", got "point"'),
    Case("pattern-D1-wrong-kind", setting(("pattern", "D1"), "line:p"), "pattern.D1",
         '"line:p" is not a feature of view 1 (views[0] has point:p)'),
    Case("view-count-mismatch", _drop_last_view, "views", "3 views but 4 cameras; give one view per camera"),
    Case("row-group-count", setting(("pattern", "rows"), [["point:p"], ["point:p"]]), "pattern.rows",
         "2 row groups but 4 views; give one list for each of views 2..4 ([] omits a view)"),
    Case("duplicate-reference", setting(("pattern", "rows", 0), ["point:p", "point:p"]), "pattern.rows[0][1]",
         '"point:p" appears twice in the stack of view 2'),
    Case("all-views-omitted", setting(("pattern", "rows"), [[], [], []]), "pattern.rows",
         "every view 2..m is omitted, so M would have no rows"),
    Case("bad-feature-name", setting(("views", 1, "points"), {"p": [1, 2, 3], "p q": [1, 2, 3]}),
         "views[1].points", """expected a feature name of 1-64 letters, digits, '_', '.' or '-', got "p q\""""),
    Case("feature-name-trailing-newline", setting(("views", 1, "points", "p\n"), [1, 2, 3]),
                   "views[1].points", "expected a feature name"),
    Case("reference-trailing-newline", setting(("pattern", "rows", 1), ["point:p\n"]), "pattern.rows[1][0]",
                   "expected a feature reference"),
    Case("unknown-camera-field", setting(("cameras", 1, "F"), [1, 0, 0]), "cameras[1]", 'unknown field "F"'),
    Case("intrinsics-not-triangular", setting(("cameras", 1, "K"), [[800, 0, 320], [1, 800, 240], [0, 0, 1]]),
         "cameras[1].K[1][0]", "intrinsics are upper triangular"),
    Case("intrinsics-singular", setting(("cameras", 1, "K"), [[0, 0, 320], [0, 800, 240], [0, 0, 1]]),
         "cameras[1].K", "singular intrinsics"),
    Case("intrinsics-wrong-shape", setting(("cameras", 1, "K"), [1, 0, 0]), "cameras[1].K[0]", "expected an array"),
    Case("expect-negative-rank", setting(("expect", "rank"), -1), "expect.rank", "expected a number ≥ 0, got -1"),
    Case("expect-bad-verdict", setting(("expect", "verdict"), "fine"), "expect.verdict",
         'expected one of "holds", "violated", "degenerate", "undecided", got "fine"'),
]


def _write(tmp_path: Path, case: Case) -> Path:
    path = tmp_path / f"{case.id}.json"
    made = case.make(example(case.example))
    if made is None:
        return path
    if isinstance(made, bytes):
        path.write_bytes(made)
    elif isinstance(made, str):
        path.write_text(made, "utf-8")
    else:
        path.write_text(json.dumps(made, indent=2, ensure_ascii=False), "utf-8")
    return path


def _assert_message(message: str, expected: str | re.Pattern[str]) -> None:
    if isinstance(expected, re.Pattern):
        assert expected.search(message), f"{message!r} does not match {expected.pattern!r}"
    else:
        assert expected in message, f"{expected!r} not in {message!r}"


def _assert_one_line(stderr: str, path: Path, case: Case) -> None:
    assert "Traceback" not in stderr
    lines = stderr.splitlines()
    assert len(lines) == 1, f"expected one line on stderr, got {len(lines)}: {stderr!r}"
    assert stderr.endswith("\n") and stderr.count("\n") == 1
    prefix = f"{path}: {case.field}: "
    assert lines[0].startswith(prefix), f"{lines[0]!r} does not start with {prefix!r}"
    _assert_message(lines[0][len(prefix):], case.message)


def _params(cases: list[Any]) -> list[Any]:
    return [pytest.param(c, id=c.id) if isinstance(c, Case) else c for c in cases]


@pytest.mark.parametrize("case", _params(CASES))
def test_bad_scene_gives_one_line_and_status_2(case: Case, tmp_path: Path, capsys: pytest.CaptureFixture[str]):
    path = _write(tmp_path, case)
    status = cli.main(["check", str(path)])
    out, err = capsys.readouterr()
    assert status == 2
    assert out == ""
    _assert_one_line(err, path, case)


def test_case_ids_are_unique():
    ids = [_unwrap(c).id for c in CASES]
    assert len(ids) == len(set(ids))


def test_the_examples_used_are_valid(tmp_path: Path, capsys: pytest.CaptureFixture[str]):
    for name in ("points-4view", "line-4view"):
        path = tmp_path / f"{name}.json"
        path.write_text(json.dumps(example(name)), "utf-8")
        assert cli.main(["check", str(path)]) == 0
        out, err = capsys.readouterr()
        assert "holds" in out and "Traceback" not in err


# --- the same, as a real process -----------------------------------------------------------------------

_BY_ID = {_unwrap(c).id: _unwrap(c) for c in CASES}
SUBPROCESS_CASES = ["not-utf8", "nan-literal", "deep-nesting", "code-like-string", "pattern-missing-feature",
                    "missing-file"]


@functools.cache
def _command() -> tuple[str, ...]:
    """``python -m mvrank.cli`` (it has a ``__main__`` guard); the console script is the fallback."""
    probe = subprocess.run([sys.executable, "-m", "mvrank.cli", "--help"], capture_output=True, text=True,
                           timeout=120)
    if probe.returncode == 0 and "check" in probe.stdout:
        return (sys.executable, "-m", "mvrank.cli")
    script = Path(sys.executable).with_name("mvrank")
    assert script.exists(), f"neither python -m mvrank.cli nor {script} works: {probe.stderr}"
    return (str(script),)


@pytest.mark.parametrize("case_id", SUBPROCESS_CASES)
def test_bad_scene_in_a_subprocess(case_id: str, tmp_path: Path):
    case = _BY_ID[case_id]
    path = _write(tmp_path, case)
    proc = subprocess.run([*_command(), "check", str(path)], capture_output=True, text=True, timeout=120,
                          cwd=tmp_path)
    assert proc.returncode == 2
    assert proc.stdout == ""
    _assert_one_line(proc.stderr, path, case)


def test_python_dash_m_runs_the_cli():
    assert _command()[1:] == ("-m", "mvrank.cli"), "python -m mvrank.cli does not work; the console script is used"


# --- accepted input must not crash either ----------------------------------------------------------------
# Not bad input: scenes the schema accepts. They must give a report (or, at worst, one error line), never a
# Python exception. `statuses` are the acceptable exit statuses.


def _no_ground_truth(d: dict[str, Any]) -> dict[str, Any]:
    d.pop("ground_truth", None)
    return d


def _float_overflow(d: dict[str, Any]) -> Made:
    return _set(_no_ground_truth(d), ("cameras", 1, "T"), [1e308, 1e308, 1e308])


CRASHES: list[Any] = [
    pytest.param(setting(("cameras", 1, "T", 0), 1.0), {0}, id="float-scene-with-ground-truth"),
    pytest.param(lambda d: _set(_no_ground_truth(d), ("cameras", 0, "R", 0, 0), 1.0), {0}, id="R-mixing-float-and-int"),
    pytest.param(lambda d: _set(_no_ground_truth(d), ("cameras", 1, "cayley", 1), 0.0), {0},
                 id="cayley-mixing-float-and-int"),
    pytest.param(_float_overflow, {0, 1, 2}, id="float-overflow-in-M"),
    pytest.param(lambda d: _set(_no_ground_truth(d), ("cameras", 0), {"P": [[1e200, 0, 0, 0], [0, 1e200, 0, 0],
                                                                           [0, 0, 1e200, 0]]}), {0},
                 id="float-camera-at-scale-1e200"),
    pytest.param(lambda d: _set(_no_ground_truth(d), ("cameras", 1, "T"), [1e-200, 2e-200, 1e-200]), {0, 1},
                 id="float-translation-at-scale-1e-200"),
    pytest.param(lambda d: _set(d, ("cameras", 1, "T", 0), "1"), {0}, id="exact-control"),
    pytest.param(lambda d: _set(_no_ground_truth(d), ("views", 1, "points", "p", 0), 3177.0), {0},
                 id="float-control"),
]


@pytest.mark.parametrize(("make", "statuses"), CRASHES)
def test_accepted_scene_does_not_crash(make: Callable[[dict[str, Any]], Made], statuses: set[int], tmp_path: Path,
                                       capsys: pytest.CaptureFixture[str]):
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(make(example("points-4view"))), "utf-8")
    status = cli.main(["check", str(path)])
    out, err = capsys.readouterr()
    assert status in statuses
    assert "Traceback" not in err
    if status == 2:
        assert out == "" and len(err.splitlines()) == 1
    else:
        assert "M_p" in out


# --- several files: the good ones are reported, each bad one has its line, the status is 2 ----------------


@pytest.mark.parametrize("bad_at", [0, 1, 2])
def test_one_bad_file_among_several_still_reports_the_good_ones(bad_at: int, tmp_path: Path,
                                                                capsys: pytest.CaptureFixture[str]):
    bad = _BY_ID["division-by-zero"]
    paths = []
    for i in range(3):
        if i == bad_at:
            paths.append(_write(tmp_path, bad))
        else:
            path = tmp_path / f"good-{i}.json"
            path.write_text(json.dumps(example("points-4view" if i % 2 else "line-4view")), "utf-8")
            paths.append(path)
    status = cli.main(["check", "--json", *map(str, paths)])
    out, err = capsys.readouterr()
    assert status == 2
    reports = [json.loads(line) for line in out.splitlines()]
    assert [r["file"] for r in reports] == [str(p) for i, p in enumerate(paths) if i != bad_at]
    assert all(r["verdict"] == "holds" for r in reports)
    _assert_one_line(err, paths[bad_at], bad)


def test_two_bad_files_give_one_line_each(tmp_path: Path, capsys: pytest.CaptureFixture[str]):
    first, second = _BY_ID["string-abc"], _BY_ID["missing-pattern"]
    good = tmp_path / "good.json"
    good.write_text(json.dumps(example("points-4view")), "utf-8")
    p1, p2 = _write(tmp_path, first), _write(tmp_path, second)
    status = cli.main(["check", str(p1), str(good), str(p2)])
    out, err = capsys.readouterr()
    assert status == 2 and "Traceback" not in err
    table = out.splitlines()
    assert len(table) == 3 and table[2].startswith(str(good)) and "holds" in table[2]
    lines = err.splitlines()
    assert len(lines) == 2
    assert lines[0].startswith(f"{p1}: {first.field}: ") and lines[1].startswith(f"{p2}: {second.field}: ")


# --- the schema's number strings and parse_number agree ------------------------------------------------

_NUMBER_RE = re.compile(NUMBER_STRING_PATTERN)
_LIMITS = ("division by zero", "exponent", "longer than", "digits")


def _number_validator() -> jsonschema.protocols.Validator:
    s = schema()
    return jsonschema.Draft202012Validator({"$defs": s["$defs"], "$ref": "#/$defs/number"})


_NUMBER_SCHEMA = _number_validator()


def test_schema_carries_the_same_number_pattern():
    strings = [alt for alt in schema()["$defs"]["number"]["anyOf"] if alt.get("type") == "string"]
    assert [alt["pattern"] for alt in strings] == [NUMBER_STRING_PATTERN]


def _check_agreement(text: str) -> None:
    matches = _NUMBER_RE.search(text) is not None
    assert _NUMBER_SCHEMA.is_valid(text) == matches
    if matches:
        try:
            parse_number(text)
        except NumberError as exc:
            assert any(why in str(exc) for why in _LIMITS), f"{text!r} matches the pattern but: {exc}"
    else:
        with pytest.raises(NumberError):
            parse_number(text)


_near_numbers = st.text(alphabet="0123456789+-./eE \t\n", max_size=12)


@given(st.text(max_size=30) | _near_numbers)
def test_random_text_parses_exactly_when_the_pattern_matches(text: str):
    _check_agreement(text)


@given(st.from_regex(NUMBER_STRING_PATTERN))
def test_pattern_strings_parse(text: str):
    _check_agreement(text)


@pytest.mark.parametrize("text", ["1/0", "-0/0", "1e1001", "1" * 1021, "1.", ".5", "+.5e-3", " 3 / 7 ", "٣/٧",
                                  ".", "e5", "1e", "- 1", "1/-2", "0x10", "1_000", "inf", "nan", "", " "])
def test_edge_number_strings(text: str):
    _check_agreement(text)
