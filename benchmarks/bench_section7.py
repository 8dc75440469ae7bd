"""``mvrank reproduce section-7``: wall time of the full default run and of ``--trials 50`` against the targets
(10 min and 30 s with 2 workers), side by side in one run, and the per-trial cost of each method.

    python benchmarks/bench_section7.py [--skip-full]

Prints, for each run: the command, its wall time, the target and the ratio; then the mean time per trial of each
method in one process (the eight-point algorithm, Algorithm 1 points only and mixed batched over 25 trials, bundle
adjustment), and where the full run's JSON was written (its medians are the README's table).
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

TARGETS = {"default (1000 trials/level)": 600.0, "--trials 50": 30.0}


def timed(args: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "mvrank", "reproduce", "section-7", *args], check=True,
                   stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def per_method(trials: int = 25) -> dict[str, float]:
    """Seconds per trial of each method alone, levels 1 … 5 px, in this process."""
    from threadpoolctl import threadpool_limits

    from mvrank.numeric import section7 as s7

    scene = s7.paper_scene()
    s7.trials(0, [(1, 0)], scene=scene)  # imports and caches out of the timing
    pairs = [(lv, t) for lv in range(1, len(s7.LEVELS_PX)) for t in range(trials)]
    out = {}
    with threadpool_limits(1):  # as the command's workers run
        for name in s7.METHODS:
            start = time.perf_counter()
            s7.trials(0, pairs, methods=(name,), scene=scene)
            out[name] = (time.perf_counter() - start) / len(pairs)
    return out


def main() -> None:
    skip_full = "--skip-full" in sys.argv
    folder = Path(tempfile.mkdtemp(prefix="bench-section7-"))
    runs = {"--trials 50": ["--trials", "50"]}
    if not skip_full:
        runs = {"default (1000 trials/level)": [], **runs}
    print(f"{'run':<30}{'wall s':>10}{'target s':>10}{'ratio':>8}")
    for label, extra in runs.items():
        out = folder / label.split()[0].strip("-")
        seconds = timed([*extra, "--workers", "2", "--out", str(out), "--quiet"])
        print(f"{label:<30}{seconds:>10.1f}{TARGETS[label]:>10.0f}{seconds / TARGETS[label]:>8.2f}", flush=True)
    print("\nper trial, one process (noise 1–5 px):")
    for name, seconds in per_method().items():
        print(f"  {name:<12}{1000 * seconds:>8.1f} ms")
    print(f"\nJSON and figures: {folder}")


if __name__ == "__main__":
    main()
