"""Remark 2 (occlusion; mismatches).

    omitted row groups and lines put in place of an occluded point keep Theorem 1's rank conditions, and
    mismatched features violate them (generically).

Main results, each a claim of `STATEMENT`:
- ``remark-2/occlusion``: M with some views omitted obeys the bounds of Theorem 1 for the pattern that is left
  (the kernel certificates are row group by row group, and fewer rows cannot raise the rank); the generic rank is
  still attained;
- ``remark-2/lines-for-point``: rows lᵀ of lines through the point in place of x̂_i keep the kernels [1, W]ᵀ
  (D_1 = x_1) and [w_l, w_X] (D_1 = l̂_1);
- ``remark-2/mismatch`` (holds generically): free (mismatched) features give rank above the bound — M_p from
  m = 2, M_l, M_lp and M_pl from m = 3 — but not every mismatch is caught (a point moved along its epipolar line
  in two views; lines and point-on-line in two views never).
"""

from __future__ import annotations

import random

from mvrank.linalg import Vector, cross, matvec, transpose
from mvrank.matrix import Pattern, m_p, multiple_view_matrix
from mvrank.proofs import theorem_1 as t1
from mvrank.proofs.claims import Claim, Size, Statement
from mvrank.proofs.kernel import Ring, Step, Sweep, Uses, Witness
from mvrank.proofs.searches import rank_search
from mvrank.symbolic.symbols import symbol_names, symbolic_inputs
from mvrank.theorem import theorem_case

QUOTE = ("If any feature is occluded in a particular view, the corresponding row (or a group of rows) is simply "
         "omitted from M; or if only the point is occluded but not the entire line(s) on which the point lies, "
         "then simply replace the missing image of the point by the corresponding image(s) of the line(s). In "
         "either case, the overall rank condition on M remains unaffected. In fact, the rank condition on M gives "
         "a very effective criterion to tell whether or not a set of (mixed) features indeed corresponds one to "
         "another. If the features are miss-matched, either due to occlusion or to errors while establishing "
         "correspondences, the rank condition will be violated.")


def _bound(c: t1.Config, text: str) -> tuple[int, int]:
    case = theorem_case(t1.pattern(c, text))
    return case.lower, case.upper


# --- remark-2/occlusion ----------------------------------------------------------------------------------------


def occluded_patterns(m: int) -> list[str]:
    """Occluded variants of M_p, M_l, M_lp and a mixed pattern (view 3 omitted; for m = 3 also view 2)."""
    def occlude(views: list[str], k: int) -> list[str]:
        return [("-" if i == k else v) for i, v in enumerate(views)]

    rest = m - 1
    bases = [["x"] + ["x"] * rest, ["l"] + ["L"] * rest, ["l"] + ["x"] * rest, ["l"] + (["x+l", "L"] * m)[:rest],
             ["x"] + (["l", "x+l"] * m)[:rest]]
    out = []
    for base in bases:
        out.append("/".join(base[:1] + occlude(base[1:], 1)))
    out.append("/".join(["l", "x"] + ["-"] * (rest - 1)))  # only one point view left: still case (51)
    out.append("/".join(["l", "-"] + ["L"] * (rest - 1)))  # the point views all omitted: now case (52)
    return out


def occlusion_steps(size: Size, drop: int = 0) -> list[Step]:
    steps: list[Step] = []
    for m in range(3, size.views("mixed") + 1):
        c = t1.config(m)
        for text in occluded_patterns(m):
            _, upper = _bound(c, text)
            steps.append(t1.kernel_step(c, text, upper - drop))
            steps.append(t1.generic_witness(f"occluded views: rank {upper - drop} (the bound of the pattern left)",
                                            m, text, upper - drop, size.seed))
    return steps


def occlusion(drop: int = 0) -> Claim:
    def search(size: Size) -> list[Step]:
        bounds: dict[str, tuple[int, int]] = {}

        def build(m: int):
            c = t1.config(m)
            mats = {}
            for text in occluded_patterns(m):
                bounds[text] = _bound(c, text)
                mats[text] = t1.matrix(c, text)
            return c.ring, mats

        return [rank_search(f"random exact configurations with occluded views: the bounds of Theorem 1 (− {drop}) "
                            "for the pattern left", build, list(range(3, size.views("mixed") + 1)),
                            lambda r, m: all(bounds[t][0] <= v <= bounds[t][1] - drop for t, v in r.items()),
                            size.trials, size.seed, t1.generic_point)]

    return Claim(
        "remark-2/occlusion", "omitting occluded views keeps the rank condition", QUOTE,
        "For every m ≥ 3 and every pattern with some views omitted (empty stacks): rank M obeys the bounds of "
        "Theorem 1 for the pattern that is left, and attains its upper bound generically; in case (51) at least one "
        "x̂_i row must be left, else the pattern is in case (52).",
        ("corresponding features (a point on a line, lines through the point)", "field ℝ", "l_1 ≠ 0"),
        proof=lambda size: occlusion_steps(size, drop) + [
            Uses("every pattern with omitted views: the kernel certificate is row group by row group",
                 "theorem-1/case-51-upper"),
            Uses("every pattern with omitted views: the kernel certificate is row group by row group",
                 "theorem-1/case-52-upper")],
        refute=search,
        evidence=lambda size: [Sweep("occluded points and lines", ["occluded-points", "occluded-lines"],
                                     size.scenes, size.seed)],
        note="'Unaffected' holds for the upper bound (a submatrix of rows has rank ≤). The lower bound of case (51) "
             "needs one x̂_i row left: omit every point view of M_lp-like patterns and the pattern is M_l-like, in "
             "case (52), where rank 0 is possible. M with one view left still has the generic rank of its case.")


# --- remark-2/lines-for-point --------------------------------------------------------------------------------


def replaced_patterns(m: int) -> list[str]:
    """x̂_i replaced by one or two lines through the point: x/x/l/…, x/l+l/x/…, l/x/l+l/…, l/l/x/…"""
    rest = m - 1

    def put(d1: str, k: int, token: str) -> str:
        views = ["x"] * rest
        views[k] = token
        return "/".join([d1] + views)

    return [put("x", 1, "l"), put("x", 0, "l+l"), put("l", 1, "l+l"), put("l", 0, "l")]


def lines_for_point_steps(size: Size, bound_drop: int = 0) -> list[Step]:
    steps: list[Step] = []
    for m in range(3, size.views("mixed") + 1):
        c = t1.config(m, per_view=2)
        for text in replaced_patterns(m):
            bound = (2 if text[0] == "l" else 1) - bound_drop
            steps.append(t1.kernel_step(c, text, bound))
            steps.append(t1.generic_witness(f"lines in place of the point: rank {bound} as before", m, text, bound,
                                            size.seed))
    return steps


def _replacement_evidence(size: Size) -> list[Step]:
    c = t1.config(3, per_view=2)
    pt = t1.generic_point(c.ring, random.Random(f"remark-2/lines-for-point:{size.seed}"))
    return [Witness("every x̂_i of l/x/x replaced by coimages of OTHER lines through p (l/l/l): rank 2, above the "
                    "bound 1 of case (52) for the new pattern (the case (51) bound 2 of l/x/x still holds); with "
                    "coimages of L itself (l/L/L) the rank is 1", c.ring, pt,
                    ranks=[("l/l/l", t1.matrix(c, "l/l/l"), 2), ("l/L/L", t1.matrix(c, "l/L/L"), 1),
                           ("l/x/x", t1.matrix(c, "l/x/x"), 2)])]


def lines_for_point(bound_drop: int = 0) -> Claim:
    return Claim(
        "remark-2/lines-for-point", "lines through an occluded point keep the rank condition", QUOTE,
        "For every m ≥ 3: replacing rows x̂_i (i ≥ 2) by coimages lᵀ of one or more lines through the point keeps "
        "rank M ≤ 1 when D_1 = x_1 and rank M ≤ 2 when D_1 = l̂_1 (the bound of the original pattern), and the "
        "generic rank; when D_1 = l̂_1 and every x̂_i is replaced, rank ≤ 1 (case (52) of the new pattern) needs the "
        "new coimages to be those of L itself.",
        ("corresponding features", "field ℝ", "l_1 ≠ 0", "the replacing lines pass through the point"),
        proof=lambda size: lines_for_point_steps(size, bound_drop) + [
            Uses("lines of L in place of every point: case (52) with D_1 = l̂_1", "theorem-1/case-52-upper")],
        evidence=_replacement_evidence,
        note="Two precisions the remark leaves out. (1) Replacing x_1 (view 1) by l̂_1 moves the pattern from case "
             "(52) to case (51), so the bound becomes 2: 'unaffected' holds only for views i ≥ 2. (2) With D_1 = l̂_1, "
             "once every x̂_i is replaced the pattern is in case (52), whose bound 1 holds only if the new coimages "
             "are of L itself; coimages of other lines through p give rank 2 (the evidence witness), which still "
             "meets the old bound 2 but not Theorem 1's bound for the new M.")


# --- remark-2/mismatch ---------------------------------------------------------------------------------------

# name, D_1, rows, family, the first m with a constraint, Theorem 1's bound, the generic rank of free features
# (the columns R_iD_1 span at most rank D_1 = 1 or 2 dimensions, plus the T column; at most m − 1 rows for lines).
MISMATCH = (("M_p", "point", "point", "points", 2, 1, lambda m: 2),
            ("M_l", "line", "line", "lines", 3, 1, lambda m: min(m - 1, 3)),
            ("M_lp", "line", "point", "mixed", 3, 2, lambda m: 3 if m > 2 else 2),
            ("M_pl", "point", "line", "mixed", 3, 1, lambda m: min(m - 1, 2)))


def free_witness(text: str, pat: Pattern, rank: int, seed: int, refutes: bool = False) -> Witness:
    """M of free features (names of mvrank.symbolic.symbols: x{i}_c, l{i}_c) at a seeded rational point."""
    ring = Ring(symbol_names(pat))
    M = multiple_view_matrix(*symbolic_inputs(pat, ring))
    pt = t1.generic_point(ring, random.Random(f"remark-2:{seed}:{pat.text()}"))
    return Witness(f"{text} ({pat.text()})", ring, pt, ranks=[("M", M, rank)], refutes=refutes)


def mismatch_steps(size: Size, first: dict[str, int] | None = None) -> list[Step]:
    first = first or {}
    steps: list[Step] = []
    for name, d1, kind, family, low, bound, generic in MISMATCH:
        for m in range(first.get(name, low), size.views(family) + 1):
            pat = Pattern(d1, tuple((kind,) for _ in range(m - 1)))
            rank = max(bound + 1, generic(m))  # the claim: above the bound; the value: the generic rank
            steps.append(free_witness(f"m = {m}: free features, rank {name} = {rank} > {bound}", pat, rank,
                                      size.seed))
    return steps


def _epipolar_witnesses(size: Size) -> list[Step]:
    """x_1 of p, x_2 of another point q in the epipolar plane (o_1, o_2, p): not caught in two views, caught by a
    third view."""
    out: list[Step] = []
    for m, rank in ((2, 1), (3, 2)):
        ring = Ring(symbol_names(Pattern("point", tuple(("point",) for _ in range(m - 1)))))
        rng = random.Random(f"remark-2/epipolar:{size.seed}")
        base = t1.generic_point(ring, rng)
        p: Vector = [base[f"x1_{c}"] for c in (1, 2, 3)]  # the point p = [x_1, 1]
        cams = [ring.camera(i) for i in range(2, m + 1)]
        R2 = [[base[f"R2_{r}{c}"] for c in (1, 2, 3)] for r in (1, 2, 3)]
        T2 = [base[f"T2_{r}"] for r in (1, 2, 3)]
        o2 = [-v for v in matvec(transpose(R2), T2)]  # the centre of view 2 (R_2 a rotation)
        q = [2 * a + b / 2 for a, b in zip(p, o2, strict=True)]  # in the plane of o_1 = 0, o_2 and p
        pt = dict(base)
        pt.update({f"x1_{c + 1}": p[c] for c in range(3)})
        x2 = [a + b for a, b in zip(matvec(R2, q), T2, strict=True)]
        pt.update({f"x2_{c + 1}": x2[c] for c in range(3)})
        for i in range(3, m + 1):
            Ri = [[base[f"R{i}_{r}{c}"] for c in (1, 2, 3)] for r in (1, 2, 3)]
            xi = [a + base[f"T{i}_{r + 1}"] for r, a in enumerate(matvec(Ri, p))]
            pt.update({f"x{i}_{c + 1}": xi[c] for c in range(3)})
        x1, x2s = ring.vec("x1"), ring.vec("x2")
        true2 = [a + b for a, b in zip(matvec(cams[0].R, x1), cams[0].T, strict=True)]
        M = m_p([ring.vec(f"x{i}") for i in range(1, m + 1)], cams)
        out.append(Witness(f"m = {m}: x_2 the image of q ≠ p in the epipolar plane of x_1 (q = 2p + o_2/2): "
                           + ("rank M_p = 1, the mismatch is NOT caught" if m == 2 else
                              "a third view of p catches it: rank M_p = 2"), ring, pt,
                           ranks=[("M_p", M, rank)],
                           nonzero=[("(x_2 × (R_2x_1 + T_2))_1: x_2 is not the image of p", cross(x2s, true2)[0])]))
    for pat, rank in ((Pattern("line", (("line",),)), 1), (Pattern("line", (("point",),)), 2),
                      (Pattern("point", (("line",),)), 1)):
        out.append(free_witness("m = 2: free features are never caught (no two-view constraint): rank at the bound",
                                pat, rank, size.seed))
    return out


MISMATCH_KINDS = ("mismatched-points", "mismatched-lines", "mismatched-point-on-line", "mismatched-plane",
                  "moved-points", "moved-lines", "moved-point-on-line")


def mismatch(first: dict[str, int] | None = None) -> Claim:
    return Claim(
        "remark-2/mismatch", "mismatched features violate the rank condition (generically)", QUOTE,
        "For generic mismatched (free, non-corresponding) features the rank exceeds Theorem 1's bound: rank M_p = 2 "
        "for m ≥ 2, rank M_l = min(m − 1, 3), rank M_lp = 3 and rank M_pl = 2 for m ≥ 3 (a nonzero minor at one "
        "rational point is a nonzero polynomial, so this holds on a dense open set; a submatrix of the first views "
        "carries it to every larger m).",
        ("field ℚ/ℝ", "generic mismatches"), sense="holds-generically",
        proof=lambda size: mismatch_steps(size, first),
        evidence=lambda size: _epipolar_witnesses(size) + [
            Sweep("mismatched and moved features", list(MISMATCH_KINDS), size.scenes, size.seed)],
        note="Literally ('will be violated' for every mismatch) false: in two views a point matched to any point on "
             "the epipolar line of x_1 is not caught (rank M_p = 1), and two-view M_l (one row), M_pl (one row) and "
             "M_lp (3×4 with rank x̂_2 = 2) cannot exceed their bounds at all. True generically, and from m = 3 "
             "for lines and point-on-line.")


STATEMENT = Statement("remark-2", "Occlusion", QUOTE, (occlusion(), lines_for_point(), mismatch()),
                      where="Section 4, Remark 2")
