"""The `IdealAnswer` steps of the ideal-level claims: questions of `mvrank.symbolic.questions` asked of Singular
for seeded exact generic cameras, m = 3 (``--quick``) or m = 3 and 4 (full).

They are exact Gröbner-basis computations, but for one camera set each, so they are evidence (`verified`, or a
counterexample at that camera set), not proofs for all generic cameras.
"""

from __future__ import annotations

from typing import Any

from mvrank.proofs.claims import Size
from mvrank.proofs.kernel import IdealAnswer, Step, verdict_is


def views(size: Size, low: int = 3) -> tuple[int, ...]:
    """m = 3 and 4 (full), the smallest of them the question allows (``--quick``)."""
    every = tuple(m for m in (3, 4) if m >= low)
    return every[:1] if size.quick else every


def asked(size: Size, question: str, role: str, accepted: tuple[str, ...], text: str, low: int = 3,
          refutes: bool = False) -> list[Step]:
    """One step per m: comparison `role` of `question` has a verdict starting with one of `accepted`."""
    return [IdealAnswer(f"{text} (m = {m})", question, m, verdict_is(role, *accepted), seed=size.seed,
                        refutes=refutes, role=role) for m in views(size, low)]


def fact(size: Size, question: str, key: str, expected: Any, text: str, low: int = 3) -> list[Step]:
    """One step per m: the answer's fact `key` (a path a/b) equals `expected`."""

    def accept(answer: Any) -> tuple[bool, str, dict[str, Any]]:
        value: Any = answer.facts
        for part in key.split("/"):
            value = value[part]
        return value == expected, f"{key} = {value}", {"facts": answer.facts}

    return [IdealAnswer(f"{text} (m = {m})", question, m, accept, seed=size.seed) for m in views(size, low)]
