"""The point statements of `mvrank.proofs` (Comment 1, Corollaries 1 and 2).

Every claim is checked at the quick size: its proof steps hold (Uses steps are resolved by the runner and
skipped here), its refuting steps refute exactly when the claim is false as stated. Each statement also builds
deliberately false variants through its factories (a bound lowered by one, a hypothesis dropped, a sign flipped,
a multiplier dropped): their proofs must fail and their searches or witnesses must find a counterexample.
"""

from __future__ import annotations

import pytest
from expected_statuses import IDEAL_CLAIMS, expected, skip_without_singular

from mvrank.linalg import cross
from mvrank.matrix import m_p
from mvrank.proofs import comment_1, corollary_1, corollary_2, lemma_1, verify
from mvrank.proofs.claims import Claim, Size
from mvrank.proofs.kernel import Outcome, Product, Step, column

EXPECTED = expected()

QUICK = Size(quick=True)
MODULES = [comment_1, corollary_1, corollary_2]
CLAIMS = {c.id: c for mod in MODULES for c in mod.STATEMENT.claims}
FALSE_AS_STATED = {"corollary-1/generators-as-written"}
OPEN: set[str] = set()  # corollary-1/generators is decided by Gröbner bases now (IDEAL_CLAIMS)
KNOWN = set(CLAIMS) | {c.id for c in lemma_1.STATEMENT.claims}
STATUSES = {cid: status for cid, status in EXPECTED.items() if cid.split("/")[0] in {m.STATEMENT.id for m in MODULES}}


def run(steps: list[Step]) -> list[tuple[Step, Outcome]]:
    return [(s, s.check()) for s in steps if s.kind != "uses"]


def uses(claim: Claim, size: Size = QUICK) -> list[str]:
    return [s.claim for s in (claim.proof(size) if claim.proof else []) if s.kind == "uses"]


@pytest.mark.parametrize("cid", sorted(CLAIMS))
def test_claim_checks_as_expected(cid: str) -> None:
    claim = CLAIMS[cid]
    skip_without_singular([s for part in (claim.proof, claim.refute, claim.evidence) if part for s in part(QUICK)])
    proof = run(claim.proof(QUICK)) if claim.proof else []
    refute = run(claim.refute(QUICK)) if claim.refute else []
    evidence = run(claim.evidence(QUICK)) if claim.evidence else []
    for step, out in proof + refute + evidence:
        assert out.ok, f"{cid}: {step.text}: {out.detail}"
    refuted = any(out.refutes for _, out in refute + evidence)
    assert refuted == (cid in FALSE_AS_STATED), cid
    if cid in FALSE_AS_STATED:
        assert not proof, "a false claim carries no proof (it would be an inconsistency)"
    if cid in OPEN:
        assert claim.open_reason and not (proof or refute or evidence)
    elif cid in IDEAL_CLAIMS:
        assert evidence and all(step.kind == "ideal" for step, _ in evidence) and not proof
    else:
        assert proof or refute
    for target in uses(claim):
        assert target in KNOWN, f"{cid} uses unknown claim {target}"


def test_statement_ids_and_fields() -> None:
    assert [m.STATEMENT.id for m in MODULES] == ["comment-1", "corollary-1", "corollary-2"]
    assert set(CLAIMS) == set(STATUSES)
    for claim in CLAIMS.values():
        assert claim.claim and claim.quote and claim.reading and claim.hypotheses
        assert "\n" not in claim.claim
        assert "u" not in "".join(n for s in (claim.proof(QUICK) if claim.proof else [])
                                  for n in getattr(getattr(s, "ring", None), "names", ()))


def test_statuses_through_the_runner() -> None:
    """`mvrank verify`'s decision for each claim (Uses resolved against lemma-1 and each other)."""
    results = verify.run(["comment-1", "corollary-1", "corollary-2"], quick=True)
    assert {r.claim.id: r.status for r in results} == STATUSES


def test_signs_worked_out() -> None:
    """a_i × b_i = −(18)_i·x_i and (19) equals the minors array exactly: the opposite signs fail."""
    ring, x, motions = lemma_1.free_images(3)
    a, b = corollary_1.row_group(m_p(x, motions), 2)
    e = corollary_1.bilinear(x[0], x[1], motions[0])
    assert Product("", column(cross(a, b)), None, column([-e * c for c in x[1]]), ring).check().ok
    assert not Product("", column(cross(a, b)), None, column([e * c for c in x[1]]), ring).check().ok
    M = m_p(x, motions)
    F = corollary_1.paper_trilinear(x[0], x[1], x[2], motions[0], motions[1])
    assert Product("", F, None, corollary_1.minors_array(M, 2, 3), ring).check().ok
    assert not Product("", F, None, corollary_1.minors_array(M, 3, 2), ring).check().ok


def test_certificates_can_fail() -> None:
    """The quadrilinear quotients use l_1ᵀx_1 = 0: with l_1 any line the membership fails."""
    ring, x, motions, S = corollary_1._quadrilinear_ring(1)
    assert not corollary_1.quadrilinear_step(ring, x, motions, (0, 1, 2, 0), 0, 1, S).check().ok
    ring, x, motions, S = corollary_1._quadrilinear_ring(None)
    assert corollary_1.quadrilinear_step(ring, x, motions, (0, 1, 2, 0), 0, None, S).check().ok


def _false_variant(claim: Claim) -> None:
    proof = run(claim.proof(QUICK))
    assert not all(out.ok for _, out in proof), f"{claim.id}: the false variant's proof checks"
    refute = run(claim.refute(QUICK))
    assert any(out.refutes for _, out in refute), f"{claim.id}: no counterexample to the false variant"


@pytest.mark.parametrize("variant", [
    lambda: corollary_1.two_and_three_view(max_images=2),  # bound lowered by one
    lambda: corollary_1.trilinear_implies_bilinear(exception=False),  # the exception (and the multiplier) dropped
    lambda: corollary_1.trilinear_form(sign=1),  # (19) with its sign flipped
    lambda: corollary_1.quadrilinear(off=1),  # hypothesis "l_1 through x_1" dropped
    lambda: corollary_1.quadrilinear(off=3),  # hypothesis "l_3 through x_3" dropped
    lambda: corollary_2.rank_one_unique(rank=0),  # rank lowered by one: the preimage is a line
    lambda: corollary_2.rank_zero_line(invertible=False),  # hypothesis "R_i invertible" dropped
    lambda: comment_1.epipolar_normals(sign=-1),  # the common scale with its sign flipped
    lambda: comment_1.kernel_depth(sign=-1),  # the kernel [λ_1, −1]
])
def test_false_variants_fail(variant) -> None:
    _false_variant(variant())
