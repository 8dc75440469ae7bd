"""Theorem 1's case split from the pattern alone, and the instance names."""

import pytest

from mvrank.matrix import Pattern
from mvrank.theorem import CASE_51, CASE_52, instance_equation, instance_name, reading, theorem_case

P, L = "point", "line"


@pytest.mark.parametrize(("d1", "rows", "case", "name"), [
    (P, ((P,), (P,)), CASE_52, "M_p"),
    (L, ((L,), (L,)), CASE_52, "M_l"),
    (L, ((P,), (P,)), CASE_51, "M_lp"),
    (P, ((L,), (L,)), CASE_52, "M_pl"),
    (P, ((L, L), (L, L)), CASE_52, "M_pl"),
    (P, ((L,), (L,), (L,), (P,), (P,)), CASE_52, "universal"),  # eq. (55)
    (L, ((P,), (P,), (P,), (L,)), CASE_51, "universal"),  # eq. (59)
    (L, ((L,), (L, P)), CASE_51, "universal"),  # one x̂_i is enough for case (51)
    (P, ((P, L, L, L),), CASE_52, "universal"),  # eq. (60)
    (L, ((), (L,)), CASE_52, "M_l"),  # an occluded view does not change the case or the name
    (L, ((), (P,)), CASE_51, "M_lp"),
])
def test_case_split(d1, rows, case, name):
    pat = Pattern(d1, rows)
    assert theorem_case(pat) is case
    assert instance_name(pat) == name


def test_bounds_and_equations():
    assert (CASE_51.lower, CASE_51.upper, CASE_51.equation) == (1, 2, "eq-51")
    assert (CASE_52.lower, CASE_52.upper, CASE_52.equation) == (0, 1, "eq-52")
    assert instance_equation(Pattern(P, ((P,),), plane=True)) == "eq-44"
    assert instance_equation(Pattern(L, ((P,),), plane=True)) == "eq-53"
    assert instance_equation(Pattern(L, ((P,),))) == "eq-33"


def test_readings():
    assert "Remark 2" in reading(Pattern(P, ((P,),)), 2)
    assert "Corollary 2" in reading(Pattern(P, ((P,),)), 0)
    assert "Corollary 4" in reading(Pattern(L, ((L,),)), 0)
    assert "not sufficient" in reading(Pattern(L, ((P,),)), 1)
    assert "generic" in reading(Pattern(L, ((P,),)), 2)
    assert "Corollary 5/7" in reading(Pattern(P, ((P,),), plane=True), 0)
