"""``mvrank vectors`` (write the reference corpus) and ``mvrank validate`` (run a target on it).

``mvrank vectors [--out DIR] [--seed S] [--families F …]`` writes one ``FAMILY.json`` per family and
``vectors.schema.json`` (`mvrank.reference.corpus`); the same seed gives byte-identical files.

``mvrank validate [TARGET …] [--callable MODULE[:ATTR] | PATH.py[:ATTR] …] [--families F …] [--vectors DIR]
[--seed S] [--json | --markdown] [--out FILE] [--poses world-to-camera|camera-to-world]
[--rotation matrix|matrix-rows|wxyz|xyzw|rotvec]`` runs each target (``opencv``, ``pycolmap``, ``poselib``,
``exact``, or a callable of the protocol, `mvrank.reference.protocol`, loaded by `mvrank.reference.loader`: a
module of the current folder or of ``sys.path``, or a file) on every vector. The text report gives, per target,
every failure with its evidence first, then one line per family, task and flag that has something to show
(passed, failed, declined as declared, not applicable; the rows where nothing applied collapse into one line),
and the totals. ``--json`` / ``--out`` give one ``mvrank-validate/2`` object (`mvrank.reference.runner.document`,
``validate.schema.json``) whatever the number of targets. Exit status 0 when no vector failed (declines a target
declared in its ``CAPABILITIES`` are not failures), 1 when some did, 2 on bad usage, a target that cannot be
loaded or declares something invalid, or a bad corpus file. A library that is not installed is reported with the
reason and counts as not applicable. Progress bars are drawn only when standard error is a terminal.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from mvrank.reference.protocol import FAMILIES, POSES, ROTATIONS


def add_parser(sub: Any) -> None:
    v = sub.add_parser("vectors", help="write the reference-check corpus (Wycheproof-style JSON test vectors)",
                       description="Write the reference test vectors, one FAMILY.json per family "
                                   f"({', '.join(FAMILIES)}), with their JSON Schema. Exact rational inputs with "
                                   "float64 renderings, flags explained in notes, expected answers derived from M.")
    v.add_argument("--out", default="vectors", metavar="DIR", help="output directory (default ./vectors)")
    v.add_argument("--seed", type=int, default=0, metavar="S", help="seed of every random draw (default 0)")
    v.add_argument("--families", nargs="+", choices=FAMILIES, metavar="F", help="only these families")
    v.set_defaults(run=_cmd_vectors)

    w = sub.add_parser("validate", help="run OpenCV, pycolmap, PoseLib or your own code on the reference vectors",
                       description="Call a target on every reference vector and judge each answer (passed, "
                                   "failed, declined as declared, not applicable) with the exact residual and the "
                                   "tolerance. Exit 0 when nothing failed, 1 when something did, 2 on bad usage.",
                       epilog="Your own code: a module or file offering protocol functions by name (essential, "
                              "triangulate, …; see mvrank.reference.protocol). A linear implementation without "
                              "minimal or nonlinear solvers declares CAPABILITIES = {'minimal': False, "
                              "'nonlinear': False}; raise mvrank.reference.protocol.NotApplicable for an input it "
                              "does not take.")
    w.add_argument("targets", nargs="*", metavar="TARGET",
                   help="opencv, pycolmap, poselib (the library adapters: pip install 'mvrank[validate]'), exact "
                        "(mvrank's exact reference)")
    w.add_argument("--callable", dest="callables", action="append", default=[], metavar="MODULE|FILE.py[:ATTR]",
                   help="your implementation (repeatable): a module in the current folder or on sys.path "
                        "(mygeom, pkg.geom:Solver) or a file (./mygeom.py[:ATTR]), offering protocol tasks by name "
                        "(essential, triangulate, …), or one function named as a task (see "
                        "mvrank.reference.protocol)")
    w.add_argument("--poses", choices=POSES, default="world-to-camera",
                   help="how the --callable writes poses (default world-to-camera: X_cam = R X + t)")
    w.add_argument("--rotation", choices=ROTATIONS, default="matrix",
                   help="how the --callable writes rotations: matrix (column vectors), matrix-rows (row vectors), "
                        "wxyz / xyzw quaternions, rotvec (axis·angle)")
    w.add_argument("--families", nargs="+", choices=FAMILIES, metavar="F",
                   help=f"only these families ({', '.join(FAMILIES)}; default all)")
    w.add_argument("--vectors", metavar="DIR",
                   help="read the corpus from DIR (written by mvrank vectors) instead of generating it")
    w.add_argument("--seed", type=int, default=0, metavar="S",
                   help="seed of the generated corpus (default 0; not used with --vectors)")
    form = w.add_mutually_exclusive_group()
    form.add_argument("--json", action="store_true",
                      help="print the report as one mvrank-validate/2 JSON object (validate.schema.json), one "
                           "entry per target under \"targets\"")
    form.add_argument("--markdown", action="store_true",
                      help="print one Markdown table of passed/failed/declined/n.a. per family, task and flag, a "
                           "column per target")
    w.add_argument("--out", metavar="FILE", help="also write the JSON report to FILE (atomically)")
    w.set_defaults(run=_cmd_validate)


def _cmd_vectors(args: argparse.Namespace) -> int:
    from mvrank.output import progress_bar
    from mvrank.reference.corpus import write_corpus

    families = tuple(args.families or FAMILIES)
    print(f"mvrank vectors: seed {args.seed}", file=sys.stderr)
    with progress_bar(total=len(families), desc="vectors", unit="family", delay=1.0) as bar:
        paths = write_corpus(args.out, args.seed, families, progress=lambda _name: bar.update())
    for p in paths:
        if p.name != "vectors.schema.json":
            doc = json.loads(p.read_text("utf-8"))
            print(f"wrote {p}: {doc['numberOfTests']} vectors, {len(doc['notes'])} flags")
    print(f"wrote {paths[-1]}")
    return 0


class CorpusFileError(ValueError):
    """A corpus file that cannot be read or does not follow the schema."""


def read_corpus(directory: str | Path, families: tuple[str, ...] = FAMILIES) -> list[dict[str, Any]]:
    """The ``FAMILY.json`` files of a directory written by ``mvrank vectors``, each checked against the schema."""
    from mvrank.schemas import first_error, validator

    root = Path(directory)
    if not root.is_dir():
        raise CorpusFileError(f"{root}: not a directory")
    docs = []
    check = validator("mvrank.reference", "vectors.schema.json")
    for name in families:
        path = root / f"{name}.json"
        if not path.exists():
            continue
        try:
            doc = json.loads(path.read_text("utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise CorpusFileError(f"{path}: cannot read: {exc}") from exc
        err = first_error(check, doc)
        if err is not None:
            raise CorpusFileError(f"{path}: {err[0]}: {err[1]}")
        if doc["family"] != name:
            raise CorpusFileError(f"{path}: family: is {doc['family']!r}, the file name says {name!r}")
        docs.append(doc)
    if not docs:
        raise CorpusFileError(f"{root}: no FAMILY.json file of {', '.join(families)}")
    return docs


def _cmd_validate(args: argparse.Namespace) -> int:
    from mvrank.output import write_atomically
    from mvrank.reference import corpus, runner

    specs = list(args.targets) + list(args.callables)
    if not specs:
        print("mvrank validate: name a target (opencv, pycolmap, poselib, exact) or --callable MODULE[:ATTR] "
              "(or --callable PATH.py)", file=sys.stderr)
        return 2
    families = tuple(args.families or FAMILIES)
    for t in args.targets:
        if t not in (*runner.LIBRARIES, "exact"):
            print(f"mvrank validate: unknown target {t!r}: use opencv, pycolmap, poselib, exact, or "
                  "--callable MODULE[:ATTR]", file=sys.stderr)
            return 2
    from mvrank.reference.conventions import Conventions

    conventions = Conventions(args.poses, args.rotation)
    if not conventions.is_protocol and not args.callables:
        print("mvrank validate: --poses / --rotation describe a --callable (the library targets map their own)",
              file=sys.stderr)
        return 2
    try:
        targets = [runner.load_target(s) for s in args.targets] + [runner.load_target(s, conventions)
                                                                     for s in args.callables]
    except runner.TargetError as exc:
        print(f"mvrank validate: {exc}", file=sys.stderr)
        return 2
    try:
        docs = read_corpus(args.vectors, families) if args.vectors else list(corpus.corpus(args.seed, families))
    except CorpusFileError as exc:
        print(f"mvrank validate: {exc}", file=sys.stderr)
        return 2
    if not args.vectors:
        print(f"mvrank validate: corpus {corpus.VERSION}, generated with seed {args.seed}", file=sys.stderr)
    reports = [runner.validate(t, docs, families) for t in targets]
    text = runner.dumps(reports) if args.out or args.json else ""
    if args.out:
        write_atomically(args.out, text)
    if args.json:
        sys.stdout.write(text)
    elif args.markdown:
        print(runner.markdown(reports))
    else:
        print("\n\n".join(r.table() for r in reports))
    if args.out:
        print(f"wrote {args.out}", file=sys.stderr)
    return 1 if any(r.failed for r in reports) else 0
