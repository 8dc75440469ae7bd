"""The course notebooks (`notebooks/`, `mvrank.docs`, `mvrank course`): executed, faithful to verify, built.

Every notebook runs once per session (two kernels at a time, warnings fatal); the tests then read the executed
notebooks: the status records the notebooks display equal ``mvrank verify --only ID --json``, every statement id
of DESIGN.md is taken up, exercises carry hidden solutions that assert, pictures carry alt text, the same run
gives the same outputs, and the site builds with no broken internal link.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import nbformat
import pytest

from mvrank import course, docs
from mvrank.docs_command import MARKER
from mvrank.proofs import registry

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"
DESIGN = Path(__file__).resolve().parent.parent.parent / "shared" / "DESIGN.md"

# The statement ids of DESIGN.md ("Statements, by id"), with its example equation ids; where DESIGN.md is at hand
# a test checks this list against it.
DESIGN_IDS = (*registry.IDS, "algorithm-1", "section-7", "eq-19", "eq-41", "eq-46", "eq-49")
UNREGISTERED: tuple[str, ...] = ()


@pytest.fixture(scope="session")
def executed() -> dict[str, nbformat.NotebookNode]:
    from mvrank.symbolic.singular import find_singular

    singular, why = find_singular()
    if singular is None:  # the notebooks assert the ideal-level statuses, which Singular decides
        pytest.skip(f"{why}: the notebooks show the ideal-level statuses it decides")
    return docs.execute_all(docs.sources(NOTEBOOKS), workers=2)


def _records(nb: nbformat.NotebookNode) -> list[dict]:
    return [out["data"][course.STATUS_MIME] for cell in nb.cells if cell.cell_type == "code"
            for out in cell.get("outputs", []) if course.STATUS_MIME in out.get("data", {})]


def _outputs(nb: nbformat.NotebookNode) -> list:
    """What a reader sees: every code cell's outputs without execution counts or metadata."""
    def strip(out: dict) -> dict:
        return {k: v for k, v in out.items() if k not in ("execution_count", "metadata")}

    return [[strip(o) for o in cell.get("outputs", [])] for cell in nb.cells if cell.cell_type == "code"]


def test_the_notebooks_are_the_ones_of_order_in_the_index() -> None:
    paths = docs.sources(NOTEBOOKS)
    assert [p.stem for p in paths] == list(docs.ORDER)
    index = (NOTEBOOKS / "index.md").read_text(encoding="utf-8")
    toctree = index.split("```{toctree}", 1)[1].split("```", 1)[0]
    assert [line.strip() for line in toctree.splitlines() if line.strip() and not line.startswith(":")] == list(
        docs.ORDER)
    assert not list(NOTEBOOKS.glob("*.ipynb")), "the .ipynb files are built, not committed"


def test_every_notebook_runs_every_cell(executed: dict) -> None:
    assert list(executed) == list(docs.ORDER)
    for name, nb in executed.items():
        code = [c for c in nb.cells if c.cell_type == "code"]
        assert code and all(c.execution_count is not None for c in code), name
        assert not [o for c in code for o in c.outputs if o.output_type == "error"], name


def test_every_design_id_is_taken_up_by_a_notebook() -> None:
    text = "\n".join(p.read_text(encoding="utf-8") for p in docs.sources(NOTEBOOKS))
    missing = [i for i in DESIGN_IDS if f"`{i}`" not in text and f'"{i}"' not in text]
    assert not missing


def test_the_id_list_is_design_md_s() -> None:
    if not DESIGN.is_file():
        pytest.skip(f"{DESIGN} not found (a fresh clone without the shared folder)")
    section = DESIGN.read_text(encoding="utf-8").split("## Statements, by id", 1)[1].split("\n## ", 1)[0]
    named = set(re.findall(r"`([a-z]+-[0-9.]+)`", section))
    ranges = {"lemma": 4, "corollary": 7, "comment": 3}  # "lemma-1 … lemma-4" is written as its two ends
    named |= {f"{k}-{i}" for k, n in ranges.items() for i in range(1, n + 1)}
    assert named == set(DESIGN_IDS), sorted(named ^ set(DESIGN_IDS))


def _verify_json(sid: str) -> dict:
    done = subprocess.run([sys.executable, "-m", "mvrank", "verify", "--only", sid, "--json"], capture_output=True,
                          text=True, check=True)
    return json.loads(done.stdout)


def test_each_notebook_shows_the_statuses_of_mvrank_verify(executed: dict) -> None:
    shown: dict[str, dict] = {}
    for name, nb in executed.items():
        for rec in _records(nb):
            assert rec["id"] not in shown, f"{rec['id']} shown twice ({name})"
            shown[rec["id"]] = rec
    assert set(registry.IDS) | set(UNREGISTERED) == set(shown), sorted(set(shown) ^ set(registry.IDS))
    with ThreadPoolExecutor(max_workers=2) as pool:
        answers = dict(zip(registry.IDS, pool.map(_verify_json, registry.IDS), strict=True))
    for sid in registry.IDS:
        rec = shown[sid]
        assert rec["registered"] and rec["seed"] == answers[sid]["seed"] == 0
        want = {c["id"]: {"status": c["status"], "summary": c["summary"]}
                for st in answers[sid]["statements"] for c in st["claims"]}
        assert rec["claims"] == want, sid
    for sid in UNREGISTERED:
        assert shown[sid]["registered"] is False and shown[sid]["why"]
        done = subprocess.run([sys.executable, "-m", "mvrank", "verify", "--only", sid], capture_output=True,
                              text=True)
        assert done.returncode == 2 and f"unknown statement or claim id '{sid}'" in done.stderr


def test_exercises_have_hidden_solutions_that_assert() -> None:
    for path in docs.sources(NOTEBOOKS):
        nb = docs.read(path)
        solutions = [c for c in nb.cells if c.cell_type == "code" and "solution" in c.metadata.get("tags", [])]
        assert len(solutions) >= 2, path.name
        for c in solutions:
            assert "hide-input" in c.metadata["tags"], path.name
            assert re.search(r"^\s*assert ", c.source, re.M), (path.name, c.source[:80])


def test_every_notebook_draws_pictures_with_alt_text(executed: dict) -> None:
    for name, nb in executed.items():
        pictures = [o["data"] for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])
                    if "image/png" in o.get("data", {})]
        assert len(pictures) >= (1 if name == "validate" else 2), name
        for data in pictures:
            assert re.search(r'<img [^>]*alt="[^"]{20,}"', data.get("text/html", "")), name


def test_the_same_run_gives_the_same_outputs(executed: dict) -> None:
    for name in ("introduction", "lemma-1"):
        again = docs.execute(NOTEBOOKS / f"{name}.md")
        assert _outputs(again) == _outputs(executed[name]), name


def test_the_site_builds_with_no_broken_link(executed: dict, tmp_path: Path) -> None:
    site = tmp_path / "site"
    docs.build_site(executed, NOTEBOOKS, site)
    assert docs.check_links(site) == []
    for name in docs.ORDER:
        page = (site / f"{name}.html").read_text(encoding="utf-8")
        assert "<img" in page and 'class="admonition hide above-input"' in page, name  # figures; hidden solutions
    index = (site / "index.html").read_text(encoding="utf-8")
    assert all(f'href="{name}.html"' in index for name in docs.ORDER)
    api = (site / "api" / "mvrank" / "matrix.html").read_text(encoding="utf-8")
    assert "multiple_view_matrix" in api and "eq. 50" in api.replace("(50)", "eq. 50")
    assert (site / "_static" / "mathjax" / docs.MATHJAX_COMPONENT).is_file()  # formulas typeset offline
    for name in docs.ORDER:
        page = (site / f"{name}.html").read_text(encoding="utf-8")
        assert f'src="_static/mathjax/{docs.MATHJAX_COMPONENT}' in page and "cdn.jsdelivr" not in page, name


def test_the_link_check_finds_broken_links_and_missing_alt(tmp_path: Path) -> None:
    (tmp_path / "a.html").write_text('<p id="here"></p><a href="b.html#there">x</a><a href="#here">ok</a>'
                                     '<a href="missing.html">y</a><img src="data:image/png;base64,AA"/>'
                                     '<a href="https://example.org/x">external</a>', encoding="utf-8")
    (tmp_path / "b.html").write_text('<p id="elsewhere"></p><a href="a.html#here">ok</a>', encoding="utf-8")
    problems = docs.check_links(tmp_path)
    assert len(problems) == 3
    assert any("missing.html: no such file" in p for p in problems)
    assert any("no id 'there' in b.html" in p for p in problems)
    assert any("without alt text" in p for p in problems)


def test_the_link_check_finds_what_a_page_loads_from_the_network(tmp_path: Path) -> None:
    (tmp_path / "a.html").write_text('<script src="https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-svg.js"></script>'
                                     '<link rel="stylesheet" href="//fonts.example.org/a.css">'
                                     '<link rel="preconnect" href="https://fonts.example.org">'
                                     '<a href="https://example.org/paper">a link, not a load</a>'
                                     '<img alt="a picture" src="data:image/png;base64,AA"/>', encoding="utf-8")
    problems = docs.check_links(tmp_path)
    assert len(problems) == 2 and all("loaded from the network" in p for p in problems)
    assert "<script> https://cdn.jsdelivr.net" in problems[0] and "<link> //fonts.example.org/a.css" in problems[1]


def test_mathjax_comes_from_its_pip_package_or_the_error_names_it(monkeypatch, capsys, tmp_path: Path) -> None:
    from mvrank.cli import main

    found = docs.mathjax_source()
    assert (found / docs.MATHJAX_COMPONENT).is_file() and (found / "input" / "tex" / "extensions").is_dir()
    copied = docs.copy_mathjax(tmp_path / "_static")
    assert (copied / docs.MATHJAX_COMPONENT).is_file() and not (copied / "tex-chtml-full-speech.js").exists()

    monkeypatch.setattr(docs, "MATHJAX_DISTRIBUTION", "no-such-mathjax-distribution")
    with pytest.raises(docs.SiteError, match="pip install no-such-mathjax-distribution"):
        docs.mathjax_source()

    def never(*args, **kwargs):
        raise AssertionError("the notebooks ran although the site could not be built")

    monkeypatch.setattr(docs, "execute_all", never)
    assert main(["docs", "--out", str(tmp_path / "site")]) == 2
    assert "no-such-mathjax-distribution, which is not installed" in capsys.readouterr().err
    assert not (tmp_path / "site").exists()


def test_a_site_of_some_notebooks_lists_those_only() -> None:
    index = (NOTEBOOKS / "index.md").read_text(encoding="utf-8")
    assert docs.landing_page(index, docs.ORDER) == index
    cut = docs.landing_page(index, ["theorem-1", "lemma-1"])
    toctree = cut.split("```{toctree}", 1)[1].split("```", 1)[0]
    assert [line.strip() for line in toctree.splitlines() if line.strip() and not line.startswith(":")] == [
        "lemma-1", "theorem-1"]
    assert cut.split("```{toctree}")[0] == index.split("```{toctree}")[0] and cut.endswith(index[-60:])


def test_no_notebook_reads_a_path_relative_to_its_folder() -> None:
    for path in docs.sources(NOTEBOOKS):
        for cell in docs.read(path).cells:
            if cell.cell_type == "code":
                assert not re.search(r"""["'](\.\.?/|examples/|notebooks/)""", cell.source), (path.name, cell.source)


def test_the_examples_are_found_from_the_package(monkeypatch, tmp_path: Path) -> None:
    folder = course.examples_dir()
    assert folder == Path(__file__).resolve().parent.parent / "examples" and (folder / "points-4view.json").is_file()
    monkeypatch.setattr(course, "EXAMPLES", tmp_path / "examples")
    with pytest.raises(course.ExamplesNotFound, match=r"not in .*examples: they ship with a checkout"):
        course.examples_dir()
    here = Path.cwd()
    with pytest.raises(ZeroDivisionError), course.in_folder(tmp_path):
        assert Path.cwd() == tmp_path.resolve()
        _ = 1 / 0
    assert Path.cwd() == here


def test_the_introduction_runs_from_any_folder(tmp_path: Path, monkeypatch) -> None:
    elsewhere = tmp_path / "elsewhere"  # no ../examples beside it: the kernel starts in the notebook's folder
    elsewhere.mkdir()
    copy = shutil.copy(NOTEBOOKS / "introduction.md", elsewhere / "introduction.md")
    monkeypatch.chdir(tmp_path)
    nb = docs.execute(Path(copy))
    check = next(c for c in nb.cells if c.cell_type == "code" and '"check"' in c.source)
    shown = "".join(o.get("text", "") for o in check.outputs)
    for name in ("points-4view.json", "point-on-baseline.json", "point-on-line.json", "lines-through-point.json"):
        assert f"\n{name} " in shown, shown
    assert "degenerate" in shown and str(tmp_path) not in shown


def _write_notebook(path: Path, *cells: str) -> Path:
    head = ("---\njupytext:\n  text_representation:\n    format_name: myst\nkernelspec:\n  display_name: Python 3\n"
            "  language: python\n  name: python3\n---\n\n")
    path.write_text(head + "\n".join(f"```{{code-cell}} ipython3\n{c}\n```\n" for c in cells), encoding="utf-8")
    return path


@pytest.mark.parametrize(("cell", "why"), [
    ("import warnings\nwarnings.warn('deprecated', DeprecationWarning)", "DeprecationWarning"),
    ("import sys\nprint('noise', file=sys.stderr)", "wrote to stderr"),
    ("assert 1 == 2, 'the solution is wrong'", "the solution is wrong"),
])
def test_a_failing_cell_fails_its_notebook(tmp_path: Path, cell: str, why: str) -> None:
    path = _write_notebook(tmp_path / "bad.md", "x = 1", cell)
    with pytest.raises(docs.NotebookError, match=why) as info:
        docs.execute(path)
    assert "bad.md" in str(info.value)


def test_a_file_that_is_not_a_myst_notebook_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "plain.md"
    path.write_text("# just Markdown\n", encoding="utf-8")
    with pytest.raises(docs.NotebookError, match="not a MyST notebook"):
        docs.read(path)
    with pytest.raises(docs.NotebookError, match="missing notebooks: introduction"):
        docs.sources(tmp_path)


def test_mvrank_docs_builds_replaces_and_refuses(executed: dict, tmp_path: Path, monkeypatch, capsys) -> None:
    from mvrank.cli import main

    monkeypatch.setattr(docs, "execute_all", lambda paths, workers, progress: dict(executed))
    out = tmp_path / "site"
    assert main(["docs", "--out", str(out), "--no-api"]) == 0
    assert (out / MARKER).exists() and (out / "lemma-1.html").exists()
    (out / "stale.html").write_text("from an earlier build", encoding="utf-8")
    assert main(["docs", "--out", str(out), "--no-api", "--source", str(NOTEBOOKS)]) == 0
    assert not (out / "stale.html").exists(), "a rebuild replaces the site"

    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "thesis.tex").write_text("precious", encoding="utf-8")
    assert main(["docs", "--out", str(mine)]) == 2
    assert "not an mvrank site" in capsys.readouterr().err
    assert [p.name for p in mine.iterdir()] == ["thesis.tex"]

    def broken(paths, workers, progress):
        raise docs.NotebookError("lemma-2.md: cell 4 failed")

    monkeypatch.setattr(docs, "execute_all", broken)
    assert main(["docs", "--out", str(tmp_path / "new")]) == 1
    assert "lemma-2.md: cell 4 failed" in capsys.readouterr().err
    assert not (tmp_path / "new").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine", "site"], "nothing half-written is left"
    assert main(["docs", "--out", str(tmp_path / "x"), "--source", str(tmp_path / "nowhere")]) == 2


def test_the_kernel_is_this_interpreter_with_warnings_fatal(tmp_path: Path) -> None:
    # and, on POSIX, it is reached over Unix sockets (no TCP port for another process to take before it binds)
    transport = "ipc" if os.name == "posix" else "tcp"
    path = _write_notebook(tmp_path / "probe.md", "import sys, warnings\n"
                           f"assert sys.executable == {sys.executable!r}, sys.executable\n"
                           "assert warnings.filters[0][0] == 'error' or any(f[0] == 'error' and f[2] is Warning "
                           "for f in warnings.filters)\n"
                           "import json, pathlib\nfrom ipykernel.connect import get_connection_file\n"
                           "info = json.loads(pathlib.Path(get_connection_file()).read_text())\n"
                           f"assert info['transport'] == {transport!r}, info\n"
                           "assert info['transport'] == 'tcp' or pathlib.Path(info['ip']).is_absolute(), info\n"
                           "print('ok')")
    nb = docs.execute(path)
    assert nb.cells[0].outputs[0]["text"] == "ok\n"


def test_printing_is_one_output_per_stream(tmp_path: Path) -> None:
    path = _write_notebook(tmp_path / "print.md", "import sys, time\nfor i in range(3):\n    print(i, end='')\n"
                           "    sys.stdout.flush()\n    time.sleep(0.05)\nprint()")
    nb = docs.execute(path)
    assert [o["text"] for o in nb.cells[0].outputs] == ["012\n"]
