"""Benchmark and accuracy table of the numeric engine (issue 4), measured side by side in one run.

    python benchmarks/bench_verdicts.py [--tracks N] [--seeds S]

1. exact verdicts for 10-view point tracks, batched (`exact_point_ranks`): scenes per second (target ≥ 50,000),
   and the time next to the pre-issue-7 hand-written M_p (`baseline_batch.py`, frozen) on the same tracks
   (issue 7: M from the one `multiple_view_matrix` over residue arrays, target new/baseline ≤ 1.5);
2. the dps-50 verdict (`hp_rank`) against `mpmath.svd_r` at dps 50 on the 27×2 and 30×4 matrices of 10 views
   (target ≥ 10×);
3. float validation of N = 100,000 tracks × 10 views (`float_point_verdicts`) against a per-track loop of
   `numpy.linalg.matrix_rank` on the same matrices (target ≥ 10×), and next to the frozen baseline (target
   new/baseline ≤ 1.5); then batched exact and float verdicts of 10-view line tracks (M_l, 9×4) and
   point-on-line tracks (M_lp, 27×4), in scenes per second;
4. per k, how often `numpy.linalg.matrix_rank` (default tolerance) and this engine's float verdict — both on M
   built from the inputs rounded to float64 — and its dps-50 verdict (on the exact data) are wrong on the
   near-degenerate families (`moved-*`: one image moved by 10⁻ᵏ; `near-*`: 10⁻ᵏ off a
   degeneracy), exact rationals, S seeds each.
"""

from __future__ import annotations

import argparse
import random
import time
from math import lcm

# the frozen pre-issue-7 batch.py (hand-written M_p), the speed and agreement baseline; benchmarks/ is on
# sys.path when this file runs as a script
import baseline_batch
import mpmath
import numpy as np
from flint import fmpq

from mvrank.geometry import Camera
from mvrank.matrix import Pattern, m_l, m_lp, m_p
from mvrank.numbers import to_float
from mvrank.numeric import scenes
from mvrank.numeric.batch import exact_point_ranks, exact_ranks, float_point_verdicts, float_verdicts
from mvrank.numeric.floatrank import float_matrix
from mvrank.numeric.highprec import hp_rank
from mvrank.numeric.rank import exact_rank, float_evidence
from mvrank.numeric.scenes import generate, primitive

TARGET_RATIO = 1.5


def best(fn, repeat: int = 7) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def _integer(v):
    d = lcm(*(int(c.q) for c in v))
    return [int(c.p) * (d // int(c.q)) for c in v]


def _float_cams(cams):
    return [Camera([[to_float(e) for e in r] for r in c.R], [to_float(t) for t in c.T]) for c in cams]


def tracks(n: int, seed: int):
    rng = random.Random(seed)
    cams = scenes.cameras(rng, 10)
    out, truth = [], []
    for i in range(n):
        xs = scenes.images(cams, scenes.point(rng))
        if i % 4 == 1:
            xs[-1] = scenes.mismatch(rng, xs[-1])
        out.append([_integer(x) for x in xs])
        truth.append(i % 4 == 1)
    return cams, np.array(out, dtype=np.int64)


def _versus(name: str, t_new: float, t_base: float) -> str:
    r = t_new / t_base
    return (f"{name}: new {t_new * 1e3:.1f} ms, baseline {t_base * 1e3:.1f} ms, ratio new/baseline {r:.2f} "
            f"(target <= {TARGET_RATIO:g}: {'meets' if r <= TARGET_RATIO else 'MISSES'})")


def part1(n: int) -> None:
    cams, T = tracks(n, 1)
    t = best(lambda: exact_point_ranks(cams, T))
    t_base = best(lambda: baseline_batch.exact_point_ranks(cams, T))
    ranks = exact_point_ranks(cams, T)
    assert (ranks == baseline_batch.exact_point_ranks(cams, T)).all()
    sample = [exact_rank(m_p([[fmpq(int(c)) for c in x] for x in T[i]], cams[1:])) for i in range(200)]
    assert list(ranks[:200]) == sample
    rate = n / t
    print(f"1. exact, batched, 10-view point tracks: {n} in {t * 1e3:.1f} ms = {rate:,.0f} scenes/s per core "
          f"(target >= 50,000: {'meets' if rate >= 50_000 else 'MISSES'})")
    print("   " + _versus(f"same {n} tracks, same ranks", t, t_base))


def part2() -> None:
    rng = random.Random(2)
    cams = scenes.cameras(rng, 10)
    L = scenes.line(rng)
    X = L.point(fmpq(2, 7), fmpq(1))
    mats = {"27x2 (M_p)": m_p(scenes.images(cams, X), cams[1:]),
            "30x4 (M_lp)": m_lp(scenes.coimages(cams[:1], L)[0], scenes.images(cams, X)[1:], cams[1:])}
    for name, M in mats.items():
        with mpmath.workdps(50):
            A = mpmath.matrix([[mpmath.mpf(int(e.p)) / int(e.q) for e in row] for row in M])
            t_svd = best(lambda: mpmath.svd_r(A, compute_uv=False))  # noqa: B023
        t_hp = best(lambda: [hp_rank(M, 50) for _ in range(20)]) / 20  # noqa: B023
        r = t_svd / t_hp
        print(f"2. dps 50, {name}: hp_rank {t_hp * 1e6:8.1f} us, mpmath.svd_r {t_svd * 1e6:8.1f} us, "
              f"ratio {r:.1f} (target >= 10: {'meets' if r >= 10 else 'MISSES'})")


def part3(n: int) -> None:
    cams, T = tracks(n, 3)
    fcams = _float_cams(cams)
    F = T.astype(float)
    t_batch = best(lambda: float_point_verdicts(fcams, F))
    Rs = [np.array(c.R, dtype=float) for c in fcams[1:]]
    Ts = [np.array(c.T, dtype=float) for c in fcams[1:]]

    def loop():
        out = np.empty(n, dtype=int)
        for i in range(n):
            x = F[i]
            a = np.concatenate([np.cross(x[j + 1], R @ x[0]) for j, R in enumerate(Rs)])
            b = np.concatenate([np.cross(x[j + 1], t) for j, t in enumerate(Ts)])
            out[i] = np.linalg.matrix_rank(np.stack([a, b], axis=1))
        return out

    t_loop = best(loop, 1)
    ranks = float_point_verdicts(fcams, F)["rank"]
    agree = (ranks == loop()).mean()
    r = t_loop / t_batch
    print(f"3. float validation, {n} tracks x 10 views: batched {t_batch * 1e3:.1f} ms, per-track matrix_rank loop "
          f"{t_loop * 1e3:.0f} ms, ratio {r:.0f} (target >= 10: {'meets' if r >= 10 else 'MISSES'}); "
          f"same rank on {agree:.1%}")
    t_base = best(lambda: baseline_batch.float_point_verdicts(fcams, F))
    assert (ranks == baseline_batch.float_point_verdicts(fcams, F)["rank"]).all()
    print("   " + _versus(f"same {n} tracks, same ranks", t_batch, t_base))


def _tile(tracks: list, n: int) -> np.ndarray:
    """`n` rows cycling through the distinct tracks (the speed does not depend on repetition)."""
    A = np.array([[[int(c) for c in v] for v in t] for t in tracks], dtype=np.int64)
    return np.resize(A, (n, *A.shape[1:]))


def line_tracks(rng: random.Random, cams, distinct: int) -> list:
    """Coimages of random lines in 10 views (M_l), one in four with one coimage mismatched (rank 2)."""
    out = []
    for i in range(distinct):
        ls = [primitive(l) for l in scenes.coimages(cams, scenes.line(rng))]
        if i % 4 == 1:
            ls[-1] = primitive(scenes.mismatch(rng, ls[-1]))
        out.append(ls)
    return out


def point_on_line_tracks(rng: random.Random, cams, distinct: int) -> list:
    """l_1 of a line and the images x_2 … x_10 of a point on it (M_lp), one in four mismatched (rank 3)."""
    out = []
    for i in range(distinct):
        L = scenes.line(rng)
        xs = [primitive(x) for x in scenes.images(cams, L.point(scenes.rational(rng), fmpq(1)))]
        if i % 4 == 1:
            xs[-1] = primitive(scenes.mismatch(rng, xs[-1]))
        out.append([primitive(scenes.coimages(cams[:1], L)[0])] + xs[1:])
    return out


def part3_patterns(n_exact: int, n_float: int) -> None:
    rng = random.Random(4)
    cams = scenes.cameras(rng, 10)
    fcams = _float_cams(cams)
    cases = (("line tracks, M_l 9x4", "l/l/l/l/l/l/l/l/l/l", line_tracks,
              lambda t: m_l(t, cams[1:])),
             ("point-on-line tracks, M_lp 27x4", "l/x/x/x/x/x/x/x/x/x", point_on_line_tracks,
              lambda t: m_lp(t[0], t[1:], cams[1:])))
    for name, text, make, single in cases:
        distinct = make(rng, cams, 500)
        truth = [exact_rank(single(t)) for t in distinct]
        pattern = Pattern.parse(text)
        E, Fl = _tile(distinct, n_exact), _tile(distinct, n_float).astype(float)
        t_exact = best(lambda: exact_ranks(pattern, cams[1:], E), 3)  # noqa: B023
        t_float = best(lambda: float_verdicts(pattern, fcams[1:], Fl), 3)  # noqa: B023
        assert (exact_ranks(pattern, cams[1:], E)[:500] == truth).all()
        fr = float_verdicts(pattern, fcams[1:], Fl)["rank"][:500]
        agree = (fr == np.array(truth)).mean()
        print(f"3. {name}, 10 views: exact {n_exact / t_exact:,.0f} scenes/s ({n_exact} in {t_exact * 1e3:.0f} ms), "
              f"float {n_float / t_float:,.0f} scenes/s ({n_float} in {t_float * 1e3:.0f} ms); ranks "
              f"{sorted(set(truth))}, exact = one at a time, float = exact on {agree:.1%}")


FAMILIES = ("moved-points", "moved-lines", "moved-point-on-line", "near-point-on-baseline",
            "near-line-coplanar-centres", "near-coincident-centres", "near-m-lp-rank-one")


def part4(seeds: int) -> None:
    ks = (1, 5, 10, 12, 13, 14, 15, 16, 20, 30, 40, 45, 50, 55, 60)
    print("4. wrong decisions per k (each cell: wrong/undecided out of the scenes; exact verdicts are always right)")
    print(f"   {'k':>3}  {'numpy matrix_rank':>18}  {'float verdict':>14}  {'dps-50 verdict':>15}")
    total_wrong_hp = 0
    for k in ks:
        wrong = {"numpy": 0, "float": 0, "hp": 0}
        undecided = {"float": 0, "hp": 0}
        n = 0
        for family in FAMILIES:
            for s in range(seeds):
                scene = generate(family, s, None, k=k)
                M = scene.matrix()
                truth = exact_rank(M)
                assert truth == scene.expected_rank
                fl, scale = float_matrix(scene.d1, scene.rows, scene.motions, scene.plane)
                n += 1
                wrong["numpy"] += int(np.linalg.matrix_rank(np.array(fl)) != truth)
                fe = float_evidence(fl, scale)
                undecided["float"] += fe.rank is None
                wrong["float"] += fe.rank is not None and fe.rank != truth
                h = hp_rank(M, 50)
                undecided["hp"] += h.rank is None
                wrong["hp"] += h.rank is not None and h.rank != truth
        total_wrong_hp += wrong["hp"]
        print(f"   {k:>3}  {wrong['numpy']:>8}/{n:<9}  {wrong['float']:>4}+{undecided['float']:>3}u/{n:<4}  "
              f"{wrong['hp']:>4}+{undecided['hp']:>3}u/{n:<5}")
    verdict = "meets" if total_wrong_hp == 0 else "MISSES"
    print(f"   dps-50 wrong decisions in total: {total_wrong_hp} (target 0: {verdict})")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tracks", type=int, default=100_000)
    ap.add_argument("--seeds", type=int, default=5)
    args = ap.parse_args()
    print(f"tracks={args.tracks} seeds={args.seeds}")
    part1(min(args.tracks, 50_000))
    part2()
    part3(args.tracks)
    part3_patterns(min(args.tracks, 20_000), args.tracks)
    part4(args.seeds)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
