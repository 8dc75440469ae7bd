"""Benchmark: the 3×3 minors of M_lp (m = 3, fully symbolic cameras) and the four-view families (m = 4).

    python benchmarks/bench_minors.py [--repeat N]

Prints, side by side in one run:
- `derive("inclusion")` (build M over fmpz_mpoly, all 80 3×3 minors, drop the 26 zeros, deduplicate) against
  expanding the same 80 determinants directly in python-flint fmpz_mpoly (rule of Sarrus on the same M) —
  target ≤ 3× — and against `sympy.Matrix.det()` + `sympy.expand` of the same determinants — target ≥ 300×;
- all four-view families (every pattern of case (51) for views 2–4) derived and matched to the quadrifocal
  form — target ≤ 2 s.
Times are the best of N repeats (sympy: one run; it is the slow side).
"""

from __future__ import annotations

import argparse
import time
from itertools import combinations

import sympy

from mvrank.symbolic.classical import match
from mvrank.symbolic.families import derive, four_view_patterns
from mvrank.symbolic.symbols import flint_matrix, sympy_matrix


def best(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def direct_flint(M) -> list:
    out = []
    for rows in combinations(range(len(M)), 3):
        for cols in combinations(range(len(M[0])), 3):
            a = [[M[r][c] for c in cols] for r in rows]
            out.append(a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
                       - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
                       + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]))
    return out


def sympy_dets(S) -> list:
    return [sympy.expand(S.extract(list(rows), list(cols)).det())
            for rows in combinations(range(S.rows), 3) for cols in combinations(range(S.cols), 3)]


def four_view_all() -> int:
    n = 0
    for pattern in four_view_patterns():
        cs = derive("four-view", pattern=pattern)
        assert all(i.holds for i in match(cs))
        n += len(cs.minors)
    return n


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=20)
    args = ap.parse_args()
    cs = derive("inclusion")
    pattern = cs.pattern
    M, _ = flint_matrix(pattern)
    direct = direct_flint(M)
    assert sum(1 for d in direct if d != 0) == len(cs.minors) == 54, len(cs.minors)

    t_engine = best(lambda: derive("inclusion"), args.repeat)
    t_direct = best(lambda: direct_flint(flint_matrix(pattern)[0]), args.repeat)
    S = sympy_matrix(pattern)
    t_sympy = best(lambda: sympy_dets(S), 1)
    t_four = best(four_view_all, 3)
    n_four = four_view_all()

    print(f"M_lp m=3: {len(cs.minors)} nonzero 3x3 minors of 80 ({cs.zeros} zero, {cs.duplicates} duplicates)")
    print(f"  mvrank derive('inclusion')                       {t_engine * 1e3:9.2f} ms")
    print(f"  direct fmpz_mpoly expansion of the 80 minors     {t_direct * 1e3:9.2f} ms")
    print(f"  sympy Matrix.det + expand of the 80 minors       {t_sympy * 1e3:9.2f} ms")
    r1, r2 = t_engine / t_direct, t_sympy / t_engine
    print(f"  engine / direct flint = {r1:.2f}  (target <= 3: {'meets' if r1 <= 3 else 'MISSES'})")
    print(f"  sympy / engine        = {r2:.0f}  (target >= 300: {'meets' if r2 >= 300 else 'MISSES'})")
    print(f"four-view, m=4, {len(four_view_patterns())} patterns, {n_four} minors derived and matched to the "
          f"quadrifocal form: {t_four:.3f} s  (target <= 2 s: {'meets' if t_four <= 2 else 'MISSES'})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
