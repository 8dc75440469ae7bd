"""Section 7.1 (simulation): reconstruction with or without incidence relations.

    The "Mixed features" algorithm gives a significant improvement in all the estimates as a result of the use of
    both point and line features in the recovery. Also notice that, at a high noise levels, even though the 8-point
    algorithm gives rather off initialization values, the two iterative algorithms manage to converge back to
    reasonable estimates.

These are claims about measurements, so their status comes from re-running the experiment
(`mvrank.numeric.section7`, the paper's four cubes and four views) at a reduced size (`Size.experiment_trials`
trials per noise level, seeded): ``reproduced`` when the measurements say what the text says, ``not-reproduced``
otherwise, with the numbers either way. `mvrank reproduce section-7` runs the full 1000 trials per level.

Main results, each a claim of `STATEMENT`:
- ``section-7/mixed-improves``: at every noise level 1 … 5 px and for every estimate (rotation and translation of
  motions 1–2, 1–3, 1–4, structure), Algorithm 1 on mixed features has a lower median error than on points only,
  significantly (one-sided paired sign test, p < 0.05); the evidence also says where bundle adjustment stands;
- ``section-7/converges``: at the high noise levels (4 and 5 px), both iterative variants meet the stopping rule of
  step 5 in at least 90 % of the trials, and their median errors are below the eight-point algorithm's for every
  estimate.
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np

from mvrank.proofs.claims import Claim, Size, Statement
from mvrank.proofs.kernel import Experiment, Step

QUOTE = ("The \u201cMixed features\u201d algorithm gives a significant improvement in all the estimates as a result of "
         "the use of both point and line features in the recovery. Also notice that, at a high noise levels, even "
         "though the 8-point algorithm gives rather off initialization values, the two iterative algorithms manage to "
         "converge back to reasonable estimates.")

HIGH_LEVELS = (4, 5)  # "high noise levels": 4 and 5 px
CONVERGED_SHARE = 0.9
SIGNIFICANCE = 0.05


@functools.lru_cache(maxsize=4)
def measured(trials: int, seed: int) -> tuple[dict[str, Any], ...]:
    """The experiment's records at `trials` trials per level (cached: both claims read one run)."""
    from mvrank.numeric import section7 as s7

    return tuple(s7.run(trials, seed))


def estimates() -> list[tuple[str, int | None, str]]:
    """(measure, motion index or None, label) of every estimate the paper plots."""
    from mvrank.numeric import section7 as s7

    out: list[tuple[str, int | None, str]] = []
    for measure in ("rotation", "translation"):
        out += [(measure, k, f"{measure} 1-{k + 2}") for k in range(len(s7.MOTIONS))]
    return out + [("structure", None, "structure")]


def _value(rec: dict[str, Any], measure: str, k: int | None) -> float | None:
    if "failed" in rec:
        return None
    v = rec[measure]
    return float(v[k] if k is not None else v)


def paired(records: tuple[dict[str, Any], ...], level: int, a: str, b: str, measure: str,
           k: int | None) -> tuple[np.ndarray, np.ndarray]:
    """The errors of methods a and b on the trials of `level` where both gave an estimate."""
    xs, ys = [], []
    for r in records:
        if r["level"] != level:
            continue
        x, y = _value(r["methods"][a], measure, k), _value(r["methods"][b], measure, k)
        if x is not None and y is not None:
            xs.append(x)
            ys.append(y)
    return np.array(xs), np.array(ys)


def sign_test(better: np.ndarray, worse: np.ndarray) -> float:
    """One-sided paired sign test: p of at least this many trials with `better` < `worse` if each were a coin toss
    (ties dropped)."""
    from scipy.stats import binomtest

    wins, losses = int(np.sum(better < worse)), int(np.sum(better > worse))
    if wins + losses == 0:
        return 1.0
    return float(binomtest(wins, wins + losses, 0.5, alternative="greater").pvalue)


def comparison(records: tuple[dict[str, Any], ...], a: str, b: str, levels: range) -> list[dict[str, Any]]:
    """Per (level, estimate): medians of a and b on their paired trials, ratio a/b, sign-test p of a < b."""
    out = []
    for lv in levels:
        for measure, k, label in estimates():
            x, y = paired(records, lv, a, b, measure, k)
            if not len(x):
                out.append({"level": lv, "estimate": label, "trials": 0})
                continue
            ma, mb = float(np.median(x)), float(np.median(y))
            out.append({"level": lv, "estimate": label, "trials": len(x), a: ma, b: mb,
                        "ratio": ma / mb if mb > 0 else float("inf"), "p": sign_test(x, y)})
    return out


def mixed_improves_measure(size: Size) -> tuple[bool, str, dict[str, Any]]:
    from mvrank.numeric import section7 as s7

    records = measured(size.experiment_trials, size.seed)
    levels = range(1, len(s7.LEVELS_PX))
    rows = comparison(records, "mixed", "points", levels)
    lower = [r for r in rows if r["trials"] and r["mixed"] < r["points"]]
    significant = [r for r in lower if r["p"] < SIGNIFICANCE]
    ratios = [r["ratio"] for r in rows if r["trials"]]
    bundle = comparison(records, "bundle", "mixed", levels)
    bundle_lower = [r for r in bundle if r["trials"] and r["bundle"] < r["mixed"]]
    worst = max((r for r in rows if r["trials"]), key=lambda r: r["ratio"])
    holds = len(significant) == len(rows)
    detail = (f"{size.experiment_trials} trials per level, seed {size.seed}: mixed below points-only in "
              f"{len(lower)} of {len(rows)} (level, estimate) medians, significantly (sign test p < {SIGNIFICANCE}) "
              f"in {len(significant)}; median ratio mixed/points {min(ratios):.2f} … {max(ratios):.2f} (worst: "
              f"{worst['estimate']} at {s7.LEVELS_PX[worst['level']]:g} px, {worst['ratio']:.2f}); bundle "
              f"adjustment below mixed in {len(bundle_lower)} of {len(bundle)}")
    summary = (f"experiment {size.experiment_trials}×{len(s7.LEVELS_PX)}: mixed lower in {len(lower)}/{len(rows)}, "
               f"significantly in {len(significant)}")
    return holds, detail, {"summary": summary, "mixed_vs_points": rows, "bundle_vs_mixed": bundle,
                           "trials": size.experiment_trials, "seed": size.seed}


def converges_measure(size: Size) -> tuple[bool, str, dict[str, Any]]:
    from mvrank.numeric import section7 as s7

    records = measured(size.experiment_trials, size.seed)
    shares: dict[str, float] = {}
    for name in ("points", "mixed"):
        runs = [r["methods"][name] for r in records if r["level"] in HIGH_LEVELS]
        shares[name] = sum(bool(x.get("converged")) for x in runs) / len(runs)
    better = {name: comparison(records, name, "eight-point", range(HIGH_LEVELS[0], HIGH_LEVELS[-1] + 1))
              for name in ("points", "mixed")}
    below = {name: [r for r in rows if r["trials"] and r[name] < r["eight-point"]] for name, rows in better.items()}
    n = len(better["points"])
    holds = all(s >= CONVERGED_SHARE for s in shares.values()) and all(len(b) == n for b in below.values())
    detail = (f"{size.experiment_trials} trials per level, seed {size.seed}, at {HIGH_LEVELS[0]}–{HIGH_LEVELS[-1]} px:"
              f" the stopping rule is met in {100 * shares['points']:.0f} % (points only) and "
              f"{100 * shares['mixed']:.0f} % (mixed) of the trials (needed {100 * CONVERGED_SHARE:.0f} %); medians "
              f"below the eight-point algorithm's in {len(below['points'])} of {n} (points only) and "
              f"{len(below['mixed'])} of {n} (mixed) estimates")
    summary = (f"experiment {size.experiment_trials}×{len(s7.LEVELS_PX)}: converged {100 * shares['points']:.0f} %/"
               f"{100 * shares['mixed']:.0f} %")
    return holds, detail, {"summary": summary, "converged": shares, "versus_eight_point": better,
                           "trials": size.experiment_trials, "seed": size.seed}


def _experiment(text: str, measure: Any) -> Any:
    def steps(size: Size) -> list[Step]:
        return [Experiment(text, lambda: measure(size))]

    return steps


def mixed_improves() -> Claim:
    return Claim(
        "section-7/mixed-improves", "mixed features improve every estimate over points only",
        "The \u201cMixed features\u201d algorithm gives a significant improvement in all the estimates as a result of "
        "the use of both point and line features in the recovery.",
        "In the Section 7.1 simulation (four cubes, four views; mvrank.numeric.section7), at every noise level 1 … 5 "
        "px (lines 0.2 … 1°) and for each estimate — rotation and translation of motions 1–2, 1–3, 1–4 and the "
        "structure α — the median error of Algorithm 1 on mixed features is below that of Algorithm 1 on points "
        "only, with a one-sided paired sign test p < 0.05 over the trials where both gave an estimate.",
        ("the paper's setup (Section 7.1), with the placements it leaves open fixed in mvrank.numeric.section7",
         "seeded noise", "both variants from the same eight-point initialisation"),
        evidence=_experiment("mixed against points only, every level and estimate", mixed_improves_measure),
        note="Measured, at the reduced size of mvrank verify; the README's table has the 1000-trial run. 'Significant' "
             "is read as a paired sign test at 5 %. The evidence also compares bundle adjustment (not in the paper) "
             "with mixed features.")


def converges() -> Claim:
    return Claim(
        "section-7/converges", "at high noise both iterative algorithms converge to better estimates than 8-point",
        "Also notice that, at a high noise levels, even though the 8-point algorithm gives rather off initialization "
        "values, the two iterative algorithms manage to converge back to reasonable estimates.",
        "At 4 and 5 px (lines 0.8°, 1°), Algorithm 1 points only and mixed meet the stopping rule of step 5 "
        "(ε = 1e-6 on the normalised α, at most 200 rounds) in at least 90 % of the trials, and each variant's "
        "median error is below the eight-point algorithm's for every estimate.",
        ("the paper's setup (Section 7.1)", "seeded noise", "ε and the round cap of mvrank.numeric.section7"),
        evidence=_experiment("convergence and improvement over the eight-point start at 4–5 px", converges_measure),
        note="'Converge back to reasonable estimates' is read as: the iteration stops by its own rule (not at the cap) "
             "and ends better than where it started. A run stopped at the cap is still scored in the medians.")


STATEMENT = Statement("section-7", "Simulation results: reconstruction with or without incidence relations", QUOTE,
                      (mixed_improves(), converges()), where="Section 7.1, Figs. 13–15")
