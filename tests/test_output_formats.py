"""Every JSON output of `mvrank` carries a format tag and validates against the JSON Schema shipped beside the module
that writes it; a broken object fails it. Every table keeps its columns apart whatever a value's length; every option
has a help text; progress bars go to a terminal only."""

from __future__ import annotations

import argparse
import copy
import io
import json
import sys
from dataclasses import replace
from pathlib import Path

import pytest

from mvrank import checking, cli, output, schemas, tracks_command
from mvrank.cli import main

ROOT = Path(__file__).resolve().parents[1]
EX = ROOT / "examples"

#: command → (package, schema file, format tag, shape)
FORMATS = {
    "check": ("mvrank", "check.schema.json", "mvrank-check/1", "JSON Lines"),
    "tracks": ("mvrank", "tracks.schema.json", "mvrank-tracks/1", "JSON Lines"),
    "sweep": ("mvrank.numeric", "sweep.schema.json", "mvrank-sweep/1", "object"),
    "reproduce": ("mvrank.numeric", "section-7.schema.json", "mvrank-section-7/1", "object"),
    "ideals": ("mvrank.symbolic", "ideals.schema.json", "mvrank-ideals/1", "object"),
    "verify": ("mvrank.proofs", "verify.schema.json", "mvrank-verify/1", "object"),
    "derive": ("mvrank.symbolic", "polynomials.schema.json", "mvrank-polynomials/1", "object"),
}


def _validate(command: str, doc: dict) -> None:
    tag = FORMATS[command][2]
    assert doc["format"] == tag
    error = schemas.first_error(schemas.output_validator(doc["format"]), doc)
    assert error is None, f"{command}: {error}"


def _lines(text: str) -> list[dict]:
    return [json.loads(line) for line in text.splitlines()]


def _pixel_scene(tmp_path: Path, name: str = "px.json") -> Path:
    """The float example with the identity as each view's map to pixels: a scene the noise model can judge."""
    doc = json.loads((EX / "points-4view-float.json").read_text())
    for view in doc["views"]:
        view["pixels"] = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    path = tmp_path / name
    path.write_text(json.dumps(doc))
    return path


# --- the schemas themselves ------------------------------------------------------------------------------------


@pytest.mark.parametrize("command", FORMATS)
def test_each_schema_is_valid_and_names_its_format(command):
    package, name, tag, _ = FORMATS[command]
    schema = schemas.load_schema(package, name)
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    assert schema["properties"]["format"] == {"const": tag} and "format" in schema["required"]
    assert tag in schema["title"] and schema["description"]
    schemas.validator(package, name)  # checked against the metaschema


def test_outputs_table_names_every_schema_by_its_tag():
    assert {tag: (package, name) for package, name, tag, _ in FORMATS.values()} == {
        tag: where for tag, where in schemas.OUTPUTS.items() if tag != "mvrank-validate/2"}
    for tag, (package, name) in schemas.OUTPUTS.items():  # validate's schema included (mvrank.reference)
        assert schemas.load_schema(package, name)["properties"]["format"] == {"const": tag}
        assert schemas.output_validator(tag) is schemas.validator(package, name)
    with pytest.raises(KeyError):
        schemas.output_validator("mvrank-nothing/1")


def test_format_tags_are_the_modules_constants():
    from mvrank.numeric import section7, sweep
    from mvrank.proofs import verify
    from mvrank.symbolic import export, ideals_command

    for module, command in ((checking, "check"), (tracks_command, "tracks"), (sweep, "sweep"),
                            (ideals_command, "ideals"), (verify, "verify")):
        package, name, tag, _ = FORMATS[command]
        assert module.FORMAT == tag and schemas.OUTPUTS[module.FORMAT] == (package, name), command
    assert section7.FORMAT == FORMATS["reproduce"][2]
    assert export.FORMAT == FORMATS["derive"][2]


def test_schema_enums_follow_the_code():
    from mvrank.numeric import section7, sweep
    from mvrank.proofs.claims import STATUSES
    from mvrank.symbolic import ideals_command

    check = schemas.load_schema("mvrank", "check.schema.json")
    assert check["$defs"]["verdict"]["enum"] == ["holds", "violated", "degenerate", "undecided"]
    tracks = schemas.load_schema("mvrank", "tracks.schema.json")
    assert tracks["$defs"]["noise_evidence"] == check["$defs"]["noise_evidence"]  # one evidence, two schemas
    sw = schemas.load_schema("mvrank.numeric", "sweep.schema.json")
    assert sw["properties"]["claim"]["enum"] == list(sweep.CLAIMS)
    assert sw["$defs"]["verdict"]["enum"] == list(sweep.VERDICTS) == check["$defs"]["verdict"]["enum"]
    s7 = schemas.load_schema("mvrank.numeric", "section-7.schema.json")
    assert s7["$defs"]["method"]["enum"] == list(section7.METHODS)
    ver = schemas.load_schema("mvrank.proofs", "verify.schema.json")
    assert ver["$defs"]["status"]["enum"] == [*STATUSES, "error"]
    ide = schemas.load_schema("mvrank.symbolic", "ideals.schema.json")
    assert ide["$defs"]["answer"]["properties"]["cameras"]["enum"] == [*ideals_command.CAMERA_SETS, "symbolic"]


# --- every output against its schema ----------------------------------------------------------------------------


def test_check_json_lines_validate(tmp_path, capsys):
    files = sorted(map(str, EX.glob("*.json")))
    runs = [["--json", *files], ["--json", "--dps", "30", str(EX / "points-4view.json")],
            ["--json", "--float", str(EX / "points-4view-moved-1e-30.json")],
            ["--json", "--noise-px", "1", str(_pixel_scene(tmp_path)), str(EX / "points-4view.json")]]
    jsonl = tmp_path / "s.jsonl"
    jsonl.write_text((EX / "line-4view.json").read_text().replace("\n", " ") + "\n")
    runs.append(["--json", str(jsonl)])
    methods = set()
    for args in runs:
        main(["check", *args])
        reports = _lines(capsys.readouterr().out)
        assert reports
        for report in reports:
            _validate("check", report)
            methods.add(report["evidence"]["method"])
    assert {"noise-model", "numpy.linalg.svd", "python-flint fmpq_mat.rank"} <= methods


def test_tracks_json_lines_validate(tmp_path, capsys):
    scenes = tmp_path / "scenes.jsonl"
    scenes.write_text(json.dumps(json.loads(_pixel_scene(tmp_path).read_text())) + "\n")
    out = tmp_path / "tracks.jsonl"
    assert main(["tracks", str(scenes), "--json", str(out)]) == 0
    rows = _lines(out.read_text())
    assert len(rows) == 1 and rows[0]["twin"] is False
    for row in rows:
        _validate("tracks", row)
    # a twin's line (the data sets make them; here one made by hand from the same fit)
    from mvrank.numeric.measured import NoiseModel

    (row,) = tracks_command.check_scenes(scenes, NoiseModel())
    _validate("tracks", replace(row, twin=True, track=4, replaced_view=1, donor=7).to_json())
    assert "t-viol" in capsys.readouterr().out


def test_tracks_of_a_data_set_validate(tmp_path, capsys):
    from mvrank.vgg import default_data_root, find_sets

    root = default_data_root()
    sets = [p for p in (find_sets(root) if root else []) if p.name == "vgg-merton-college-3"]
    if not sets:
        pytest.skip("no VGG data: set $MVRANK_DATA to the folder holding vgg-*")
    out = tmp_path / "tracks.jsonl"
    assert main(["tracks", str(sets[0]), "--json", str(out)]) == 0
    rows = _lines(out.read_text())
    assert any(r["twin"] for r in rows) and any(not r["twin"] for r in rows)
    for row in rows:
        _validate("tracks", row)
    capsys.readouterr()


def test_sweep_json_validates(tmp_path, capsys):
    from mvrank.numeric import sweep

    out = tmp_path / "sweep.json"
    assert main(["sweep", "lemma-1", "--scenes", "30", "--out", str(out)]) == 0
    _validate("sweep", json.loads(out.read_text()))
    with_problems = json.loads(sweep.render_json(sweep.run_sweep("lemma-1", 400, 1, use_float=True)))
    assert with_problems["problems"]
    _validate("sweep", with_problems)
    _validate("sweep", json.loads(sweep.render_json(sweep.run_sweep("corollary-2", 20, 1, dps=30))))
    capsys.readouterr()


def test_reproduce_section_7_json_validates(tmp_path, capsys):
    assert main(["reproduce", "section-7", "--trials", "2", "--no-plots", "--quiet", "--out", str(tmp_path)]) == 0
    _validate("reproduce", json.loads((tmp_path / "section-7.json").read_text()))
    capsys.readouterr()


def test_verify_json_validates(capsys):
    assert main(["verify", "--only", "lemma-1", "section-5.2", "--quick", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert "false-as-stated" in doc["counts"]  # a counterexample's data is in the document too
    _validate("verify", doc)


def test_derive_json_validates(capsys):
    assert main(["derive", "bilinear", "--format", "json"]) == 0
    _validate("derive", json.loads(capsys.readouterr().out))


def test_ideals_json_validates(capsys):
    from mvrank.symbolic.singular import find_singular

    path, how = find_singular()
    if path is None:
        pytest.skip(f"no Singular: {how}")
    assert main(["ideals", "lines-minors", "--views", "3", "--json"]) == 0
    _validate("ideals", json.loads(capsys.readouterr().out))


# --- a broken object fails its schema ---------------------------------------------------------------------------


def _samples(tmp_path: Path) -> dict[str, dict]:
    """One small valid object per format (made by the writers, not by hand)."""
    from mvrank.numeric import section7 as s7
    from mvrank.numeric import sweep
    from mvrank.numeric.measured import NoiseModel
    from mvrank.symbolic import export
    from mvrank.symbolic.families import derive

    check = json.loads(checking.check_source(checking.Source(str(EX / "points-4view.json")),
                                             checking.Options(form="jsonl")).text)
    scenes = tmp_path / "scenes.jsonl"
    scenes.write_text(json.dumps(json.loads(_pixel_scene(tmp_path).read_text())) + "\n")
    (row,) = tracks_command.check_scenes(scenes, NoiseModel())
    section7 = {"format": "mvrank-section-7/1", "experiment": "section-7", "seed": 0, "trials": 1, "levels_px": [0.0],
                "line_deg_at_5px": 1.0, "methods": ["points"], "setup": s7.setup(), "summary": {"points": []},
                "records": [{"level": 0, "trial": 0, "point_px": 0.0, "line_deg": 0.0,
                             "methods": {"points": {"failed": "initialisation: no motion"}}}]}
    verify = {"format": "mvrank-verify/1", "mvrank": "0", "paper": "p", "quick": True, "seed": 0, "only": [],
              "statuses": {"proved": "…"}, "counts": {"proved": 1}, "claims": 1, "statements": [
                  {"id": "lemma-1", "title": "t", "where": "", "quote": "q", "claims": [
                      {"id": "lemma-1/x", "claim": "c", "quote": "q", "reading": "r", "hypotheses": [],
                       "status": "proved", "meaning": "m", "reason": "r", "note": "", "summary": "s",
                       "counterexample": None,
                       "steps": [{"part": "proof", "kind": "product", "text": "t", "ok": True, "detail": ""}]}]}]}
    ideals = {"format": "mvrank-ideals/1", "seed": 0, "answers": [
        {"question": "lines-minors", "views": 3, "cameras": "generic", "seed": 0, "statements": ["lemma-2"],
         "comparisons": [{"role": "a vs b", "left": "a", "right": "b", "verdict": "equal-after-saturation by ⟨l1⟩",
                          "raw": {"relation": "strictly-contained", "witness_right_not_in_left": "l1_1"},
                          "saturated": [{"by": "⟨l1⟩", "relation": "equal"}], "ring": ["l1_1"],
                          "left_generators": 1, "right_generators": 1}], "facts": {}}]}
    swept = json.loads(sweep.render_json(sweep.run_sweep("lemma-1", 400, 1, use_float=True)))
    swept["problems"] = swept["problems"][:1]  # one problem is enough, and keeps the key-by-key test quick
    return {"check": check, "tracks": row.to_json(), "sweep": swept,
            "reproduce": section7, "ideals": ideals, "verify": verify,
            "derive": json.loads(export.to_json(derive("bilinear", 2)))}


def _paths(doc, path=()):
    """(path, object) of every object inside `doc`, `doc` itself first."""
    if isinstance(doc, dict):
        yield path, doc
        for k, v in doc.items():
            yield from _paths(v, (*path, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from _paths(v, (*path, i))


@pytest.fixture(scope="module")
def samples(tmp_path_factory):
    return _samples(tmp_path_factory.mktemp("samples"))


@pytest.mark.parametrize("command", FORMATS)
def test_the_samples_are_valid(samples, command):
    _validate(command, samples[command])


@pytest.mark.parametrize("command", FORMATS)
def test_every_required_key_is_required(samples, command):
    package, name, _, _ = FORMATS[command]
    v = schemas.validator(package, name)
    schema = schemas.load_schema(package, name)
    doc = samples[command]
    for key in schema["required"]:
        broken = {k: x for k, x in doc.items() if k != key}
        assert schemas.first_error(v, broken) == ("$", f"missing required field {json.dumps(key)}"), (command, key)
    dropped = 0
    for path, obj in list(_paths(doc))[1:]:  # and keys of nested objects the schema requires
        for key in list(obj):
            broken = copy.deepcopy(doc)
            target = broken
            for p in path:
                target = target[p]
            del target[key]
            error = schemas.first_error(v, broken)
            if error is not None and error[1] == f"missing required field {json.dumps(key)}":
                dropped += 1
    assert dropped > 0, command


@pytest.mark.parametrize("command", FORMATS)
def test_a_wrong_format_tag_or_an_unknown_field_fails(samples, command):
    package, name, tag, _ = FORMATS[command]
    v = schemas.validator(package, name)
    doc = samples[command]
    assert schemas.first_error(v, {**doc, "format": tag[:-1] + "2"})[0] == "format"
    assert schemas.first_error(v, {**doc, "colour": "blue"}) == ("$", 'unknown field "colour"')


@pytest.mark.parametrize(("command", "path", "value"), [
    ("check", ("verdict",), "fine"),
    ("check", ("rank",), "1"),
    ("check", ("instance",), "M_q"),
    ("tracks", ("verdict",), "degenerate"),
    ("tracks", ("evidence", "dof"), 1.5),
    ("sweep", ("precision",), "double"),
    ("sweep", ("problems", 0, "verdict"), "maybe"),
    ("reproduce", ("methods", 0), "five-point"),
    ("reproduce", ("records", 0, "methods", "points"), {"failed": 3}),
    ("ideals", ("answers", 0, "comparisons", 0, "raw", "relation"), "contained"),
    ("ideals", ("answers", 0, "cameras"), "orthographic"),
    ("verify", ("statements", 0, "claims", 0, "status"), "probably"),
    ("verify", ("statements", 0, "claims", 0, "steps", 0, "part"), "lemma"),
    ("derive", ("ring",), "GF(7)"),
])
def test_a_wrong_value_fails(samples, command, path, value):
    package, name, _, _ = FORMATS[command]
    broken = copy.deepcopy(samples[command])
    target = broken
    for p in path[:-1]:
        target = target[p]
    target[path[-1]] = value
    assert schemas.first_error(schemas.validator(package, name), broken) is not None


def test_a_twin_line_needs_its_donor(samples):
    v = schemas.validator("mvrank", "tracks.schema.json")
    row = {**samples["tracks"], "twin": True}
    assert schemas.first_error(v, row) is not None
    assert schemas.first_error(v, {**row, "replaced_view": 1, "donor": 2}) is None
    assert schemas.first_error(v, {**samples["tracks"], "donor": 2}) is not None  # a true track has no donor


# --- tables: columns never run together ----------------------------------------------------------------------------

LONG = ["31.186144939", "123456789.123", "-0.000000001", "98765432109876"]


def _columns_apart(lines: list[str], cells: int) -> None:
    """Every line (of non-empty cells) splits into `cells` cells at runs of two spaces or more."""
    import re

    for line in lines:
        assert len(re.split(r" {2,}", line.strip())) == cells, line


def _ruled(text: str, columns: int) -> list[str]:
    """The lines of a table with a rule of dashes under its head: the rule has `columns` runs of dashes two spaces
    or more apart, and every line is blank wherever the rule is (no value reaches into the gap of two columns)."""
    lines = text.splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith("-"))
    rule = lines[at]
    assert len([run for run in rule.split("  ") if run]) == columns and set(rule) == {"-", " "}, rule
    gaps = [i for i, ch in enumerate(rule) if ch == " "]
    for line in lines[at - 1:at] + lines[at + 1:]:
        assert all(i >= len(line) or line[i] == " " for i in gaps), line
    return lines[at + 1:]


def test_output_table_separates_cells_of_any_length():
    text = output.table(["a", "b", "c"], [LONG[:3], ["x", "", "z"], LONG[1:]], right={1, 2})
    lines = text.splitlines()
    assert _ruled(text, 3) == lines[2:]
    assert lines[2].split() == LONG[:3] and not any(line.endswith(" ") for line in lines)
    assert output.GAP == "  "


def test_check_table_rows_stay_apart():
    opts = checking.Options(width=4)
    report = {"instance": "universal-but-very-long", "case": "eq-51", "shape": [123456789, 98765], "rank": 31186144939,
              "bounds": [123456789, 987654321], "verdict": "undecided-for-now", "exact": False, "as_expected": False}
    row = checking.render(report, "a/very/long/path/to/a/scene/file.json", opts)
    head = checking.table_head(opts.width).splitlines()
    _columns_apart([head[0], row], 9)


def test_tracks_table_stays_apart_and_explains_its_columns():
    summary = [{"source": "/x/a-source-with-a-long-name", "kind": "points", "tracks": 123456789, "holds": 31186144939,
                "violated": 0, "undecided": 98765432109876, "violated_rate": 0.5,
                "twins": {"count": 123456789, "holds": 1, "violated": 123456789, "undecided": 31186144939,
                          "caught_rate": 1.0, "decided_violated_rate": None, "auc": 0.123456789, "auc_decided": 1.0}},
               {"source": "s", "kind": "lines", "tracks": 1, "holds": 1, "violated": 0, "undecided": 0,
                "violated_rate": 0.0}]
    text = tracks_command.table(summary)
    legend, table = text.split("\n\n")
    lines = table.splitlines()
    _columns_apart([lines[0], *lines[2:]], 15)
    _ruled(table, 15)
    for column in ("t-viol", "dec-viol%", "AUC-dec", "caught%", "viol%"):
        assert column in legend and column in lines[0]
    assert tracks_command.table(summary, legend=False) == table


def test_reproduce_table_keeps_long_numbers_apart():
    from mvrank.reproduce_command import table

    quart = {"q1": 0.0, "median": 31.186144939, "q3": 0.0}
    huge = {"q1": 0.0, "median": 123456789.123, "q3": 0.0}
    cell = {"rotation-1-2": quart, "rotation-1-4": huge, "translation-1-2": huge, "translation-1-4": None,
            "structure": huge, "failed": 123456789, "unconverged": 0}
    text = table({"bundle": [cell, cell]}, [0.0, 12345.5], ["bundle"])
    lines = text.splitlines()
    _columns_apart([lines[0], *lines[2:]], 9)
    _ruled(text, 9)
    assert "31.186  123456789.123  123456789.123" in lines[2]  # the run-together "31.186144939.032" is gone
    assert lines[3].split()[:2] == ["12345.5", "bundle"]


def test_verify_table_keeps_columns_apart():
    from mvrank.proofs import registry, verify

    statement, claim = registry.select(["lemma-1"])[0]
    long_id = replace(claim, id="lemma-1/" + "x" * 60)
    results = [verify.ClaimResult(statement, long_id, [], 123456789.123, "holds-set-theoretically", "r"),
               verify.ClaimResult(statement, claim, [], 31.186144939, "proved", "r")]
    text = verify.table(results)
    rows = _ruled(text.split("\n\n")[0], 4)
    assert rows[0].startswith(long_id.id + "  holds-set-theoretically  ") and rows[0].endswith("123456789.12")


def test_derive_summary_table_keeps_columns_apart(monkeypatch, capsys):
    from mvrank.symbolic import report

    row = {"family": "a-family-with-a-long-name", "equation": "eq-123456789", "views": 123456789,
           "pattern": "x/l+l/l/l/l/l/l", "size": 31186144939, "minors": 123456789, "zeros": 0, "duplicates": 7,
           "image_multidegree": ["(1,1,1,1)"], "terms": [123456789, 31186144939], "kind": ["multilinear"],
           "factors": "irreducible"}
    monkeypatch.setattr(report, "summary_rows", lambda: [row, {**row, "family": "f"}])
    assert main(["derive", "--summary"]) == 0
    text = capsys.readouterr().out
    _columns_apart(_ruled(text, 12), 12)


def test_ideals_list_keeps_names_apart(capsys):
    from mvrank.symbolic.questions import QUESTIONS

    assert main(["ideals", "list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split("  ")[0] for line in lines] == list(QUESTIONS)


# --- help texts ------------------------------------------------------------------------------------------------


def _actions(p: argparse.ArgumentParser, path: tuple[str, ...] = ("mvrank",)):
    for action in p._actions:
        if isinstance(action, argparse._HelpAction):
            continue
        yield path, action
        if isinstance(action, argparse._SubParsersAction):
            listed = {a.dest: a.help for a in action._choices_actions}
            for name, sub in action.choices.items():
                assert listed.get(name), f"{' '.join(path)} {name}: no help line in the command list"
                yield from _actions(sub, (*path, name))


def test_every_option_and_positional_has_a_help_text():
    missing = [f"{' '.join(path)} {'/'.join(a.option_strings) or a.dest}"
               for path, a in _actions(cli.parser()) if not a.help or a.help == argparse.SUPPRESS]
    assert missing == []
    commands = {path[1] for path, _ in _actions(cli.parser()) if len(path) > 1}
    assert {"check", "verify", "derive", "sweep", "plot", "ideals", "import", "tracks", "validate", "docs",
            "reproduce"} <= commands


def test_json_options_name_their_format(capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "1000")  # argparse would wrap "mvrank-check/1" at its hyphen
    for command, tag in (("check", "mvrank-check/1"), ("tracks", "mvrank-tracks/1"), ("ideals", "mvrank-ideals/1"),
                         ("verify", "mvrank-verify/1"), ("sweep", "mvrank-sweep/1"),
                         ("reproduce", "mvrank-section-7/1"), ("derive", "mvrank-polynomials/1")):
        with pytest.raises(SystemExit):
            main([command, "--help"])
        text = " ".join(capsys.readouterr().out.split())
        assert tag in text, command
    with pytest.raises(SystemExit):
        main(["tracks", "--help"])
    assert "dec-viol%" in capsys.readouterr().out


# --- progress bars: on a terminal only ------------------------------------------------------------------------------


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_bar_only_on_a_terminal(monkeypatch):
    assert not output.show_progress()  # pytest's captured stderr is no terminal
    bar = output.progress_bar(range(3), total=3, desc="x", unit="item")
    assert list(bar) == [0, 1, 2]
    terminal = _Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    assert output.show_progress() and not output.show_progress(quiet=True)
    assert list(output.progress_bar(range(3), total=3, desc="work", unit="item")) == [0, 1, 2]
    assert "work" in terminal.getvalue()
    before = terminal.getvalue()
    with output.progress_bar(total=3, desc="quiet", unit="item", quiet=True) as bar:
        bar.update(3)
    assert terminal.getvalue() == before


def test_commands_draw_no_bar_into_a_redirected_stderr(tmp_path, capsys):
    assert main(["reproduce", "section-7", "--trials", "1", "--no-plots", "--out", str(tmp_path)]) == 0
    assert main(["sweep", "lemma-1", "--scenes", "5", "--out", str(tmp_path / "s.json")]) == 0
    err = capsys.readouterr().err
    assert "it/s" not in err and "trial/s" not in err and "chunk/s" not in err and "%|" not in err


def test_every_schema_is_shipped_in_its_package():
    """The README's table of formats (command, tag, shape, schema) is this test's `FORMATS`; each schema file sits
    in the package of the module that writes the output, and the package data globs (``*.schema.json``) ship it."""
    from importlib import resources

    for command, (package, name, _, _) in FORMATS.items():
        assert resources.files(package).joinpath(name).is_file(), command
