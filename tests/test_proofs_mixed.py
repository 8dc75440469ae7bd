"""The mixed and planar statements (Lemmas 3, 4, Corollaries 5, 7, Section 5.2): every claim's checks behave as the
status it should get, and deliberately false variants built through the factories fail their proofs and are refuted."""

from __future__ import annotations

import pytest
from expected_statuses import skip_without_singular

from mvrank.proofs import corollary_5, corollary_7, lemma_3, lemma_4, section_5_2
from mvrank.proofs.claims import Claim, Size
from mvrank.proofs.kernel import Inverse, Ring, Uses

QUICK = Size(quick=True)
MODULES = (lemma_3, lemma_4, corollary_5, corollary_7, section_5_2)
CLAIMS = [c for mod in MODULES for c in mod.STATEMENT.claims]

FALSE_AS_STATED = {"lemma-3/not-multilinear", "corollary-7/multi-quadratic", "section-5.2/rank-one-iff"}
OPEN: set[str] = set()
VERIFIED = {"corollary-7/coplanar-rank", "section-5.2/eq59", "corollary-7/all-constraints"}


def outcomes(claim: Claim, part: str, size: Size = QUICK):
    build = getattr(claim, part)
    if build is None:
        return []
    return [(step, step.check()) for step in build(size) if not isinstance(step, Uses)]


def test_ids_are_unique_and_extend_their_statement():
    ids = [c.id for c in CLAIMS]
    assert len(ids) == len(set(ids))
    assert {c.id.split("/")[0] for c in CLAIMS} == {m.STATEMENT.id for m in MODULES}


@pytest.mark.parametrize("claim", CLAIMS, ids=lambda c: c.id)
def test_claim_checks_behave(claim: Claim):
    skip_without_singular([s for part in (claim.proof, claim.refute, claim.evidence) if part for s in part(QUICK)])
    proof = outcomes(claim, "proof")
    refute = outcomes(claim, "refute")
    evidence = outcomes(claim, "evidence")
    for step, out in proof:
        assert out.ok, f"{step.text}: {out.detail}"
    for step, out in refute + evidence:
        assert out.ok, f"{step.text}: {out.detail}"
    refuted = any(out.refutes for _, out in refute + evidence)
    assert refuted == (claim.id in FALSE_AS_STATED), [out.detail for _, out in refute]
    if claim.id in FALSE_AS_STATED:
        assert claim.proof is None
    if claim.id in OPEN:
        assert claim.open_reason and claim.proof is None and claim.refute is None
    if claim.id in VERIFIED:
        assert claim.proof is None and (refute or evidence)
    if claim.id not in FALSE_AS_STATED | OPEN | VERIFIED:
        assert claim.proof is not None


def _fails_and_refuted(claim: Claim, refutable: bool = True):
    proof = outcomes(claim, "proof")
    assert proof and not all(out.ok for _, out in proof), claim.id
    if refutable:
        assert any(out.refutes for _, out in outcomes(claim, "refute")), claim.id


@pytest.mark.parametrize("variant", [
    lambda: lemma_3.upper_bound(1),  # bound lowered by one
    lambda: lemma_3.lower_bound(invertible=False),  # hypothesis dropped
    lambda: lemma_3.relation(offset=2),  # bound lowered by one
    lambda: lemma_4.upper_bound(0),  # bound lowered by one
    lambda: lemma_4.point_line_line(drop="l_jᵀT_j"),  # factor dropped
    lambda: corollary_5.bounds(on_plane=False),  # hypothesis dropped
    lambda: corollary_5.homography(sign=+1),  # sign flipped
    lambda: corollary_7.bounds(on_plane=False),  # hypothesis dropped
    lambda: section_5_2.never_zero(invertible=False),  # hypothesis dropped
], ids=["lemma-3-upper", "lemma-3-lower", "lemma-3-relation", "lemma-4-upper", "lemma-4-pll", "corollary-5-bounds",
        "corollary-5-homography", "corollary-7-bounds", "section-5.2-never-zero"])
def test_false_variants_fail_and_are_refuted(variant):
    _fails_and_refuted(variant())


def test_degree_variant_fails():
    _fails_and_refuted(lemma_3.degree_five((2, 2, 2)), refutable=False)


def test_not_multilinear_data():
    (_, out), = outcomes(lemma_3.not_multilinear(), "refute")
    assert out.refutes and out.data["minors"] == 54 and not out.data["failures"]


def test_multi_quadratic_data():
    (_, out), = outcomes(corollary_7.multi_quadratic(), "refute")
    assert out.refutes and out.data["largest degree in one image"] == 1


def test_block_lower_bound_can_fail():
    ring = Ring(["A_1", "A_2"])
    a, b, one, zero = ring("A_1"), ring("A_2"), ring.const(1), ring.zero()
    A = [[a, one], [b, zero]]  # [[B, C], [Z, 0]] with C = [1], Z = [b]
    C = [[one]]
    good = lemma_3.BlockLowerBound("ok", A, [0], [1], [0], [1], Inverse("C", C, [[one]], [one], "always", ring),
                                   [[b]], ring)
    assert good.check().ok and good.check().data["bound"] == 1
    A_bad = [[a, one], [b, a]]  # the bottom-right block is not zero
    bad = lemma_3.BlockLowerBound("bad", A_bad, [0], [1], [0], [1], Inverse("C", C, [[one]], [one], "always", ring),
                                  [[b]], ring)
    assert not bad.check().ok


def test_helpers():
    ring = Ring(["A_1", "A_2", "A_3", "A_4", "A_5", "A_6", "A_7", "A_8", "A_9"])
    R = [[ring(f"A_{3 * r + c + 1}") for c in range(3)] for r in range(3)]
    adj = lemma_3.adjugate(R)
    d = lemma_3.det(R)
    prod = [[sum((R[r][k] * adj[k][c] for k in range(3)), ring.zero()) for c in range(3)] for r in range(3)]
    assert prod == [[d if r == c else ring.zero() for c in range(3)] for r in range(3)]
