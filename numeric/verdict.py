"""A verdict on M: its rank against Theorem 1's bounds, with the evidence (the `mvrank check` report).

- `holds`: rank = the upper bound (the generic value for corresponding features);
- `violated`: rank above the bound — the features do not correspond (Remark 2);
- `degenerate`: rank below the upper bound — one of the degenerate configurations of Section 5;
- `undecided`: the precision does not decide the rank (see `mvrank.numeric.rank`).

`rank_verdict(M, pattern, precision)` with precision ``"exact"`` (rationals, python-flint), an integer
number of digits (certified ball arithmetic on exact data; the tolerance model on mpmath numbers) or
``"float"`` (float64 and the tolerance model). Every verdict serialises with the keys of ``mvrank check``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import flint

from mvrank.linalg import Matrix
from mvrank.matrix import Pattern
from mvrank.numeric.rank import RankEvidence, exact_evidence, float_evidence, hp_evidence, mpmath_evidence
from mvrank.theorem import instance_equation, instance_name, reading, theorem_case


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


def _is_exact(M: Matrix) -> bool:
    return all(isinstance(e, flint.fmpq | flint.fmpz | int) for row in M for e in row)


def evidence_for(M: Matrix, precision: str | int = "exact", scale: float | None = None) -> RankEvidence:
    """The rank evidence at `precision` ("exact", "float" or a number of digits)."""
    if precision == "exact":
        if not _is_exact(M):
            raise ValueError("precision 'exact' needs rational entries")
        return exact_evidence(M)
    if precision == "float":
        return float_evidence(M, scale)
    if isinstance(precision, int) and not isinstance(precision, bool) and precision >= 5:
        return hp_evidence(M, precision) if _is_exact(M) else mpmath_evidence(M, precision, scale)
    raise ValueError(f"precision: expected 'exact', 'float' or digits ≥ 5, got {precision!r}")


def rank_verdict(M: Matrix, pattern: Pattern, precision: str | int = "exact", scale: float | None = None
                 ) -> Verdict:
    """Decide rank(M) at `precision` and judge it against Theorem 1 for `pattern` (eqs. 51/52)."""
    evidence = evidence_for(M, precision, scale)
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
        exact=evidence.exact,
        evidence=evidence,
        reading=("the precision does not decide the rank; see the evidence" if rank is None
                 else reading(pattern, rank)),
    )
