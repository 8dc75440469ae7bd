"""`mvrank derive`: every family through the CLI, the exports it writes, the summary, the refusals."""

import json
from pathlib import Path

import pytest

from mvrank.cli import main
from mvrank.symbolic.export import from_json
from mvrank.symbolic.families import FAMILIES, derive

EX = Path(__file__).resolve().parents[1] / "examples"


def _run(capsys, *args):
    code = main(["derive", *map(str, args)])
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.mark.parametrize("family", sorted(FAMILIES))
def test_every_family_derives_as_json(capsys, family):
    code, out, err = _run(capsys, family, "--format", "json")
    assert code == 0, err
    data = from_json(out)
    assert len(data.polynomials) == len(derive(family).minors) > 0


def test_text_output_and_out_file(tmp_path, capsys):
    target = tmp_path / "bilinear.txt"
    code, out, _ = _run(capsys, "bilinear", "--out", target)
    assert code == 0 and out == ""
    text = target.read_text()
    assert "x2_1" in text and "R2_11" in text
    assert [p.name for p in tmp_path.iterdir()] == ["bilinear.txt"]  # no temporary file left behind


def test_match_prints_identities(capsys):
    code, out, _ = _run(capsys, "trilinear", "--match")
    assert code == 0
    lines = out.strip().splitlines()
    assert len(lines) == len(derive("trilinear").minors)
    assert all(line.endswith("[holds]") for line in lines)
    assert any("Σ_k x_1k T_k" in line for line in lines)


def test_structure_and_summary(capsys):
    code, out, _ = _run(capsys, "inclusion", "--structure")
    assert code == 0 and out.count("trilinear") == len(derive("inclusion").minors)
    code, out, _ = _run(capsys, "--summary")
    assert code == 0
    for family in FAMILIES:
        assert family in out


def test_pattern_minors_and_planar(capsys):
    code, out, _ = _run(capsys, "minors", "--pattern", "l/x/l", "--format", "json")
    assert code == 0 and from_json(out).polynomials
    code, out, _ = _run(capsys, "planar", "--pattern", "l/x", "--format", "json")
    assert code == 0 and "pi2" in json.loads(out)["symbols"]


def test_cameras_from_a_scene(capsys):
    code, out, err = _run(capsys, "trilinear", "--views", "4", "--cameras-from", EX / "points-4view.json",
                          "--format", "json")
    assert code == 0, err
    names = json.loads(out)["symbols"]
    assert names and all(n.startswith("x") for n in names)


@pytest.mark.parametrize(("args", "message"), [
    (["nonsense"], "unknown family"),
    (["minors", "--pattern", "x/y"], "--pattern"),
    (["bilinear", "--pattern", "x/x"], "fixed matrix"),
    (["trilinear", "--views", "2"], "at least 3 views"),
    (["minors", "--pattern", "x/x/x", "--views", "4"], "--views is 4"),
    (["inclusion", "--views", "30"], "refusing: about"),
    (["trilinear", "--views", "3", "--cameras-from", EX / "points-4view.json"], "4 views"),
    (["trilinear", "--views", "4", "--cameras-from", EX / "points-4view-float.json"], "floats"),
    ([], "give a FAMILY"),
])
def test_refusals_exit_2_with_one_line(capsys, args, message):
    code, out, err = _run(capsys, *args)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and message in err
