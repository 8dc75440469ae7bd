"""The notebooks and the site: wall time against the issue's target, measured side by side in one run.

    python benchmarks/bench_notebooks.py

Target: all notebooks together ≤ 5 min on a 2-core machine. Prints each notebook's own execution time (the two
kernels run at once, as in the test suite), the wall time of the whole set with 2 workers and its ratio to the
target, then the site build (Sphinx with MyST-NB over the executed notebooks, pdoc for the API) and the link check.
"""

from __future__ import annotations

import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from mvrank import docs

TARGET_S = 300.0
NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"


def timed(path: Path) -> tuple[object, float]:
    t = time.perf_counter()
    nb = docs.execute(path)
    return nb, time.perf_counter() - t


def main() -> None:
    paths = docs.sources(NOTEBOOKS)
    t = time.perf_counter()
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(timed, paths))
    total = time.perf_counter() - t
    print(f"{'notebook':<16}{'s':>8}")
    for path, (_, s) in zip(paths, results, strict=True):
        print(f"{path.stem:<16}{s:>8.1f}")
    print(f"\n{'all notebooks, 2 workers':<34}{total:>8.1f} s   target {TARGET_S:.0f} s   ratio {total / TARGET_S:.3f}")
    executed = {p.stem: nb for p, (nb, _) in zip(paths, results, strict=True)}
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        docs.build_site(executed, NOTEBOOKS, Path(tmp) / "site")
        build = time.perf_counter() - t
        t = time.perf_counter()
        problems = docs.check_links(Path(tmp) / "site")
        links = time.perf_counter() - t
        pages = len(list((Path(tmp) / "site").rglob("*.html")))
    print(f"{'site build (Sphinx + pdoc)':<34}{build:>8.1f} s   {pages} pages")
    print(f"{'link check':<34}{links:>8.1f} s   {len(problems)} problems")
    print(f"{'notebooks + site':<34}{total + build + links:>8.1f} s")


if __name__ == "__main__":
    main()
