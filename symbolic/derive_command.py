"""``mvrank derive``: a thin layer from the command line to `mvrank.symbolic` (families, report, export)."""

from __future__ import annotations

import argparse
import sys

from mvrank.errors import InputError
from mvrank.matrix import Pattern
from mvrank.output import write_atomically
from mvrank.symbolic.families import FAMILIES, derive
from mvrank.symbolic.report import estimate, identity_lines, summary_table
from mvrank.symbolic.structure import structures
from mvrank.symbolic.symbols import camera_values


def _fail(message: str) -> int:
    print(f"mvrank derive: {message}", file=sys.stderr)
    return 2


def _fixed_cameras(path: str, views: int) -> dict:
    from mvrank.scene import load_scene

    scene = load_scene(path)
    if not scene.exact:
        raise InputError("--cameras-from", "the scene holds floats; fixed cameras must be exact")
    if scene.m != views:
        raise InputError("--cameras-from", f"the scene has {scene.m} views, the derivation {views}")
    return camera_values(scene.cameras)


def run(args: argparse.Namespace) -> int:
    if args.summary:
        text = summary_table() + "\n"
        return _emit(args, text)
    if not args.family:
        return _fail("give a FAMILY (or --summary)")
    if args.family not in FAMILIES:
        return _fail(f"unknown family {args.family!r}; choose one of {', '.join(FAMILIES)}")
    try:
        pattern = Pattern.parse(args.pattern, plane=args.plane) if args.pattern else None
    except ValueError as exc:
        return _fail(f"--pattern: {exc}")
    if args.plane and pattern is None:
        return _fail("--plane needs --pattern")
    fam = FAMILIES[args.family]
    views = args.views if args.views is not None else (pattern.views if pattern else fam.min_views)
    if pattern is not None and args.views is not None and pattern.views != args.views:
        return _fail(f"--pattern has {pattern.views} views but --views is {args.views}")
    if views < fam.min_views:
        return _fail(f"{args.family} needs at least {fam.min_views} views, got {views}")
    if views > 60:
        return _fail(f"--views {views}: more than 60 views is not supported")
    if pattern is not None and args.family not in ("minors", "planar", "four-view"):
        return _fail(f"{args.family} has a fixed matrix; --pattern applies to minors, planar and four-view")
    est = estimate(args.family, views, pattern)
    if est.terms > args.max_terms or est.seconds > 3600:
        return _fail(f"refusing: {est.text()}, more than --max-terms {args.max_terms:,} or an hour; "
                     "ask for fewer views, or raise --max-terms if this machine can take it")
    try:
        fixed = _fixed_cameras(args.cameras_from, views) if args.cameras_from else None
    except InputError as exc:
        return _fail(str(exc))
    cs = derive(args.family, views, pattern, fixed)
    if args.match:
        lines = identity_lines(cs)
        text = "\n".join(lines) + "\n" if lines else f"# {args.family}: no classical form to match\n"
    elif args.structure:
        rows = []
        for n, (m, st) in enumerate(zip(cs.minors, structures(cs), strict=True)):
            views_text = ",".join(str(v) if v else "plane" for v in m.views)
            rows.append(f"minor {n}: views {views_text}; degree {st.degree}; {st.terms} terms; {st.kind()}; "
                        f"{st.shape()}")
        text = "\n".join(rows) + "\n"
    else:
        from mvrank.symbolic.export import FORMATS

        text = FORMATS[args.format](cs)
        if not text.endswith("\n"):
            text += "\n"
    return _emit(args, text)


def _emit(args: argparse.Namespace, text: str) -> int:
    if args.out:
        try:
            write_atomically(args.out, text)
        except OSError as exc:
            return _fail(f"--out {args.out}: {exc.strerror or exc}")
    else:
        sys.stdout.write(text)
    return 0
