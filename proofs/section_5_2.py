"""Section 5.2 (case 1 of Theorem 1: 1 ≤ rank(M) ≤ 2), eqs. (56)–(59).

Main results, each a claim of `STATEMENT`:
- ``section-5.2/never-zero``: the block [x̂_iR_il̂_1, x̂_iT_i] (56) is never zero when x_i ≠ 0, l_1 ≠ 0 and R_i is
  invertible (lemma-3/lower-bound), and invertibility is needed (a witness with R_i singular);
- ``section-5.2/rank-one-iff`` (false as stated): the paper's three conditions for rank(M_lp) = 1 hold on exact
  scenes of rank 2 (generator ``m-lp-paper-reading``); the missing condition is that nᵀc_i (n = d × l_1, c_i the
  centres) is the same for every view, checked on ``m-lp-rank-one`` scenes;
- ``section-5.2/eq59``: Fig. 10 / (59) on exact scenes (``eq59-degenerate``, ``mixed-59``);
- ``section-5.2/generic-rank-two``: rank(M_lp) = 2 generically (lemma-3/generic-rank).
"""

from __future__ import annotations

from typing import Any

from mvrank.linalg import Vector, cross, dot, matvec
from mvrank.matrix import m_lp
from mvrank.numeric.scenes import GeneratedScene, generate
from mvrank.proofs.claims import Claim, Size, Statement
from mvrank.proofs.kernel import Ring, Step, Sweep, Uses, Witness, evaluate
from mvrank.proofs.lemma_3 import adjugate, det, free_inclusion, lower_steps, singular_witness

QUOTE = ("In this case, the matrix M must contain at least one sub-matrix of the type: [x̂_iR_il̂_1 x̂_iT_i] ∈ "
         "R^{3×4}, (56) for some i ≥ 2. It is easy to verify that such a sub-matrix can never be zero, hence the only "
         "possible values for the rank of M are: (a) rank(M) = 2, and (b) rank(M) = 1. (57)")


def never_zero(invertible: bool = True) -> Claim:
    def proof(size: Size) -> list[Step]:
        steps: list[Step] = [s for m in range(2, size.views("mixed") + 1) for s in lower_steps(m, invertible)]
        steps.append(Uses("the block x̂_iR_il̂_1 of (56) is nonzero for every m", "lemma-3/lower-bound"))
        if invertible:
            steps.append(singular_witness(False))
        return steps

    hyps = ("x_i ≠ 0", "l_1 ≠ 0", "any images, corresponding or not")
    return Claim(
        "section-5.2/never-zero", "the block (56) is never zero",
        "It is easy to verify that such a sub-matrix can never be zero",
        "For every view i with x_i ≠ 0" + (" and R_i invertible" if invertible else "") + ", and l_1 ≠ 0: "
        "[x̂_iR_il̂_1, x̂_iT_i] ≠ 0 (any images)" + ("; without 'R_i invertible' it can be zero." if invertible else "."),
        (("R_i invertible",) if invertible else ()) + hyps,
        proof=proof,
        refute=None if invertible else (lambda size: [singular_witness(True)]),
        note="'Never' needs R_i invertible (the paper assumes it in Section 3.1) and x_i, l_1 ≠ 0: with R_i = x_iaᵀ "
             "(rank 1) and T_i ∥ x_i the whole block is zero (the witness, which refutes the variant without "
             "invertibility). The T part alone can vanish (x_i on the baseline); the R part cannot: "
             "det(R_i)·l_1x_iᵀ = R_iᵀAR_iᵀ − ½tr(AR_iᵀ)R_iᵀ with A = x̂_iR_il̂_1.")


# --- section-5.2/rank-one-iff --------------------------------------------------------------------------------


def _point(ring: Ring, scene: GeneratedScene) -> dict[str, Any]:
    """The ring variables of `free_inclusion` at an M_lp scene (l_1, x_i, R_i, T_i)."""
    point: dict[str, Any] = {f"l1_{c + 1}": v for c, v in enumerate(scene.d1.vector)}
    for i, (stack, cam) in enumerate(zip(scene.rows, scene.motions, strict=True), start=2):
        point.update({f"x{i}_{c + 1}": v for c, v in enumerate(stack[0].vector)})
        for r in range(3):
            point[f"T{i}_{r + 1}"] = cam.T[r]
            for c in range(3):
                point[f"R{i}_{r + 1}{c + 1}"] = cam.R[r][c]
    return point


def conditions(ring: Ring, m: int) -> tuple[list[tuple[str, Any]], list[tuple[str, Any]]]:
    """The paper's conditions as polynomials (R_i⁻¹ = adj(R_i)/det(R_i)), and the missing one.

    Paper: l_1ᵀadj(R_i)x_i = 0, l_1ᵀadj(R_i)T_i = 0, adj(R_i)x_i × adj(R_j)x_j = 0. Missing: with d = adj(R_2)x_2,
    n = d × l_1 and c_i = −adj(R_i)T_i/det(R_i): nᵀc_i = nᵀc_j, i.e. det(R_j)·nᵀadj(R_i)T_i − det(R_i)·nᵀadj(R_j)T_j
    = 0."""
    l1 = ring.vec("l1")
    cams = {i: ring.camera(i) for i in range(2, m + 1)}
    A = {i: adjugate(c.R) for i, c in cams.items()}
    d = {i: det(c.R) for i, c in cams.items()}
    rays = {i: matvec(A[i], ring.vec(f"x{i}")) for i in cams}
    paper: list[tuple[str, Any]] = []
    for i in cams:
        paper.append((f"l_1ᵀadj(R_{i})x_{i}", dot(l1, rays[i])))
        paper.append((f"l_1ᵀadj(R_{i})T_{i}", dot(l1, matvec(A[i], cams[i].T))))
    for i in cams:
        for j in cams:
            if i < j:
                paper += [(f"(adj(R_{i})x_{i} × adj(R_{j})x_{j})_{k + 1}", v)
                          for k, v in enumerate(cross(rays[i], rays[j]))]
    n: Vector = cross(rays[2], l1)
    missing = []
    for i in cams:
        for j in cams:
            if i < j:
                missing.append((f"nᵀc_{i} − nᵀc_{j} (× det R_{i} det R_{j})",
                                d[j] * dot(n, matvec(A[i], cams[i].T)) - d[i] * dot(n, matvec(A[j], cams[j].T))))
    return paper, missing


def scene_witness(kind: str, seed: int, m: int, refutes: bool) -> Witness:
    scene = generate(kind, seed, m)
    ring, l1, xs, motions = free_inclusion(m)
    point = _point(ring, scene)
    paper, missing = conditions(ring, m)
    dets = [(f"det R_{i}", det(c.R)) for i, c in enumerate(motions, start=2)]
    M = m_lp(l1, xs, motions)
    if kind == "m-lp-paper-reading":
        differing = [(name, p) for name, p in missing if evaluate([[p]], ring, point)[0][0] != 0][:1]
        return Witness(f"{kind} (seed {seed}, m = {m}): the paper's conditions hold (R_i⁻¹x_i ∥, ⊥ l_1; "
                       "R_i⁻¹T_i ⊥ l_1) but rank M_lp = 2", ring, point, ranks=[("M_lp", M, 2)], zero=paper,
                       nonzero=dets + (differing or missing[:1]), refutes=refutes)
    return Witness(f"{kind} (seed {seed}, m = {m}): rank M_lp = 1, and the paper's conditions and nᵀc_i = nᵀc_j "
                   "all hold",
                   ring, point, ranks=[("M_lp", M, 1)], zero=paper + missing, nonzero=dets, refutes=refutes)


def rank_one_iff() -> Claim:
    def refute(size: Size) -> list[Step]:
        return [scene_witness("m-lp-paper-reading", size.seed + k, m, True) for m in (3, 4)
                for k in range(1 if size.quick else 3)]

    def evidence(size: Size) -> list[Step]:
        return [scene_witness("m-lp-rank-one", size.seed + k, m, False) for m in (2, 3, 4)
                for k in range(1 if size.quick else 3)]

    return Claim(
        "section-5.2/rank-one-iff", "rank(M_lp) = 1 iff the R_i⁻¹x_i are parallel and ⊥ l_1 and R_i⁻¹T_i ⊥ l_1",
        "it is direct to show that M_lp is of rank 1 if and only if all the vectors R_i^{-1}x_i, i = 2, …, m are "
        "parallel to each other and they are all orthogonal to l_1, and R_i^{-1}T_i, i = 2, …, m are also orthogonal "
        "to l_1.",
        "For every m ≥ 2, l_1 ≠ 0, x_i ≠ 0 and invertible R_i: rank M_lp = 1 if and only if (i) the R_i⁻¹x_i are "
        "parallel, (ii) l_1ᵀR_i⁻¹x_i = 0 and (iii) l_1ᵀR_i⁻¹T_i = 0 for i = 2 … m. Refuted by an exact scene (m = 3, "
        "4) where (i)–(iii) hold and rank M_lp = 2.",
        ("field ℝ", "R_i invertible (rotations)", "x_i ≠ 0, l_1 ≠ 0"),
        refute=refute, evidence=evidence,
        note="The 'if' direction is false from m = 3 on: with d the common direction of the R_i⁻¹x_i, n = d × l_1 and"
             " c_i = −R_i⁻¹T_i the centres, view i's block has row space span{[nᵀl̂_1, −nᵀc_i]}, so rank 1 needs in "
             "addition nᵀc_i to be the same for every i ≥ 2 (o_2 … o_m and p on one line parallel to d in the "
             "preimage plane of l_1; for a finite point 'parallel rays' already forces this, the gap shows for p at "
             "infinity). The scenes m-lp-paper-reading (p at infinity, centres on the plane, nᵀc_i not constant) "
             "satisfy the three stated conditions and have rank 2; the m-lp-rank-one scenes (evidence) have rank 1 "
             "and satisfy the stated conditions and nᵀc_i = nᵀc_j — consistent with the corrected statement (not "
             "proved here).")


# --- section-5.2/eq59 ----------------------------------------------------------------------------------------


def eq59() -> Claim:
    return Claim(
        "section-5.2/eq59", "Fig. 10: the line-point-point-point-line matrix (59) of rank 1",
        "For example, suppose that m = 5 and choose M to be: … ∈ R^{10×4}. (59) The geometric configuration of the "
        "point and line features corresponding to the condition rank(M) = 1 is illustrated in Fig. 10.",
        "The pattern of (59) (D_1 = l̂_1, point views 2–4, a line view 5, more line views for m > 5) has rank 2 for "
        "generic corresponding features (mixed-59) and rank 1 exactly on the configuration worked out in "
        "numeric/degenerate.py: o_2, o_3, o_4 and p on one line K in the preimage plane P_1 of l_1, and the preimage "
        "plane of every line view holding K (L = K, or the line view's centre in P_1) (eq59-degenerate); checked on "
        "exact scenes.",
        ("field ℝ", "exact generated scenes"),
        evidence=lambda size: [Sweep("eq. (59) scenes: generic (rank 2) and Fig. 10 (rank 1)",
                                     ["eq59-degenerate", "mixed-59"], size.scenes, size.seed)],
        note="The README: 'Fig. 10 / (59) needs more than the text says'. The text only says the point features "
             "'intersected at a point p at infinity' and the line incidences hold; the generator needs the rays of "
             "x_2, x_3, x_4 to be ONE line K in the preimage plane of l_1 (o_2, o_3, o_4, p on K) and the plane of l_5 "
             "to contain K (L = K, or o_5 in P_1). The sweep checks that such scenes have rank 1 and generic ones "
             "rank 2; it does not prove that nothing else gives rank 1.")


def generic_rank_two() -> Claim:
    return Claim(
        "section-5.2/generic-rank-two", "rank(M_lp) = 2 in the generic case (a)",
        "Case (a), when the rank of M is 2, corresponds to the generic cases for which the incidence condition among "
        "the features is effective.",
        "For a generic point on a generic line and generic cameras, rank M_lp = 2 (m ≥ 2).",
        ("field ℝ", "generic configurations"),
        proof=lambda size: [Uses("rank M_lp = 2 at a rational point, for each m", "lemma-3/generic-rank")])


STATEMENT = Statement("section-5.2", "Case 1 of Theorem 1: 1 ≤ rank(M) ≤ 2", QUOTE,
                      (never_zero(), rank_one_iff(), eq59(), generic_rank_two()), where="Section 5.2, eqs. (56)–(59)")
