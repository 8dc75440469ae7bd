"""Group D proof modules: theorem-1, remark-1, remark-2, section-5.1 (quick sizes).

Every claim's checks behave as its expected status says (Uses steps are resolved by mvrank.proofs.verify and skipped
here), and deliberately false variants built through the factories fail their proofs and are refuted.
"""

from __future__ import annotations

import pytest
from expected_statuses import IDEAL_CLAIMS, expected

from mvrank.proofs import remark_1, remark_2, section_5_1, theorem_1, verify
from mvrank.proofs.claims import Claim, Size
from mvrank.proofs.kernel import Outcome, Step, Uses

ALL_EXPECTED = expected()

QUICK = Size(quick=True)
MODULES = (theorem_1, remark_1, remark_2, section_5_1)

EXPECTED = {cid: status for cid, status in ALL_EXPECTED.items()
            if cid.split("/")[0] in {m.STATEMENT.id for m in MODULES}}


def outcomes(steps: list[Step]) -> list[Outcome]:
    return [s.check() for s in steps if not isinstance(s, Uses)]


@pytest.fixture(scope="module")
def decided() -> dict[str, str]:
    """`mvrank verify`'s own decision for these statements (their Uses resolved by the runner)."""
    return {r.claim.id: r.status for r in verify.run([m.STATEMENT.id for m in MODULES], quick=True)}


def all_claims() -> list[Claim]:
    return [c for mod in MODULES for c in mod.STATEMENT.claims]


def test_every_claim_is_listed() -> None:
    assert sorted(c.id for c in all_claims()) == sorted(EXPECTED)


@pytest.mark.parametrize("claim", all_claims(), ids=lambda c: c.id)
def test_claim_status(claim: Claim, decided: dict[str, str]) -> None:
    assert decided[claim.id] == EXPECTED[claim.id]
    if claim.proof:
        for step, o in zip([s for s in claim.proof(QUICK) if not isinstance(s, Uses)],
                           outcomes(claim.proof(QUICK)), strict=True):
            assert o.ok, f"{claim.id}: {step.text}: {o.detail}"
    if EXPECTED[claim.id] == "open" and claim.id not in IDEAL_CLAIMS:
        assert claim.open_reason and claim.proof is None and claim.refute is None and claim.evidence is None


def _fails_and_refuted(claim: Claim) -> None:
    proof = outcomes(claim.proof(QUICK)) if claim.proof else []
    assert claim.proof is None or not all(o.ok for o in proof), f"{claim.id}: the false variant's proof checks"
    assert any(o.refutes for o in outcomes(claim.refute(QUICK))), f"{claim.id}: the false variant is not refuted"


@pytest.mark.parametrize("claim", [
    theorem_1.case_51_upper(bound=1),
    theorem_1.case_52_upper(bound=0),
    remark_1.same_bounds(drop=1),
    remark_1.projective(singular=True),
    remark_2.occlusion(drop=1),
    section_5_1.generic(expected=0),
], ids=lambda c: c.claim)
def test_false_variants(claim: Claim) -> None:
    _fails_and_refuted(claim)


def test_false_variants_without_search() -> None:
    # a sign flipped in the frame factor, a bound lowered, a mismatch claimed where no constraint exists
    for claim in (remark_1.projective(sign=-1), remark_2.lines_for_point(bound_drop=1),
                  remark_2.mismatch({"M_l": 2}), remark_2.mismatch({"M_lp": 2})):
        assert not all(o.ok for o in outcomes(claim.proof(QUICK))), claim.id


def test_case_51_lower_variant_refuted_by_degenerate_scenes() -> None:
    claim = theorem_1.case_51_lower(lower=2)
    assert any(o.refutes for o in outcomes(claim.refute(QUICK)))


def test_unique_line_true_for_three_views_and_one_line() -> None:
    assert not section_5_1.unique_line_witness(3, 0).check().refutes
    one_line = section_5_1.unique_line_witness(4, 0, distinct=False).check()
    assert one_line.ok and not one_line.refutes
    assert section_5_1.unique_line_witness(4, 0).check().refutes


def test_kernel_certificate_fails_for_lines_of_other_lines_with_line_d1() -> None:
    # D_1 = l̂_1 and coimages of different lines through p: the three-vector kernel of case (52) does not apply
    c = theorem_1.config(3)
    assert not theorem_1.kernel_step(c, "l/l/l", 1).check().ok
    assert theorem_1.kernel_step(c, "l/l/l", 2).check().ok
    assert theorem_1.kernel_step(c, "l/L/L", 1).check().ok
