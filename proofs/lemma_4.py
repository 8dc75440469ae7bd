"""Lemma 4 (rank condition for intersection), eq. (40).

    0 ≤ rank(M_pl) ≤ 1.

Main results, each a claim of `STATEMENT`:
- ``lemma-4/upper-bound``: rank(M_pl) ≤ 1 for the image x_1 = X of any point [X, W] of P³ and ANY coimages
  l_i = x_i × S_i of lines through its images (one or two per view), from M_pl[1, W]ᵀ = 0, and by the paper's
  route (38): M_pl = U·M_p with U = blockdiag(u_iᵀ), u_i = −S_i (l_i = x̂_iᵀu_i);
- ``lemma-4/generic-rank``: rank(M_pl) = 1 generically;
- ``lemma-4/point-line-line``: the 2×2 minors of M_pl are (41), which is Hartley–Zisserman's point–line–line
  incidence l_iᵀ(Σ_k x_1k T_k)l_j, and (41) vanishes on every configuration;
- ``lemma-4/lines-need-not-correspond``: the lines need only pass through p: a witness with three lines through p
  that are not one 3-D line (their back-projected planes have rank 3) and rank(M_pl) = 1.
"""

from __future__ import annotations

import random
from typing import Any

from mvrank.linalg import Matrix, dot, matvec
from mvrank.matrix import m_p, m_pl, n_l
from mvrank.proofs import configurations as cf
from mvrank.proofs.claims import Claim, Size, Statement
from mvrank.proofs.kernel import AllViews, Inverse, Kernel, Product, Ring, Step, Uses, Witness, block_diag, column
from mvrank.proofs.lemma_1 import reference
from mvrank.proofs.lemma_3 import import_poly
from mvrank.proofs.searches import rank_search, vanish_search
from mvrank.symbolic import classical
from mvrank.symbolic.families import derive

QUOTE = ("Given the image of a point p and multiple images of lines intersecting at p, the multiple-view matrix M_pl "
         "defined above satisfies: 0 ≤ rank(M_pl) ≤ 1. (40)")


def intersection(m: int, per_view: int = 1):
    """x_1 = X, x_i = R_iX + WT_i, and `per_view` lines l_i^k = x_i × S_i^k through x_i in every view i ≥ 2."""
    c = cf.point_config(m, extra=cf.through_names(m, per_view))
    x = c.images
    lines = [cf.lines_through(c.ring, x[i], i + 1, per_view) for i in range(1, m)]
    return c, x, lines


def mpl(x1, lines: list[list], motions) -> Matrix:
    """M_pl (39) from the one M: one coimage or a stack of coimages per view."""
    return m_pl(x1, [ls[0] if len(ls) == 1 else ls for ls in lines], motions)


def upper_steps(m: int, per_view: int, bound: int = 1) -> list[Step]:
    c, x, lines = intersection(m, per_view)
    ring = c.ring
    one, zero = ring.const(1), ring.zero()
    M = mpl(x[0], lines, c.motions)
    k = column([one, c.W]) if bound >= 1 else [[one, zero], [c.W, one]]
    pick = [[one, zero]] if bound >= 1 else [[one, zero], [-c.W, one]]
    S = [[ring.vec(f"S{i}k{j}") for j in range(1, per_view + 1)] for i in range(2, m + 1)]
    U = block_diag([[[-s for s in v] for v in S[i]] for i in range(m - 1)], zero)
    return [
        Kernel(f"m = {m}, {per_view} line(s) per view: M_pl [1, W]ᵀ = l_iᵀ(R_iX + WT_i) = l_iᵀx_i = 0: "
               f"rank M_pl ≤ {2 - len(k[0])}", M, k,
               Inverse("the kernel vectors are independent", k, pick, [one] * len(k[0]), "always", ring), ring),
        Product(f"m = {m}, {per_view} line(s) per view: M_pl = U·M_p with U = blockdiag(u_iᵀ), u_i = −S_i "
                "(l_i = x_i × S_i = x̂_iᵀu_i), eq. (38): the rows of M_pl are combinations of those of M_p",
                U, m_p(x, c.motions), M, ring),
    ]


def stacked(m: int) -> tuple[Matrix, list[Matrix]]:
    c, x, lines = intersection(m, 2)
    return mpl(x[0], lines, c.motions), [mpl(x[0], [lines[i - 1]], [c.motions[i - 1]]) for i in range(1, m)]


def all_views(size: Size) -> AllViews:
    return AllViews("every m: M_pl is the stack of its per-view rows", stacked, 2, size.views("mixed"),
                    "M_pl[1, W]ᵀ is computed row by row and each row l_iᵀ(R_iX + WT_i) is the same identity for every "
                    "view and every line through x_i; U is block diagonal with one block per view")


def _sampler(ring: Ring, rng: random.Random) -> dict[str, Any]:
    point = cf.random_point(ring, rng)
    if rng.random() < 0.25:
        point["W"] = 0  # a point at infinity (Remark 1)
    return point


def upper_bound(bound: int = 1) -> Claim:
    def search(size: Size) -> list[Step]:
        def build(m: int):
            c, x, lines = intersection(m, 2 if m % 2 else 1)
            return c.ring, {"M_pl": mpl(x[0], lines, c.motions)}

        return [rank_search(f"random exact points and lines through them (W = 0 included): rank M_pl ≤ {bound}",
                            build, list(range(2, size.views("mixed") + 1)), lambda r, m: r["M_pl"] <= bound,
                            size.trials, size.seed, _sampler)]

    return Claim(
        "lemma-4/upper-bound", f"rank(M_pl) ≤ {bound}", QUOTE,
        f"For every m ≥ 2, every point [X, W] of P³ with images x_1 = X, x_i = R_iX + WT_i and any coimages "
        f"l_i^k = x_i × S_i^k of lines through x_i (one or two per view, S free): rank M_pl (39) ≤ {bound}.",
        ("field ℝ or ℂ", "any point of P³, at infinity included", "any lines through the images", "any cameras"),
        proof=lambda size: [s for m in range(2, size.views("mixed") + 1) for n in (1, 2)
                            for s in upper_steps(m, n, bound)] + [
            Uses("the paper's route: rank M_pl = rank(U·M_p) ≤ rank M_p ≤ 1", "lemma-1/upper-bound"), all_views(size)],
        refute=search,
        note="The direct kernel M_pl[1, W]ᵀ = 0 needs no hypothesis (not even x_i ≠ 0); the paper's route (38) writes "
             "l_i = x̂_iᵀu_i, which here is u_i = −S_i.")


def generic_steps(m: int, seed: int) -> list[Step]:
    c, x, lines = intersection(m, 1)
    point = cf.random_point(c.ring, random.Random(f"lemma-4/generic:{seed}:{m}"))
    return [Witness(f"m = {m}: at a rational point with random lines through its images, rank M_pl = 1", c.ring, point,
                    ranks=[("M_pl", mpl(x[0], lines, c.motions), 1)])]


def generic_rank() -> Claim:
    return Claim(
        "lemma-4/generic-rank", "rank(M_pl) = 1 generically", QUOTE,
        "For every m ≥ 2 the upper bound is attained: for generic points, lines through them and cameras, "
        "rank M_pl = 1.",
        ("field ℝ", "generic configurations"),
        proof=lambda size: [s for m in range(2, size.views("mixed") + 1) for s in generic_steps(m, size.seed)])


# --- lemma-4/point-line-line --------------------------------------------------------------------------------------


def eq41(l_i, R_i, T_i, l_j, R_j, T_j, x1, drop: str = "") -> Any:
    """(41) as printed: [l_iᵀR_ix_1][l_jᵀT_j] − [l_iᵀT_i][l_jᵀR_jx_1]; `drop` removes one bracket (a control)."""
    a, b = dot(l_i, matvec(R_i, x1)), dot(l_j, T_j)
    c, d = dot(l_i, T_i), dot(l_j, matvec(R_j, x1))
    if drop == "l_jᵀT_j":
        b = 1
    elif drop == "l_iᵀT_i":
        c = 1
    return a * b - c * d


def pll_steps(m: int, drop: str = "") -> list[Step]:
    cs = derive("point-line-line", m)
    ids = classical.match(cs)
    ring = Ring(cs.names)
    x1 = ring.vec("x1")
    forms, minors, factors, printed = [], [], [], []
    for ident in ids:
        mn = cs.minors[ident.minor]
        i, j = (lab.view for lab in mn.labels)
        li, lj = ring.vec(f"l{i}"), ring.vec(f"l{j}")
        ci, cj = ring.camera(i), ring.camera(j)
        Ts = classical.trifocal(ci.R, ci.T, cj.R, cj.T)
        forms.append(dot(li, matvec(classical.contract(Ts, x1), lj)))
        minors.append(import_poly(ring, mn.det))
        factors.append(import_poly(ring, ident.factor))
        printed.append(eq41(li, ci.R, ci.T, lj, cj.R, cj.T, x1, drop))
    D = [[factors[r] if r == c else ring.zero() for c in range(len(ids))] for r in range(len(ids))]
    named = sorted({str(f) for f in factors})
    # (41) on the configuration: x_1 = X, l_i = (R_iX + WT_i) × S_i
    c, x, lines = intersection(m, 1)
    vanish = []
    for i in range(2, m + 1):
        for j in range(i + 1, m + 1):
            ci, cj = c.motions[i - 2], c.motions[j - 2]
            vanish.append(eq41(lines[i - 2][0], ci.R, ci.T, lines[j - 2][0], cj.R, cj.T, x[0], drop))
    return [
        Product(f"m = {m}: the {len(ids)} distinct 2×2 minors of M_pl (free x_1, l_i) are (41) as printed",
                column(minors), None, column(printed), ring),
        Product(f"m = {m}: minor = factor · l_iᵀ(Σ_k x_1k T_k)l_j (HZ point–line–line, T_k = a_kb₄ᵀ − a₄b_kᵀ); "
                f"factors (classical.match): {', '.join(named)}", D, column(forms), column(minors), ring),
        Product(f"m = {m}: (41) vanishes identically for x_1 = X and lines l_i = x_i × S_i through the images",
                column(vanish), None, [[0] for _ in vanish], c.ring),
    ]


def point_line_line(drop: str = "") -> Claim:
    def search(size: Size) -> list[Step]:
        def build(m: int):
            c, x, lines = intersection(m, 1)
            polys = {}
            for i in range(2, m + 1):
                for j in range(i + 1, m + 1):
                    ci, cj = c.motions[i - 2], c.motions[j - 2]
                    polys[f"(41)_{i}{j}"] = eq41(lines[i - 2][0], ci.R, ci.T, lines[j - 2][0], cj.R, cj.T, x[0], drop)
            return c.ring, polys

        return [vanish_search("(41) on random exact points with lines through their images", build,
                              list(range(3, size.views("mixed") + 1)), size.trials, size.seed, _sampler)]

    printed = "[l_iᵀR_ix_1][l_jᵀT_j] − [l_iᵀT_i][l_jᵀR_jx_1]" if not drop else f"(41) without [{drop}]"
    return Claim(
        "lemma-4/point-line-line", "the 2×2 minors of M_pl are the point–line–line constraints (41)",
        "it is necessary that all 2 × 2 minors of M_pl be zero, i.e., the following constraints hold among arbitrary "
        "triplets of given images: [l_i^T R_i x_1][l_j^T T_j] − [l_i^T T_i][l_j^T R_j x_1] = 0 ∈ R, i, j = 2, …, m. "
        "(41) These are exactly the well-known point-line-line relationships among three views",
        f"For m = 3 … 4 with free x_1, l_i and generic cameras, the 2×2 minor of rows i < j of M_pl is {printed}, "
        "which equals Hartley–Zisserman's point–line–line form l_iᵀ(Σ_k x_1k T_k)l_j; and it vanishes identically on "
        "the images of a point with any lines through them (i = j gives 0 = 0).",
        ("field ℚ (polynomial identities)", "any lines through the point's images"),
        proof=lambda size: [s for m in range(3, size.views("mixed") + 1) for s in pll_steps(m, drop)],
        refute=search,
        note="The identification with the trifocal form holds with factor 1 (T_k = a_kb₄ᵀ − a₄b_kᵀ for the cameras "
             "[I|0], [R_i|T_i], [R_j|T_j]); the minors with i = j are zero (M_pl has one row per line).")


# --- lemma-4/lines-need-not-correspond ----------------------------------------------------------------------------


def correspondence_witness(seed: int) -> Witness:
    c, x, lines = intersection(4, 1)
    ring = c.ring
    point = cf.random_point(ring, random.Random(f"lemma-4/no-correspondence:{seed}"))
    cams = [reference(ring)] + c.motions
    planes = n_l(cams[1:], [ls[0] for ls in lines])  # l_iᵀΠ_i, i = 2, 3, 4
    return Witness("m = 4, random lines l_i = x_i × S_i through the images of p: rank M_pl = 1 while the "
                   "back-projected planes l_iᵀΠ_i (i = 2, 3, 4) have rank 3, so they meet only in p and no 3-D line "
                   "has these images",
                   ring, point, ranks=[("M_pl", mpl(x[0], lines, c.motions), 1), ("[l_iᵀΠ_i]_{i=2,3,4}", planes, 3)])


def lines_need_not_correspond() -> Claim:
    return Claim(
        "lemma-4/lines-need-not-correspond", "the lines need only pass through p",
        "However, here l_i and l_j do not have to be coimages of the same line in E³. Their preimages only have to "
        "intersect at the same point p.",
        "The kernel certificate of lemma-4/upper-bound holds for arbitrary S_i (any lines through the images, not "
        "one 3-D line); at m = 4 there are lines through p whose back-projected planes l_iᵀΠ_i (i = 2, 3, 4) have "
        "rank 3 (they are not the images of one 3-D line) and rank M_pl = 1.",
        ("field ℝ", "lines through the point's images, not necessarily of one 3-D line"),
        proof=lambda size: upper_steps(4, 1)[:1] + [correspondence_witness(size.seed)])


STATEMENT = Statement("lemma-4", "Rank condition for intersection", QUOTE,
                      (upper_bound(), generic_rank(), point_line_line(), lines_need_not_correspond()),
                      where="Section 3.3.2, eq. (40)")
