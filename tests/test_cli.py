"""`mvrank check`: the must-show verdicts, stable JSON, the table, and the exit codes."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from mvrank.cli import main

ROOT = Path(__file__).resolve().parents[1]
EX = ROOT / "examples"
KEYS = {"instance", "case", "shape", "rank", "bounds", "verdict", "exact", "evidence"}


def _check(capsys, *args):
    code = main(["check", *map(str, args)])
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.mark.parametrize(("name", "rank", "verdict"), [
    ("points-4view", 1, "holds"),
    ("points-4view-moved-1e-30", 2, "violated"),
    ("point-on-baseline", 0, "degenerate"),
    ("line-4view", 1, "holds"),
    ("point-on-line", 2, "holds"),
    ("coplanar-plane-row", 1, "holds"),
])
def test_must_show_verdicts(capsys, name, rank, verdict):
    code, out, _ = _check(capsys, "--json", EX / f"{name}.json")
    report = json.loads(out)
    assert code == 0
    assert KEYS <= set(report)
    assert (report["rank"], report["verdict"], report["exact"]) == (rank, verdict, True)


def test_json_is_identical_on_every_run():
    files = sorted(map(str, EX.glob("*.json")))
    runs = [subprocess.run([sys.executable, "-m", "mvrank.cli", "check", "--json", *files],
                           capture_output=True, text=True, check=True).stdout for _ in range(2)]
    assert runs[0] == runs[1]
    reports = [json.loads(line) for line in runs[0].splitlines()]  # several files: JSON Lines, in input order
    assert [r["file"] for r in reports] == files


def test_degenerate_reading_names_the_corollary(capsys):
    _, out, _ = _check(capsys, "--json", EX / "point-on-baseline.json")
    assert "Corollary 2" in json.loads(out)["reading"]
    _, out, _ = _check(capsys, "--json", EX / "line-coplanar-centres.json")
    assert "Corollary 4" in json.loads(out)["reading"]


def test_float_scene_reports_singular_values_and_tolerance(capsys):
    code, out, _ = _check(capsys, "--json", EX / "points-4view-float.json")
    report = json.loads(out)
    assert code == 0 and report["exact"] is False and report["rank"] == 1
    ev = report["evidence"]
    assert len(ev["singular_values"]) == 2
    assert ev["singular_values"][1] <= ev["zero_threshold"] < ev["nonzero_threshold"] < ev["singular_values"][0]


def test_forcing_float_on_the_1e30_scene_is_wrong_and_says_so(capsys):
    """float64 cannot see the 1e-30 move; the scene's `expect` block turns that into exit status 1."""
    code, out, _ = _check(capsys, "--json", "--float", EX / "points-4view-moved-1e-30.json")
    report = json.loads(out)
    assert report["rank"] == 1 and report["exact"] is False and report["as_expected"] is False
    assert code == 1
    code, out, _ = _check(capsys, "--json", "--dps", "50", EX / "points-4view-moved-1e-30.json")
    assert json.loads(out)["rank"] == 2 and code == 0


def test_table_over_all_examples(capsys):
    code, out, _ = _check(capsys, *sorted(EX.glob("*.json")))
    assert code == 0
    lines = out.strip().splitlines()
    assert lines[0].split()[:3] == ["file", "instance", "case"]
    assert len(lines) == 2 + len(list(EX.glob("*.json")))
    assert "MISMATCH" not in out


def test_ground_truth_mismatch_is_reported(tmp_path, capsys):
    scene = json.loads((EX / "points-4view.json").read_text())
    scene["ground_truth"]["points"]["p"] = [1, 1, 1, 1]
    path = tmp_path / "s.json"
    path.write_text(json.dumps(scene))
    _, out, _ = _check(capsys, "--json", path)
    assert json.loads(out)["ground_truth_mismatches"] == [f"views[{i}].points.p" for i in range(4)]


def test_usage_errors_exit_2(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["check", "--dps", "abc", str(EX / "points-4view.json")])
    assert exc.value.code == 2
    with pytest.raises(SystemExit):
        main([])


def test_check_without_a_scene_gives_one_line_and_status_2(capsys):
    code, out, err = _check(capsys)
    assert code == 2 and out == ""
    assert err == ("mvrank check: no scene given; name scene files (.json), JSON Lines files (.jsonl) or "
                   "directories\n")
    code, out, err = _check(capsys, "--workers", "0", EX / "points-4view.json")
    assert code == 2 and out == "" and err == "mvrank check: --workers must be at least 1\n"


def test_version_and_python_dash_m_mvrank():
    import mvrank

    meta = (ROOT / "pyproject.toml").read_text()
    assert f'version = "{mvrank.__version__}"' in meta
    run = subprocess.run([sys.executable, "-m", "mvrank", "--version"], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0 and run.stdout == f"mvrank {mvrank.__version__}\n"
    run = subprocess.run([sys.executable, "-m", "mvrank", "check", "--json", str(EX / "points-4view.json")],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0 and json.loads(run.stdout)["verdict"] == "holds"
    run = subprocess.run([sys.executable, "-m", "mvrank", "check", str(ROOT / "no-such-scene.json")],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 2 and run.stdout == ""
    assert run.stderr == (f"{ROOT / 'no-such-scene.json'}: file: cannot read '{ROOT / 'no-such-scene.json'}': "
                          "No such file or directory\n")


def test_help_texts_name_the_engines(capsys):
    with pytest.raises(SystemExit):
        main(["check", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "certified ball arithmetic" in text and "arb)" in text and "mpmath" not in text
    assert "JSON Lines" in text and "--workers" in text and "atomically" in text
