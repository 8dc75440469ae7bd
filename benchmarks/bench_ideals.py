"""Benchmark: every ideal question of `mvrank ideals` for m = 3 and m = 4 (generic exact cameras), against the
issue's targets (each m = 3 question ≤ 2 s, each m = 4 question ≤ 60 s), and — side by side in the same run —
the same comparisons recomputed by Macaulay2 from the raw generators (`mvrank.symbolic.macaulay2`).

    python benchmarks/bench_ideals.py [--views 3 4] [--cameras generic] [--no-m2]

Columns: Singular seconds (the whole question: building the ideals, eliminations, comparisons), the ratio to the
target (≤ 1 meets it), Macaulay2 seconds for the question's comparisons, and the ratio M2 / Singular.
"""

from __future__ import annotations

import argparse
import time

from mvrank.symbolic.questions import QUESTIONS, ask
from mvrank.symbolic.singular import find_singular

TARGET = {3: 2.0, 4: 60.0}


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--views", type=int, nargs="+", default=[3, 4])
    p.add_argument("--cameras", default="generic")
    p.add_argument("--no-m2", action="store_true", help="skip the Macaulay2 column")
    args = p.parse_args()
    path, how = find_singular()
    if path is None:
        print(f"bench_ideals: {how}")
        return 1
    m2 = None
    if not args.no_m2:
        from mvrank.symbolic import macaulay2

        m2 = macaulay2 if macaulay2.m2_path() else None
    print(f"Singular: {path} ({how}); Macaulay2: {'yes' if m2 else 'not used'}; cameras: {args.cameras}")
    print(f"{'question':22} {'m':>2} {'Singular s':>10} {'/target':>8} {'M2 s':>8} {'M2/Sing':>8}  verdicts")
    worst: dict[int, float] = {}
    for m in args.views:
        for name, q in QUESTIONS.items():
            if q.min_views > m:
                continue
            start = time.perf_counter()
            ans = ask(name, m, args.cameras)
            t_sing = time.perf_counter() - start
            ratio = t_sing / TARGET.get(m, 60.0)
            worst[m] = max(worst.get(m, 0.0), ratio)
            m2_cell = ratio_cell = "—"
            if m2 is not None:
                start = time.perf_counter()
                for _, c in ans.comparisons:
                    m2.run_m2_comparison(c, c.saturation_objects)
                t_m2 = time.perf_counter() - start
                m2_cell, ratio_cell = f"{t_m2:8.2f}", f"{t_m2 / t_sing:8.1f}"
            verdicts = "; ".join(c.verdict.split(" (")[0] for _, c in ans.comparisons)
            print(f"{name:22} {m:>2} {t_sing:10.2f} {ratio:8.2f} {m2_cell:>8} {ratio_cell:>8}  {verdicts}")
    for m, r in sorted(worst.items()):
        print(f"m = {m}: slowest question at {r:.2f} of the {TARGET.get(m, 60.0):g} s target "
              f"({'met' if r <= 1 else 'MISSED'})")
    return 0 if all(r <= 1 for r in worst.values()) else 1


if __name__ == "__main__":
    raise SystemExit(main())
