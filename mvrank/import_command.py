"""``mvrank import vgg DIR [--out FILE] [--kind points|lines|both] [--min-views N]``.

Turns every track of a data set into an ``mvrank-scene/1`` document, one per line (JSON Lines), that
``mvrank check FILE.jsonl`` reads: the point tracks first, then the line tracks, each in row order. With ``--out``
the file is written atomically (a failed run leaves the old file, or none) and one line
``wrote FILE: N point scenes, M line scenes`` goes to standard error. Bad input: one line
``mvrank import: FIELD: message`` on standard error, exit status 2, nothing written. NumPy and the loader are
imported only when the command runs, so ``mvrank``'s start-up does not pay for them.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

FORMATS = ("vgg",)


def add_parser(sub: Any) -> None:
    """Add the ``import`` subcommand to the subparsers `sub`."""
    p = sub.add_parser(
        "import", help="import a data set's tracks as scenes (JSON Lines)",
        description="Read a multi-view data set and write one mvrank-scene/1 document per track seen in at least "
                    "--min-views views, one per line (JSON Lines). These are measured images: judge them with a "
                    "noise model, 'mvrank check FILE.jsonl --noise-px 1' (the image noise in pixels; without it the "
                    "float64 tolerance model, meant for computed data, calls nearly every measured track violated), "
                    "or all at once with 'mvrank tracks'. vgg: a folder of the Oxford VGG multi-view data (###.P, "
                    "###.corners, ###.lines, nview-corners, nview-lines, p3d, l3d); cameras P in pixels, corners "
                    "and segment endpoints in pixels.")
    p.add_argument("format", choices=FORMATS, help="the data set's format")
    p.add_argument("dir", metavar="DIR", help="the data set's folder")
    p.add_argument("--out", metavar="FILE", help="write the JSON Lines here (atomically) instead of standard output")
    p.add_argument("--kind", choices=("points", "lines", "both"), default="both",
                   help="which tracks (default both)")
    p.add_argument("--min-views", type=int, default=2, metavar="N",
                   help="only tracks seen in at least N views (default 2; at least 2)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run ``mvrank import``; returns the exit status."""
    if args.min_views < 2:
        print(f"mvrank import: --min-views: {args.min_views} is below 2; a scene needs at least 2 views",
              file=sys.stderr)
        return 2
    from mvrank.errors import InputError
    from mvrank.vgg import load_vgg, scenes

    try:
        ds = load_vgg(args.dir)
    except InputError as exc:
        print(f"mvrank import: {exc.field}: {exc.message}", file=sys.stderr)
        return 2
    kinds = [k for k in ("points", "lines") if args.kind in (k, "both")]
    counts = {"points": 0, "lines": 0}

    def write(out: Any) -> None:
        for kind in kinds:
            for doc in scenes(ds, kind, min_views=args.min_views):
                out.write(json.dumps(doc) + "\n")
                counts[kind] += 1

    if args.out:
        from mvrank.output import atomic_writer

        try:
            with atomic_writer(args.out) as fh:
                write(fh)
        except OSError as exc:
            print(f"mvrank import: {args.out}: cannot write: {exc.strerror or exc}", file=sys.stderr)
            return 2
        print(f"wrote {args.out}: {counts['points']} point scenes, {counts['lines']} line scenes", file=sys.stderr)
    else:
        write(sys.stdout)
    return 0
