"""The ``mvrank`` command: one subcommand per job, each a thin call into a room.

``mvrank check SCENE... [--json] [--dps N | --float]`` builds M (eq. 50) for each scene's pattern and
reports its instance, Theorem 1's case, shape, rank, bounds and verdict with the evidence. Bad input
prints one line ``FIELD: what was wrong`` per file and exits with status 2, before any report is printed.
Exit status 1 means a scene's ``expect`` block disagreed with the verdict.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from typing import Any

from mvrank.errors import InputError, MvrankError
from mvrank.numeric.floatrank import float_matrix
from mvrank.numeric.verdict import rank_verdict
from mvrank.output import write_atomically
from mvrank.scene import Scene, load_scene


def check_scene(scene: Scene, dps: int | None = None, force_float: bool = False) -> dict[str, Any]:
    """The report of ``mvrank check`` for one scene (a JSON-ready dict).

    Exact scenes are decided exactly, or with certified ball arithmetic at `dps` digits, or (`force_float`)
    in float64; scenes holding floats always get the float64 verdict of the tolerance model.
    """
    notes = []
    scale = None
    if scene.exact and not force_float:
        precision: str | int = "exact" if dps is None else dps
        M = scene.matrix()
    else:  # floats in the scene, or exact data decided in float64 on purpose: M from float64 inputs
        precision = "float"
        M, scale = float_matrix(scene.d1, scene.rows, scene.cameras[1:], scene.plane)
        if not scene.exact and dps is not None:
            notes.append("--dps ignored: the scene's numbers are floats, so the float64 tolerance model applies")
    verdict = rank_verdict(M, scene.pattern, precision, scale)
    report = {"scene": scene.name, **verdict.to_json()}
    if notes:
        report["notes"] = notes
    if scene.exact and (scene.ground_truth_points or scene.ground_truth_lines):
        report["ground_truth_mismatches"] = scene.ground_truth_mismatches()
    if scene.expect:
        got = {"rank": verdict.rank, "verdict": verdict.verdict}
        report["expected"] = scene.expect
        report["as_expected"] = all(got[k] == v for k, v in scene.expect.items())
    return report


def _table(reports: list[dict[str, Any]]) -> str:
    head = ["file", "instance", "case", "shape", "rank", "bounds", "verdict", "exact", "expected"]
    rows = []
    for r in reports:
        rows.append([
            r["file"], r["instance"], r["case"], "×".join(map(str, r["shape"])),
            "?" if r["rank"] is None else str(r["rank"]), "{}..{}".format(*r["bounds"]), r["verdict"],
            "yes" if r["exact"] else "no",
            "-" if "as_expected" not in r else ("ok" if r["as_expected"] else "MISMATCH"),
        ])
    widths = [max(len(h), *(len(row[i]) for row in rows)) for i, h in enumerate(head)]
    lines = ["  ".join(h.ljust(w) for h, w in zip(head, widths, strict=True))]
    lines.append("  ".join("-" * w for w in widths))
    lines += ["  ".join(c.ljust(w) for c, w in zip(row, widths, strict=True)) for row in rows]
    return "\n".join(lines)


def _cmd_check(args: argparse.Namespace) -> int:
    scenes: list[tuple[str, Scene]] = []
    errors = []
    for path in args.scenes:
        try:
            scenes.append((path, load_scene(path)))
        except InputError as exc:
            errors.append(f"{path}: {exc}")
    if errors:
        print("\n".join(errors), file=sys.stderr)
        return 2
    reports = []
    for path, scene in _progress(scenes, "check"):
        try:
            reports.append({"file": path, **check_scene(scene, dps=args.dps, force_float=args.float)})
        except MvrankError as exc:  # e.g. float64 overflow in M: bad data, reported like bad input
            errors.append(f"{path}: scene: {exc}")
    if errors:
        print("\n".join(errors), file=sys.stderr)
        return 2
    if args.json:
        out: Any = reports[0] if len(reports) == 1 else reports
        print(json.dumps(out, indent=2, ensure_ascii=False))
    else:
        print(_table(reports))
    return 1 if any(r.get("as_expected") is False for r in reports) else 0


def _progress(items: Sequence, what: str):
    try:
        from tqdm import tqdm
    except ImportError:  # pragma: no cover - tqdm is a dependency; keep the CLI usable without it
        return items
    return tqdm(items, desc=what, unit="scene", disable=None, leave=False, file=sys.stderr)


def _cmd_derive(args: argparse.Namespace) -> int:
    from mvrank.symbolic import derive_command  # sympy/flint polynomial machinery only when asked for

    return derive_command.run(args)


def _cmd_sweep(args: argparse.Namespace) -> int:
    from mvrank.numeric import sweep

    if args.scenes < 1 or args.scenes > 10**8:
        print("mvrank sweep: --scenes must be between 1 and 100000000", file=sys.stderr)
        return 2
    if args.workers < 1:
        print("mvrank sweep: --workers must be at least 1", file=sys.stderr)
        return 2
    print(f"mvrank sweep {args.claim}: {args.scenes} scenes, seed {args.seed}, {args.workers} worker(s)",
          file=sys.stderr)

    def progress(items):
        try:
            from tqdm import tqdm
        except ImportError:  # pragma: no cover - tqdm is a dependency
            return items
        return tqdm(items, total=-(-args.scenes // sweep.CHUNK), desc=f"sweep {args.claim}", unit="chunk",
                    file=sys.stderr)

    try:
        result = sweep.run_sweep(args.claim, args.scenes, args.seed, args.workers, args.executor, args.dps,
                                 args.float, progress)
    except ValueError as exc:
        print(f"mvrank sweep: {exc}", file=sys.stderr)
        return 2
    out = args.out or f"sweep-{args.claim}-seed{args.seed}.json"
    write_atomically(out, sweep.render_json(result))
    print(sweep.table(result))
    print(f"wrote {out}: {result['counterexamples']} counterexamples, {result['unexpected']} unexpected")
    return 1 if result["counterexamples"] or result["unexpected"] else 0


def _cmd_plot(args: argparse.Namespace) -> int:
    try:
        from mvrank.numeric.plots import plot_near
    except ImportError:  # pragma: no cover - matplotlib is an optional extra
        print("mvrank plot: needs matplotlib: pip install 'mvrank[plots]'", file=sys.stderr)
        return 2
    try:
        path = plot_near(args.kind, args.out, args.seed)
    except ValueError as exc:
        print(f"mvrank plot: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {path}")
    return 0


def _positive(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}") from None
    if not 5 <= value <= 100000:
        raise argparse.ArgumentTypeError(f"expected digits between 5 and 100000, got {value}")
    return value


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="mvrank", description="Rank conditions on the multiple-view matrix "
                                "(Ma, Huang, Vidal, Košecká, Sastry, IJCV 2004).")
    sub = p.add_subparsers(dest="command", required=True)
    c = sub.add_parser("check", help="rank of M for scene files, against Theorem 1's bounds",
                       description="Build M (eq. 50) for each scene's pattern and decide its rank: exactly for "
                                   "exact scenes, in float64 (with singular values and tolerance) otherwise.")
    c.add_argument("scenes", nargs="+", metavar="SCENE", help="scene file(s), format mvrank-scene/1")
    c.add_argument("--json", action="store_true", help="print the report as JSON (one object, or a list)")
    prec = c.add_mutually_exclusive_group()
    prec.add_argument("--dps", type=_positive, help="decide with mpmath at this many digits instead")
    prec.add_argument("--float", action="store_true", help="decide in float64 even for exact scenes")
    c.set_defaults(run=_cmd_check)

    d = sub.add_parser("derive", help="constraint polynomials: minors of M for a family or a pattern",
                       description="Derive a constraint family of the paper as minors of M (eqs. 51/52) with "
                                   "symbolic images and cameras, and export it.")
    d.add_argument("family", nargs="?", help="bilinear, trilinear, line-rotation, line-trilinear, point-line-line, "
                   "homography-points, homography-lines, inclusion, coplanar, planar, four-view, minors")
    d.add_argument("--views", type=int, metavar="M", help="number of views m (default: the family's smallest)")
    d.add_argument("--pattern", help="D1/view2/…, e.g. l/x/x or x/l+l/l (for minors, planar, four-view)")
    d.add_argument("--plane", action="store_true", help="append the plane row (53) to --pattern")
    d.add_argument("--cameras-from", metavar="SCENE", help="fix the cameras to an exact scene's (images stay symbolic)")
    d.add_argument("--format", default="text", choices=["text", "latex", "json", "srepr", "m2", "singular",
                                                         "numpy", "c"])
    d.add_argument("--out", metavar="FILE", help="write here (atomically) instead of standard output")
    d.add_argument("--match", action="store_true", help="print the identities with the classical forms instead")
    d.add_argument("--structure", action="store_true", help="print each minor's factorisation and multidegree")
    d.add_argument("--summary", action="store_true", help="the multidegree/factorisation table of every family")
    d.add_argument("--max-terms", type=int, default=20_000_000, metavar="N",
                   help="refuse requests whose estimated size exceeds N terms (default 2e7)")
    d.set_defaults(run=_cmd_derive)

    w = sub.add_parser("sweep", help="check a claim on many generated scenes",
                       description="Check a statement of the paper (theorem-1, lemma-1 … lemma-4, corollary-2, "
                                   "corollary-4, corollary-7, remark-1, remark-2) on generated exact scenes.")
    w.add_argument("claim")
    w.add_argument("--scenes", type=int, default=1000, metavar="N")
    w.add_argument("--seed", type=int, default=0, metavar="S")
    w.add_argument("--workers", type=int, default=1, metavar="W")
    w.add_argument("--executor", choices=["local", "dask"], default="local")
    wp = w.add_mutually_exclusive_group()
    wp.add_argument("--dps", type=_positive, help="decide with certified ball arithmetic at this many digits")
    wp.add_argument("--float", action="store_true", help="decide in float64 with the tolerance model")
    w.add_argument("--out", metavar="FILE", help="JSON result (default sweep-CLAIM-seedS.json)")
    w.set_defaults(run=_cmd_sweep)

    g = sub.add_parser("plot", help="singular values against the distance 10^-k to a degeneracy, per precision")
    g.add_argument("kind", help="a near family: near-point-on-baseline, moved-points, …")
    g.add_argument("--out", default="near.png", metavar="FILE.png")
    g.add_argument("--seed", type=int, default=0)
    g.set_defaults(run=_cmd_plot)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = parser().parse_args(argv)
    return args.run(args)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
