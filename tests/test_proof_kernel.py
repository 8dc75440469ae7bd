"""The proof kernel: every step kind accepts a true fact and rejects a false one; statuses follow `decide`."""

from __future__ import annotations

import pytest

from mvrank.geometry import hat
from mvrank.linalg import dot, matmul
from mvrank.proofs import lemma_1, verify
from mvrank.proofs.claims import Claim, Size, Statement
from mvrank.proofs.kernel import (
    AllViews,
    BlockRank,
    Inverse,
    Kernel,
    Membership,
    Product,
    RankAtMost,
    Ring,
    Search,
    Sweep,
    Witness,
    column,
)


@pytest.fixture
def ring() -> Ring:
    return Ring(["a_1", "a_2", "a_3", "b"])


def test_product_accepts_identity_and_rejects_a_wrong_sign(ring):
    x = ring.vec("a")
    X = hat(x)
    gram = matmul([[c] for c in x], [x])  # x xᵀ
    XtX = matmul([list(r) for r in zip(*X, strict=True)], X)  # x̂ᵀx̂
    n = dot(x, x)
    lhs = [[gram[i][j] + XtX[i][j] for j in range(3)] for i in range(3)]
    good = [[n if i == j else 0 for j in range(3)] for i in range(3)]
    assert Product("x xᵀ + x̂ᵀx̂ = ‖x‖² I", lhs, None, good, ring).check().ok
    bad = [[-n if i == j else 0 for j in range(3)] for i in range(3)]
    out = Product("wrong sign", lhs, None, bad, ring).check()
    assert not out.ok and "differs" in out.detail


def test_inverse_needs_the_stated_diagonal_and_a_granted_hypothesis(ring):
    x = ring.vec("a")
    D = [list(x)] + hat(x)  # [xᵀ; x̂], the paper's D_p block
    L = [[x[r]] + [-h for h in hat(x)[r]] for r in range(3)]  # [x, x̂ᵀ]
    n = dot(x, x)
    assert Inverse("left inverse", D, L, [n] * 3, "x ≠ 0", ring).check().ok
    assert not Inverse("wrong diagonal", D, L, [2 * n] * 3, "x ≠ 0", ring).check().ok
    # with no hypothesis granted, a non-constant diagonal does not certify full rank
    assert not Inverse("no hypothesis", D, L, [n] * 3, "", ring).check().ok


def test_block_rank_requires_a_zero_block(ring):
    a, b = ring("a_1"), ring("b")
    one, zero = ring.const(1), ring.zero()
    A = [[one, zero], [a, b]]
    assert BlockRank("lower triangular", A, [0, 1], [0, 1], 1, ring, target=[[b]]).check().ok
    A2 = [[one, a], [a, b]]
    assert not BlockRank("no zero block", A2, [0, 1], [0, 1], 1, ring).check().ok
    assert not BlockRank("wrong target", A, [0, 1], [0, 1], 1, ring, target=[[a]]).check().ok


def test_kernel_and_rank_at_most(ring):
    a, b = ring("a_1"), ring("b")
    one = ring.const(1)
    M = [[a, a * b], [b, b * b]]
    K = column([b, -one])
    inv = Inverse("K ≠ 0", K, [[ring.zero(), -one]], [one], "always", ring)
    assert Kernel("M K = 0", M, K, inv, ring).check().ok
    K2 = column([one, -one])
    assert not Kernel("not a kernel", M, K2, Inverse("", K2, [[one, ring.zero()]], [one], "always", ring), ring
                      ).check().ok
    assert RankAtMost("rank ≤ 1", M, 1, ring).check().ok
    assert not RankAtMost("rank ≤ 0", M, 0, ring).check().ok


def test_membership_with_multiplier(ring):
    a, b = ring("a_1"), ring("b")
    assert Membership("a²b ∈ (ab)", a * a * b, [a * b], [a], ring).check().ok
    assert Membership("b·a ∈ (ab) : b^∞", a, [a * b], [ring.const(1)], ring, multiplier=b).check().ok
    assert not Membership("a ∈ (ab)", a, [a * b], [ring.const(1)], ring).check().ok


def test_witness_checks_ranks_zeros_nonzeros_at_an_exact_point(ring):
    a, b = ring("a_1"), ring("b")
    M = [[a, b], [a * b, b * b]]
    point = {"a_1": 2, "a_2": 0, "a_3": 0, "b": 3}
    assert Witness("rank 1", ring, point, ranks=[("M", M, 1)], zero=[("det", a * b * b - b * a * b)]).check().ok
    out = Witness("rank 2?", ring, point, ranks=[("M", M, 2)], refutes=True).check()
    assert not out.ok and not out.refutes
    assert not Witness("incomplete point", ring, {"a_1": 1}, nonzero=[("a", a)]).check().ok


def test_search_reports_the_first_counterexample():
    s = Search("every draw is below 0.9", lambda rng: ((v := rng.random()) < 0.9, {"value": v}), 200, 1)
    out = s.check()
    assert out.ok and out.refutes and out.data["counterexample"]["value"] >= 0.9
    quiet = Search("every draw is below 1", lambda rng: (rng.random() < 1, {}), 50, 1).check()
    assert quiet.ok and not quiet.refutes


def test_sweep_counts_and_all_views():
    out = Sweep("points and their mismatches", ["points", "mismatched-points"], 20, 3).check()
    assert out.ok and not out.refutes and out.data["counterexamples"] == 0
    assert out.data["kinds"]["mismatched-points"].get("violated", 0) == 10
    assert AllViews("stack", lemma_1.stacked_points, 2, 4, "per view").check().ok

    def broken(m):
        M, blocks = lemma_1.stacked_points(m)
        return M, blocks[::-1]

    assert not AllViews("reversed", broken, 3, 3, "per view").check().ok


# --- decide --------------------------------------------------------------------------------------------------


def _result(claim: Claim, *records: verify.StepRecord) -> verify.ClaimResult:
    st = Statement("lemma-1", "t", "q", (claim,))
    return verify.ClaimResult(st, claim, list(records), 0.0)


def _claim(**kw) -> Claim:
    base = {"id": "lemma-1/x", "claim": "c", "quote": "q", "reading": "r", "hypotheses": ()}
    base.update(kw)
    if not any(k in kw for k in ("proof", "refute", "evidence", "open_reason")):
        base["proof"] = lambda size: []
    return Claim(**base)


def _rec(part, ok=True, refutes=False, certificate=True, error=None, kind="product"):
    return verify.StepRecord(part, kind, "t", certificate, ok=ok, refutes=refutes, error=error)


def test_decide_every_branch():
    c = _claim()
    assert verify.decide(_result(c, _rec("proof")), {})[0] == "proved"
    assert verify.decide(_result(_claim(sense="holds-after-saturation"), _rec("proof")), {})[0] == \
        "holds-after-saturation"
    assert verify.decide(_result(c, _rec("proof", error="ValueError: x")), {})[0] == "error"
    assert verify.decide(_result(c, _rec("proof"), _rec("refute", refutes=True, kind="witness")), {})[0] == "error"
    assert verify.decide(_result(c, _rec("proof", ok=False), _rec("refute", refutes=True)), {})[0] == \
        "false-as-stated"
    assert verify.decide(_result(c, _rec("proof", ok=False)), {})[0] == "open"
    # a checked proof beside evidence that does not hold (a generator's unexpected rank) is an inconsistency
    assert verify.decide(_result(c, _rec("proof"), _rec("evidence", ok=False, kind="sweep", certificate=False)),
                         {})[0] == "error"
    # a counterexample whose supporting fact does not check is not accepted
    assert verify.decide(_result(_claim(refute=lambda s: []), _rec("refute", refutes=True, kind="witness"),
                                 _rec("evidence", ok=False)), {})[0] == "open"
    # numeric evidence inside a proof is not a certificate
    assert verify.decide(_result(c, _rec("proof", certificate=False, kind="sweep")), {})[0] == "open"
    assert verify.decide(_result(c, _rec("evidence", certificate=False, kind="sweep")), {})[0] == "verified"
    uses = verify.StepRecord("proof", "uses", "t", True, uses="lemma-1/y", uses_statuses=("proved",))
    assert verify.decide(_result(c, uses), {"lemma-1/y": "proved"})[0] == "proved"
    uses2 = verify.StepRecord("proof", "uses", "t", True, uses="lemma-1/y", uses_statuses=("proved",))
    assert verify.decide(_result(c, uses2), {"lemma-1/y": "false-as-stated"})[0] == "open"
    assert verify.decide(_result(_claim(open_reason="needs Gröbner bases")), {}) == ("open", "needs Gröbner bases")


def test_a_claim_needs_checks_or_a_reason():
    with pytest.raises(ValueError):
        Claim("lemma-1/x", "c", "q", "r", ())
    with pytest.raises(ValueError):
        Claim("lemma-1/x", "c", "q", "r", (), sense="false-as-stated", open_reason="x")


# --- negative controls for lemma-1 (the other statements' are in tests/test_proofs_*.py) ---------------------


def _outcomes(claim: Claim, part: str):
    builder = getattr(claim, part)
    return [s.check() for s in builder(Size(quick=True)) if s.kind != "uses"]


def test_lemma_1_true_claims_check_and_find_no_counterexample():
    for claim in lemma_1.STATEMENT.claims:
        if claim.proof is None:  # lemma-1/ideal: Singular's evidence (tests/test_verify.py)
            continue
        assert all(o.ok for o in _outcomes(claim, "proof")), claim.id
        if claim.refute:
            assert not any(o.refutes for o in _outcomes(claim, "refute")), claim.id


@pytest.mark.parametrize("variant", [lemma_1.upper_bound(0), lemma_1.rank_identity(allow_zero=True)],
                         ids=["bound-lowered-by-one", "hypothesis-x_i≠0-dropped"])
def test_lemma_1_false_variants_are_refuted(variant):
    assert not all(o.ok for o in _outcomes(variant, "proof"))
    found = [o for o in _outcomes(variant, "refute") if o.refutes]
    assert found and found[0].data["counterexample"]["ranks"]


def test_search_is_seeded():
    a = lemma_1.upper_bound(0).refute(Size(quick=True, seed=4))[0].check().data
    b = lemma_1.upper_bound(0).refute(Size(quick=True, seed=4))[0].check().data
    assert a == b
    c = lemma_1.upper_bound(0).refute(Size(quick=True, seed=5))[0].check().data
    assert c["counterexample"]["point"] != a["counterexample"]["point"]
