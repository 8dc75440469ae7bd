"""``mvrank verify``: run every claim's checks and decide its status, with the evidence.

    mvrank verify [--quick] [--only ID ...] [--json] [--report FILE.md] [--seed S] [--workers W]
                  [--export-certificates DIR]

A claim's checks (`mvrank.proofs.claims.Claim`: `proof`, `refute`, `evidence`) run in one work unit; units go
to a process pool (`--workers`) and come back in registry order, so the output does not depend on W. `Uses`
steps are resolved afterwards from the statuses of the claims they cite (dependencies outside `--only` are run
too). `decide` then gives the status:

1. a step that raised → ``error`` (the run exits 1: a check failed to run);
2. a confirmed counterexample (a refuting `Witness`, or a `Search`/`Sweep` that found one) → ``false-as-stated``,
   unless the proof also checks, which is an inconsistency → ``error`` (as is a checked proof beside a search,
   sweep or witness that does not hold), or a certificate step beside it in
   `refute`/`evidence` (a fact the counterexample rests on) does not check → ``open``;
3. every proof step checks (and every step it `Uses` has an admissible status) → the claim's `sense`
   (``proved`` or a weaker sense the certificate shows, such as ``holds-after-saturation``);
4. a proof that does not check, with no counterexample → ``open`` (the failing step is the reason);
5. no proof, and only `Experiment` checks (a re-run of the paper's simulation) → ``reproduced`` when every one
   measures what the text says, else ``not-reproduced`` (with the numbers);
6. no proof, and searches or sweeps that ran without a counterexample → ``verified``;
7. otherwise ``open`` with the claim's `open_reason`.

The JSON (`FORMAT`, described by the JSON Schema ``verify.schema.json`` beside this module) holds no timings, so
the same seed gives byte-identical JSON for any number of workers; the table and the Markdown report add the
seconds each claim took.
"""

from __future__ import annotations

import json
import multiprocessing
import os
import sys
import threading
import time
import traceback
from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from typing import Any

import flint

from mvrank import __version__
from mvrank.output import table as text_table
from mvrank.proofs import registry
from mvrank.proofs.claims import STATUSES, Claim, Size, Statement
from mvrank.proofs.kernel import Step, Uses

FORMAT = "mvrank-verify/1"
PAPER = "Ma, Huang, Vidal, Košecká, Sastry, Rank Conditions on the Multiple-View Matrix, IJCV 2004"
PARTS = ("proof", "refute", "evidence")


@dataclass
class StepRecord:
    part: str
    kind: str
    text: str
    certificate: bool
    ok: bool | None = None
    refutes: bool = False
    detail: str = ""
    data: dict[str, Any] = field(default_factory=dict)
    error: str | None = None
    uses: str | None = None
    uses_statuses: tuple[str, ...] = ()
    seconds: float = 0.0

    @property
    def mark(self) -> str:
        """How the step came out, in one word: error, refutes, ok or fails."""
        if self.error:
            return "error"
        if self.refutes:
            return "refutes"
        return "ok" if self.ok else "fails"

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"part": self.part, "kind": self.kind, "text": self.text, "ok": self.ok,
                               "detail": self.detail}
        if self.refutes:
            out["refutes"] = True
        if self.uses:
            out["uses"] = self.uses
        if self.error:
            out["error"] = self.error
        if self.data:
            out["data"] = self.data
        return out


@dataclass
class ClaimResult:
    statement: Statement
    claim: Claim
    steps: list[StepRecord]
    seconds: float
    status: str = ""
    reason: str = ""

    def by_part(self, part: str) -> list[StepRecord]:
        return [s for s in self.steps if s.part == part]


def build_steps(claim: Claim, size: Size) -> list[tuple[str, Step]]:
    out = []
    for part in PARTS:
        builder = getattr(claim, part)
        if builder is not None:
            out += [(part, s) for s in builder(size)]
    return out


def check_claim(claim_id: str, quick: bool, seed: int) -> tuple[list[StepRecord], float]:
    """Build and check every step of one registered claim (the unit of work sent to a worker)."""
    _, claim = registry.claim(claim_id)
    return check(claim, Size(quick, seed))


def check(claim: Claim, size: Size) -> tuple[list[StepRecord], float]:
    """Build and check every step of a claim (registered or not: the tests' false variants go through here)."""
    start = time.perf_counter()
    records: list[StepRecord] = []
    try:
        steps = build_steps(claim, size)
    except Exception as exc:  # a builder that fails is a check that failed to run
        failed = StepRecord("proof", "build", "building the steps", True, error=_error(exc))
        return [failed], time.perf_counter() - start
    for part, step in steps:
        rec = StepRecord(part, step.kind, step.text, step.certificate)
        t = time.perf_counter()
        if isinstance(step, Uses):
            rec.uses, rec.uses_statuses = step.claim, step.statuses
        else:
            try:
                outcome = step.check()
                rec.ok, rec.refutes, rec.detail = outcome.ok, outcome.refutes, outcome.detail
                rec.data = plain(outcome.data)
            except Exception as exc:
                rec.error = _error(exc)
        rec.seconds = time.perf_counter() - t
        records.append(rec)
    return records, time.perf_counter() - start


def plain(value: Any) -> Any:
    """Step data as JSON values: python-flint integers become ints, rationals and other numbers strings."""
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, (str, bool, int, float)) or value is None:
        return value
    if isinstance(value, flint.fmpz):
        return int(value)
    return str(value)


def _error(exc: BaseException) -> str:
    last = traceback.extract_tb(exc.__traceback__)[-1] if exc.__traceback__ else None
    where = f" ({os.path.basename(last.filename)}:{last.lineno})" if last else ""
    return f"{type(exc).__name__}: {exc}{where}"


def decide(result: ClaimResult, statuses: dict[str, str]) -> tuple[str, str]:
    """The status of a claim from its step records and the statuses of the claims it uses (see the module doc)."""
    claim, steps = result.claim, result.steps
    errors = [s for s in steps if s.error]
    if errors:
        return "error", f"{errors[0].kind} step failed to run: {errors[0].error}"
    for s in steps:  # resolve Uses
        if s.uses is not None:
            got = statuses.get(s.uses)
            s.ok = got in s.uses_statuses
            s.detail = f"{s.uses}: {got}" + ("" if s.ok else f" (needs {' or '.join(s.uses_statuses)})")
    refuting = [s for s in steps if s.refutes]
    proof = result.by_part("proof")
    failed = [s for s in proof if not s.ok]
    proof_ok = bool(proof) and not failed and all(s.certificate for s in proof if s.uses is None)
    if refuting and proof_ok:
        return "error", f"inconsistent: the proof checks but {refuting[0].kind} step '{refuting[0].text}' refutes it"
    broken = [s for s in result.by_part("refute") + result.by_part("evidence") if not s.ok and not s.refutes]
    if proof_ok and broken:
        return "error", (f"inconsistent: the proof checks but the {broken[0].kind} step '{broken[0].text}' beside it "
                         f"did not: {broken[0].detail}")
    support = [s for s in result.by_part("refute") + result.by_part("evidence")
               if s.certificate and s.uses is None and not s.refutes and not s.ok]
    if refuting and support:
        return "open", (f"a counterexample was found, but the fact it rests on, '{support[0].text}', did not check: "
                        f"{support[0].detail}")
    if refuting:
        return "false-as-stated", f"counterexample: {refuting[0].text}: {refuting[0].detail}"
    if proof_ok:
        return claim.sense, f"{len(proof)} proof step(s) checked"
    if proof:
        bad = failed[0] if failed else next(s for s in proof if not s.certificate)
        why = "did not check" if failed else "is numeric evidence, not a certificate"
        return "open", f"proof step '{bad.text}' {why}: {bad.detail}; no counterexample found"
    checks = result.by_part("refute") + result.by_part("evidence")
    experiments = [s for s in checks if s.kind == "experiment"]
    if experiments and len(experiments) == len(checks):
        bad_runs = [s for s in experiments if not s.ok]
        if not bad_runs:
            return "reproduced", "; ".join(s.detail for s in experiments)
        return "not-reproduced", f"{bad_runs[0].text}: {bad_runs[0].detail}"
    if checks and all(s.ok for s in checks):
        return "verified", f"{len(checks)} check(s), no counterexample"
    if claim.open_reason:
        return "open", claim.open_reason
    bad = next(s for s in checks if not s.ok)
    return "open", f"check '{bad.text}' did not hold: {bad.detail}"


def _resolve(results: list[ClaimResult]) -> None:
    """Decide every claim, dependencies first (`Uses`); a cycle is an error."""
    statuses: dict[str, str] = {}
    pending = {r.claim.id: r for r in results}
    while pending:
        ready = [r for r in pending.values()
                 if all(s.uses in statuses or s.uses not in pending for s in r.steps if s.uses)]
        if not ready:
            for r in pending.values():
                r.status, r.reason = "error", "circular Uses between claims: " + ", ".join(sorted(pending))
            return
        for r in ready:
            r.status, r.reason = decide(r, statuses)
            statuses[r.claim.id] = r.status
            del pending[r.claim.id]


def _context() -> Any:
    if sys.platform.startswith("linux") and threading.active_count() == 1:
        return multiprocessing.get_context("fork")
    return multiprocessing.get_context("spawn")


def run(only: list[str] | None = None, quick: bool = False, seed: int = 0, workers: int = 1,
        progress: Callable[[Iterable[Any], int], Iterable[Any]] | None = None) -> list[ClaimResult]:
    """Check the selected claims (and the claims they use) and decide their statuses."""
    selected = registry.select(only)
    todo = [c.id for _, c in selected]
    done: dict[str, ClaimResult] = {}
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=_context()) if workers > 1 else None
    try:
        while todo:
            if pool is None:
                outcomes: Iterable[Any] = (check_claim(i, quick, seed) for i in todo)
            else:
                outcomes = pool.map(check_claim, todo, [quick] * len(todo), [seed] * len(todo))
            if progress is not None:
                outcomes = progress(outcomes, len(todo))
            for cid, (steps, seconds) in zip(todo, outcomes, strict=True):
                st, c = registry.claim(cid)
                done[cid] = ClaimResult(st, c, steps, seconds)
            missing = sorted({s.uses for r in done.values() for s in r.steps if s.uses and s.uses not in done})
            for m in missing:
                try:
                    registry.claim(m)
                except KeyError:
                    raise KeyError(f"a Uses step cites the unknown claim {m}") from None
            todo = missing
    finally:
        if pool is not None:
            pool.shutdown()
    _resolve(list(done.values()))
    return [done[c.id] for _, c in selected]


# --- output ---------------------------------------------------------------------------------------------------


def summary(r: ClaimResult) -> str:
    """One line of evidence for the table."""
    parts = []
    proof = [s for s in r.by_part("proof") if s.uses is None]
    if proof:
        parts.append(f"{sum(bool(s.ok) for s in proof)}/{len(proof)} certificate steps")
    uses = [s.uses for s in r.steps if s.uses]
    if uses:
        parts.append("uses " + ", ".join(dict.fromkeys(u for u in uses if u)))
    for s in r.by_part("refute") + r.by_part("evidence"):
        if s.kind == "sweep":
            parts.append(f"sweep {s.data.get('scenes', '?')} scenes: "
                         f"{s.data.get('counterexamples', '?')} counterexamples")
        elif s.kind == "search":
            parts.append("search: counterexample" if s.refutes else f"search {s.data.get('trials', '?')}: none")
        elif s.kind == "witness":
            parts.append("counterexample" if s.refutes else "witness")
        elif s.kind == "experiment":
            parts.append(str(s.data.get("summary", "experiment")))
        elif _not_computed(s):
            continue  # counted below
        else:
            parts.append(s.kind)
    lost = sum(map(_not_computed, r.steps))
    if lost:
        parts.append(f"{lost} ideal{'s' if lost > 1 else ''} not computed: Singular not found")
    if r.status in ("open", "error") and not parts:
        parts.append(r.reason)
    counted = {p: parts.count(p) for p in parts}  # "witness; witness; witness" → "3 witnesses"
    return "; ".join(p if n == 1 else f"{n} {p}es" if p.endswith("s") else f"{n} {p}s" for p, n in counted.items())


def to_json(results: list[ClaimResult], quick: bool, seed: int, only: list[str] | None) -> dict[str, Any]:
    counts = {s: 0 for s in (*STATUSES, "error")}
    statements: dict[str, dict[str, Any]] = {}
    for r in results:
        counts[r.status] += 1
        st = r.statement
        entry = statements.setdefault(st.id, {"id": st.id, "title": st.title, "where": st.where, "quote": st.quote,
                                              "claims": []})
        c = r.claim
        witness = next((s.data for s in r.steps if s.refutes), None)
        entry["claims"].append({
            "id": c.id, "claim": c.claim, "quote": c.quote, "reading": c.reading, "hypotheses": list(c.hypotheses),
            "status": r.status, "meaning": STATUSES.get(r.status, "a check failed to run"), "reason": r.reason,
            "note": c.note, "summary": summary(r), "counterexample": witness,
            "steps": [s.to_json() for s in r.steps]})
    return {"format": FORMAT, "mvrank": __version__, "paper": PAPER, "quick": quick, "seed": seed,
            "only": only or [], "statuses": STATUSES, "counts": {k: v for k, v in counts.items() if v},
            "claims": len(results), "statements": list(statements.values())}


def render_json(obj: dict[str, Any]) -> str:
    return json.dumps(obj, indent=1, ensure_ascii=False, sort_keys=False) + "\n"


def table(results: list[ClaimResult], width: int = 44) -> str:
    head = ("claim", "status", "evidence", "s")
    rows = [(r.claim.id, r.status, _clip(summary(r), width + 30), f"{r.seconds:.2f}") for r in results]
    lines = [text_table(head, rows, right={3})]  # columns never run together, whatever a value's length
    counts: dict[str, int] = {}
    for r in results:
        counts[r.status] = counts.get(r.status, 0) + 1
    lines.append("")
    lines.append(f"{len(results)} claims: " + ", ".join(f"{n} {s}" for s, n in counts.items()))
    missing = without_singular(results)
    if missing:
        lines.append(singular_note(missing))
    return "\n".join(lines)


def _not_computed(step: Any) -> bool:
    """An ideal step that did not run because Singular was not found (`kernel.IdealAnswer`: never guessed)."""
    return step.kind == "ideal" and bool((step.data or {}).get("not_computed"))


def without_singular(results: list[ClaimResult]) -> list[str]:
    """The claims left open because their ideal steps could not run: Singular was not found."""
    return [r.claim.id for r in results if r.status == "open" and any(map(_not_computed, r.steps))]


def singular_note(claims: list[str]) -> str:
    """The summary line of a run without Singular: which claims stay open because of it, and how to install it."""
    from mvrank.symbolic.singular import find_singular

    _, why = find_singular()
    return (f"{len(claims)} claim(s) open only because Singular was not found ({', '.join(claims)}). {why}; "
            "then run mvrank verify again.")


def _clip(text: str, n: int) -> str:
    return text if len(text) <= n else text[: n - 1] + "…"


def report(results: list[ClaimResult], quick: bool, seed: int) -> str:
    """A Markdown page: per statement its quote, per claim the status, reading, hypotheses, evidence, witness."""
    out = [f"# mvrank verify — {PAPER}", "",
           f"mvrank {__version__}, {'quick' if quick else 'full'} run, seed {seed}. Statuses: "
           + "; ".join(f"**{k}**: {v}" for k, v in STATUSES.items()) + ".", ""]
    current = None
    for r in results:
        st, c = r.statement, r.claim
        if st.id != current:
            current = st.id
            out += [f"## {st.id}: {st.title}" + (f" ({st.where})" if st.where else ""), "", f"> {st.quote}", ""]
        out += [f"### `{c.id}` — {r.status}", "", f"**Claim.** {c.claim}", "", f"**The paper.** “{c.quote}”", "",
                f"**Reading checked.** {c.reading}", "",
                "**Hypotheses.** " + "; ".join(c.hypotheses) + ".", "",
                f"**Status.** {r.status} — {STATUSES.get(r.status, 'a check failed to run')}. {r.reason} "
                f"({r.seconds:.2f} s)", ""]
        if c.note:
            out += [f"**Note.** {c.note}", ""]
        out.append("**Evidence.**")
        out.append("")
        for s in r.steps:
            out.append(f"- [{s.part}, {s.kind}, {s.mark}] {s.text}: {s.error or s.detail}")
        witness = next((s.data for s in r.steps if s.refutes), None)
        if witness:
            out += ["", "**Counterexample.**", "", "```json", json.dumps(witness, indent=1, ensure_ascii=False)[:4000],
                    "```"]
        out.append("")
    return "\n".join(out)
