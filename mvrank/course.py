"""What the notebooks (`notebooks/`, course material) call: live statuses, the statement's text, formulas.

`verdicts(ID)` runs ``mvrank verify --only ID`` in the notebook (`mvrank.proofs.verify.run`, same seed, same
sizes as the command) and shows each claim's status, meaning, evidence and reason; every proof step listed was
checked in this run. Nothing is typed by hand: a notebook's statuses are the registry's, and the test suite
compares the status record each display carries (`STATUS_MIME`) with ``mvrank verify --only ID --json``.
`unregistered(ID)` shows the same record for an id of DESIGN.md that ``mvrank verify`` does not check yet.

`quote(ID)` is the statement as the registry quotes it; `formula` shows LaTeX (a string or sympy objects).

Files come from the package, never from the notebook's folder: `examples_dir()` is the checkout's ``examples/``
found from where `mvrank` is installed, and `in_folder(DIR)` runs a command there (so that its output names
``points-4view.json``, the same on every machine); a notebook copied anywhere, or opened from another folder,
runs the same.
"""

from __future__ import annotations

import contextlib
import html
import os
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mvrank.errors import MvrankError
from mvrank.proofs import registry
from mvrank.proofs.claims import STATUSES
from mvrank.proofs.verify import ClaimResult, StepRecord, run, summary

#: The MIME type of the status record a `Verdicts` display carries (read back by the tests).
STATUS_MIME = "application/vnd.mvrank.status+json"


@dataclass
class Verdicts:
    """The statuses of one statement's claims, decided by `mvrank.proofs.verify` in this session."""

    statement_id: str
    results: list[ClaimResult]
    seed: int

    def status(self, claim_id: str) -> str:
        """The status of a claim (``lemma-1/upper-bound`` or just ``upper-bound``)."""
        return self.result(claim_id).status

    def result(self, claim_id: str) -> ClaimResult:
        full = claim_id if "/" in claim_id else f"{self.statement_id}/{claim_id}"
        for r in self.results:
            if r.claim.id == full:
                return r
        raise KeyError(f"{full} is not a claim of {self.statement_id}: "
                       f"{', '.join(r.claim.id for r in self.results)}")

    def steps(self, claim_id: str, part: str | None = None) -> list[StepRecord]:
        """The step records of a claim (all parts, or ``proof`` / ``refute`` / ``evidence``), as checked."""
        r = self.result(claim_id)
        return [s for s in r.steps if part is None or s.part == part]

    def record(self) -> dict[str, Any]:
        return {"id": self.statement_id, "registered": True, "seed": self.seed,
                "claims": {r.claim.id: {"status": r.status, "summary": summary(r)} for r in self.results}}

    def _repr_mimebundle_(self, include: Any = None, exclude: Any = None) -> dict[str, Any]:
        return {"text/plain": self.text(), "text/html": self.html(), STATUS_MIME: self.record()}

    def text(self) -> str:
        lines = [f"mvrank verify --only {self.statement_id} (seed {self.seed})"]
        lines += [f"  {r.claim.id}: {r.status} — {summary(r)}" for r in self.results]
        return "\n".join(lines)

    def html(self) -> str:
        e = html.escape
        rows = []
        for r in self.results:
            rows.append(f"<tr><td><code>{e(r.claim.id)}</code></td><td><b>{e(r.status)}</b></td>"
                        f"<td>{e(r.claim.claim)}</td><td>{e(summary(r))}</td></tr>")
        out = [f"<p><code>mvrank verify --only {e(self.statement_id)}</code>, seed {self.seed}, run in this "
               f"notebook:</p>",
               "<table><thead><tr><th>claim</th><th>status</th><th>what it says</th><th>evidence</th></tr></thead>",
               "<tbody>", *rows, "</tbody></table>", "<dl>"]
        for status in dict.fromkeys(r.status for r in self.results):
            out.append(f"<dt><b>{e(status)}</b></dt><dd>{e(STATUSES.get(status, 'a check failed to run'))}</dd>")
        out.append("</dl>")
        for r in self.results:
            out.append(f"<details><summary><code>{e(r.claim.id)}</code>: {e(r.status)} — {e(r.reason)}</summary>")
            out.append(f"<p><i>Reading checked.</i> {e(r.claim.reading)}</p>")
            if r.claim.note:
                out.append(f"<p><i>Note.</i> {e(r.claim.note)}</p>")
            out.append("<ul>")
            out += [f"<li>[{e(s.part)}, {e(s.kind)}, {s.mark}] {e(s.text)}: {e(s.error or s.detail)}</li>"
                    for s in r.steps]
            out.append("</ul></details>")
        return "\n".join(out)


def verdicts(statement_id: str, seed: int = 0) -> Verdicts:
    """Check every claim of a registered statement (``mvrank verify --only ID --seed S``, full size, one worker)."""
    return Verdicts(statement_id, run(only=[statement_id], seed=seed), seed)


@dataclass
class Unregistered:
    """An id of DESIGN.md that ``mvrank verify`` does not check (``--only`` rejects it): said so, with why."""

    statement_id: str
    why: str

    def record(self) -> dict[str, Any]:
        return {"id": self.statement_id, "registered": False, "why": self.why}

    def _repr_mimebundle_(self, include: Any = None, exclude: Any = None) -> dict[str, Any]:
        text = f"{self.statement_id}: not checked by mvrank verify — {self.why}"
        return {"text/plain": text, "text/html": f"<p><b>{html.escape(text)}</b></p>", STATUS_MIME: self.record()}


def unregistered(statement_id: str, why: str) -> Unregistered:
    """The status display of an id that is not in `mvrank.proofs.registry.IDS` (raises if it is)."""
    if statement_id in registry.IDS:
        raise ValueError(f"{statement_id} is checked by mvrank verify: show verdicts({statement_id!r})")
    return Unregistered(statement_id, why)


@dataclass
class Quote:
    text: str

    def _repr_mimebundle_(self, include: Any = None, exclude: Any = None) -> dict[str, Any]:
        return {"text/markdown": self.text, "text/plain": self.text}


def quote(statement_id: str) -> Quote:
    """The statement as `mvrank.proofs` quotes it (title, where, the paper's words) as a Markdown block quote."""
    st = registry.statement(statement_id)
    where = f" ({st.where})" if st.where else ""
    body = "\n".join("> " + line for line in st.quote.splitlines())
    return Quote(f"**{st.id}: {st.title}**{where}\n\n{body}")


def formula(*items: Any, sep: str = r",\quad ") -> Any:
    """LaTeX display of strings (taken as LaTeX) and sympy objects (through `sympy.latex`)."""
    import sympy
    from IPython.display import Math

    return Math(sep.join(i if isinstance(i, str) else sympy.latex(i) for i in items))


#: The checkout's example scenes: ``examples/`` beside the package folder (``mvrank/``) in a checkout.
EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


class ExamplesNotFound(MvrankError, FileNotFoundError):
    """The example scenes are not where the package expects them (an install without the checkout)."""


def examples_dir() -> Path:
    """The folder of the example scene files (`EXAMPLES`, located from this package, not from the current
    folder); raises `ExamplesNotFound` naming where it looked when it holds no scene file."""
    if not any(EXAMPLES.glob("*.json")):
        raise ExamplesNotFound(f"the example scenes are not in {EXAMPLES}: they ship with a checkout of mvrank, "
                               f"not with an installed wheel; clone the repository and pip install -e . there")
    return EXAMPLES


@contextlib.contextmanager
def in_folder(folder: str | os.PathLike[str]) -> Iterator[Path]:
    """Make `folder` the current folder for the ``with`` block (and back after it, even on error)."""
    before = Path.cwd()
    os.chdir(folder)
    try:
        yield Path(folder)
    finally:
        os.chdir(before)
