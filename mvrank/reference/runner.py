"""The runner of `mvrank validate`: a target, the corpus → per vector passed / failed / not applicable, with evidence.

A target is loaded by name (``opencv``, ``pycolmap``, ``poselib``: `mvrank.reference.targets`; ``exact``: the
exact reference `mvrank.reference.reference`) or from ``module:attribute`` (`load_target`). A library that is not
installed gives a target whose every vector is *not applicable* with the reason (the ImportError).

The report (`Report.to_json`, format ``mvrank-validate/1``): the target (name, version, exact or float inputs),
the corpus (version, seed), `summary` (per family, task and flag: passed, failed, not applicable) and `results`
(per vector: family, task, tcId, flags, result, outcome, reason, residual, tolerance, the returned value and the
exception text if any). No timings: the same corpus and target give the same report.
"""

from __future__ import annotations

import importlib
import json
import sys
import types
from collections import Counter
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mvrank.reference.conventions import Conventions
from mvrank.reference.exact import fractions, parse
from mvrank.reference.judge import ALWAYS_JUDGED, Judgement, declined, judge, render
from mvrank.reference.protocol import FAMILIES, TASKS, NotApplicable

REPORT_FORMAT = "mvrank-validate/1"
LIBRARIES = ("opencv", "pycolmap", "poselib")


class TargetError(ValueError):
    """A ``--callable`` that cannot be loaded or offers no task of the protocol."""


@dataclass
class Target:
    """What a target offers: its task functions, whether it takes exact inputs, and why it lacks the others."""

    name: str
    version: str
    tasks: dict[str, Callable[..., Any]]
    exact: bool = False
    not_applicable: dict[str, str] = field(default_factory=dict)
    missing: str | None = None  # the reason the whole target is unavailable (library not installed)
    conventions: Conventions = field(default_factory=Conventions)

    def reason(self, task: str) -> str:
        if self.missing:
            return self.missing
        return self.not_applicable.get(task, f"{self.name} offers no {task}()")


def from_object(name: str, obj: Any) -> Target:
    """The target of an object: a module, object or dict offering protocol tasks by name, or one task function."""
    if callable(obj) and getattr(obj, "__name__", None) in TASKS and not isinstance(obj, types.ModuleType):
        return Target(name, "", {obj.__name__: obj}, bool(getattr(obj, "MVRANK_EXACT", False)))
    get = obj.get if isinstance(obj, dict) else lambda k: getattr(obj, k, None)
    tasks = {t: f for t in TASKS if callable(f := get(t))}
    if not tasks:
        raise TargetError(f"{name} offers none of the protocol's tasks ({', '.join(TASKS)})")
    version = get("version")
    return Target(name, str(version() if callable(version) else version or ""), tasks,
                  bool(get("MVRANK_EXACT")), dict(get("NOT_APPLICABLE") or {}))


def load_target(spec: str, conventions: Conventions | None = None) -> Target:
    """``opencv`` / ``pycolmap`` / ``poselib`` / ``exact``, or ``module:attribute`` / ``module`` (a callable).

    `conventions` (a callable's way of writing poses and rotations) apply to a callable only: the library
    adapters map their library's conventions themselves."""
    if conventions is not None and not conventions.is_protocol and (spec in LIBRARIES or spec == "exact"):
        raise TargetError(f"{spec}: --poses / --rotation describe a --callable; the {spec} target maps its own")
    if spec in LIBRARIES:
        try:
            module = importlib.import_module(f"mvrank.reference.targets.{spec}")
        except ImportError as exc:
            return Target(spec, "", {}, missing=f"{spec} is not installed ({exc}); pip install 'mvrank[validate]'")
        return from_object(spec, module)
    if spec == "exact":
        return from_object("exact", importlib.import_module("mvrank.reference.reference"))
    module_name, _, attr = spec.partition(":")
    try:
        module = importlib.import_module(module_name)
    except ImportError as exc:
        raise TargetError(f"--callable {spec}: cannot import {module_name!r}: {exc}") from exc
    obj: Any = module
    for part in filter(None, attr.split(".")):
        if not hasattr(obj, part):
            raise TargetError(f"--callable {spec}: {module_name} has no attribute {attr!r}")
        obj = getattr(obj, part)
    target = from_object(spec, obj)
    if conventions is not None and not conventions.is_protocol:
        if target.exact:
            raise TargetError(f"--callable {spec}: an exact target (MVRANK_EXACT) takes the protocol's conventions")
        target.conventions = conventions
    return target


def _arguments(task: str, vector: dict[str, Any], exact: bool) -> list[Any]:
    if exact:
        return [fractions(parse(vector["input"][a])) for a in TASKS[task].arguments]
    return [np.array(vector["float"][a], dtype=np.float64) for a in TASKS[task].arguments]


@dataclass
class Row:
    family: str
    task: str
    vector: dict[str, Any]
    judgement: Judgement
    exception: str | None = None

    def to_json(self) -> dict[str, Any]:
        j = self.judgement
        out = {"family": self.family, "task": self.task, "tcId": self.vector["tcId"],
               "comment": self.vector["comment"], "flags": self.vector["flags"], "result": self.vector["result"],
               "outcome": j.outcome, "reason": j.reason, "residual": j.residual,
               "tolerance": self.vector["tolerance"], "returned": j.returned}
        if self.exception:
            out["exception"] = self.exception
        if j.extra:
            out["evidence"] = j.extra
        return out


def run_vector(target: Target, family: str, task: str, vector: dict[str, Any],
               cache: dict[str, Any] | None = None) -> Row:
    """Call the target on one vector and judge the answer."""
    if task not in target.tasks:
        return Row(family, task, vector, Judgement("not-applicable", target.reason(task)))
    args = _arguments(task, vector, target.exact)
    key = None
    if task == "trifocal" and cache is not None:  # one tensor per camera triple
        key = json.dumps(vector["input"]["P1"]) + json.dumps(vector["input"]["P2"]) + json.dumps(
            vector["input"]["P3"])
    exception = None
    try:
        if key is not None and key in cache:  # type: ignore[operator]
            answer = cache[key]  # type: ignore[index]
        else:
            answer = target.conventions.wrap(task, target.tasks[task])(*args)
            if key is not None:
                cache[key] = answer  # type: ignore[index]
    except NotApplicable as exc:
        return Row(family, task, vector, Judgement("not-applicable", str(exc) or "not applicable"))
    except Exception as exc:  # a library's failure is a decline, recorded with its text
        answer, exception = None, f"{type(exc).__name__}: {str(exc).strip()[:300]}"
    result = vector["result"]
    if exception is not None or declined(answer):
        how = f"raised {exception}" if exception else f"returned {render(answer)!r}"
        ok = result == "acceptable" if task in ALWAYS_JUDGED else result in ("invalid", "acceptable")
        why = "" if ok else (": an answer is required" if task in ALWAYS_JUDGED else
                             ": a valid vector needs an answer")
        return Row(family, task, vector, Judgement("passed" if ok else "failed", f"declined ({how}){why}"),
                   exception)
    if result == "invalid" and task not in ALWAYS_JUDGED:
        return Row(family, task, vector, Judgement("failed", "answered a vector that has no answer",
                                                   returned=render(answer)))
    return Row(family, task, vector, judge(task, vector, answer), exception)


@dataclass
class Report:
    target: Target
    corpus: list[dict[str, Any]]
    rows: list[Row]

    def counts(self) -> list[dict[str, Any]]:
        """Per family, task and flag: passed / failed / not-applicable (a vector counts under each of its flags)."""
        c: Counter = Counter()
        keys: dict[tuple[str, str, str], None] = {}  # in order of first appearance
        for r in self.rows:
            for flag in r.vector["flags"]:
                k = (r.family, r.task, flag)
                keys.setdefault(k)
                c[(*k, r.judgement.outcome)] += 1
        return [{"family": f, "task": t, "flag": fl, "passed": c[(f, t, fl, "passed")],
                 "failed": c[(f, t, fl, "failed")], "not_applicable": c[(f, t, fl, "not-applicable")]}
                for f, t, fl in keys]

    @property
    def totals(self) -> Counter:
        """passed / failed / not-applicable over every vector."""
        return Counter(r.judgement.outcome for r in self.rows)

    @property
    def failed(self) -> list[Row]:
        return [r for r in self.rows if r.judgement.outcome == "failed"]

    def to_json(self) -> dict[str, Any]:
        return {"format": REPORT_FORMAT,
                "target": {"name": self.target.name, "version": self.target.version, "exact": self.target.exact,
                           "poses": self.target.conventions.poses, "rotation": self.target.conventions.rotation,
                           "available": self.target.missing is None, "reason": self.target.missing},
                "corpus": [{"family": d["family"], "version": d["version"], "seed": d["seed"],
                            "numberOfTests": d["numberOfTests"]} for d in self.corpus],
                "totals": dict(self.totals),
                "summary": self.counts(), "results": [r.to_json() for r in self.rows]}

    def table(self) -> str:
        """The text report: one line per family/task/flag, then every failure with its evidence."""
        head = f"{'family':<16}{'task':<26}{'flag':<26}{'passed':>7}{'failed':>7}{'n/a':>5}"
        lines = [f"target {self.target.name} {self.target.version}".rstrip()
                 + (f" — unavailable: {self.target.missing}" if self.target.missing else ""), head,
                 "-" * len(head)]
        for c in self.counts():
            lines.append(f"{c['family']:<16}{c['task']:<26}{c['flag']:<26}{c['passed']:>7}{c['failed']:>7}"
                         f"{c['not_applicable']:>5}")
        totals = self.totals
        lines.append(f"total: {totals['passed']} passed, {totals['failed']} failed, "
                     f"{totals['not-applicable']} not applicable")
        for r in self.failed:
            lines.append(f"FAILED {r.family}/{r.task} tcId {r.vector['tcId']} [{', '.join(r.vector['flags'])}] "
                         f"({r.vector['result']}): {r.vector['comment']}")
            lines.append(f"    {r.judgement.reason}")
            if r.judgement.returned is not None:
                lines.append(f"    returned: {json.dumps(r.judgement.returned)[:240]}")
        return "\n".join(lines)


def vectors_of(docs: Iterable[dict[str, Any]], families: Iterable[str] | None = None):
    """(family, task, vector) for every vector of the chosen families."""
    chosen = set(families) if families else set(FAMILIES)
    for d in docs:
        if d["family"] not in chosen:
            continue
        for group in d["testGroups"]:
            for v in group["tests"]:
                yield d["family"], group["task"], v


def validate(target: Target, docs: list[dict[str, Any]], families: Iterable[str] | None = None,
             progress: bool = True) -> Report:
    """Run `target` on every vector of `docs` (the chosen families) and judge each answer."""
    from tqdm import tqdm

    todo = list(vectors_of(docs, families))
    cache: dict[str, Any] = {}
    rows = [run_vector(target, f, t, v, cache)
            for f, t, v in tqdm(todo, desc=f"validate {target.name}", unit="vector", file=sys.stderr,
                                disable=not progress, delay=1.0, leave=False)]
    return Report(target, [d for d in docs if not families or d["family"] in set(families)], rows)


def markdown(reports: list[Report]) -> str:
    """One Markdown table: a row per family, task and flag, a column per target (passed / **failed** / n/a)."""
    keys: list[tuple[str, str, str]] = []
    cells: dict[tuple[str, str, str, int], dict[str, int]] = {}
    for i, rep in enumerate(reports):
        for c in rep.counts():
            k = (c["family"], c["task"], c["flag"])
            if k not in keys:
                keys.append(k)
            cells[(*k, i)] = c
    names = [f"{r.target.name} {r.target.version}".strip() for r in reports]
    lines = ["| family | task | flag | " + " | ".join(names) + " |",
             "|---|---|---|" + "---|" * len(reports)]
    for k in keys:
        row = []
        for i in range(len(reports)):
            c = cells.get((*k, i))
            if c is None or c["passed"] + c["failed"] == 0:
                row.append("n/a")
            else:
                row.append(f"{c['passed']} pass" + (f", **{c['failed']} fail**" if c["failed"] else "")
                           + (f" ({c['not_applicable']} n/a)" if c["not_applicable"] else ""))
        lines.append(f"| {k[0]} | `{k[1]}` | {k[2]} | " + " | ".join(row) + " |")
    totals = []
    for rep in reports:
        t = rep.totals
        totals.append(f"{t['passed']} pass, {t['failed']} fail, {t['not-applicable']} n/a")
    lines.append("| **all** | | | " + " | ".join(totals) + " |")
    return "\n".join(lines)
