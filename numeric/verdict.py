"""A verdict on M: its rank against Theorem 1's bounds, with the evidence (the `mvrank check` report).

- `holds`: rank = the upper bound (the generic value for corresponding features);
- `violated`: rank above the bound — the features do not correspond (Remark 2);
- `degenerate`: rank below the upper bound — one of the degenerate configurations of Section 5;
- `undecided`: an inexact rank the precision cannot decide (see `mvrank.numeric.rank`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from mvrank.linalg import Matrix
from mvrank.matrix import Pattern
from mvrank.numeric.rank import RankEvidence, exact_evidence, float_rank, mpmath_rank
from mvrank.theorem import instance_equation, instance_name, reading, theorem_case

VERDICTS = ("holds", "violated", "degenerate", "undecided")


@dataclass(frozen=True)
class Verdict:
    instance: str
    equation: str
    case: str
    shape: tuple[int, int]
    rank: int | None
    bounds: tuple[int, int]
    verdict: str
    exact: bool
    evidence: RankEvidence
    reading: str

    def to_json(self) -> dict[str, Any]:
        """The stable object printed by ``mvrank check --json`` (keys documented in the README)."""
        return {
            "instance": self.instance,
            "equation": self.equation,
            "case": self.case,
            "shape": list(self.shape),
            "rank": self.rank,
            "bounds": list(self.bounds),
            "verdict": self.verdict,
            "exact": self.exact,
            "evidence": self.evidence.to_json(),
            "reading": self.reading,
        }


def classify(rank: int | None, upper: int) -> str:
    if rank is None:
        return "undecided"
    if rank > upper:
        return "violated"
    return "holds" if rank == upper else "degenerate"


def verdict_for(M: Matrix, pattern: Pattern, exact: bool, dps: int | None = None) -> Verdict:
    """Decide rank(M) exactly (rationals), at `dps` digits (mpmath), or in float64, and judge it."""
    if exact:
        evidence = exact_evidence(M)
    elif dps is not None:
        evidence = mpmath_rank(M, dps)
    else:
        evidence = float_rank(M)
    case = theorem_case(pattern)
    rank = evidence.rank
    return Verdict(
        instance=instance_name(pattern),
        equation=instance_equation(pattern),
        case=case.equation,
        shape=(len(M), len(M[0]) if M else pattern.shape()[1]),
        rank=rank,
        bounds=(case.lower, case.upper),
        verdict=classify(rank, case.upper),
        exact=exact,
        evidence=evidence,
        reading=("the precision does not decide the rank; see the singular values and thresholds"
                 if rank is None else reading(pattern, rank)),
    )
