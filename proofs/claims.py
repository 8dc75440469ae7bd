"""Statements and claims: what the paper says, the reading the toolkit checks, and the checks that decide it.

A `Statement` is one numbered statement of the paper (its id from DESIGN.md: ``lemma-1``, ``corollary-3``,
``section-5.2``…); it splits into `Claim`\\ s, one per thing it says (``corollary-1/generators``). A claim
carries the paper's words (`quote`), the precise `reading`, its `hypotheses` (field, invertible R_i, nonzero
images, generic or all configurations) and three lists of checks, built lazily for a `Size`:

- `proof`: certificate steps (`mvrank.proofs.kernel`); if every one checks, the claim has the status `sense`
  (``proved``, or a weaker sense such as ``holds-set-theoretically`` when the certificate proves only that);
- `refute`: witnesses and searches that would refute it (a `Witness` with ``refutes=True``, a `Search`);
- `evidence`: numeric sweeps over the generators, or the measurements of a re-run experiment (`Experiment`).

`mvrank.proofs.verify.decide` turns the outcomes into a status (see `STATUSES`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from mvrank.proofs.kernel import Step

STATUSES = {
    "proved": "a symbolic certificate under the stated hypotheses, every step checked",
    "verified": "exact checks on generated scenes (adversarial ones included) found no counterexample; no certificate",
    "holds-generically": "true for generic configurations (certificate), false on a stated special set (witness)",
    "holds-set-theoretically": "the zero sets agree (certificate); the ideal-theoretic reading is not decided here",
    "holds-after-saturation": "true after removing a stated locus (a membership certificate with a multiplier)",
    "false-as-stated": "a counterexample in exact numbers satisfies the hypotheses and violates the claim",
    "reproduced": "the paper's experiment, re-run (seeded, at the stated size), measures what the text says",
    "not-reproduced": "the paper's experiment, re-run (seeded, at the stated size), does not measure what the text "
                      "says; the numbers are given",
    "open": "not decided by the toolkit; the reason is given",
}


@dataclass(frozen=True)
class Size:
    """How far the checks go: symbolic m bounds per matrix family, sweep sizes and search trials."""

    quick: bool = False
    seed: int = 0

    def views(self, family: str) -> int:
        """The largest m for symbolic certificates: M_p and M_l up to 8, mixed and planar forms up to 5 (full; the
        issue's floor is 6 and 4); 3 for every family with ``--quick``."""
        if self.quick:
            return 3
        return {"points": 8, "lines": 8}.get(family, 5)

    @property
    def scenes(self) -> int:
        return 60 if self.quick else 4000

    @property
    def trials(self) -> int:
        return 8 if self.quick else 200

    @property
    def experiment_trials(self) -> int:
        """Trials per noise level of the paper's simulation (`mvrank reproduce section-7` runs 1000)."""
        return 6 if self.quick else 30


Builder = Callable[[Size], list[Step]]


@dataclass(frozen=True)
class Claim:
    id: str
    claim: str  # one line, for the table
    quote: str  # the paper's words
    reading: str  # the precise mathematical statement the checks decide
    hypotheses: tuple[str, ...]
    sense: str = "proved"  # the status a fully checked `proof` establishes
    proof: Builder | None = None
    refute: Builder | None = None
    evidence: Builder | None = None
    open_reason: str | None = None
    note: str = ""  # what a reader should know about the status (where the text is imprecise)

    def __post_init__(self) -> None:
        if self.sense not in STATUSES or self.sense in ("false-as-stated", "open", "verified", "reproduced",
                                                          "not-reproduced"):
            raise ValueError(f"{self.id}: a proof establishes proved or a weaker sense, not {self.sense!r}")
        if self.proof is None and self.refute is None and self.evidence is None and self.open_reason is None:
            raise ValueError(f"{self.id}: a claim needs checks or a reason why it is open")


@dataclass(frozen=True)
class Statement:
    id: str  # DESIGN.md's id
    title: str
    quote: str  # the statement as the paper gives it (abridged where long)
    claims: tuple[Claim, ...]
    where: str = ""  # section / equation

    def __post_init__(self) -> None:
        for c in self.claims:
            if not c.id.startswith(self.id + "/"):
                raise ValueError(f"claim {c.id} does not extend statement id {self.id}")
