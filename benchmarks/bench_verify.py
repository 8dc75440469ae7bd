"""Benchmark of `mvrank verify`, the main job (issue 8), measured side by side in one run.

    python benchmarks/bench_verify.py [--runs R]

Times the whole command as a user runs it (start-up included), the best of R runs each:
1. ``mvrank verify --quick --json`` on 1 worker: target ≤ 15 s;
2. ``mvrank verify --json`` on 1 and on 2 workers: target ≤ 120 s; the ratio 1 worker / 2 workers is printed;
3. the JSON of the 1- and 2-worker runs (and of two runs with the same seed) must be byte-identical.
Prints each time next to its target and the ratio target / measured (≥ 1 meets the target), plus the slowest
claims of the full run (from the table's seconds column).
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path


def command() -> list[str]:
    script = Path(sys.executable).with_name("mvrank")
    return [str(script)] if script.exists() else [sys.executable, "-m", "mvrank"]


def timed(args: list[str], runs: int) -> tuple[float, str]:
    best, out = float("inf"), ""
    for _ in range(runs):
        t = time.perf_counter()
        proc = subprocess.run([*command(), *args], capture_output=True, text=True)
        elapsed = time.perf_counter() - t
        if proc.returncode != 0:
            raise SystemExit(f"mvrank {' '.join(args)} failed ({proc.returncode}):\n{proc.stderr}")
        if elapsed < best:
            best, out = elapsed, proc.stdout
    return best, out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=1)
    args = ap.parse_args()
    quick, quick_json = timed(["verify", "--quick", "--json"], args.runs)
    _, quick_again = timed(["verify", "--quick", "--json"], 1)
    full1, json1 = timed(["verify", "--json"], args.runs)
    full2, json2 = timed(["verify", "--json", "--workers", "2"], args.runs)
    table = subprocess.run([*command(), "verify", "--workers", "2"], capture_output=True, text=True).stdout
    rows = []
    for line in table.splitlines()[2:]:
        parts = line.split()
        if len(parts) >= 3 and "/" in parts[0]:
            try:
                rows.append((float(parts[-1]), parts[0]))
            except ValueError:
                pass
    print(f"mvrank verify (whole command, best of {args.runs})")
    print(f"{'run':<28}{'seconds':>10}{'target':>10}{'target/measured':>18}")
    for name, t, target in (("--quick, 1 worker", quick, 15.0), ("full, 1 worker", full1, 120.0),
                            ("full, 2 workers", full2, 120.0)):
        print(f"{name:<28}{t:>10.2f}{target:>10.0f}{target / t:>18.2f}")
    print(f"full: 1 worker / 2 workers = {full1 / full2:.2f}")
    print(f"JSON identical for 1 and 2 workers: {json1 == json2}; for two quick runs: {quick_json == quick_again}")
    print("slowest claims (full, seconds):", ", ".join(f"{c} {t:.1f}" for t, c in sorted(rows, reverse=True)[:6]))
    if json1 != json2 or quick_json != quick_again:
        raise SystemExit("the JSON differs between runs")


if __name__ == "__main__":
    main()
