"""``mvrank docs --out DIR [--source DIR] [--workers W] [--no-api]``: the course site, built in one command.

Executes every notebook of `mvrank.docs.ORDER` (warnings fatal, a progress bar), renders them with the API
reference into static HTML, and checks every internal link and every image's alt text (`mvrank.docs`). DIR is
replaced only when all of that passed: the site is built beside it and renamed into place, so a failed build
leaves the previous site (or nothing) — never half a site. A folder that exists and is not an mvrank site is
refused rather than overwritten. The pages open offline: MathJax comes from a pip package
(`mvrank.docs.MATHJAX_DISTRIBUTION`), checked for before any notebook runs. Exit status: 0 built; 1 a notebook,
the Sphinx build or the link check failed (the message names the notebook and cell, the warning or the links);
2 bad usage, or the MathJax package missing (the message says what to install).
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
from pathlib import Path
from typing import Any

MARKER = ".mvrank-site"  # written into every site, so that `--out` may replace an earlier one and nothing else


def add_parser(sub: Any) -> None:
    d = sub.add_parser(
        "docs", help="execute the notebooks and build the course site (HTML, with the API reference)",
        description="Execute the text notebooks of notebooks/ (warnings fatal), render them with an API reference "
                    "generated from the docstrings into static HTML that opens from disk, and check its links.")
    d.add_argument("--out", required=True, metavar="DIR", help="the site folder (replaced only by a complete site)")
    d.add_argument("--source", metavar="DIR", help="the notebooks folder (default: ./notebooks, or the checkout's)")
    d.add_argument("--workers", type=int, default=2, metavar="W", help="notebooks executed at once (default 2)")
    d.add_argument("--no-api", action="store_true", help="leave out the API reference (faster)")
    d.set_defaults(run=run)


def _fail(message: str, status: int) -> int:
    print(f"mvrank docs: {message}", file=sys.stderr)
    return status


def run(args: argparse.Namespace) -> int:
    from mvrank import docs

    out = Path(args.out)
    if args.workers < 1:
        return _fail(f"--workers must be at least 1, got {args.workers}", 2)
    if out.exists() and not (out.is_dir() and ((out / MARKER).exists() or not any(out.iterdir()))):
        return _fail(f"--out {out}: exists and is not an mvrank site (no {MARKER}); choose a new or empty folder", 2)
    try:
        paths = docs.sources(docs.source_dir(args.source))
    except docs.NotebookError as exc:
        return _fail(str(exc), 2)
    try:  # before the notebooks run for minutes: the site could not typeset a formula without it
        docs.mathjax_source()
    except docs.SiteError as exc:
        return _fail(str(exc), 2)

    from mvrank.output import progress_bar

    def bar(items: Any, n: int) -> Any:  # drawn only on a terminal (mvrank.output.show_progress)
        return progress_bar(items, total=n, desc="notebooks", unit="nb", leave=True)

    try:
        executed = docs.execute_all(paths, workers=args.workers, progress=bar)
    except docs.NotebookError as exc:
        return _fail(str(exc), 1)
    folder = out.resolve().parent
    folder.mkdir(parents=True, exist_ok=True)
    new = Path(tempfile.mkdtemp(dir=folder, prefix=f".{out.name}.new."))
    try:
        try:
            docs.build_site(executed, paths[0].parent, new, api=not args.no_api)
        except Exception as exc:  # Sphinx raises its warnings as errors; pdoc an import failure
            return _fail(f"the site did not build: {type(exc).__name__}: {exc}", 1)
        problems = docs.check_links(new)
        if problems:
            return _fail(f"{len(problems)} broken link(s) or image(s) without alt text:\n  " + "\n  ".join(problems),
                         1)
        (new / MARKER).write_text("built by mvrank docs\n", encoding="utf-8")
        if out.exists():
            old = Path(tempfile.mkdtemp(dir=folder, prefix=f".{out.name}.old."))
            out.rename(old / "site")
            new.rename(out)
            shutil.rmtree(old)
        else:
            new.rename(out)
    finally:
        if new.exists():
            shutil.rmtree(new)
    print(f"site: {out / 'index.html'} ({len(executed)} notebooks"
          f"{'' if args.no_api else ', API reference in api/'}); links checked")
    return 0
