"""Theorem 1's case split and bounds, the instance a pattern names, and what a lower rank means.

Theorem 1: for any choice of D_1 and D_i^⊥ in eq. (50),
- case (51): if D_1 = l̂_1 and D_i^⊥ = x̂_i for some i ≥ 2, then 1 ≤ rank(M) ≤ 2;
- case (52): otherwise 0 ≤ rank(M) ≤ 1.
Corollary 7: appending the plane row (53) leaves the bounds unchanged.

The upper bound is the generic value for corresponding features; a rank above it means the features
do not correspond (Remark 2), a rank below it is one of the degenerate configurations of Section 5
(for the named matrices, Corollaries 2 and 4, Lemma 4 and Section 5.2).
"""

from __future__ import annotations

from dataclasses import dataclass

from mvrank.matrix import Pattern


@dataclass(frozen=True)
class Case:
    """Which case of Theorem 1 a pattern falls in and its rank bounds."""

    number: int  # 1 or 2, as numbered in Theorem 1
    equation: str  # "eq-51" or "eq-52"
    lower: int
    upper: int


CASE_51 = Case(1, "eq-51", 1, 2)
CASE_52 = Case(2, "eq-52", 0, 1)


def theorem_case(pattern: Pattern) -> Case:
    """Case (51) iff D_1 = l̂_1 and some D_i^⊥ contains x̂_i (i ≥ 2); otherwise case (52)."""
    if pattern.d1 == "line" and any("point" in view for view in pattern.rows):
        return CASE_51
    return CASE_52


def instance_name(pattern: Pattern) -> str:
    """The paper's name for the matrix a pattern builds, or "universal" (eq. 50) for other mixes.

    Occluded views (empty stacks) do not change the name (Remark 2).
    """
    kinds = {k for view in pattern.rows for k in view}
    single = all(len(view) <= 1 for view in pattern.rows)
    if pattern.d1 == "point" and kinds == {"point"} and single:
        return "M_p"
    if pattern.d1 == "line" and kinds == {"line"} and single:
        return "M_l"
    if pattern.d1 == "line" and kinds == {"point"} and single:
        return "M_lp"
    if pattern.d1 == "point" and kinds == {"line"}:
        return "M_pl"
    return "universal"


_EQUATIONS = {"M_p": "eq-16", "M_l": "eq-23", "M_lp": "eq-33", "M_pl": "eq-39", "universal": "eq-50"}


def instance_equation(pattern: Pattern) -> str:
    """Where the instance is defined: eq. (16), (23), (33), (39) or (50); eq. (44)/(53) with the plane row."""
    name = instance_name(pattern)
    if pattern.plane:
        return "eq-44" if name in ("M_p", "M_l") else "eq-53"
    return _EQUATIONS[name]


def reading(pattern: Pattern, rank: int) -> str:
    """What `rank` means for this pattern, in the paper's words (Sections 3 and 5)."""
    case = theorem_case(pattern)
    name = instance_name(pattern)
    if rank > case.upper:
        return ("rank above the bound of Theorem 1: the features do not correspond to one point/line "
                "configuration (Remark 2)")
    if rank == case.upper:
        return "generic rank: the features satisfy the incidence conditions (Section 5, case (a))"
    if pattern.plane and name in ("M_p", "M_l", "M_pl", "M_lp"):
        prefix = "with the plane row (Corollary 5/7): "
    else:
        prefix = ""
    if name == "M_p" and rank == 0:
        return prefix + ("M_p = 0: the point lies on the line through all camera centres; it is determined "
                         "only up to that line (Corollary 2, Fig. 2)")
    if name == "M_l" and rank == 0:
        return prefix + ("M_l = 0: the line and all camera centres lie on one plane; the line is determined "
                         "only up to that plane (Corollary 4, Fig. 3)")
    if name == "M_pl" and rank == 0:
        return prefix + ("M_pl = 0: every line's preimage plane contains o_1 and the ray of x_1, so the "
                         "point is determined only up to that ray (Lemma 4; Section 5.1, case (b))")
    if name == "M_lp" and rank == 1:
        return prefix + ("rank(M_lp) = 1: the point-line incidence is lost (Section 5.2, case (b), Fig. 10). "
                         "Note: the paper's reading (centres on the plane through o_1 normal to l_1, R_i⁻¹x_i "
                         "parallel and orthogonal to l_1) is not sufficient for rank 1: the generator kind "
                         "m-lp-paper-reading is a rank-2 witness")
    if case is CASE_51:
        return prefix + ("rank 1 in case (51): a degenerate configuration in which the point-line incidence "
                         "no longer holds (Section 5.2, case (b))")
    return prefix + ("M = 0: a degenerate configuration; the point is determined only up to the line through "
                     "the camera centres of its views and the line only up to the plane through the other "
                     "centres (Section 5.1, case (b), Fig. 8)")
