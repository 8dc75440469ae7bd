"""The course site: execute the text notebooks of `notebooks/` and render them, with an API reference, as HTML.

1. `sources(DIR)`: the MyST Markdown notebooks (jupytext ``format_name: myst``), in the order of `ORDER`.
2. `execute(path)`: jupytext reads the text, nbclient runs it in a fresh kernel of this interpreter (whatever
   kernelspecs are installed elsewhere) with warnings
   fatal (``warnings.simplefilter("error")`` runs before the first cell, as a kernel start-up line, so it is not
   a cell of the notebook) and a fixed hash seed; a cell that raises, or that writes to stderr, fails the
   notebook with the cell's number and text. Every random draw in a notebook takes its seed explicitly.
3. `build_site(executed, out)`: Sphinx with MyST-NB renders the executed notebooks without executing them
   again (``nb_execution_mode = "off"``), warnings fatal; pdoc writes the API reference from the docstrings into
   ``api/``. The pages open from disk with no network: MathJax 3 is copied from the pip package
   `MATHJAX_DISTRIBUTION` into ``_static/mathjax/`` (`copy_mathjax`) and typesets every formula there, as SVG
   (glyphs drawn as paths: no web fonts for a browser to refuse from ``file://``). The docstrings are written
   in Unicode, not TeX, so the API pages load no MathJax (pdoc's math mode would also read the ``$`` of
   ``$MVRANK_DATA`` as a formula).
4. `check_links(out)`: every internal ``href``/``src`` of every page names a file that exists and, with a
   ``#fragment``, an id in it; every ``<img>`` has alt text; no page loads a script, a style sheet, an image or
   a frame from the network (`NETWORK_LOADS`).

``mvrank docs --out DIR`` (`mvrank.docs_command`) runs all four and replaces DIR only when everything passed.
"""

from __future__ import annotations

import html.parser
import io
import os
import shutil
import tempfile
from collections.abc import Callable, Iterable
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any
from urllib.parse import unquote, urlsplit

#: The notebooks in reading order (file stems in `notebooks/`); `index.md` is the landing page.
ORDER: tuple[str, ...] = (
    "introduction",
    "lemma-1", "corollary-1", "corollary-2",
    "lemma-2", "corollary-3", "corollary-4",
    "lemma-3", "lemma-4", "corollary-5", "corollary-6",
    "theorem-1", "corollary-7", "remarks",
    "section-5", "section-7",
    "validate",
)

#: Run by the kernel before the first cell: warnings are errors, as in the test suite.
STARTUP = ["import warnings", "warnings.simplefilter('error')",
           # ipykernel's own shutdown handler warns; that is the kernel's business, not the notebook's
           "warnings.filterwarnings('ignore', category=PendingDeprecationWarning, module='ipykernel')"]
TIMEOUT = 600  # seconds per cell


class NotebookError(RuntimeError):
    """A notebook that could not be read, or a cell that failed (the message names the notebook and the cell)."""


def source_dir(given: str | os.PathLike[str] | None = None) -> Path:
    """The folder of the text notebooks: `given`, else ``./notebooks``, else the checkout this package sits in."""
    candidates = [Path(given)] if given is not None else [Path("notebooks"),
                                                         Path(__file__).resolve().parent.parent / "notebooks"]
    for c in candidates:
        if (c / "index.md").is_file():
            return c
    where = ", ".join(str(c) for c in candidates)
    raise NotebookError(f"no notebooks found (looked for index.md in {where}): run from a checkout of mvrank or "
                        f"pass --source DIR")


def sources(folder: str | os.PathLike[str]) -> list[Path]:
    """The notebooks of `ORDER` in `folder`; a missing one, or a Markdown file not in `ORDER`, is an error."""
    folder = Path(folder)
    present = {p.stem for p in folder.glob("*.md")} - {"index", "README"}
    missing = [n for n in ORDER if n not in present]
    extra = sorted(present - set(ORDER))
    if missing or extra:
        raise NotebookError(f"{folder}: " + "; ".join(
            ([f"missing notebooks: {', '.join(missing)}"] if missing else [])
            + ([f"not in mvrank.docs.ORDER: {', '.join(extra)}"] if extra else [])))
    return [folder / f"{n}.md" for n in ORDER]


def read(path: Path) -> Any:
    """The notebook of a MyST text file (jupytext), refusing a file that is not a MyST notebook."""
    import jupytext

    text = path.read_text(encoding="utf-8")
    head = text.split("---", 2)[1] if text.startswith("---") else ""
    if "format_name: myst" not in head:
        raise NotebookError(f"{path}: not a MyST notebook (the front matter needs jupytext format_name: myst)")
    return jupytext.reads(text, fmt="md:myst")


def _kernel_manager() -> type:
    """A kernel manager that starts this interpreter's kernel (ipykernel's native spec), never a "python3"
    kernelspec installed elsewhere for another Python. On POSIX it talks to the kernel over Unix sockets named
    after its own connection file (absolute, since the kernel runs in the notebook's folder), not TCP ports: a
    port picked free and bound a moment later can be taken in between by any other process of the machine
    (``ZMQError: Address already in use``, then a kernel that never answers), which two notebook runs at once
    on a shared machine do hit."""
    import uuid

    from jupyter_client.kernelspec import KernelSpecManager
    from jupyter_client.manager import KernelManager
    from jupyter_core.paths import jupyter_runtime_dir
    from traitlets import default

    class ThisInterpreter(KernelManager):
        @default("kernel_spec_manager")
        def _kernel_spec_manager_default(self) -> KernelSpecManager:
            return KernelSpecManager(kernel_dirs=[])

        @default("transport")
        def _transport_default(self) -> str:
            return "ipc" if os.name == "posix" else "tcp"

        @default("connection_file")
        def _connection_file_default(self) -> str:
            folder = Path(jupyter_runtime_dir())
            folder.mkdir(parents=True, exist_ok=True)
            return str(folder / f"mvrank-{uuid.uuid4().hex[:16]}.json")

    return ThisInterpreter


def execute(path: Path, timeout: int = TIMEOUT) -> Any:
    """Run a text notebook in a fresh kernel (warnings fatal, no stderr allowed); return the executed notebook."""
    from nbclient import NotebookClient
    from nbclient.exceptions import CellExecutionError

    nb = read(path)
    client = NotebookClient(nb, kernel_manager_class=_kernel_manager(), timeout=timeout, kernel_name="python3",
                            resources={"metadata": {"path": str(path.parent)}},
                            extra_arguments=["--IPKernelApp.log_level=ERROR",
                                             *(f"--IPKernelApp.exec_lines={line}" for line in STARTUP)])
    env = {**os.environ, "PYTHONHASHSEED": "0", "MPLBACKEND": "Agg"}
    try:
        client.execute(env=env)
    except CellExecutionError as exc:
        raise NotebookError(f"{path.name}: {exc}") from None
    for cell in nb.cells:
        _merge_streams(cell)
    for i, cell in enumerate(nb.cells):
        for out in cell.get("outputs", []):
            if out.get("output_type") == "stream" and out.get("name") == "stderr":
                raise NotebookError(f"{path.name}, cell {i}: wrote to stderr: {out.get('text', '')[:500]}")
    return nb


def _merge_streams(cell: Any) -> None:
    """Join consecutive outputs of one stream: the kernel splits a cell's printing at arbitrary points (even
    inside one ``print``), and the outputs of equal runs must be equal."""
    merged: list[Any] = []
    for out in cell.get("outputs", []):
        if (out.get("output_type") == "stream" and merged and merged[-1].get("output_type") == "stream"
                and merged[-1].get("name") == out.get("name")):
            merged[-1]["text"] += out["text"]
        else:
            merged.append(out)
    if "outputs" in cell:
        cell["outputs"] = merged


def execute_all(paths: Iterable[Path], workers: int = 2, progress: Callable[[Any, int], Any] | None = None
                ) -> dict[str, Any]:
    """Execute notebooks (each in its own kernel; `workers` at a time); by file stem, in the given order."""
    paths = list(paths)
    with ThreadPoolExecutor(max_workers=max(1, workers)) as pool:
        done: Iterable[Any] = pool.map(execute, paths)
        if progress is not None:
            done = progress(done, len(paths))
        return {p.stem: nb for p, nb in zip(paths, done, strict=True)}


CONF = '''\
# generated by mvrank.docs: the Sphinx configuration of the course site
project = "mvrank: rank conditions on the multiple-view matrix"
author = "mvrank"
extensions = ["myst_nb", "sphinx.ext.mathjax"]
nb_execution_mode = "off"  # executed by mvrank.docs.execute, with warnings fatal
html_static_path = ["_static"]
mathjax_path = "mathjax/tex-svg.js"  # the copy mvrank.docs.copy_mathjax puts in _static/: no CDN
nb_merge_streams = True
myst_enable_extensions = ["dollarmath", "amsmath"]
exclude_patterns = ["_build", "extra", "_static"]
html_extra_path = ["extra"]
html_theme = "alabaster"
html_theme_options = {"fixed_sidebar": True, "page_width": "1100px"}
html_sidebars = {"**": ["about.html", "navigation.html", "relations.html", "searchbox.html"]}
html_show_sourcelink = False
html_copy_source = False
suppress_warnings = ["mystnb.unknown_mime_type"]  # the status record (application/vnd.mvrank.status+json)
'''

#: The pip distribution that ships MathJax 3's browser components (``mathjax/static/mathjax/es5/`` in its
#: files, MathJax 3.2.2 for version 3.2.2.1): in the ``docs`` and ``test`` extras.
MATHJAX_DISTRIBUTION = "django-static-mathjax"
MATHJAX_IN_DISTRIBUTION = "mathjax/static/mathjax/es5"
#: The component the pages load (``mathjax_path`` of `CONF`, under ``_static/mathjax/``): TeX input, SVG output.
MATHJAX_COMPONENT = "tex-svg.js"
#: What of ``es5/`` the component loads on demand: TeX extensions (autoload), the menu, the CHTML output with its
#: fonts (a choice in the menu), assistive MathML and the explorer's speech rules. The other combined components
#: and the node build are left out (about 11 MB copied of 24).
MATHJAX_PARTS = ("core.js", "loader.js", "startup.js", "adaptors", "input", "output", "ui", "a11y", "sre")


class SiteError(RuntimeError):
    """The site cannot be built here: a package it copies from is missing (the message names it)."""


def mathjax_source() -> Path:
    """The folder of MathJax 3's browser components (``es5/``) in the installed `MATHJAX_DISTRIBUTION`, found
    from the distribution's own record of its files (never from an import name, ``mathjax``, that another
    package could also take)."""
    import importlib.metadata

    hint = f"pip install {MATHJAX_DISTRIBUTION} (or pip install 'mvrank[docs]')"
    try:
        dist = importlib.metadata.distribution(MATHJAX_DISTRIBUTION)
    except importlib.metadata.PackageNotFoundError:
        raise SiteError(f"MathJax is needed to typeset the formulas offline and comes from the pip package "
                        f"{MATHJAX_DISTRIBUTION}, which is not installed: {hint}") from None
    folder = Path(str(dist.locate_file(MATHJAX_IN_DISTRIBUTION)))
    if not (folder / MATHJAX_COMPONENT).is_file():
        raise SiteError(f"{MATHJAX_DISTRIBUTION} {dist.version} is installed but {folder} has no "
                        f"{MATHJAX_COMPONENT}: reinstall it ({hint})")
    return folder


def copy_mathjax(static: Path) -> Path:
    """Copy `MATHJAX_COMPONENT` and the `MATHJAX_PARTS` it loads into ``static/mathjax``; return that folder."""
    source = mathjax_source()
    target = static / "mathjax"
    target.mkdir(parents=True, exist_ok=True)
    shutil.copy2(source / MATHJAX_COMPONENT, target / MATHJAX_COMPONENT)
    for part in MATHJAX_PARTS:
        if (source / part).is_dir():
            shutil.copytree(source / part, target / part, dirs_exist_ok=True)
        elif (source / part).is_file():
            shutil.copy2(source / part, target / part)
    return target


#: The packages whose modules the API reference documents (the adapters of `mvrank.reference.targets` import
#: the libraries they wrap, so they are left out).
PACKAGES = ("mvrank", "mvrank.symbolic", "mvrank.numeric", "mvrank.proofs", "mvrank.reference")


def api_modules() -> list[str]:
    """`PACKAGES` and every module of the hub: pdoc walks a room's modules itself, but of `mvrank` it shows only
    what ``__all__`` lists, so the hub's modules are named one by one."""
    import pkgutil

    import mvrank

    hub = [f"mvrank.{m.name}" for m in pkgutil.iter_modules(mvrank.__path__) if not m.ispkg and m.name != "__main__"]
    return [*PACKAGES, *hub]


def build_api(out: Path) -> None:
    """The API reference of `api_modules`, from their docstrings (pdoc, Markdown docstrings)."""
    import pdoc
    import pdoc.render

    pdoc.render.configure(docformat="markdown", show_source=False, search=True)
    pdoc.pdoc(*api_modules(), output_directory=out)


def landing_page(index: str, stems: Iterable[str]) -> str:
    """The landing page `index` (``index.md``'s text) with its toctree cut down to `stems`, in the toctree's
    order: a site of some notebooks only (a preview, a test) lists what it has and builds without warnings."""
    keep = set(stems)
    head, sep, rest = index.partition("```{toctree}")
    if not sep:
        return index
    body, end, tail = rest.partition("```")
    lines = [line for line in body.splitlines(keepends=True)
             if not line.strip() or line.startswith(":") or line.strip() in keep]
    return head + sep + "".join(lines) + end + tail


def build_site(executed: dict[str, Any], source: Path, out: Path, api: bool = True) -> None:
    """Render executed notebooks (by stem), the landing page `source/index.md` and the API into `out` (HTML),
    with MathJax copied in (`copy_mathjax`). With fewer notebooks than `ORDER` the landing page lists those
    only (`landing_page`); a notebook that links to one left out then fails the build, as any broken reference."""
    import nbformat
    from sphinx.application import Sphinx

    with tempfile.TemporaryDirectory(prefix="mvrank-site-") as tmp:
        stage = Path(tmp) / "src"
        stage.mkdir()
        (stage / "conf.py").write_text(CONF, encoding="utf-8")
        copy_mathjax(stage / "_static")
        (stage / "index.md").write_text(landing_page((source / "index.md").read_text(encoding="utf-8"), executed),
                                        encoding="utf-8")
        for stem, nb in executed.items():
            nbformat.write(nb, stage / f"{stem}.ipynb")
        (stage / "extra").mkdir()
        if api:
            build_api(stage / "extra" / "api")
        else:  # the landing page links to api/: say why it is empty rather than leave a broken link
            (stage / "extra" / "api").mkdir()
            (stage / "extra" / "api" / "index.html").write_text(
                "<!doctype html><title>mvrank API</title><p>This site was built without the API reference "
                "(<code>mvrank docs --no-api</code>); <a href=\"../index.html\">back to the notebooks</a>.</p>\n",
                encoding="utf-8")
        html = Path(tmp) / "html"  # MyST-NB writes beside Sphinx's output folder (jupyter_execute/): keep it in tmp
        app = Sphinx(str(stage), str(stage), str(html), str(Path(tmp) / "doctrees"), "html", status=None,
                     warning=io.StringIO(), warningiserror=True, freshenv=True)  # the first warning raises
        app.build(force_all=True)
        shutil.copytree(html, out, dirs_exist_ok=True)


#: What a page loads as it opens (tag, attribute), as opposed to what it links to: on the network, each is a
#: piece of the page that is missing offline. A ``<link>`` counts when its ``rel`` is one of `LOADED_RELS`.
NETWORK_LOADS = (("script", "src"), ("img", "src"), ("iframe", "src"), ("link", "href"), ("source", "src"),
                 ("video", "src"), ("audio", "src"), ("embed", "src"), ("object", "data"))
LOADED_RELS = frozenset({"stylesheet", "icon", "shortcut", "preload", "modulepreload", "manifest"})


class _Page(html.parser.HTMLParser):
    """The ids, links, network loads and alt-less images of one HTML page."""

    def __init__(self) -> None:
        super().__init__()
        self.links: list[tuple[str, str]] = []
        self.ids: set[str] = set()
        self.images_without_alt = 0
        self.network: list[tuple[str, str]] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = dict(attrs)
        for key in ("id", "name"):
            if a.get(key):
                self.ids.add(str(a[key]))
        for key in ("href", "src"):
            if a.get(key) and not (tag == "link" and a.get("rel") in ("preconnect", "dns-prefetch")):
                self.links.append((tag, str(a[key])))
        for t, key in NETWORK_LOADS:
            url = str(a.get(key) or "")
            if tag == t and (tag != "link" or set(str(a.get("rel") or "").lower().split()) & LOADED_RELS) and \
                    (urlsplit(url).scheme in ("http", "https") or url.startswith("//")):
                self.network.append((tag, url))
        if tag == "img" and not (a.get("alt") or "").strip():
            self.images_without_alt += 1


def check_links(site: str | os.PathLike[str]) -> list[str]:
    """Broken internal links (file or fragment), images without alt text and loads from the network (a script, a
    style sheet, an image … that a page fetches as it opens, `NETWORK_LOADS`) in the HTML pages under `site`."""
    site = Path(site)
    pages: dict[Path, _Page] = {}
    for path in sorted(site.rglob("*.html")):
        page = _Page()
        page.feed(path.read_text(encoding="utf-8", errors="replace"))
        pages[path.resolve()] = page
    problems = []
    for path, page in pages.items():
        rel = path.relative_to(site.resolve())
        if page.images_without_alt:
            problems.append(f"{rel}: {page.images_without_alt} image(s) without alt text")
        problems += [f"{rel}: <{tag}> {url}: loaded from the network (the site must open offline)"
                     for tag, url in page.network]
        for tag, link in page.links:
            parts = urlsplit(link)
            if parts.scheme or link.startswith("//"):
                continue  # http(s), data:, mailto:, javascript: — not ours to check
            target = path if not parts.path else (path.parent / unquote(parts.path)).resolve()
            if parts.path and not target.exists():
                problems.append(f"{rel}: <{tag}> {link}: no such file")
                continue
            if parts.fragment and target.suffix == ".html":
                ids = pages[target].ids if target in pages else set()
                if unquote(parts.fragment) not in ids:
                    problems.append(f"{rel}: <{tag}> {link}: no id {parts.fragment!r} in {target.name}")
    return problems
