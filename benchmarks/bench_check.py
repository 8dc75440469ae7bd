"""Benchmark: build M (eq. 50) and decide its exact rank for a 10-view point scene, next to NumPy's float SVD.

    python benchmarks/bench_check.py [--seed S] [--views M] [--number N]

Prints the times measured side by side in one run and their ratio; the target (issue 2) is
exact build + rank ≤ 30 × `numpy.linalg.svd` of the same 27×2 matrix in float64.
Each figure is the best of 5 repeats of N calls (the minimum is the least noisy estimate here).
"""

from __future__ import annotations

import argparse
import random
import timeit

import numpy as np
import sympy

from mvrank.matrix import m_p
from mvrank.numbers import to_float
from mvrank.numeric import scenes
from mvrank.numeric.rank import exact_rank

TARGET = 30.0


def best(fn, number: int) -> float:
    return min(timeit.repeat(fn, number=number, repeat=5)) / number


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--views", type=int, default=10)
    ap.add_argument("--number", type=int, default=2000)
    args = ap.parse_args()
    print(f"seed={args.seed} views={args.views} number={args.number}")

    rng = random.Random(args.seed)
    cams = scenes.cameras(rng, args.views)
    xs = scenes.images(cams, scenes.point(rng))
    motions = cams[1:]
    M = m_p(xs, motions)
    A = np.array([[to_float(e) for e in row] for row in M])
    assert exact_rank(M) == 1 and np.linalg.matrix_rank(A) == 1

    t_build = best(lambda: m_p(xs, motions), args.number)
    t_rank = best(lambda: exact_rank(M), args.number)
    t_exact = best(lambda: exact_rank(m_p(xs, motions)), args.number)
    t_svd = best(lambda: np.linalg.svd(A, compute_uv=False), args.number)
    S = sympy.Matrix([[sympy.Rational(int(e.p), int(e.q)) for e in row] for row in M])
    t_sympy = best(lambda: S.rank(), max(1, args.number // 100))

    rows = [
        (f"build M ({len(M)}x{len(M[0])}, python-flint rationals)", t_build),
        ("exact rank of M (python-flint fmpq_mat.rank)", t_rank),
        ("build M + exact rank", t_exact),
        ("numpy.linalg.svd of the same matrix (float64)", t_svd),
        ("sympy.Matrix.rank of the same matrix (for scale)", t_sympy),
    ]
    width = max(len(r[0]) for r in rows)
    for name, t in rows:
        print(f"{name.ljust(width)}  {t * 1e6:10.2f} us  {t / t_svd:8.1f} x numpy")
    ratio = t_exact / t_svd
    verdict = "meets" if ratio <= TARGET else "MISSES"
    print(f"ratio (build + exact rank) / numpy svd = {ratio:.1f}  (target <= {TARGET:.0f}: {verdict})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
