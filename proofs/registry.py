"""The statement registry: every numbered statement of the paper, by the ids of DESIGN.md, in the paper's order.

Each id has one module in `mvrank.proofs` named after it (``lemma-1`` → `mvrank.proofs.lemma_1`,
``section-5.2`` → `mvrank.proofs.section_5_2`) that defines ``STATEMENT`` (a `Statement` with its claims).
"""

from __future__ import annotations

import importlib

from mvrank.proofs.claims import Claim, Statement

#: The statement ids of DESIGN.md that ``mvrank verify`` covers, in the order the paper states them.
IDS: tuple[str, ...] = (
    "lemma-1", "comment-1", "corollary-1", "corollary-2",
    "lemma-2", "comment-2", "corollary-3", "comment-3", "corollary-4",
    "lemma-3", "lemma-4", "corollary-5", "corollary-6",
    "theorem-1", "corollary-7", "remark-1", "remark-2",
    "section-5.1", "section-5.2", "algorithm-1", "section-7",
)


def module_name(statement_id: str) -> str:
    return "mvrank.proofs." + statement_id.replace("-", "_").replace(".", "_")


def statement(statement_id: str) -> Statement:
    """The `Statement` of an id (raises `KeyError` for an id that is not in `IDS`)."""
    if statement_id not in IDS:
        raise KeyError(statement_id)
    st = importlib.import_module(module_name(statement_id)).STATEMENT
    if st.id != statement_id:
        raise ValueError(f"{module_name(statement_id)} defines {st.id}, expected {statement_id}")
    return st


def statements() -> list[Statement]:
    return [statement(i) for i in IDS]


def claims() -> list[tuple[Statement, Claim]]:
    return [(st, c) for st in statements() for c in st.claims]


def claim(claim_id: str) -> tuple[Statement, Claim]:
    """The statement and claim of a claim id (``lemma-1/rank-identity``); loads that statement's module only."""
    st = statement(claim_id.split("/", 1)[0])
    for c in st.claims:
        if c.id == claim_id:
            return st, c
    raise KeyError(claim_id)


def select(only: list[str] | None) -> list[tuple[Statement, Claim]]:
    """The claims of the statement or claim ids in `only` (all when None), in registry order; an unknown id raises
    `KeyError`. Only the statements named are loaded."""
    if not only:
        return claims()
    out: list[tuple[Statement, Claim]] = []
    for i in only:
        if "/" in i:
            pair = claim(i)
            if pair not in out:
                out.append(pair)
        else:
            out += [(st, c) for st, c in ((statement(i), c) for c in statement(i).claims) if (st, c) not in out]
    order = {sid: n for n, sid in enumerate(IDS)}
    return sorted(out, key=lambda p: (order[p[0].id], [c.id for c in p[0].claims].index(p[1].id)))
