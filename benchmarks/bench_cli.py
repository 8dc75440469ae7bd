"""Benchmark of `mvrank check` as users meet it (issue 7), measured side by side in one run.

    python benchmarks/bench_cli.py [--runs R] [--files N]

1. start-up: the median wall time of R runs of ``mvrank check examples/points-4view.json`` next to
   ``python -c "import numpy, flint"`` (runs interleaved, so both see the same machine); targets ≤ 0.35 s and
   ≤ 2.5 × the baseline;
2. throughput: files/s of ``mvrank check --json`` over N generated exact scene files of every kind
   (`mvrank.numeric.scenes`, every m from the kind's minimum to 8, seeds 0, 1, …), with 1 and with 2 workers,
   the whole command timed (start-up included; the best of 3 runs each); targets ≥ 1,000 files/s on one worker and
   ≥ 1.7 × that with 2. The reports of both runs must be identical, byte for byte.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from mvrank.numeric.scenes import MAX_VIEWS, all_kinds, generate, min_views

ROOT = Path(__file__).resolve().parents[1]


def command() -> list[str]:
    """The installed console script next to this interpreter, else ``python -m mvrank``."""
    script = Path(sys.executable).with_name("mvrank")
    return [str(script)] if script.exists() else [sys.executable, "-m", "mvrank"]


def wall(cmd: list[str], **kw) -> tuple[float, subprocess.CompletedProcess]:
    t = time.perf_counter()
    run = subprocess.run(cmd, capture_output=True, **kw)
    return time.perf_counter() - t, run


def part1(runs: int) -> None:
    example = str(ROOT / "examples" / "points-4view.json")
    ours, base = [], []
    for _ in range(runs):
        t, run = wall([*command(), "check", example])
        assert run.returncode == 0, run.stderr
        ours.append(t)
        t, run = wall([sys.executable, "-c", "import numpy, flint"])
        assert run.returncode == 0, run.stderr
        base.append(t)
    m, b = statistics.median(ours), statistics.median(base)
    ok = m <= 0.35 and m <= 2.5 * b
    print(f"1. start-up, median of {runs}: mvrank check points-4view.json {m:.3f} s; python -c 'import numpy, flint' "
          f"{b:.3f} s; ratio {m / b:.2f} (targets <= 0.35 s and <= 2.5x: {'meets' if ok else 'MISSES'})")


def make_files(folder: Path, n: int) -> None:
    combos = [(k, m) for k in all_kinds() for m in range(min_views(k), MAX_VIEWS + 1)]
    for i in range(n):
        kind, m = combos[i % len(combos)]
        doc = generate(kind, i // len(combos), m).to_json()
        (folder / f"{i:05d}.json").write_text(json.dumps(doc, indent=2) + "\n", "utf-8")


def part2(n: int) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        t = time.perf_counter()
        make_files(folder, n)
        print(f"2. {n} scene files of {len(all_kinds())} kinds, m = 2..{MAX_VIEWS}, generated in "
              f"{time.perf_counter() - t:.1f} s")
        rates, outputs = {}, {}
        for workers in (1, 2):
            best = None
            for _ in range(3):
                t, run = wall([*command(), "check", "--json", "--workers", str(workers), str(folder)])
                assert run.returncode == 0, run.stderr[-2000:]
                best = t if best is None else min(best, t)
                outputs[workers] = run.stdout
            rates[workers] = n / best
            print(f"   --workers {workers}: {best:.2f} s = {rates[workers]:,.0f} files/s")
        assert outputs[1] == outputs[2], "the reports differ between 1 and 2 workers"
        assert len(outputs[1].splitlines()) == n
        ratio = rates[2] / rates[1]
        print(f"   one worker: {rates[1]:,.0f} files/s (target >= 1,000: {'meets' if rates[1] >= 1000 else 'MISSES'}); "
              f"two workers / one: {ratio:.2f} (target >= 1.7: {'meets' if ratio >= 1.7 else 'MISSES'}); "
              "reports identical")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--files", type=int, default=4000)
    args = ap.parse_args()
    print(f"command: {' '.join(command())}; runs={args.runs} files={args.files}")
    part1(args.runs)
    part2(args.files)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
