"""``mvrank vectors`` and ``mvrank validate``: wall time against the issue's targets, measured side by side.

    python benchmarks/bench_reference.py

Targets: writing the corpus ≤ 20 s, the full OpenCV run ≤ 60 s. Prints, for the corpus and for each target
(opencv, pycolmap, poselib, the exact reference, the NumPy reference): the wall time of the command (a fresh
process, as a user runs it) and in-process, the number of vectors, the outcome counts (passed, failed, declined as
declared, not applicable) with the exit status, and the ratio to the target.
A library that is not installed is listed with the reason.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from collections import Counter

from mvrank.reference import corpus, runner

VECTORS_TARGET_S = 20.0
OPENCV_TARGET_S = 60.0


def wall(argv: list[str]) -> tuple[float, int]:
    t = time.perf_counter()
    rc = subprocess.run([sys.executable, "-m", "mvrank", *argv], capture_output=True, text=True).returncode
    return time.perf_counter() - t, rc


def main() -> None:
    with tempfile.TemporaryDirectory() as d:
        cli_s, rc = wall(["vectors", "--out", d])
        t = time.perf_counter()
        docs = list(corpus.corpus(0))
        gen_s = time.perf_counter() - t
        n = sum(doc["numberOfTests"] for doc in docs)
        print(f"{'job':<34}{'vectors':>8}{'command s':>11}{'in-proc s':>11}{'target s':>10}{'ratio':>8}  outcomes")
        print(f"{'mvrank vectors':<34}{n:>8}{cli_s:>11.2f}{gen_s:>11.3f}{VECTORS_TARGET_S:>10.0f}"
              f"{cli_s / VECTORS_TARGET_S:>8.3f}  exit {rc}")
        for spec in ("opencv", "pycolmap", "poselib", "exact", "mvrank.reference.numpy_reference"):
            target = runner.load_target(spec)
            args = ["validate", "--vectors", d] + ([spec] if spec in (*runner.LIBRARIES, "exact") else
                                                   ["--callable", spec])
            cli_s, rc = wall(args)
            t = time.perf_counter()
            report = runner.validate(target, docs, progress=False)
            run_s = time.perf_counter() - t
            counts = Counter(r.judgement.outcome for r in report.rows)
            label = f"mvrank validate {spec if len(spec) < 18 else 'numpy_reference'}"
            version = target.version or ("not installed" if target.missing else "")
            target_s = OPENCV_TARGET_S if spec == "opencv" else None
            ratio = f"{cli_s / target_s:>8.3f}" if spec == "opencv" else f"{'':>8}"
            print(f"{label:<34}{n:>8}{cli_s:>11.2f}{run_s:>11.3f}{target_s or '—':>10}{ratio}  "
                  f"{counts['passed']} passed, {counts['failed']} failed, "
                  f"{counts['declined-as-declared']} declined as declared, {counts['not-applicable']} n/a "
                  f"({version}; exit {rc})")


if __name__ == "__main__":
    main()
