"""The runner of `mvrank validate`: a target, the corpus → per vector an outcome, with the evidence.

Targets come from `mvrank.reference.loader` (``opencv``, ``pycolmap``, ``poselib``, ``exact``, or a user's
``--callable``; re-exported here). Each vector gets one of four outcomes (`OUTCOMES`):

- ``passed`` / ``failed``: what the vector's ``result`` requires, judged by `mvrank.reference.judge`;
- ``declined-as-declared``: a ``valid`` vector of a kind the target declares it has no solver for (its
  ``CAPABILITIES``, `mvrank.reference.protocol`), declined: not a failure, counted apart;
- ``not-applicable``: a task the target does not offer, an input it refused with `NotApplicable`, or a library
  that is not installed.

The report (`document`, format ``mvrank-validate/2``, schema ``validate.schema.json`` in this package) is one
object whatever the number of targets: the corpus (version, seed of each file) and ``targets``, a list with one
entry per target (`Report.to_json`): the target (name, version, exact, conventions, availability, declared
capabilities), ``totals``, ``summary`` (per family, task and flag: the four counts) and ``results`` (per vector:
family, task, tcId, comment, flags, result, outcome, reason, residual, tolerance, the returned value, the
exception text and extra evidence if any). No timings: the same corpus and targets give the same report.
"""

from __future__ import annotations

import json
import math
from collections import Counter
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from mvrank import __version__
from mvrank.reference.exact import fractions, parse
from mvrank.reference.judge import ALWAYS_JUDGED, Judgement, declined, judge, render
from mvrank.reference.loader import LIBRARIES, Target, TargetError, from_object, load_target
from mvrank.reference.protocol import CAPABILITIES, FAMILIES, TASKS, NotApplicable

REPORT_FORMAT = "mvrank-validate/2"
SCHEMA = "validate.schema.json"
# the outcomes, in report order, and their keys in the JSON counts
OUTCOMES: dict[str, str] = {"passed": "passed", "failed": "failed", "declined-as-declared": "declined_as_declared",
                            "not-applicable": "not_applicable"}

__all__ = ["LIBRARIES", "OUTCOMES", "REPORT_FORMAT", "Report", "Row", "Target", "TargetError", "document",
           "from_object", "load_target", "markdown", "run_vector", "validate", "vectors_of"]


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
               "outcome": j.outcome, "reason": j.reason, "residual": _finite(j.residual),
               "tolerance": self.vector["tolerance"], "returned": _json_safe(j.returned)}
        if self.exception:
            out["exception"] = self.exception
        if j.extra:
            out["evidence"] = _json_safe(j.extra)
        return out


def _finite(x: float | None) -> float | None:
    """A residual for JSON: an infinite or NaN one is null (the reason gives it in words)."""
    return x if x is None or math.isfinite(x) else None


def _json_safe(value: Any) -> Any:
    """`value` with every non-finite float written as text ("inf", "nan"), so that the report is strict JSON."""
    if isinstance(value, float) and not math.isfinite(value):
        return repr(value)
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_json_safe(v) for v in value]
    return value


def _declined(target: Target, family: str, task: str, vector: dict[str, Any], how: str,
              exception: str | None) -> Row:
    """The outcome of a decline: passed where the vector allows it, declined-as-declared where the target
    declares it lacks the solver the vector needs, failed otherwise (with what the target would have to do)."""
    result = vector["result"]
    if task in ALWAYS_JUDGED:
        ok, why = result == "acceptable", ": an answer is required"
    else:
        ok, why = result in ("invalid", "acceptable"), ": a valid vector needs an answer"
    if ok:
        return Row(family, task, vector, Judgement("passed", f"declined ({how})"), exception)
    if task not in ALWAYS_JUDGED:
        for capability, (flag, what) in CAPABILITIES.items():
            if flag not in vector["flags"]:
                continue
            if not target.has(capability):
                return Row(family, task, vector, Judgement(
                    "declined-as-declared", f"declined ({how}) a {flag} vector, as declared: "
                    f"CAPABILITIES[{capability!r}] is False (no {what})", extra={"declared": capability}),
                    exception)
            if capability in target.capabilities:
                why += f", and CAPABILITIES[{capability!r}] is True (the target claims {what})"
            else:
                why += (f"; a target without {what} declares CAPABILITIES = {{{capability!r}: False}} "
                        "(mvrank.reference.protocol)")
    return Row(family, task, vector, Judgement("failed", f"declined ({how}){why}"), exception)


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
        return Row(family, task, vector, Judgement("not-applicable", str(exc) or "not applicable (NotApplicable)"))
    except Exception as exc:  # a library's failure is a decline, recorded with its text
        answer, exception = None, f"{type(exc).__name__}: {str(exc).strip()[:300]}"
    if exception is not None or declined(answer):
        how = f"raised {exception}" if exception else f"returned {render(answer)!r}"
        return _declined(target, family, task, vector, how, exception)
    if vector["result"] == "invalid" and task not in ALWAYS_JUDGED:
        return Row(family, task, vector, Judgement("failed", "answered a vector that has no answer",
                                                   returned=render(answer)))
    return Row(family, task, vector, judge(task, vector, answer), exception)


def _counts(counter: Counter) -> dict[str, int]:
    return {key: counter[outcome] for outcome, key in OUTCOMES.items()}


@dataclass
class Report:
    target: Target
    corpus: list[dict[str, Any]]
    rows: list[Row]

    def counts(self) -> list[dict[str, Any]]:
        """Per family, task and flag: passed / failed / declined_as_declared / not_applicable (a vector counts
        under each of its flags)."""
        c: dict[tuple[str, str, str], Counter] = {}  # in order of first appearance
        for r in self.rows:
            for flag in r.vector["flags"]:
                c.setdefault((r.family, r.task, flag), Counter())[r.judgement.outcome] += 1
        return [{"family": f, "task": t, "flag": fl, **_counts(n)} for (f, t, fl), n in c.items()]

    @property
    def totals(self) -> Counter:
        """passed / failed / declined-as-declared / not-applicable over every vector (keys: the outcomes)."""
        return Counter(r.judgement.outcome for r in self.rows)

    @property
    def failed(self) -> list[Row]:
        return [r for r in self.rows if r.judgement.outcome == "failed"]

    @property
    def declined_as_declared(self) -> list[Row]:
        return [r for r in self.rows if r.judgement.outcome == "declined-as-declared"]

    def to_json(self) -> dict[str, Any]:
        """This target's entry of the ``mvrank-validate/2`` document (`document`)."""
        t = self.target
        return {"target": {"name": t.name, "version": t.version, "exact": t.exact, "poses": t.conventions.poses,
                           "rotation": t.conventions.rotation, "available": t.missing is None, "reason": t.missing,
                           "capabilities": {c: t.has(c) for c in CAPABILITIES},
                           "declared": sorted(t.capabilities)},
                "totals": _counts(self.totals), "summary": self.counts(),
                "results": [r.to_json() for r in self.rows]}

    def _declaration(self) -> str:
        t = self.target
        if t.missing:
            return f" — unavailable: {t.missing}"
        lacks = [what.split(" (")[0] for c, (_, what) in CAPABILITIES.items() if not t.has(c)]
        return f" (declares no {' and no '.join(lacks)})" if lacks else ""

    def table(self) -> str:
        """The text report: the target, every failure with its evidence, then one line per family/task/flag that
        has something to show (the rows where every vector was not applicable collapse into one line), and the
        totals."""
        lines = [f"target {self.target.name} {self.target.version}".rstrip() + self._declaration()]
        failed = self.failed
        if failed:
            lines.append(f"{len(failed)} failed:")
        for r in failed:
            lines.append(f"FAILED {r.family}/{r.task} tcId {r.vector['tcId']} [{', '.join(r.vector['flags'])}] "
                         f"({r.vector['result']}): {r.vector['comment']}")
            lines.append(f"    {r.judgement.reason}")
            if r.judgement.returned is not None:
                lines.append(f"    returned: {json.dumps(_json_safe(r.judgement.returned))[:240]}")
        counts = self.counts()
        shown = [c for c in counts if c["passed"] + c["failed"] + c["declined_as_declared"]]
        if shown:
            head = (f"{'family':<16}{'task':<26}{'flag':<26}{'passed':>7}{'failed':>7}{'declined':>9}"
                    f"{'n/a':>5}")
            lines += ([""] if failed else []) + [head, "-" * len(head)]
            for c in shown:
                lines.append(f"{c['family']:<16}{c['task']:<26}{c['flag']:<26}{c['passed']:>7}{c['failed']:>7}"
                             f"{c['declined_as_declared']:>9}{c['not_applicable']:>5}")
        hidden = [c for c in counts if c not in shown]
        if hidden:
            tasks = list(dict.fromkeys(c["task"] for c in hidden))
            keys = {(c["family"], c["task"], c["flag"]) for c in hidden}
            vectors = sum(any((r.family, r.task, f) in keys for f in r.vector["flags"]) for r in self.rows)
            lines.append(f"not applicable, not shown: {len(hidden)} family/task/flag rows, {vectors} vectors, of "
                         f"{', '.join(tasks)}" + ("" if self.target.missing else " (not offered, or NotApplicable)"))
        totals = self.totals
        lines.append(f"total: {totals['passed']} passed, {totals['failed']} failed, "
                     f"{totals['declined-as-declared']} declined as declared, "
                     f"{totals['not-applicable']} not applicable")
        return "\n".join(lines)


def document(reports: list[Report]) -> dict[str, Any]:
    """The ``mvrank-validate/2`` report of one or more targets run on one corpus: always one object."""
    corpus = reports[0].corpus if reports else []
    return {"format": REPORT_FORMAT, "schema": SCHEMA, "generator": f"mvrank {__version__}",
            "corpus": [{"family": d["family"], "version": d["version"], "seed": d["seed"],
                        "numberOfTests": d["numberOfTests"]} for d in corpus],
            "failed": any(r.failed for r in reports),
            "targets": [r.to_json() for r in reports]}


def dumps(reports: list[Report]) -> str:
    """The text of `document` (strict JSON: no NaN or Infinity)."""
    return json.dumps(document(reports), indent=1, ensure_ascii=False, allow_nan=False) + "\n"


def vectors_of(docs: Iterable[dict[str, Any]], families: Iterable[str] | None = None
               ) -> Iterator[tuple[str, str, dict[str, Any]]]:
    """(family, task, vector) for every vector of the chosen families."""
    chosen = set(families) if families else set(FAMILIES)
    for d in docs:
        if d["family"] not in chosen:
            continue
        for group in d["testGroups"]:
            for v in group["tests"]:
                yield d["family"], group["task"], v


def validate(target: Target, docs: list[dict[str, Any]], families: Iterable[str] | None = None,
             progress: bool | None = None) -> Report:
    """Run `target` on every vector of `docs` (the chosen families) and judge each answer. A progress bar is drawn
    on standard error when it is a terminal (`mvrank.output.progress_bar`), never with ``progress=False``."""
    from mvrank.output import progress_bar

    chosen = set(families) if families else None
    todo = list(vectors_of(docs, chosen))
    cache: dict[str, Any] = {}
    rows = [run_vector(target, f, t, v, cache)
            for f, t, v in progress_bar(todo, total=len(todo), desc=f"validate {target.name}", unit="vector",
                                        quiet=progress is False, delay=1.0)]
    return Report(target, [d for d in docs if chosen is None or d["family"] in chosen], rows)


def _cell(c: dict[str, Any] | None) -> str:
    if c is None or c["passed"] + c["failed"] + c["declined_as_declared"] == 0:
        return "n/a"
    text = f"{c['passed']} pass" + (f", **{c['failed']} fail**" if c["failed"] else "")
    extra = [f"{c['declined_as_declared']} declined as declared"] if c["declined_as_declared"] else []
    extra += [f"{c['not_applicable']} n/a"] if c["not_applicable"] else []
    return text + (f" ({', '.join(extra)})" if extra else "")


def markdown(reports: list[Report]) -> str:
    """One Markdown table: a row per family, task and flag, a column per target (passed / **failed** / declined
    as declared / n/a)."""
    keys: list[tuple[str, str, str]] = []
    cells: dict[tuple[str, str, str, int], dict[str, Any]] = {}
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
        row = [_cell(cells.get((*k, i))) for i in range(len(reports))]
        lines.append(f"| {k[0]} | `{k[1]}` | {k[2]} | " + " | ".join(row) + " |")
    totals = []
    for rep in reports:
        t = rep.totals
        totals.append(f"{t['passed']} pass, {t['failed']} fail, "
                      + (f"{t['declined-as-declared']} declined as declared, " if t["declined-as-declared"] else "")
                      + f"{t['not-applicable']} n/a")
    lines.append("| **all** | | | " + " | ".join(totals) + " |")
    return "\n".join(lines)
