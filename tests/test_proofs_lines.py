"""The line statements of `mvrank.proofs` (Lemma 2, Comment 2, Corollary 3, Comment 3, Corollaries 4 and 6).

Every claim is checked at the quick size: its proof steps hold (Uses steps are resolved by the runner and
skipped here), its refuting steps refute exactly when the claim is false as stated. Each statement also builds
deliberately false variants through its factories (a bound lowered by one, a hypothesis dropped, a sign flipped,
a scale dropped): their proofs must fail and their searches must find a counterexample.
"""

from __future__ import annotations

import pytest
from expected_statuses import IDEAL_CLAIMS, skip_without_singular

from mvrank.proofs import comment_2, comment_3, corollary_3, corollary_4, corollary_6, lemma_1, lemma_2
from mvrank.proofs.claims import Claim, Size
from mvrank.proofs.kernel import Outcome, Step

QUICK = Size(quick=True)
MODULES = [lemma_2, comment_2, corollary_3, comment_3, corollary_4, corollary_6]
CLAIMS = {c.id: c for mod in MODULES for c in mod.STATEMENT.claims}
FALSE_AS_STATED = {"comment-2/distance"}
OPEN: set[str] = set()  # corollary-3/only-constraints is decided by Gröbner bases now
KNOWN = set(CLAIMS) | {c.id for c in lemma_1.STATEMENT.claims}


def run(steps: list[Step]) -> list[tuple[Step, Outcome]]:
    return [(s, s.check()) for s in steps if s.kind != "uses"]


def uses(claim: Claim, size: Size = QUICK) -> list[str]:
    return [s.claim for s in (claim.proof(size) if claim.proof else []) if s.kind == "uses"]


@pytest.mark.parametrize("cid", sorted(CLAIMS))
def test_claim_checks_as_expected(cid: str) -> None:
    claim = CLAIMS[cid]
    proof = run(claim.proof(QUICK)) if claim.proof else []
    refute = run(claim.refute(QUICK)) if claim.refute else []
    skip_without_singular([s for part in (claim.proof, claim.refute, claim.evidence) if part for s in part(QUICK)])
    evidence = run(claim.evidence(QUICK)) if claim.evidence else []
    for step, out in proof:
        assert out.ok, f"{cid}: {step.text}: {out.detail}"
    for step, out in refute + evidence:
        assert out.ok, f"{cid}: {step.text}: {out.detail}"
    refuted = any(out.refutes for _, out in refute + evidence)
    assert refuted == (cid in FALSE_AS_STATED), cid
    if cid in FALSE_AS_STATED:
        assert not proof, "a false claim carries no proof (it would be an inconsistency)"
    if cid in OPEN:
        assert claim.open_reason and "ideal" in claim.open_reason and not proof
    elif cid in IDEAL_CLAIMS:
        assert evidence and all(step.kind == "ideal" for step, _ in evidence + proof)
    else:
        assert proof or refute
    for target in uses(claim):
        assert target in KNOWN, f"{cid} uses unknown claim {target}"


def test_statement_ids_and_fields() -> None:
    ids = [m.STATEMENT.id for m in MODULES]
    assert ids == ["lemma-2", "comment-2", "corollary-3", "comment-3", "corollary-4", "corollary-6"]
    for claim in CLAIMS.values():
        assert claim.claim and claim.quote and claim.reading and claim.hypotheses
        assert "\n" not in claim.claim


def test_certificates_can_fail() -> None:
    """Every Product/Kernel/Inverse target is written independently: the reduction at l_1 = 0 fails."""
    outs = [s.check() for s in lemma_2.reduction_steps(3, l1_zero=True)]
    assert not outs[0].ok and not outs[2].ok  # D_l G = diag(0, 0, 0, 1); the pivot l_1ᵀl_1 vanishes


def _false_variant(claim: Claim) -> None:
    proof = run(claim.proof(QUICK))
    assert not all(out.ok for _, out in proof), f"{claim.id}: the false variant's proof checks"
    refute = run(claim.refute(QUICK))
    assert any(out.refutes for _, out in refute), f"{claim.id}: no counterexample to the false variant"


@pytest.mark.parametrize("variant", [
    lambda: lemma_2.upper_bound(bound=0),  # bound lowered by one
    lambda: lemma_2.rank_identity(allow_zero=True),  # hypothesis l_1 ≠ 0 dropped
    lambda: comment_2.direction(with_scale=False),  # v = V exactly: the scale σW dropped
    lambda: corollary_3.trilinear_forms(sign=-1),  # (26) with its sign flipped
    lambda: corollary_3.no_two_view(views=3),  # "no constraint" for three views
    lambda: comment_3.rotation_only("line-trilinear"),  # (26) does involve T
    lambda: corollary_4.rank_one_unique(n_rank=1),  # rank N_l lowered by one
    lambda: corollary_6.points_to_line(bound=0),  # bound lowered by one
    lambda: corollary_6.lines_to_point(bound=0),  # bound lowered by one
], ids=["lemma-2/bound-0", "lemma-2/l1-zero", "comment-2/no-scale", "corollary-3/sign", "corollary-3/three-views",
        "comment-3/trilinear", "corollary-4/rank-1", "corollary-6/points-bound-0", "corollary-6/lines-bound-0"])
def test_false_variants_fail_and_are_refuted(variant) -> None:
    _false_variant(variant())


@pytest.mark.parametrize("variant", [
    lambda: corollary_3.three_view(at_most=2),
    lambda: corollary_3.trilinear_not_sufficient(through_o1=False),
    lambda: comment_3.contained(parallel=False),
    lambda: comment_2.distance_scale(normalised=False),
], ids=["three-view-2", "not-sufficient-generic", "contained-generic", "distance-unnormalised"])
def test_false_certificates_fail(variant) -> None:
    claim = variant()
    assert not all(out.ok for _, out in run(claim.proof(QUICK)))


def test_distance_witnesses() -> None:
    """1/‖v‖² = d²/‖l_1‖²: 1 vs 5 at l_1 = (2, −1, 0); equal (4 = 4) at the unit coimage (3/5, 4/5, 0)."""
    claim = CLAIMS["comment-2/distance"]
    (step, out), = run(claim.refute(QUICK))
    assert out.refutes and "1/‖v‖² = 1 and d(o_1, L)² = 5" in step.text
    (step, out), = run(claim.evidence(QUICK))
    assert out.ok and not out.refutes and "1/‖v‖² = 4 and d(o_1, L)² = 4" in step.text


def test_kernel_of_m_l_is_the_papers_line() -> None:
    """The direct certificate of Lemma 2 at a larger m than the quick size (one view more)."""
    for step in lemma_2.kernel_steps(4):
        assert step.check().ok
