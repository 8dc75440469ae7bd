"""The README runs: every shell, Python and JSON block is run as copied, so that no snippet can rot.

A fenced block tagged ``sh``, ``python`` or ``json`` is a snippet; an untagged block is a synopsis or a printed
output, not run. The line before a block may say how to take it:

- ``<!-- ci: main -->`` / ``<!-- ci: test -->``: the two set-up commands, run by ``.ci/run`` (which reads them
  from the README), not here;
- ``<!-- readme: skip REASON -->``: not run, for the reason given (a server, a long run);
- ``<!-- readme: scene [OPTIONS VERDICT] -->``: a scene file, checked (and, with ``--noise-px S VERDICT``, judged
  by the noise model, which must give VERDICT).

Python blocks whose first line is ``# NAME.py`` are files: they are written into one folder, where the other
blocks then run (a ``test_*.py`` file is run by pytest there). Shell blocks run with bash (``set -euo pipefail``)
in that folder, which also holds copies of ``examples/`` and ``notebooks/``, with ``.venv/bin/`` meaning this
interpreter's folder.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
BIN = Path(sys.executable).parent


@dataclass(frozen=True)
class Block:
    line: int  # of the opening fence, from 1
    lang: str
    text: str
    marker: str  # the HTML comment on the line before, or ""

    def __str__(self) -> str:
        return f"README.md:{self.line}"

    @property
    def filename(self) -> str | None:
        m = re.match(r"# ([\w.-]+\.py)\b", self.text)
        return m.group(1) if self.lang == "python" and m else None


def blocks() -> list[Block]:
    lines = README.read_text(encoding="utf-8").splitlines()
    out, i = [], 0
    while i < len(lines):
        m = re.match(r"^```(\w*)\s*$", lines[i])
        if not m:
            i += 1
            continue
        start, lang = i, m.group(1)
        j = i + 1
        while not lines[j].startswith("```"):
            j += 1
        before = lines[start - 1].strip() if start else ""
        marker = before if before.startswith("<!--") else ""
        out.append(Block(start + 1, lang, "\n".join(lines[start + 1:j]) + "\n", marker))
        i = j + 1
    return out


SNIPPETS = [b for b in blocks() if b.lang]


def test_the_readme_has_snippets_and_only_known_kinds():
    assert {b.lang for b in SNIPPETS} <= {"sh", "python", "json"}, {b.lang for b in SNIPPETS}
    assert sum(b.lang == "python" for b in SNIPPETS) >= 3 and sum(b.lang == "sh" for b in SNIPPETS) >= 3
    for b in SNIPPETS:
        if b.marker:
            assert re.match(r"<!-- (ci: (main|test)|readme: (skip \S.*|scene( .*)?)) -->$", b.marker), (str(b),
                                                                                                       b.marker)
    assert [b.marker for b in SNIPPETS if b.marker.startswith("<!-- ci:")] == ["<!-- ci: main -->",
                                                                               "<!-- ci: test -->"]


@pytest.fixture(scope="module")
def folder(tmp_path_factory) -> Path:
    """One folder with the README's files, and copies of examples/ and notebooks/ (so snippets write nothing into
    the repository)."""
    where = tmp_path_factory.mktemp("readme")
    for name in ("examples", "notebooks"):
        shutil.copytree(ROOT / name, where / name)
    for b in SNIPPETS:
        if b.filename:
            (where / b.filename).write_text(b.text, encoding="utf-8")
    return where


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PATH"] = f"{BIN}{os.pathsep}{env.get('PATH', '')}"
    env.pop("PYTHONPATH", None)
    return env


def _run(cmd: list[str], cwd: Path, timeout: float = 900) -> subprocess.CompletedProcess:
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout, env=_env(),
                          stdin=subprocess.DEVNULL)


@pytest.mark.parametrize("block", SNIPPETS, ids=str)
def test_snippet_runs_as_copied(block: Block, folder: Path):
    if block.marker.startswith("<!-- ci:"):
        pytest.skip("a set-up command: .ci/run reads it from the README and runs it in a fresh environment")
    if block.marker.startswith("<!-- readme: skip"):
        pytest.skip(block.marker.removeprefix("<!-- readme: skip").removesuffix("-->").strip())
    if block.lang == "json":
        _check_scene(block)
        return
    if block.lang == "python" and block.filename and not block.filename.startswith("test_"):
        compile(block.text, block.filename, "exec")  # a module the other snippets use (and run)
        return
    if block.lang == "python" and block.filename:
        proc = _run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", block.filename], folder)
        assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-2000:]
        assert re.search(r"\d+ passed", proc.stdout), proc.stdout[-2000:]
        return
    if block.lang == "python":
        proc = _run([sys.executable, "-c", block.text], folder)
    else:
        script = block.text.replace(".venv/bin/", f"{BIN}/")
        proc = _run(["bash", "-c", "set -euo pipefail\n" + script], folder)
    assert proc.returncode == 0, f"{block} exited {proc.returncode}:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"


def _check_scene(block: Block) -> None:
    from mvrank.checking import check_scene
    from mvrank.numeric.measured import NoiseModel
    from mvrank.scene import build_scene

    assert block.marker.startswith("<!-- readme: scene"), f"{block}: a JSON block must say how to take it"
    scene = build_scene(json.loads(block.text))
    options = block.marker.removeprefix("<!-- readme: scene").removesuffix("-->").split()
    if options:
        flag, sigma, verdict = options
        assert flag == "--noise-px"
        assert check_scene(scene, noise=NoiseModel(float(sigma)))["verdict"] == verdict
    else:
        report = check_scene(scene)
        assert report.get("as_expected", True), report
        assert report.get("ground_truth_mismatches", []) == [], report


def test_a_broken_snippet_would_fail(tmp_path):
    """The runner's own negative case: a Python block that raises, and a shell block that fails, are caught."""
    bad_py = Block(1, "python", "raise SystemExit(3)\n", "")
    bad_sh = Block(2, "sh", "mvrank check no-such-file.json\n", "")
    for b in (bad_py, bad_sh):
        with pytest.raises(AssertionError):
            test_snippet_runs_as_copied(b, tmp_path)
