"""``mvrank reproduce section-7 [--trials N] [--seed S] [--workers W] [--out DIR]``: the paper's simulation, re-run.

Section 7.1's experiment (`mvrank.numeric.section7`): four cubes seen in four views, point noise 0 … 5 px and line
noise 0 … 1°, `--trials` trials per noise level, four methods (the eight-point algorithm, Algorithm 1 on points only,
Algorithm 1 on mixed features, bundle adjustment) from the same initialisation. Writes into DIR (created if needed,
each file atomically): ``section-7.json`` (format ``mvrank-section-7/1``: the setup, the summary and every trial's
errors; no timings, so the same seed gives the same bytes for any number of workers; JSON Schema
``section-7.schema.json`` in `mvrank.numeric`), and unless ``--no-plots`` the
figures ``views.png`` (Fig. 13), ``motion.png`` (Fig. 14) and ``structure.png`` (Fig. 15). Prints the seed and a
table of median errors per level and method. Exit status: 0 done, 2 bad usage.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from mvrank.output import table as text_table

EXPERIMENTS = ("section-7",)


def add_parser(sub: Any) -> None:
    r = sub.add_parser(
        "reproduce", help="re-run the paper's simulation (Section 7.1) and compare Algorithm 1 with other methods",
        description="Section 7.1 of the paper: four cubes, four views, point and line noise; the eight-point "
                    "algorithm, Algorithm 1 (points only and mixed features) and bundle adjustment from the same "
                    "initialisation. Writes the JSON of every trial and the figures (Figs. 13-15) into --out.")
    r.add_argument("experiment", choices=EXPERIMENTS,
                   help="the experiment to re-run: section-7 (Section 7.1, Figs. 13-15)")
    r.add_argument("--trials", type=int, default=1000, metavar="N", help="trials per noise level (default 1000)")
    r.add_argument("--seed", type=int, default=0, metavar="S",
                   help="seed of the noise (default 0): trial t of level l draws from (S, l, t), whatever --workers")
    r.add_argument("--workers", type=int, default=1, metavar="W", help="processes (default 1)")
    r.add_argument("--out", default="section-7", metavar="DIR",
                   help="output folder (default ./section-7): section-7.json (format mvrank-section-7/1) and the "
                        "figures")
    r.add_argument("--line-noise", type=float, default=None, metavar="DEG",
                   help="line noise at 5 px point noise, in degrees (default 1, the text; Fig. 13's caption: 0.5)")
    r.add_argument("--no-plots", action="store_true", help="write the JSON only")
    r.add_argument("--quiet", action="store_true",
                   help="no progress bar (one is drawn only when standard error is a terminal anyway)")
    r.set_defaults(run=run)


def _fail(message: str) -> int:
    print(f"mvrank reproduce: {message}", file=sys.stderr)
    return 2


def table(summary: dict[str, Any], levels: list[float], methods: list[str]) -> str:
    """The medians per level and method (rotation and translation of motions 1–2 and 1–4, structure); columns are
    separated by two spaces whatever a value's length (`mvrank.output.table`)."""
    last = 4
    keys = [("rotation-1-2", "R 1-2 °"), (f"rotation-1-{last}", f"R 1-{last} °"), ("translation-1-2", "T 1-2 °"),
            (f"translation-1-{last}", f"T 1-{last} °"), ("structure", "α %")]
    head = ["px", "method", *(label for _, label in keys), "failed", "unconv."]
    rows = []
    for lv, px in enumerate(levels):
        for name in methods:
            cell = summary[name][lv]
            vals = [f"{cell[k]['median']:.3f}" if cell.get(k) else "-" for k, _ in keys]
            rows.append([f"{px:g}", name, *vals, str(cell["failed"]), str(cell["unconverged"])])
    return text_table(head, rows, right={0, *range(2, len(head))})


def run(args: argparse.Namespace) -> int:
    if args.trials < 1:
        return _fail(f"--trials must be at least 1, got {args.trials}")
    if args.workers < 1:
        return _fail(f"--workers must be at least 1, got {args.workers}")
    if args.line_noise is not None and not (args.line_noise >= 0 and args.line_noise < 90):
        return _fail(f"--line-noise must be an angle in degrees in [0, 90), got {args.line_noise}")
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        return _fail(f"--out {out}: exists and is not a folder")

    from mvrank.numeric import section7 as s7
    from mvrank.output import progress_bar, write_atomically

    line_deg = s7.LINE_DEG_AT_5PX if args.line_noise is None else args.line_noise
    levels = list(s7.LEVELS_PX)
    print(f"section 7.1: {args.trials} trials x {len(levels)} noise levels x {len(s7.METHODS)} methods, "
          f"seed {args.seed}, {args.workers} worker(s)", file=sys.stderr)
    with progress_bar(total=args.trials * len(levels), desc="trials", unit="trial", quiet=args.quiet,
                      leave=True) as bar:
        records = s7.run(args.trials, args.seed, args.workers, levels, line_deg, progress=bar.update)
    summary = s7.summary(records, levels)
    doc = {"format": s7.FORMAT, "experiment": "section-7", "seed": args.seed, "trials": args.trials,
           "levels_px": levels, "line_deg_at_5px": line_deg, "methods": list(s7.METHODS), "setup": s7.setup(),
           "summary": summary, "records": records}
    out.mkdir(parents=True, exist_ok=True)
    write_atomically(out / "section-7.json", json.dumps(doc, sort_keys=True, allow_nan=False) + "\n")
    if not args.no_plots:
        from mvrank.numeric import section7_plots as plots

        plots.plot_views(out / "views.png", args.seed, levels[-1], line_deg)
        plots.plot_motion(summary, out / "motion.png")
        plots.plot_structure(summary, out / "structure.png")
    print(f"seed {args.seed}; medians over the trials each method finished (failed: no estimate; unconv.: stopped "
          f"at the iteration cap)")
    print(table(summary, levels, list(s7.METHODS)))
    print(f"written: {out / 'section-7.json'}" + ("" if args.no_plots else ", views.png, motion.png, structure.png"))
    return 0
