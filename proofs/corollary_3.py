"""Corollary 3 (relationships among multiple views of a line), eqs. (25), (26), and the text after Comment 3.

    For any given m images of a line L, the rank deficient matrix M_l implies that any algebraic constraints
    among the m images algebraically depend on those involving only 3 images at a time, characterised by the
    trilinear constraints (25) l_iᵀR_i l̂_1 R_jᵀl_j = 0 and (26) l_jᵀT_j l_iᵀR_i l̂_1 − l_iᵀT_i l_jᵀR_j l̂_1 = 0.

Main results, each a claim of `STATEMENT`:
- ``corollary-3/three-view``: every 2×2 minor of M_l involves only views 1, i, j (so the rank condition, whose
  zero set is that of the minors, is a conjunction of three-view conditions): set-theoretically;
- ``corollary-3/trilinear-forms``: the 2×2 minors of M_l are ±l_1k·(25) (first three columns) and exactly (26)
  (with the T column), and equal the line–line–line trifocal form ((l_iᵀT_k l_j)_k × l_1)_c; (26) vanishes
  identically on the coimages of a line;
- ``corollary-3/trilinear-not-sufficient``: an exact witness where every (26) vanishes and rank M_l = 2;
- ``corollary-3/no-two-view``: for m = 2, M_l (1×4) and N_l (2×4) satisfy the rank bounds for any coimages;
- ``corollary-3/only-constraints``: the ideal-theoretic claim, from Singular's answers at seeded exact cameras
  (m = 3 and 4): verified.
"""

from __future__ import annotations

import random
from collections.abc import Sequence
from itertools import combinations
from typing import Any

import flint

from mvrank.geometry import hat
from mvrank.linalg import Matrix, Vector, cross, dot, matmul, matvec, transpose
from mvrank.matrix import m_l, n_l
from mvrank.proofs import configurations as cf
from mvrank.proofs import ideal_steps
from mvrank.proofs.claims import Claim, Size, Statement
from mvrank.proofs.kernel import Degrees, Product, RankAtMost, Ring, Step, Uses, Witness
from mvrank.proofs.lemma_1 import reference
from mvrank.proofs.lemma_2 import all_views, free_coimages, row_block
from mvrank.proofs.searches import rank_search, vanish_search
from mvrank.symbolic.classical import match, trifocal
from mvrank.symbolic.families import derive

QUOTE = ("For any given m images of a line L in E³ relative to m camera frames, the rank deficient matrix M_l "
         "implies that any algebraic constraints among the m images algebraically depend those involving only 3 "
         "images at a time, characterized by the so-called trilinear constraints.")
QUOTE_FORMS = ("From the linear dependency of the two vectors l_iᵀR_i l̂_1, l_jᵀR_j l̂_1 from first three columns, "
               "we get l_iᵀR_i l̂_1 R_jᵀl_j = 0. (25) Taking into account the last column, we have the more "
               "conventional trilinear constraints for lines: l_jᵀT_j l_iᵀR_i l̂_1 − l_iᵀT_i l_jᵀR_j l̂_1 = 0. (26) "
               "Both equations are trilinear among the 1st, ith and jth images.")
QUOTE_NOT_SUFFICIENT = ("Although the trilinear constraints (26) are necessary for the rank of matrix M_l (hence N_l) "
                        "to be 1, rigorously speaking they are not sufficient.")
QUOTE_NO_TWO_VIEW = ("It is easy to see from the rank of matrix M_l that there will be no other relationships among "
                     "either pairwise or quadruple-wise images of a line.")
QUOTE_ONLY = ("Hence trilinear constraints are the only constraints that corresponding images of a single line in "
              "3-D space satisfy.")


def view_of(name: str) -> int:
    """The view a symbol belongs to: ``l3_2`` → 3, ``R2_11`` → 2, ``T4_1`` → 4 (l1 → 1)."""
    return int(name.split("_", 1)[0][1:])


def views_used(p: Any, names: Sequence[str]) -> set[int]:
    return {view_of(n) for n, d in zip(names, p.degrees(), strict=True) if d > 0}


def eq25(l: Sequence[Vector], motions, i: int, j: int) -> Any:
    """l_iᵀ R_i l̂_1 R_jᵀ l_j (25), as the paper writes it."""
    Ri, Rj = motions[i - 2].R, motions[j - 2].R
    return dot(matmul([list(l[i - 1])], matmul(Ri, hat(l[0])))[0], matvec(transpose(Rj), l[j - 1]))


def eq26(l: Sequence[Vector], motions, i: int, j: int, sign: int = 1) -> Vector:
    """l_jᵀT_j l_iᵀR_i l̂_1 − l_iᵀT_i l_jᵀR_j l̂_1 (26) (with `sign` = −1 the minus becomes a plus: the false
    variant), a row vector of three entries."""
    ci, cj = dot(l[i - 1], motions[i - 2].T), dot(l[j - 1], motions[j - 2].T)
    ri, rj = row_block(l[i - 1], motions[i - 2], l[0]), row_block(l[j - 1], motions[j - 2], l[0])
    return [cj * a - sign * ci * b for a, b in zip(ri, rj, strict=True)]


# --- corollary-3/three-view -------------------------------------------------------------------------------------


def three_view_step(m: int, at_most: int = 3) -> Step:
    rot, tri = derive("line-rotation", m), derive("line-trilinear", m)
    names = rot.names
    if tri.names != names:
        raise ValueError("the two families of M_l name different symbols")
    polys = [mn.poly for cs in (rot, tri) for mn in cs.minors]

    def predicate(ps) -> tuple[bool, str]:
        bad = [sorted(views_used(p, names)) for p in ps
               if 1 not in views_used(p, names) or len(views_used(p, names)) > at_most]
        n = len(ps)
        if bad:
            return False, f"{len(bad)} of {n} minors involve other views, e.g. views {bad[0]}"
        return True, f"all {n} distinct nonzero 2×2 minors of M_l involve view 1 and at most {at_most - 1} other views"

    return Degrees(f"m = {m}: every 2×2 minor of M_l (derive line-rotation and line-trilinear) involves only the "
                   f"symbols of views 1, i, j (l_1, l_i, l_j, R_i, T_i, R_j, T_j)", polys, predicate)


def three_view(at_most: int = 3) -> Claim:
    return Claim(
        "corollary-3/three-view", f"the rank condition on M_l is a conjunction of {at_most}-view conditions", QUOTE,
        "For every m ≥ 3 and coimages with l_1 ≠ 0: rank N_l ≤ 2 ⇔ rank M_l ≤ 1 (Lemma 2) ⇔ every 2×2 minor of M_l "
        "vanishes, and each 2×2 minor (rows i, j) is a polynomial in l_1, l_i, l_j, R_i, T_i, R_j, T_j only. So "
        f"the zero set of the rank condition for m views is the intersection of the zero sets of its "
        f"{at_most}-view conditions (views 1, i, j).",
        ("field ℝ", "l_1 ≠ 0", "any coimages and cameras", "set-theoretic reading (zero sets, not ideals)"),
        sense="holds-set-theoretically",
        proof=lambda size: [three_view_step(m, at_most) for m in range(3, size.views("lines") + 1)] + [
            Uses("rank N_l ≤ 2 ⇔ rank M_l ≤ 1", "lemma-2/rank-identity"), all_views(size, 3)],
        note="'Algebraically depend' is read set-theoretically: the three-view minors cut out the rank-deficient "
             "locus. Whether they generate the ideal of all constraints (the ideal-theoretic reading) is "
             "corollary-3/only-constraints. The minors always involve view 1 (through l_1), the reference: any "
             "three views with one of them as the reference.")


# --- corollary-3/trilinear-forms --------------------------------------------------------------------------------


def to_ring(p: Any, ring: Ring) -> Any:
    """A python-flint polynomial of a `derive` context (same names, same order) as an element of `ring`."""
    if p.context().names() != ring.names:
        raise ValueError("derive's ring and the proof ring name different symbols")
    return ring.ctx.from_dict({e: flint.fmpq(c) for e, c in p.to_dict().items()})


def _det2(M: Matrix, rows: Sequence[int], cols: Sequence[int]) -> Any:
    (a, b), (c, d) = rows, cols
    return M[a][c] * M[b][d] - M[a][d] * M[b][c]


def form_steps(m: int, sign: int = 1) -> list[Step]:
    """The identities minor = factor·classical for every 2×2 minor of M_l (m views), re-checked in one ring."""
    ring, l, motions = free_coimages(m)
    Ml = m_l(l, motions)
    rot, tri = derive("line-rotation", m), derive("line-trilinear", m)
    lhs25, rhs25, factors25 = [], [], set()
    for ident in match(rot):
        mn = rot.minors[ident.minor]
        i, j = (lab.view for lab in mn.labels)
        f = to_ring(ident.factor, ring)
        factors25.add(str(f))
        lhs25.append(_det2(Ml, mn.rows, mn.cols))
        rhs25.append(f * eq25(l, motions, i, j))
    lhs26, rhs26, rhs_tri, factors_tri = [], [], [], set()
    for ident in match(tri):
        mn = tri.minors[ident.minor]
        i, j = (lab.view for lab in mn.labels)
        c = mn.cols[0]
        lhs26.append(_det2(Ml, mn.rows, mn.cols))
        rhs26.append(eq26(l, motions, i, j, sign)[c])
        Ts = trifocal(motions[i - 2].R, motions[i - 2].T, motions[j - 2].R, motions[j - 2].T)
        w = [dot(l[i - 1], matvec(Ts[k], l[j - 1])) for k in range(3)]
        f = to_ring(ident.factor, ring)
        factors_tri.add(str(f))
        rhs_tri.append(f * cross(w, l[0])[c])
    pairs = len(list(combinations(range(2, m + 1), 2)))
    return [
        Product(f"m = {m}: each of the {len(lhs25)} minors of M_l in two of its first three columns (rows i < j, "
                f"{pairs} pair(s)) = (factor)·l_iᵀR_i l̂_1 R_jᵀl_j (25), factors {sorted(factors25)} (the entry of l_1 "
                "not among the columns: (a × l) × (b × l) = −det(a, l, b)·l)", [lhs25], None, [rhs25], ring),
        Product(f"m = {m}: each of the {len(lhs26)} minors of M_l in columns (c, 4) = the c-th entry of "
                "l_jᵀT_j l_iᵀR_i l̂_1 " + ("−" if sign == 1 else "+") + " l_iᵀT_i l_jᵀR_j l̂_1 (26), factor 1",
                [lhs26], None, [rhs26], ring),
        Product(f"m = {m}: the same minors = (factor)·((l_iᵀT_k l_j)_k × l_1)_c, the line–line–line incidence of the "
                f"trifocal tensor T_k = a_k b₄ᵀ − a₄ b_kᵀ of views 1, i, j, factors {sorted(factors_tri)}",
                [lhs26], None, [rhs_tri], ring),
    ]


def config_forms(m: int, sign: int = 1) -> tuple[Ring, dict[str, Any]]:
    """(25) and (26) (with `sign`) on the coimages of one line, every pair i < j."""
    c = cf.line_config(m)
    l = c.coimages
    polys = {}
    for i, j in combinations(range(2, m + 1), 2):
        polys[f"(25) views 1, {i}, {j}"] = eq25(l, c.motions, i, j)
        for k, e in enumerate(eq26(l, c.motions, i, j, sign), start=1):
            polys[f"(26)_{k} views 1, {i}, {j}"] = e
    return c.ring, polys


def config_step(m: int, sign: int = 1) -> Step:
    ring, polys = config_forms(m, sign)
    values = list(polys.values())
    return Product(f"m = {m}: (25) and (26)" + ("" if sign == 1 else " with the sign flipped")
                   + " vanish identically on the coimages l_1 = X × V, l_i = (R_i X + W T_i) × R_i V of one line "
                   f"({len(values)} polynomials)", [values], None, [[0] * len(values)], ring)


def trilinear_forms(sign: int = 1) -> Claim:
    def proof(size: Size) -> list[Step]:
        views = range(3, size.views("lines") + 1)
        return [s for m in views for s in form_steps(m, sign)] + [config_step(m, sign) for m in views] + [
            all_views(size, 3)]

    def refute(size: Size) -> list[Step]:
        return [vanish_search("random exact lines and cameras: (25) and (26)" + ("" if sign == 1 else " (sign flipped)")
                              + " vanish", lambda m: config_forms(m, sign), list(range(3, size.views("lines") + 1)),
                              size.trials, size.seed)]

    op = "−" if sign == 1 else "+"
    return Claim(
        "corollary-3/trilinear-forms", "the 2×2 minors of M_l are (25) and (26) up to stated factors", QUOTE_FORMS,
        "For every m ≥ 3 and free coimages: the minor of M_l with rows i < j and columns {a, b} ⊂ {1, 2, 3} equals "
        "±l_1k·(25) (k the third column), the minor with columns (c, 4) equals the c-th entry of "
        f"l_jᵀT_j l_iᵀR_i l̂_1 {op} l_iᵀT_i l_jᵀR_j l̂_1 (26) and the line–line–line trifocal form "
        "((l_iᵀT_k l_j)_k × l_1)_c; on the coimages of one line (eq. 9) every (25) and (26) vanishes identically.",
        ("field ℝ (identities over ℚ)", "free coimages for the identities; one line for the vanishing",
         "any cameras"),
        proof=proof, refute=refute,
        note="(25) is a minor only up to the factor ±l_1k, so it follows from rank M_l ≤ 1 only where l_1 ≠ 0 "
             "(each coordinate of l_1 gives one minor, and some l_1k ≠ 0). (26) is a row vector: three scalar "
             "equations per pair i < j, which are exactly the minors with the T column (factor 1). Both (25) and "
             "(26) are trilinear (degree 1 in each of l_1, l_i, l_j), as the paper says; the minors in the first "
             "three columns are not (degree 2 in l_1: the factor l_1k times (25)).")


# --- corollary-3/trilinear-not-sufficient ---------------------------------------------------------------------


def not_sufficient_witness(seed: int, through_o1: bool = True) -> Witness:
    m = 3
    ring, l, motions = free_coimages(m)
    rng = random.Random(f"corollary-3/not-sufficient:{seed}")
    point = cf.random_point(ring, rng)
    if through_o1:  # l_i ⊥ T_i: the plane of coimage i passes through o_1 (T_i is o_1 in frame i)
        for i in (2, 3):
            T = [point[f"T{i}_{k}"] for k in (1, 2, 3)]
            li = cross(T, [cf.rational(rng) for _ in range(3)])
            point.update({f"l{i}_{k}": li[k - 1] for k in (1, 2, 3)})
    Ml, Nl = m_l(l, motions), n_l([reference(ring)] + motions, l)
    zero = [(f"(26)_{k} for views 1, 2, 3", e) for k, e in enumerate(eq26(l, motions, 2, 3), start=1)]
    zero += [("l_2ᵀT_2", dot(l[1], motions[0].T)), ("l_3ᵀT_3", dot(l[2], motions[1].T))]
    return Witness("m = 3, exact coimages with l_2ᵀT_2 = l_3ᵀT_3 = 0 (both coimage planes through o_1): every "
                   "entry of (26) vanishes, (25) does not, and rank M_l = 2 (rank N_l = 3: the three planes meet only "
                   "in o_1, no line)", ring, point, ranks=[("M_l", Ml, 2), ("N_l", Nl, 3)], zero=zero,
                   nonzero=[("(25) for views 1, 2, 3", eq25(l, motions, 2, 3))])


def trilinear_not_sufficient(through_o1: bool = True) -> Claim:
    return Claim(
        "corollary-3/trilinear-not-sufficient", "(26) does not imply rank M_l ≤ 1", QUOTE_NOT_SUFFICIENT,
        "There are coimages l_1, l_2, l_3 (m = 3, l_1 ≠ 0) and cameras at which every entry of (26) vanishes but "
        "rank M_l = 2 (so rank N_l = 3): (26) is necessary (corollary-3/trilinear-forms) but not sufficient.",
        ("field ℚ ⊂ ℝ", "m = 3", "rotations R_i (Cayley, exact)"),
        proof=lambda size: [not_sufficient_witness(size.seed, through_o1),
                            Uses("(26) is necessary: the minors with the T column", "corollary-3/trilinear-forms")],
        note="The witness is the degenerate case the paper names: l_iᵀT_i = 0 for i = 2, 3 (o_1 on the plane of "
             "each coimage, e.g. the line meets or is parallel to the baselines o_1o_i; 'parallel to the "
             "translational direction' is one instance), where (26) is trivial while (25) still fails. With "
             "(25) added, rank M_l ≤ 1 holds there (comment-3/contained gives the converse gap).")


# --- corollary-3/no-two-view ------------------------------------------------------------------------------------


def no_two_view(views: int = 2) -> Claim:
    def proof(size: Size) -> list[Step]:
        ring, l, motions = free_coimages(views)
        Ml, Nl = m_l(l, motions), n_l([reference(ring)] + motions, l)
        point = cf.random_point(ring, random.Random(f"corollary-3/no-two-view:{size.seed}"))
        return [RankAtMost(f"m = {views}: rank M_l ≤ 1 for any coimages (M_l is {len(Ml)}×4)", Ml, 1, ring),
                RankAtMost(f"m = {views}: rank N_l ≤ 2 for any coimages (any two planes through o_1, o_2 meet in "
                           "a line)", Nl, 2, ring),
                Witness(f"m = {views}: generic free coimages give rank M_l = 1, rank N_l = 2 (no constraint, and "
                        "no smaller rank)", ring, point, ranks=[("M_l", Ml, 1), ("N_l", Nl, 2)])]

    def refute(size: Size) -> list[Step]:
        def build(m: int):
            ring, l, motions = free_coimages(m)
            return ring, {"M_l": m_l(l, motions)}

        return [rank_search(f"random exact free coimages, m = {views}: rank M_l ≤ 1", build, [views],
                            lambda r, m: r["M_l"] <= 1, size.trials, size.seed)]

    return Claim(
        "corollary-3/no-two-view", "no constraint between two views of a line", QUOTE_NO_TWO_VIEW,
        f"For m = {views} and any coimages l_1, l_2 and camera: rank M_l ≤ 1 and rank N_l ≤ 2 hold identically, "
        "so the rank condition imposes no pairwise constraint.",
        ("field ℝ", "any coimages and cameras"), proof=proof, refute=refute,
        note="The quadruple-wise part of the sentence is corollary-3/three-view: every 2×2 minor involves three "
             "views, so four views add no constraint beyond the three-view ones (set-theoretically).")


def only_constraints() -> Claim:
    return Claim(
        "corollary-3/only-constraints", "the trilinear constraints generate all constraints on line images",
        QUOTE_ONLY,
        "For fixed generic cameras, the ideal of all polynomials in l_1 … l_m vanishing on corresponding coimages "
        "of one line is "
        "generated by the 2×2 minors of M_l (the trilinear constraints (25), (26)), possibly after saturation by "
        "l_1.",
        ("field ℝ", "corresponding coimages of one line", "ideal-theoretic reading",
         "fixed generic cameras (checked at seeded exact cameras, m = 3, 4)"),
        evidence=lambda size: ideal_steps.asked(
            size, "lines-multiview", "I₃(N_l) vs J_l", ("equal",),
            "I₃(N_l) is the vanishing ideal J_l of corresponding coimages (Singular)")
        + ideal_steps.asked(size, "lines-minors", "I₂(M_l) vs I₃(N_l)", ("equal", "equal-after-saturation by ⟨l1⟩"),
                            "the 2×2 minors of M_l generate I₃(N_l) after saturation by ⟨l1⟩ (Singular)"),
        note="The set-theoretic reading is corollary-3/three-view (holds-set-theoretically). Since the minors are "
             "±l_1k·(25), the minors and (25), (26) differ by the factor l_1k: the ideal they generate is at best "
             "the vanishing ideal after saturation by l_1.")


STATEMENT = Statement("corollary-3", "Relationships among multiple views of a line", QUOTE,
                      (three_view(), trilinear_forms(), trilinear_not_sufficient(), no_two_view(), only_constraints()),
                      where="Section 3.2, eqs. (25), (26)")
