"""The ``mvrank`` command: one subcommand per job, each a thin call into a room.

``mvrank verify [--quick] [--only ID ...] [--json] [--report FILE.md] [--export-certificates DIR]`` is the main
job: every claim of the paper with its status and evidence (`mvrank.proofs.verify`).

``mvrank ideals QUESTION|all|list [--views M …] [--cameras KIND …] [--json]`` answers the ideal-theoretic questions
with Singular (`mvrank.symbolic.questions`).

``mvrank docs --out DIR`` executes the course notebooks and builds the site with the API reference
(`mvrank.docs_command`).

``mvrank check SCENE|DIR|FILE.jsonl... [--json] [--dps N | --float] [--workers W] [--out FILE]`` builds M
(eq. 50) for each scene's pattern and streams its instance, Theorem 1's case, shape, rank, bounds and verdict with
the evidence (`mvrank.checking`). Bad input prints one line ``FILE: FIELD: what was wrong`` (``FILE:LINE: …``
in a JSON Lines file) on standard error; every good scene is still checked. Exit status: 0 when every scene was
checked and met its ``expect`` block, 1 when some verdict differed from it, 2 when some input was bad.

Every JSON output carries a ``format`` tag and has a JSON Schema shipped in the package (`mvrank.schemas`):
``check --json`` (JSON Lines, ``mvrank-check/1``), ``tracks --json FILE`` (JSON Lines, ``mvrank-tracks/1``),
``sweep`` (``mvrank-sweep/1``), ``reproduce section-7`` (``mvrank-section-7/1``), ``ideals --json``
(``mvrank-ideals/1``), ``verify --json`` (``mvrank-verify/1``) and ``derive --format json``
(``mvrank-polynomials/1``). Progress bars are drawn only when standard error is a terminal
(`mvrank.output.progress_bar`).
"""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
from collections.abc import Iterable, Iterator, Sequence
from typing import Any, TextIO

from mvrank import __version__, checking
from mvrank.output import atomic_writer, progress_bar, show_progress, write_atomically

PROGRESS_DELAY = 1.0  # seconds before `mvrank check` draws its progress bar: short runs show none


def _cmd_check(args: argparse.Namespace) -> int:
    if not args.scenes:
        print("mvrank check: no scene given; name scene files (.json), JSON Lines files (.jsonl) or directories",
              file=sys.stderr)
        return 2
    if args.workers < 1:
        print("mvrank check: --workers must be at least 1", file=sys.stderr)
        return 2
    files = checking.scene_files(args.scenes)
    form: checking.Form = "jsonl" if args.json else "table"  # one shape whatever the number of inputs
    noise = None
    if args.noise_px is not None or args.alpha is not None or args.detect_px is not None:
        from mvrank.numeric.measured import NoiseModel

        if args.noise_px is None:
            print("mvrank check: --alpha and --detect-px go with --noise-px S (the image noise in pixels)",
                  file=sys.stderr)
            return 2
        try:
            noise = NoiseModel.from_options(args.noise_px, args.alpha, args.detect_px)
        except ValueError as exc:
            print(f"mvrank check: {exc}", file=sys.stderr)
            return 2
    opts = checking.Options(args.dps, args.float, form, checking.label_width(files), noise)
    outcomes = checking.run(checking.sources(files), opts, args.workers)
    bad = mismatched = written = floats = 0
    with _report(args.out) as out, _progress(outcomes, None if any(
            f.path.endswith(checking.JSON_LINES) for f in files) else len(files)) as (shown, emit):
        for outcome in shown:
            if outcome.error is not None:
                bad += 1
                emit(outcome.error, sys.stderr)
                continue
            if form == "table" and written == 0:
                emit(checking.table_head(opts.width), out)
            written += 1
            floats += outcome.floats
            mismatched += outcome.as_expected is False
            emit(outcome.text, out)
    if args.out:
        print(f"wrote {args.out}: {written} report(s)" + (f", {bad} bad input(s)" if bad else ""))
    if floats:
        print(f"mvrank check: {floats} scene(s) hold floats and were judged by the float64 tolerance model, which is "
              "for computed data (another implementation's cameras and features, exact up to rounding); for "
              "measured images give --noise-px S (the image noise in pixels) to judge them by a noise model",
              file=sys.stderr)
    return 2 if bad else 1 if mismatched else 0


@contextlib.contextmanager
def _report(path: str | None) -> Iterator[TextIO]:
    """Standard output, or a file written atomically (nothing is left behind if the run fails)."""
    if path is None:
        yield sys.stdout
    else:
        with atomic_writer(path) as fh:
            yield fh


@contextlib.contextmanager
def _progress(items: Iterable[Any], total: int | None) -> Iterator[tuple[Iterable[Any], Any]]:
    """`items` with a progress bar on standard error when it is a terminal (drawn after `PROGRESS_DELAY`), and
    the function that prints a line without breaking the bar."""

    def plain(text: str, file: TextIO) -> None:
        print(text, file=file)

    if not show_progress():
        yield items, plain
        return
    with progress_bar(items, total=total, desc="check", unit="scene", delay=PROGRESS_DELAY) as bar:
        def emit(text: str, file: TextIO) -> None:
            if file.isatty() or file is sys.stderr:
                bar.write(text, file=file)
            else:
                print(text, file=file)

        yield bar, emit


def _cmd_verify(args: argparse.Namespace) -> int:
    from mvrank.proofs import certificates, registry, verify

    if args.workers < 1:
        print("mvrank verify: --workers must be at least 1", file=sys.stderr)
        return 2
    only = args.only or None
    try:
        registry.select(only)
    except KeyError as exc:
        known = ", ".join(registry.IDS)
        print(f"mvrank verify: --only: unknown statement or claim id {exc.args[0]!r} (statements: {known}; claim ids "
              "extend them, e.g. lemma-1/rank-identity)", file=sys.stderr)
        return 2
    print(f"mvrank verify: {'quick' if args.quick else 'full'} run, seed {args.seed}, {args.workers} worker(s)",
          file=sys.stderr)

    def progress(items, total):
        return progress_bar(items, total=total, desc="verify", unit="claim")

    results = verify.run(only, args.quick, args.seed, args.workers, progress)
    obj = verify.to_json(results, args.quick, args.seed, only)
    if args.json:
        sys.stdout.write(verify.render_json(obj))
        missing = verify.without_singular(results)
        if missing:  # the table carries this line; a JSON reader is told on stderr
            print(f"mvrank verify: {verify.singular_note(missing)}", file=sys.stderr)
    else:
        print(verify.table(results))
    if args.report:
        write_atomically(args.report, verify.report(results, args.quick, args.seed))
        print(f"wrote {args.report}", file=sys.stderr)
    if args.export_certificates:
        from mvrank.proofs.claims import Size

        size = Size(args.quick, args.seed)
        paths = certificates.export(args.export_certificates,
                                    [(r.claim.id, verify.build_steps(r.claim, size)) for r in results])
        scripts = sum(p.endswith((".m2", ".sing")) for p in paths)
        print(f"wrote {args.export_certificates}: {scripts} certificate scripts (Macaulay2 and Singular)",
              file=sys.stderr)
    errors = [r for r in results if r.status == "error"]
    for r in errors:
        print(f"mvrank verify: {r.claim.id}: a check failed to run: {r.reason}", file=sys.stderr)
    return 1 if errors else 0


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
        return progress_bar(items, total=-(-args.scenes // sweep.CHUNK), desc=f"sweep {args.claim}", unit="chunk")

    try:
        result = sweep.run_sweep(args.claim, args.scenes, args.seed, args.workers, args.executor, args.dps,
                                 args.float, progress)
    except ValueError as exc:
        print(f"mvrank sweep: {exc}", file=sys.stderr)
        return 2
    found = f"{result['counterexamples']} counterexamples, {result['unexpected']} unexpected"
    status = 1 if result["counterexamples"] or result["unexpected"] else 0
    if args.out == "-":  # the JSON on standard output, the table and messages on standard error
        sys.stdout.write(sweep.render_json(result))
        print(sweep.table(result), file=sys.stderr)
        print(f"mvrank sweep: {found}", file=sys.stderr)
        return status
    out = os.path.abspath(args.out or sweep.default_out(args.claim, args.seed))
    try:
        write_atomically(out, sweep.render_json(result))
    except OSError as exc:
        print(f"mvrank sweep: --out {out}: cannot write: {exc.strerror or exc}", file=sys.stderr)
        return 2
    print(sweep.table(result))
    print(f"mvrank sweep: wrote {out}: {found}", file=sys.stderr)
    return status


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
    p.add_argument("--version", action="version", version=f"mvrank {__version__}")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND",
                           help="the job to run; 'mvrank COMMAND --help' describes its options")
    c = sub.add_parser(
        "check", help="rank of M for scene files, against Theorem 1's bounds",
        description="Build M (eq. 50) for each scene's pattern and decide its rank against Theorem 1: exactly "
                    "(python-flint) for exact scenes, with the float64 tolerance model for scenes holding floats. "
                    "Reports stream in input order; bad input gives one line FILE: FIELD: what on standard error "
                    "(FILE:LINE: … in JSON Lines) and every good scene is still checked. Exit status 0: all "
                    "checked and as expected; 1: some verdict differs from its expect block; 2: bad input.")
    c.add_argument("scenes", nargs="*", metavar="SCENE",
                   help="scene files (mvrank-scene/1), JSON Lines files (*.jsonl, one scene per line) or "
                        "directories (every *.json and *.jsonl below them, sorted)")
    c.add_argument("--json", action="store_true",
                   help="JSON Lines reports, whatever the number of inputs: one object per scene, in input order, "
                        "each tagged \"format\": \"mvrank-check/1\" (JSON Schema: mvrank/check.schema.json)")
    prec = c.add_mutually_exclusive_group()
    prec.add_argument("--dps", type=_positive, metavar="N",
                      help="decide exact scenes with certified ball arithmetic (python-flint arb) at N digits "
                           "instead: certified, or undecided")
    prec.add_argument("--float", action="store_true",
                      help="decide in float64 with the tolerance model even for exact scenes (inputs rounded "
                           "to float64, as another implementation would hold them)")
    prec.add_argument("--noise-px", type=float, metavar="S",
                      help="judge float scenes by a stated image noise: S pixels (std of each coordinate of a corner "
                           "or segment endpoint; 1 is a good start); holds / violated / undecided from the "
                           "pixel residual of the best rank-deficient fit and its chi-square law "
                           "(mvrank.numeric.measured)")
    c.add_argument("--alpha", type=float, metavar="A",
                   help="with --noise-px: the false-alarm level (default 0.001)")
    c.add_argument("--detect-px", type=float, metavar="D",
                   help="with --noise-px: 'holds' needs any single mismatch of D pixels to be seen with "
                        "probability 0.8, else 'undecided' (default 30 x S)")
    c.add_argument("--workers", type=int, default=1, metavar="W",
                   help="check in W processes (default 1); the output is the same for every W")
    c.add_argument("--out", metavar="FILE", help="write the report to FILE (atomically) instead of standard output")
    c.set_defaults(run=_cmd_check)

    v = sub.add_parser(
        "verify", help="the main job: every claim of the paper, its status and evidence",
        description="Run the checks of every claim of the paper's numbered statements (lemma-1 … section-7; see "
                    "mvrank.proofs.registry) and print a table: claim, status (proved, verified, holds-generically, "
                    "holds-set-theoretically, holds-after-saturation, false-as-stated, reproduced, not-reproduced, "
                    "open), evidence, seconds. "
                    "Exit status 0 when every check ran, whatever the statuses; 1 when a check failed to run; 2 on bad "
                    "usage.")
    v.add_argument("--quick", action="store_true", help="every claim at reduced sizes (symbolic m ≤ 3, small sweeps)")
    v.add_argument("--only", nargs="+", action="extend", metavar="ID",
                   help="statement ids (lemma-1) or claim ids (lemma-1/rank-identity); their dependencies run too")
    v.add_argument("--json", action="store_true", help="print the mvrank-verify/1 JSON object instead of the table")
    v.add_argument("--report", metavar="FILE.md", help="also write a Markdown report (claim, quote, status, evidence)")
    v.add_argument("--seed", type=int, default=0, metavar="S", help="seed of every witness, search and sweep")
    v.add_argument("--workers", type=int, default=1, metavar="W", help="claims checked in W processes (same output)")
    v.add_argument("--export-certificates", metavar="DIR",
                   help="write each claim's polynomial steps as Macaulay2 (.m2) and Singular (.sing) scripts")
    v.set_defaults(run=_cmd_verify)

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
                                                         "numpy", "c"],
                   help="how to write the minors (default text): text, latex, json (mvrank-polynomials/1, schema "
                        "mvrank/symbolic/polynomials.schema.json), srepr (sympy), m2 (Macaulay2), singular, numpy "
                        "(a generated Python module) or c (generated C, double precision)"),
    d.add_argument("--out", metavar="FILE", help="write here (atomically) instead of standard output")
    d.add_argument("--match", action="store_true", help="print the identities with the classical forms instead")
    d.add_argument("--structure", action="store_true", help="print each minor's factorisation and multidegree")
    d.add_argument("--summary", action="store_true", help="the multidegree/factorisation table of every family")
    d.add_argument("--max-terms", type=int, default=20_000_000, metavar="N",
                   help="refuse requests whose estimated size exceeds N terms (default 2e7)")
    d.set_defaults(run=_cmd_derive)

    from mvrank import (  # light: argparse only; numpy when they run
        docs_command,
        import_command,
        reproduce_command,
        tracks_command,
    )
    from mvrank.reference import commands as reference_commands  # light: the libraries load when validate runs
    from mvrank.symbolic import ideals_command  # light: argparse only; Singular is found when it runs

    ideals_command.add_parser(sub)
    import_command.add_parser(sub)
    tracks_command.add_parser(sub)
    reference_commands.add_parser(sub)
    docs_command.add_parser(sub)
    reproduce_command.add_parser(sub)

    w = sub.add_parser("sweep", help="check a claim on many generated scenes",
                       description="Check a statement of the paper (theorem-1, lemma-1 … lemma-4, corollary-2, "
                                   "corollary-4, corollary-7, remark-1, remark-2) on generated exact scenes. Writes "
                                   "the mvrank-sweep/1 JSON (schema mvrank/numeric/sweep.schema.json) to --out and "
                                   "prints a table of verdicts per scene kind; standard error names the file "
                                   "written (its absolute path). Exit status 0: no counterexample and nothing "
                                   "unexpected; 1: some; 2: bad usage.")
    w.add_argument("claim", metavar="CLAIM",
                   help="the statement to check: theorem-1, lemma-1 … lemma-4, corollary-2, corollary-4, "
                        "corollary-7, remark-1 or remark-2")
    w.add_argument("--scenes", type=int, default=1000, metavar="N",
                   help="number of generated scenes (default 1000), cycling through the claim's scene kinds")
    w.add_argument("--seed", type=int, default=0, metavar="S",
                   help="seed of the sweep (default 0): scene i is generated from seed S·10⁹ + i")
    w.add_argument("--workers", type=int, default=1, metavar="W",
                   help="check in W processes (default 1); the JSON is the same for every W")
    w.add_argument("--executor", choices=["local", "dask"], default="local",
                   help="where the workers run: local processes (default) or a dask.distributed cluster "
                        "(needs mvrank[dask])")
    wp = w.add_mutually_exclusive_group()
    wp.add_argument("--dps", type=_positive, metavar="N",
                    help="decide with certified ball arithmetic (python-flint arb) at N digits")
    wp.add_argument("--float", action="store_true", help="decide in float64 with the tolerance model")
    w.add_argument("--out", metavar="FILE",
                   help="where to write the JSON result, atomically (default ./sweep-CLAIM-seedS.json); '-' writes "
                        "it to standard output and the table to standard error")
    w.set_defaults(run=_cmd_sweep)

    g = sub.add_parser("plot", help="singular values against the distance 10^-k to a degeneracy, per precision")
    g.add_argument("kind", help="a near family: near-point-on-baseline, moved-points, …")
    g.add_argument("--out", default="near.png", metavar="FILE.png",
                   help="the PNG to write (default near.png)")
    g.add_argument("--seed", type=int, default=0, metavar="S",
                   help="seed of the generated scenes, one per distance 10^-k (default 0)")
    g.set_defaults(run=_cmd_plot)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = parser().parse_args(argv)
    try:
        return args.run(args)
    except BrokenPipeError:  # `mvrank check DIR | head`: the reader has gone; stop quietly, as other tools do
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # so that the interpreter's final flush does not complain again
        return 141  # 128 + SIGPIPE, the status a shell reports for a pipe writer that was cut off


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
