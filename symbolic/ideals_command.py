"""``mvrank ideals QUESTION|all|list [--views M …] [--cameras KIND …] [--seed S] [--json] [--out FILE]``.

Answers the ideal-theoretic questions of `mvrank.symbolic.questions` with Singular, for exact camera sets of
`mvrank.symbolic.multiview.CAMERA_SETS`. Exit status: 0 answered; 2 bad usage or no Singular (the message says
how to install it, or a question out of reach with ``--cameras symbolic``); 1 when Singular failed on a question
(the message quotes it). With ``all --cameras symbolic`` only the questions within reach are asked.

``--json`` prints one object (`FORMAT`, ``mvrank-ideals/1``) holding every answer, described by the JSON Schema
``ideals.schema.json`` beside this module.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from mvrank.output import progress_bar, write_atomically

FORMAT = "mvrank-ideals/1"  # schema: mvrank.schemas.OUTPUTS
CAMERA_SETS = ("generic", "collinear", "coplanar", "coincident")  # = multiview.CAMERA_SETS (a test checks)


def add_parser(sub: Any) -> None:
    q = sub.add_parser(
        "ideals", help="ideal-theoretic answers (Singular): what the minors of M generate",
        description="Compare the ideals of minors of M, the paper's written constraints and the vanishing ideals "
                    "of the multi-view varieties, for exact cameras, with Singular: equal, equal-after-saturation "
                    "by …, strictly-contained (with a witness) or incomparable. QUESTION is a question name, 'all', "
                    "or 'list' (print the questions).")
    q.add_argument("question", help="a question (see 'mvrank ideals list'), 'all' or 'list'")
    q.add_argument("--views", type=int, nargs="+", default=[3], metavar="M", help="numbers of views (default 3)")
    q.add_argument("--cameras", nargs="+", default=["generic"], choices=[*CAMERA_SETS, "symbolic"],
                   help="camera sets (default generic)")
    q.add_argument("--seed", type=int, default=0, metavar="S", help="seed of the cameras (and planes, weights)")
    q.add_argument("--json", action="store_true",
                   help="print the mvrank-ideals/1 JSON object (JSON Schema: mvrank/symbolic/ideals.schema.json)")
    q.add_argument("--out", metavar="FILE", help="write the output here (atomically) instead of standard output")
    q.set_defaults(run=run)


def _line(role: str, c: Any) -> list[str]:
    out = [f"  {role}: {c.verdict}"]
    w = c.witness()
    if w is not None:
        text = c.left.text(w)
        out.append(f"    witness (raw): {text if len(text) <= 160 else text[:157] + '…'}")
    for label, rel in c.saturated:
        out.append(f"    after saturation by {label}: {rel.relation}")
    if c.zero_sets is not None:
        out.append(f"    zero sets (after the last saturation): {c.zero_sets}")
    if c.left_invariants and c.right_invariants:
        a, b = c.left_invariants, c.right_invariants
        out.append(f"    dim/degree: {a.dimension}/{a.degree} vs {b.dimension}/{b.degree}")
    return out


def run(args: argparse.Namespace) -> int:
    from mvrank.symbolic.questions import QUESTIONS, ask
    from mvrank.symbolic.singular import SingularError, find_singular

    if args.question == "list":
        width = max(len(q) for q in QUESTIONS)
        for q in QUESTIONS.values():
            print(f"{q.name.ljust(width)}  m ≥ {q.min_views}  {q.title}  [{', '.join(q.statements)}]")
        return 0
    names = list(QUESTIONS) if args.question == "all" else [args.question]
    if names[0] not in QUESTIONS:
        print(f"mvrank ideals: unknown question {args.question!r}; one of: {', '.join(QUESTIONS)}, all, list",
              file=sys.stderr)
        return 2
    bad = [m for m in args.views if m < 2 or m > 6]
    if bad:
        print(f"mvrank ideals: --views: {bad[0]} is outside 2 … 6", file=sys.stderr)
        return 2
    if args.question != "all":
        low = [m for m in args.views if m < QUESTIONS[names[0]].min_views]
        if low:
            print(f"mvrank ideals: --views: question {names[0]!r} needs at least "
                  f"{QUESTIONS[names[0]].min_views} views, got {low[0]}", file=sys.stderr)
            return 2
    path, how = find_singular()
    if path is None:
        print(f"mvrank ideals: {how}", file=sys.stderr)
        return 2
    jobs = [(n, m, k) for k in args.cameras for m in args.views for n in names if QUESTIONS[n].min_views <= m
            and (k != "symbolic" or args.question != "all" or QUESTIONS[n].symbolic >= m)]
    print(f"mvrank ideals: {len(jobs)} question(s), seed {args.seed}, Singular at {path} ({how})", file=sys.stderr)
    items = progress_bar(jobs, total=len(jobs), desc="ideals", unit="question")
    answers = []
    for name, m, kind in items:
        try:
            answers.append(ask(name, m, kind, args.seed))
        except SingularError as exc:
            print(f"mvrank ideals: {name} (m = {m}, {kind} cameras): {exc}", file=sys.stderr)
            return 1
        except ValueError as exc:  # a question out of reach with symbolic cameras
            print(f"mvrank ideals: --cameras {kind}: {exc}", file=sys.stderr)
            return 2
    if args.json:
        text = json.dumps({"format": FORMAT, "seed": args.seed,
                           "answers": [a.as_json() for a in answers]}, indent=1, ensure_ascii=False) + "\n"
    else:
        lines = []
        for a in answers:
            lines.append(f"{a.question} (m = {a.views}, {a.cameras} cameras, seed {a.seed}; "
                         f"{', '.join(a.statements)}) — {a.seconds:.2f} s")
            for role, c in a.comparisons:
                lines += _line(role, c)
            for key, value in a.facts.items():
                lines.append(f"  {key}: {json.dumps(value, ensure_ascii=False)}")
        text = "\n".join(lines) + "\n"
    if args.out:
        write_atomically(args.out, text)
        print(f"wrote {args.out}", file=sys.stderr)
    else:
        sys.stdout.write(text)
    return 0
