"""`mvrank validate --callable`: a user's module in the current folder or a file by path, as a new user runs it;
one-line errors (exit 2, no traceback) for what cannot be loaded; the text report (failures first, nothing-to-show
rows collapsed); the help of every option; progress bars only on a terminal.

The subprocess tests run the installed console script, whose sys.path holds its own bin folder and not the
current one (which is how ``--callable mygeom`` used to fail), with cwd = a fresh folder holding the target."""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from mvrank.cli import main, parser
from mvrank.reference import loader

TARGET = Path(__file__).with_name("test_validate_eight_point.py")  # the 8-point E with its CAPABILITIES
N_VECTORS = 149
# the 8-point E on the corpus: 11 passed, the 4 five-point and 2 six-point samples declined as declared, the
# 132 vectors of the other tasks not applicable
COUNTS = {"passed": 11, "failed": 0, "declined_as_declared": 6, "not_applicable": N_VECTORS - 17}


def _command() -> list[str]:
    """The console script next to this interpreter, else the module in isolated mode (-I: no cwd on sys.path)."""
    script = Path(sys.executable).with_name("mvrank")
    return [str(script)] if script.exists() else [sys.executable, "-I", "-m", "mvrank"]


def _cli(cwd: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([*_command(), "validate", *args], cwd=cwd, capture_output=True, text=True, timeout=300)


def test_a_file_path_runs_and_passes(tmp_path):
    shutil.copy(TARGET, tmp_path / "mygeom.py")
    done = _cli(tmp_path, "--callable", "./mygeom.py")
    assert done.returncode == 0, done.stderr + done.stdout
    assert "total: 11 passed, 0 failed, 6 declined as declared, 132 not applicable" in done.stdout
    assert done.stdout.splitlines()[0] == ("target ./mygeom.py 8pt-1 (declares no minimal solvers and no "
                                           "nonlinear solvers)")
    assert "Traceback" not in done.stderr


def test_a_module_in_the_current_folder_runs_and_passes(tmp_path):
    shutil.copy(TARGET, tmp_path / "mygeom.py")
    done = _cli(tmp_path, "--callable", "mygeom", "--json", "--out", "report.json")
    assert done.returncode == 0, done.stderr
    doc = json.loads(done.stdout)
    assert doc == json.loads((tmp_path / "report.json").read_text())
    (entry,) = doc["targets"]
    assert entry["target"]["name"] == "mygeom" and entry["totals"] == COUNTS
    assert entry["target"]["capabilities"] == {"minimal": False, "nonlinear": False}


def test_a_broken_file_is_one_line_exit_2_no_traceback(tmp_path):
    (tmp_path / "mygeom.py").write_text("def essential(x1, x2)\n    return []\n")  # a syntax error
    done = _cli(tmp_path, "--callable", "./mygeom.py")
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert done.stderr.count("\n") == 1, done.stderr
    assert done.stderr.startswith("mvrank validate: --callable ./mygeom.py: importing ")
    assert "raised SyntaxError" in done.stderr
    done = _cli(tmp_path, "--callable", "nomodule")
    assert done.returncode == 2 and "Traceback" not in done.stderr and done.stderr.count("\n") == 1
    assert f"--callable nomodule: no module named 'nomodule' in the current folder ({tmp_path}" in done.stderr


def _write(folder: Path, name: str, text: str) -> str:
    (folder / f"{name}.py").write_text(text)
    return str(folder / f"{name}.py")


def _essential_file(folder: Path, name: str, declaration: str | None, body: str = "") -> str:
    """The 8-point target with its declaration replaced (None: removed), and `body` appended."""
    source = TARGET.read_text()
    line = 'CAPABILITIES = {"minimal": False, "nonlinear": False}\n'
    assert line in source
    return _write(folder, name, source.replace(line, "" if declaration is None else declaration + "\n") + body)


def test_an_undeclared_decline_fails_through_the_cli(tmp_path, capsys):
    path = _essential_file(tmp_path, "undeclared", None)
    assert main(["validate", "--callable", path, "--families", "two-view"]) == 1
    out = capsys.readouterr().out
    assert "total: 11 passed, 6 failed, 0 declined as declared" in out
    assert "a valid vector needs an answer; a target without minimal solvers" in out


def test_a_declared_solver_that_declines_fails_through_the_cli(tmp_path, capsys):
    path = _essential_file(tmp_path, "claims", 'CAPABILITIES = {"minimal": True, "nonlinear": False}')
    assert main(["validate", "--callable", path, "--families", "two-view"]) == 1
    out = capsys.readouterr().out
    assert "total: 11 passed, 4 failed, 2 declined as declared" in out
    assert out.count("CAPABILITIES['minimal'] is True") == 4


def test_a_wrong_answer_fails_through_the_cli(tmp_path, capsys):
    path = _essential_file(tmp_path, "transposed", 'CAPABILITIES = {"minimal": False, "nonlinear": False}',
                           "\n\n_right = essential\n\n\ndef essential(x1, x2):\n"
                           "    return [E.T for E in _right(x1, x2)]\n")
    assert main(["validate", "--callable", path, "--families", "two-view"]) == 1
    out = capsys.readouterr().out
    assert "FAILED two-view/essential" in out and "sine to the expected E" in out


@pytest.mark.parametrize(("source", "spec", "message"), [
    (None, "./missing.py", "no such file './missing.py'"),
    ("raise RuntimeError('no licence')\n", "PATH", "raised RuntimeError: no licence"),
    ("import not_a_module_anywhere\n", "NAME", "importing 'NAME' failed: ModuleNotFoundError: No module named "
                                               "'not_a_module_anywhere'"),
    ("def essentail(x1, x2):\n    return []\n", "PATH", "offers none of the protocol's tasks (essential, "),
    ("def essentail(x1, x2):\n    return []\n", "PATH", "; rename essentail() → essential"),
    ("def essential(x1, x2):\n    return []\n", "PATH:solve", "has no attribute 'solve' (it has essential)"),
    ("def essential(x1, x2):\n    return []\nCAPABILITIES = {'minimal': 'no'}\n", "PATH",
     "CAPABILITIES['minimal'] must be True or False, not 'no'"),
    ("def essential(x1, x2):\n    return []\nCAPABILITIES = ['minimal']\n", "NAME",
     "CAPABILITIES must be a dict such as {'minimal': False, 'nonlinear': False}, not a list"),
    ("def essential(x1, x2):\n    return []\nCAPABILITIES = {'fast': False}\n", "PATH",
     "CAPABILITIES: unknown capability 'fast'"),
])
def test_callable_errors_name_the_option_and_the_problem(tmp_path, monkeypatch, capsys, source, spec, message):
    name = f"user_{abs(hash((source, spec))) % 10**8}"
    if source is not None:
        path = _write(tmp_path, name, source)
        spec = spec.replace("PATH", path).replace("NAME", name)
        message = message.replace("NAME", name)
    monkeypatch.chdir(tmp_path)
    before = list(sys.path)
    assert main(["validate", "--callable", spec]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"mvrank validate: --callable {spec}: ") and message in err, err
    assert err.count("\n") == 1
    assert sys.path == before  # the folder was on sys.path for the import only


def test_split_spec_and_paths():
    assert loader.split_spec("mygeom") == ("mygeom", "")
    assert loader.split_spec("pkg.geom:Solver.impl") == ("pkg.geom", "Solver.impl")
    assert loader.split_spec("./mygeom.py:essential") == ("./mygeom.py", "essential")
    assert loader.split_spec(r"C:\work\mygeom.py") == (r"C:\work\mygeom.py", "")
    assert loader.is_path("mygeom.py") and loader.is_path("sub/mygeom") and not loader.is_path("pkg.mod")


def test_a_file_named_like_another_module_does_not_shadow_it(tmp_path):
    path = _write(tmp_path, "json", "def essential(x1, x2):\n    return []\n")
    target = loader.load_target(path)
    assert set(target.tasks) == {"essential"}
    assert hasattr(json, "dumps") and sys.modules["json"] is json  # the standard library's json is untouched
    (tmp_path / "sub").mkdir()
    path = _write(tmp_path / "sub", "colorsys", "def essential(x1, x2):\n    return []\n")  # not imported yet
    assert set(loader.load_target(path).tasks) == {"essential"}
    import colorsys

    assert hasattr(colorsys, "rgb_to_hsv")  # the standard library's, not the file registered under its name


def test_the_text_report_puts_failures_first_and_collapses_empty_rows(tmp_path, capsys):
    path = _essential_file(tmp_path, "undeclared_text", None)
    assert main(["validate", "--callable", path]) == 1
    lines = capsys.readouterr().out.splitlines()
    first_failure = next(i for i, x in enumerate(lines) if x.startswith("FAILED "))
    header = next(i for i, x in enumerate(lines) if x.startswith("family "))
    assert lines[1] == "6 failed:" and first_failure == 2 and first_failure < header
    rows = lines[header + 2:]
    table = [x for x in rows if not x.startswith(("not applicable", "total:"))]
    assert len(table) == 8 and all(x.split()[1] == "essential" for x in table)  # only rows with something in them
    collapsed = [x for x in rows if x.startswith("not applicable, not shown: ")]
    assert len(collapsed) == 1 and "132 vectors" in collapsed[0] and "triangulate" in collapsed[0]
    assert lines[-1] == "total: 11 passed, 6 failed, 0 declined as declared, 132 not applicable"


def _subparser(name: str) -> argparse.ArgumentParser:
    sub = next(a for a in parser()._actions if isinstance(a, argparse._SubParsersAction))
    return sub.choices[name]


@pytest.mark.parametrize("command", ["validate", "vectors"])
def test_every_option_has_a_help_text(command):
    p = _subparser(command)
    for action in p._actions:
        assert action.help and action.help != argparse.SUPPRESS, action.option_strings or action.dest
    assert "CAPABILITIES" in (p.epilog or "") or command == "vectors"


def test_json_and_markdown_exclude_each_other(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["validate", "exact", "--json", "--markdown"])
    assert stop.value.code == 2 and "--markdown: not allowed with argument --json" in capsys.readouterr().err


class _Stream:
    def __init__(self, tty: bool) -> None:
        self.tty, self.text = tty, []

    def isatty(self) -> bool:
        return self.tty

    def write(self, s: str) -> int:
        self.text.append(s)
        return len(s)

    def flush(self) -> None:
        pass


@pytest.mark.parametrize("tty", [False, True])
def test_progress_bars_only_on_a_terminal(monkeypatch, tmp_path, tty):
    import tqdm

    seen = []

    class Recorder(tqdm.tqdm):
        def __init__(self, *a, **k):
            seen.append(k.get("disable"))
            super().__init__(*a, **{**k, "disable": True})

    monkeypatch.setattr(tqdm, "tqdm", Recorder)
    monkeypatch.setattr(sys, "stderr", _Stream(tty))
    assert main(["validate", "exact", "--families", "planes"]) == 0
    assert main(["vectors", "--out", str(tmp_path / "v"), "--families", "planes"]) == 0
    assert seen == [not tty, not tty]
