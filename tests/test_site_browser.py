"""The course site seen in a browser, offline: every formula typeset by the MathJax copied into the site.

A two-notebook site (lemma-1 and theorem-1, no API reference: `mvrank.docs.build_site` of a subset) is opened in
headless Chromium with every host name unresolvable (``--host-resolver-rules``), so a page that needed a CDN shows
its TeX as text here even on a machine that has a network. The checker (`typesetting`) reads the DOM after the
scripts ran: no raw TeX (``\\(``, ``\\[``, ``\\begin{``, ``$$``) in the visible text outside code, every math element
turned into an ``mjx-container``, no MathJax error. It is shown not to pass vacuously: the built pages hold TeX
before typesetting, and a hand-made page and a copy of lemma-1 that loads MathJax from its CDN both fail it.
Skips, with the reason, where no Chromium or Chrome is installed (``apt-get install chromium``).
"""

from __future__ import annotations

import html.parser
import re
import shutil
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from mvrank import docs

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"
PAGES = ("lemma-1", "theorem-1")
BROWSERS = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")
WINDOW = (1200, 1600)
CDN = "https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-svg.js"  # where Sphinx's default would load MathJax from

#: TeX that MathJax replaces when it typesets: the delimiters Sphinx writes and the environments of amsmath.
RAW_TEX = re.compile(r"\\\(|\\\)|\\\[|\\\]|\\begin\{|\$\$")
#: Elements whose text a reader does not see as prose (code keeps its backslashes on purpose; MathJax's own
#: output and its MathML for screen readers hold no TeX).
NOT_PROSE = frozenset({"head", "script", "style", "pre", "code", "textarea", "noscript", "template", "svg",
                       "mjx-assistive-mml"})


@dataclass
class Typesetting:
    """What a page's DOM says about its formulas: raw TeX left in its visible text, its math elements (Sphinx's
    ``class="math"``), MathJax's output elements (``mjx-container``) and MathJax errors (``mjx-merror``)."""

    raw: list[str] = field(default_factory=list)
    math: int = 0
    containers: int = 0
    errors: int = 0

    def problems(self) -> list[str]:
        """Why the formulas of the page are not all typeset (empty when they are)."""
        out = [f"raw TeX in the visible text: {t!r}" for t in self.raw[:5]]
        if self.math == 0:
            out.append("no math element (class=\"math\") on the page")
        if self.containers < self.math:
            out.append(f"{self.math} math elements but {self.containers} typeset (mjx-container)")
        if self.errors:
            out.append(f"{self.errors} MathJax error(s) (mjx-merror)")
        return out


class _Reader(html.parser.HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.result = Typesetting()
        self.hidden = 0  # depth inside NOT_PROSE elements

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        if tag in NOT_PROSE:
            self.hidden += 1
        classes = (dict(attrs).get("class") or "").split()
        self.result.math += "math" in classes and tag in ("span", "div")
        self.result.containers += tag == "mjx-container"
        self.result.errors += tag == "mjx-merror" or any(k == "data-mjx-error" for k, _ in attrs)

    def handle_endtag(self, tag: str) -> None:
        if tag in NOT_PROSE and self.hidden:
            self.hidden -= 1

    def handle_data(self, data: str) -> None:
        if not self.hidden and RAW_TEX.search(data):
            self.result.raw.append(data.strip()[:120])


def typesetting(page: str) -> Typesetting:
    """Read a page (its HTML source, or the DOM a browser dumped after running its scripts)."""
    reader = _Reader()
    reader.feed(page)
    reader.close()
    return reader.result


def _browser() -> str | None:
    return next((path for name in BROWSERS if (path := shutil.which(name))), None)


@pytest.fixture(scope="module")
def browser() -> str:
    found = _browser()
    if found is None:
        pytest.skip(f"no Chromium or Chrome found (looked for {', '.join(BROWSERS)}): apt-get install chromium")
    return found


@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    from mvrank.symbolic.singular import find_singular

    singular, why = find_singular()
    if singular is None:  # theorem-1 asserts the ideal-level statuses, which Singular decides
        pytest.skip(f"{why}: the notebooks show the ideal-level statuses it decides")
    executed = docs.execute_all([NOTEBOOKS / f"{name}.md" for name in PAGES], workers=2)
    out = tmp_path_factory.mktemp("site") / "site"
    docs.build_site(executed, NOTEBOOKS, out, api=False)
    return out


def _run(browser: str, profile: Path, url: str, *options: str) -> str:
    """Open `url` in headless Chromium with no name resolution (so no network), after the page's scripts ran."""
    done = subprocess.run([browser, "--headless=new", "--no-sandbox", "--disable-gpu", "--no-first-run",
                           f"--user-data-dir={profile}", "--host-resolver-rules=MAP * ~NOTFOUND",
                           "--virtual-time-budget=20000", *options, url],
                          capture_output=True, text=True, timeout=180)
    assert done.returncode == 0, done.stderr[-2000:]
    return done.stdout


def dom(browser: str, page: Path, profile: Path) -> str:
    """The DOM of `page` once its scripts (MathJax) ran, as Chromium serialises it."""
    return _run(browser, profile, page.resolve().as_uri(), "--dump-dom")


def test_the_site_ships_mathjax_and_loads_nothing_from_the_network(site: Path) -> None:
    assert (site / "_static" / "mathjax" / docs.MATHJAX_COMPONENT).is_file()
    extensions = site / "_static" / "mathjax" / "input" / "tex" / "extensions"
    assert (extensions / "boldsymbol.js").is_file()  # what MathJax loads on demand is there too
    assert docs.check_links(site) == []  # a script or style sheet from the network would be listed
    for name in PAGES:
        page = (site / f"{name}.html").read_text(encoding="utf-8")
        assert f'src="_static/mathjax/{docs.MATHJAX_COMPONENT}' in page, name
        assert "cdn.jsdelivr.net" not in page and "mathjax@3" not in page, name


def test_the_pages_hold_tex_before_typesetting(site: Path) -> None:
    for name in PAGES:
        before = typesetting((site / f"{name}.html").read_text(encoding="utf-8"))
        assert before.math >= 10 and before.containers == 0, (name, before)
        assert before.raw and before.problems(), name  # what the browser must turn into formulas
    lemma = (site / "lemma-1.html").read_text(encoding="utf-8")
    assert r"\(\mathbf{x}_1\)" in lemma and r"\begin{split}" in lemma


@pytest.mark.parametrize("name", PAGES)
def test_the_browser_typesets_every_formula_offline(site: Path, browser: str, tmp_path: Path, name: str) -> None:
    from PIL import Image

    after = typesetting(dom(browser, site / f"{name}.html", tmp_path / "profile"))
    assert after.problems() == [], name
    assert after.math >= 10 and after.containers >= after.math

    shot = tmp_path / f"{name}.png"
    _run(browser, tmp_path / "profile", (site / f"{name}.html").resolve().as_uri(), f"--screenshot={shot}",
         f"--window-size={WINDOW[0]},{WINDOW[1]}", "--hide-scrollbars")
    assert shot.is_file() and shot.stat().st_size > 10_000
    with Image.open(shot) as image:
        assert image.size == WINDOW
        colours = image.convert("RGB").getcolors(maxcolors=WINDOW[0] * WINDOW[1])
    assert colours is not None and len(colours) > 16, "a blank screenshot"


def test_the_checker_fails_a_page_whose_tex_was_not_typeset(browser: str, tmp_path: Path) -> None:
    page = tmp_path / "raw.html"
    page.write_text('<!doctype html><title>raw</title><p>A point <span class="math notranslate">\\(\\mathbf{x}_1'
                    '\\)</span>, and</p><div class="math">\\[\\begin{split}M_p = 0\\end{split}\\]</div>'
                    '<pre>print(r"\\(kept\\)")</pre>', encoding="utf-8")
    result = typesetting(dom(browser, page, tmp_path / "profile"))
    assert result.math == 2 and result.containers == 0
    assert len(result.raw) == 2, result.raw  # the two formulas; the code block is not prose
    assert any("raw TeX" in p for p in result.problems()) and any("0 typeset" in p for p in result.problems())


def test_the_checker_fails_the_page_that_loads_mathjax_from_its_cdn(site: Path, browser: str,
                                                                     tmp_path: Path) -> None:
    page = (site / "lemma-1.html").read_text(encoding="utf-8")
    local = re.search(r'src="(_static/mathjax/[^"]+)"', page)
    assert local is not None
    cdn = site / "lemma-1-cdn.html"  # beside the original, so that its other _static links still resolve
    cdn.write_text(page.replace(local.group(1), CDN), encoding="utf-8")
    try:
        result = typesetting(dom(browser, cdn, tmp_path / "profile"))
    finally:
        cdn.unlink()
    assert result.containers == 0 and result.raw
    assert result.problems()
