"""`mvrank check` at scale: directories, JSON Lines, streamed reports, --out, --workers, the progress bar, the
exit status with good and bad inputs mixed, and a start-up that imports only what the check uses."""

from __future__ import annotations

import io
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from mvrank import checking, cli
from mvrank.numeric.scenes import all_kinds, generate, min_views

ROOT = Path(__file__).resolve().parents[1]
EX = ROOT / "examples"


def _run(capsys, *args) -> tuple[int, str, str]:
    code = cli.main(["check", *map(str, args)])
    out = capsys.readouterr()
    return code, out.out, out.err


def _doc(name: str = "points-4view") -> dict:
    return json.loads((EX / f"{name}.json").read_text())


def _jsonl(path: Path, lines: list[str]) -> Path:
    path.write_text("".join(line + "\n" for line in lines), "utf-8")
    return path


def test_json_lines_file_reports_every_scene_and_names_bad_lines(tmp_path, capsys):
    good, line = json.dumps(_doc()), json.dumps(_doc("line-4view"))
    broken = json.dumps({**_doc(), "cameras": "abc"})
    path = _jsonl(tmp_path / "s.jsonl", [good, "", line, broken, "{not json", "   ", good])
    code, out, err = _run(capsys, "--json", path)
    assert code == 2
    reports = [json.loads(x) for x in out.splitlines()]
    assert [(r["file"], r["line"], r["verdict"]) for r in reports] == [
        (str(path), 1, "holds"), (str(path), 3, "holds"), (str(path), 7, "holds")]
    assert err.splitlines() == [f"{path}:4: cameras: expected an array, got a string",
                                f"{path}:5: line: invalid JSON at column 2: Expecting property name enclosed in "
                                "double quotes"]


def test_json_lines_bad_bytes_and_empty_files(tmp_path, capsys):
    path = tmp_path / "s.jsonl"
    path.write_bytes(json.dumps(_doc()).encode() + b"\n" + b'{"name": "\xff"}\n')
    code, out, err = _run(capsys, path)
    assert code == 2 and "holds" in out
    assert err == f"{path}:2: line: not UTF-8 text (byte 10)\n"
    empty = _jsonl(tmp_path / "empty.jsonl", ["", "  "])
    code, out, err = _run(capsys, empty)
    assert (code, out) == (2, "")
    assert err == f"{empty}: file: no scenes; a JSON Lines file holds one scene (a JSON object) per line\n"
    code, out, err = _run(capsys, tmp_path / "missing.jsonl")
    assert code == 2 and err.startswith(f"{tmp_path / 'missing.jsonl'}: file: cannot read ")


def test_an_overlong_line_is_refused_and_the_next_one_read(tmp_path, capsys, monkeypatch):
    good = json.dumps(_doc())
    monkeypatch.setattr(checking, "MAX_FILE_BYTES", len(good) + 10)
    path = _jsonl(tmp_path / "s.jsonl", [good, good + " " * 50, good + "\r"])
    code, out, err = _run(capsys, "--json", path)
    assert code == 2 and [json.loads(x)["line"] for x in out.splitlines()] == [1, 3]
    assert err == f"{path}:2: line: more than {len(good) + 10} bytes, the limit for one scene\n"


def test_a_closed_pipe_stops_quietly(tmp_path):
    inputs = _mixed_inputs(tmp_path)
    run = subprocess.run(f"{sys.executable} -m mvrank check --json {' '.join(inputs)} | head -n 2", shell=True,
                         capture_output=True, text=True, timeout=300)
    assert len(run.stdout.splitlines()) == 2 and "Traceback" not in run.stderr and "BrokenPipe" not in run.stderr


def test_directories_are_walked_in_sorted_order_without_hidden_files(tmp_path, capsys):
    (tmp_path / "b").mkdir()
    (tmp_path / "a").mkdir()
    (tmp_path / ".hidden").mkdir()
    for p in (tmp_path / "b" / "2.json", tmp_path / "a" / "9.json", tmp_path / "a" / "10.json",
              tmp_path / ".hidden" / "x.json", tmp_path / "a" / ".x.json"):
        p.write_text(json.dumps(_doc()))
    _jsonl(tmp_path / "a" / "many.jsonl", [json.dumps(_doc("line-4view"))] * 2)
    (tmp_path / "a" / "notes.txt").write_text("not a scene")
    code, out, err = _run(capsys, "--json", tmp_path)
    assert (code, err) == (0, "")
    labels = [(r["file"], r.get("line")) for r in map(json.loads, out.splitlines())]
    a, b = tmp_path / "a", tmp_path / "b"
    assert labels == [(str(a / "10.json"), None), (str(a / "9.json"), None), (str(a / "many.jsonl"), 1),
                      (str(a / "many.jsonl"), 2), (str(b / "2.json"), None)]
    (tmp_path / "void").mkdir()
    code, out, err = _run(capsys, tmp_path / "void")
    assert (code, out) == (2, "")
    assert err == f"{tmp_path / 'void'}: file: a directory without .json or .jsonl scene files\n"


def test_json_is_json_lines_whatever_the_number_of_inputs(tmp_path, capsys):
    """One shape: one line per scene, each tagged with the format, for one scene file as for many."""
    code, out, _ = _run(capsys, "--json", EX / "points-4view.json")
    assert code == 0 and len(out.splitlines()) == 1 and out.endswith("}\n")
    report = json.loads(out)
    assert report["format"] == checking.FORMAT == "mvrank-check/1" and report["file"] == str(EX / "points-4view.json")
    assert list(report)[:2] == ["format", "file"] and "line" not in report
    one = _jsonl(tmp_path / "one.jsonl", [json.dumps(_doc())])
    code, out, _ = _run(capsys, "--json", one)
    assert len(out.splitlines()) == 1 and json.loads(out)["line"] == 1
    code, out, _ = _run(capsys, "--json", EX / "points-4view.json", EX / "line-4view.json")
    assert [json.loads(x)["format"] for x in out.splitlines()] == ["mvrank-check/1"] * 2


def test_exit_status_mismatch_and_bad_input(tmp_path, capsys):
    wrong = tmp_path / "wrong.json"
    wrong.write_text(json.dumps({**_doc(), "expect": {"rank": 2}}))
    code, out, _ = _run(capsys, EX / "points-4view.json", wrong)
    assert code == 1 and "MISMATCH" in out
    bad = tmp_path / "bad.json"
    bad.write_text("{")
    code, out, err = _run(capsys, EX / "points-4view.json", wrong, bad)
    assert code == 2 and "MISMATCH" in out and err.startswith(f"{bad}: file: invalid JSON")


def test_table_streams_with_fixed_columns(tmp_path, capsys):
    path = _jsonl(tmp_path / "s.jsonl", [json.dumps(_doc())] * 3)
    code, out, _ = _run(capsys, path, EX / "line-4view.json")
    rows = out.splitlines()
    assert code == 0 and len(rows) == 6 and rows[0].split()[:3] == ["file", "instance", "case"]
    starts = {row.index("M_") for row in rows[2:]}
    assert len(starts) == 1, "the instance column starts at the same place in every row"
    assert rows[2].startswith(f"{path}:1 ")


def _mixed_inputs(tmp_path: Path) -> list[str]:
    """A few hundred scenes of every kind, in files and in a JSON Lines file, with bad ones among them."""
    docs = [generate(kind, s, min_views(kind)).to_json() for kind in all_kinds() for s in range(4)]
    folder = tmp_path / "scenes"
    folder.mkdir()
    for i, doc in enumerate(docs[:80]):
        (folder / f"{i:03d}.json").write_text(json.dumps(doc))
    (folder / "050.json").write_text('{"format": "mvrank-scene/1"}')
    lines = [json.dumps(d) for d in docs[80:]]
    lines[7] = "[1, 2"
    _jsonl(tmp_path / "more.jsonl", lines)
    return [str(folder), str(tmp_path / "more.jsonl")]


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "mvrank", "check", *args], capture_output=True, text=True,
                          timeout=300)


def test_output_is_the_same_for_any_number_of_workers(tmp_path):
    inputs = _mixed_inputs(tmp_path)
    runs = [_cli("--json", "--workers", str(w), *inputs) for w in (1, 2, 3)]
    assert {r.returncode for r in runs} == {2}
    assert runs[0].stdout == runs[1].stdout == runs[2].stdout
    assert runs[0].stderr == runs[1].stderr == runs[2].stderr
    assert len(runs[0].stdout.splitlines()) == 4 * len(all_kinds()) - 2 and len(runs[0].stderr.splitlines()) == 2
    table = [_cli("--workers", str(w), *inputs).stdout for w in (1, 2)]
    assert table[0] == table[1]


def test_workers_in_process_match_one_at_a_time(tmp_path, capsys):
    inputs = _mixed_inputs(tmp_path)
    one = _run(capsys, "--json", *inputs)
    two = _run(capsys, "--json", "--workers", "2", *inputs)
    assert one == two and one[0] == 2


def test_out_writes_atomically(tmp_path, capsys, monkeypatch):
    inputs = _mixed_inputs(tmp_path)
    target = tmp_path / "report.jsonl"
    code, out, err = _run(capsys, "--json", "--out", target, *inputs)
    _, plain, _ = _run(capsys, "--json", *inputs)
    assert code == 2 and target.read_text() == plain
    n = len(plain.splitlines())
    assert out == f"wrote {target}: {n} report(s), 2 bad input(s)\n" and len(err.splitlines()) == 2

    calls = []

    def interrupted(src, opts):
        calls.append(src)
        if len(calls) == 30:
            raise KeyboardInterrupt
        return original(src, opts)

    original = checking.check_source
    monkeypatch.setattr(checking, "check_source", interrupted)
    with pytest.raises(KeyboardInterrupt):
        cli.main(["check", "--json", "--out", str(target), *inputs])
    assert target.read_text() == plain, "an interrupted run leaves the previous file as it was"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["more.jsonl", "report.jsonl", "scenes"]


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_bar_on_a_terminal_only(tmp_path, capsys, monkeypatch):
    inputs = _mixed_inputs(tmp_path)
    monkeypatch.setattr(cli, "PROGRESS_DELAY", 0.0)
    code, out, err = _run(capsys, "--json", *inputs)
    assert "scene/s" not in err and "it/s" not in err  # not a terminal: no bar
    terminal = _Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    assert cli.main(["check", "--json", *inputs]) == code
    shown = terminal.getvalue()
    assert "check:" in shown and "scene" in shown
    assert "050.json: scene: missing required field" in shown  # the error lines are still written, whole
    assert "more.jsonl:8: line: invalid JSON at column 6" in shown
    assert capsys.readouterr().out == out


_PROBE = """
import sys
from mvrank.cli import main
status = main(["check", *sys.argv[1:]])
heavy = ("sympy", "numpy", "mpmath", "jsonschema", "matplotlib", "dask", "tqdm")
print(status, *sorted({m.split(".")[0] for m in sys.modules} & set(heavy)))
"""


@pytest.mark.parametrize(("scene", "loaded"), [
    ("points-4view.json", []),  # exact: python-flint and the compiled schema only
    ("line-4view.json", []),
    ("points-4view-float.json", ["numpy"]),  # float64 verdict: numpy, nothing else
])
def test_start_up_imports_only_what_the_check_uses(scene, loaded, tmp_path):
    run = subprocess.run([sys.executable, "-c", _PROBE, str(EX / scene)], capture_output=True, text=True,
                         timeout=120, cwd=tmp_path, env={**os.environ, "PYTHONWARNINGS": "error"})
    assert run.returncode == 0, run.stderr
    last = run.stdout.splitlines()[-1].split()
    assert last == ["0", *loaded], run.stdout


def test_a_bad_scene_loads_jsonschema_to_word_its_error(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({**_doc(), "cameras": 3}))
    run = subprocess.run([sys.executable, "-c", _PROBE, str(bad)], capture_output=True, text=True, timeout=120)
    assert run.stdout.split() == ["2", "jsonschema"]
    assert run.stderr == f"{bad}: cameras: expected an array, got a number\n"
