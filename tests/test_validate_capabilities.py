"""`CAPABILITIES` (mvrank.reference.protocol): a target that declares it has no minimal or nonlinear solvers has its
declines of those vectors counted apart ("declined as declared"), never as failures; everything else is judged as
before. Each property is checked where it could fail: no declaration, a declaration of True, a partial declaration,
a wrong answer, a decline outside the declared kinds, NotApplicable, and malformed declarations."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
import test_validate_eight_point as eight_point

from mvrank.reference import corpus, runner
from mvrank.reference.protocol import NotApplicable

NO_SOLVERS = {"minimal": False, "nonlinear": False}
MINIMAL, NONLINEAR = "minimal-sample", "nonlinear-sample"


@pytest.fixture(scope="module")
def two_view():
    return [corpus.family("two-view")]


def _run(docs, essential=eight_point.essential, **declared):
    target = runner.from_object("t", SimpleNamespace(essential=essential, **declared))
    return runner.validate(target, docs, progress=False)


def _flags(rows):
    return [set(r.vector["flags"]) for r in rows]


def test_declared_declines_are_not_failures(two_view):
    rep = _run(two_view, CAPABILITIES=NO_SOLVERS)
    assert not rep.failed, rep.table()
    declined = rep.declined_as_declared
    assert len(declined) == 6 and all(f & {MINIMAL, NONLINEAR} for f in _flags(declined))
    assert all(r.vector["result"] == "valid" for r in declined)
    assert rep.totals["passed"] == 11
    assert {r.judgement.extra["declared"] for r in declined} == {"minimal", "nonlinear"}
    assert "CAPABILITIES['minimal'] is False" in declined[0].judgement.reason


def test_declining_without_a_declaration_fails(two_view):
    rep = _run(two_view)
    assert len(rep.failed) == 6 and not rep.declined_as_declared
    assert all(f & {MINIMAL, NONLINEAR} for f in _flags(rep.failed))
    assert all("declares CAPABILITIES = {" in r.judgement.reason for r in rep.failed)  # says how to declare


def test_declaring_the_solver_and_declining_fails(two_view):
    rep = _run(two_view, CAPABILITIES={"minimal": True, "nonlinear": False})
    assert len(rep.failed) == 4 and all(MINIMAL in f for f in _flags(rep.failed))
    assert all("CAPABILITIES['minimal'] is True" in r.judgement.reason for r in rep.failed)
    assert len(rep.declined_as_declared) == 2 and all(NONLINEAR in f for f in _flags(rep.declined_as_declared))


def test_a_capability_left_out_is_claimed(two_view):
    rep = _run(two_view, CAPABILITIES={"minimal": False})
    assert len(rep.failed) == 2 and all(NONLINEAR in f for f in _flags(rep.failed))
    assert len(rep.declined_as_declared) == 4


def test_a_wrong_answer_fails_declared_or_not(two_view):
    transposed = _run(two_view, lambda x1, x2: [E.T for E in eight_point.essential(x1, x2)],
                      CAPABILITIES=NO_SOLVERS)
    assert any(f == {"generic"} for f in _flags(transposed.failed))
    assert all(r.judgement.residual is not None for r in transposed.failed)

    def guesses(x1, x2):  # answers the minimal samples it declares it cannot solve, wrongly
        return eight_point.essential(x1, x2) or [np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 0]])]

    rep = _run(two_view, guesses, CAPABILITIES=NO_SOLVERS)
    wrong = [r for r in rep.failed if MINIMAL in r.vector["flags"]]
    assert len(wrong) == 4 and not rep.declined_as_declared


def test_a_declaration_covers_only_its_own_vectors(two_view):
    rep = _run(two_view, lambda x1, x2: [], CAPABILITIES=NO_SOLVERS)  # declines everything
    generic = [r for r in rep.failed if _flags([r])[0] == {"generic"}]
    assert len(generic) == 6  # 8, 12 and 20 points: the declaration does not excuse these
    assert len(rep.declined_as_declared) == 6


def test_not_applicable_is_counted_apart(two_view):
    def essential(x1, x2):
        if len(x1) < 8:
            raise NotApplicable("this estimator takes 8 or more points")
        return eight_point.essential(x1, x2)

    rep = _run(two_view, essential)
    assert not rep.failed and not rep.declined_as_declared
    na = [r for r in rep.rows if r.judgement.outcome == "not-applicable" and r.task == "essential"]
    assert len(na) == 7 and {r.judgement.reason for r in na} == {"this estimator takes 8 or more points"}


def test_a_single_function_declares_by_attribute(two_view):
    def essential(x1, x2):
        return eight_point.essential(x1, x2)

    essential.CAPABILITIES = NO_SOLVERS  # type: ignore[attr-defined]
    rep = runner.validate(runner.from_object("f", essential), two_view, progress=False)
    assert not rep.failed and len(rep.declined_as_declared) == 6


@pytest.mark.parametrize(("declared", "message"), [
    (["minimal"], "CAPABILITIES must be a dict such as {'minimal': False, 'nonlinear': False}, not a list"),
    ({"minimum": False}, "CAPABILITIES: unknown capability 'minimum'; the known ones are 'minimal'"),
    ({"minimal": "no"}, "CAPABILITIES['minimal'] must be True or False, not 'no'"),
    ({"nonlinear": 0}, "CAPABILITIES['nonlinear'] must be True or False, not 0"),
])
def test_a_malformed_declaration_is_a_clear_error(declared, message):
    with pytest.raises(runner.TargetError) as err:
        runner.from_object("mine", SimpleNamespace(essential=eight_point.essential, CAPABILITIES=declared))
    assert str(err.value).startswith("mine: ") and message in str(err.value)


def test_not_applicable_declaration_is_checked():
    with pytest.raises(runner.TargetError, match=r"NOT_APPLICABLE: 'triangulation' is not a task of the protocol "
                                                 r"\(did you mean triangulate\?\)"):
        runner.from_object("mine", SimpleNamespace(essential=eight_point.essential,
                                                   NOT_APPLICABLE={"triangulation": "none"}))


def test_the_report_shows_the_declaration(two_view):
    rep = _run(two_view, CAPABILITIES=NO_SOLVERS)
    assert rep.table().splitlines()[0] == "target t (declares no minimal solvers and no nonlinear solvers)"
    md = runner.markdown([rep])
    assert "| two-view | `essential` | minimal-sample | 0 pass (4 declined as declared) |" in md
    assert md.splitlines()[-1].startswith("| **all** | | | 11 pass, 0 fail, 6 declined as declared, ")
    entry = rep.to_json()["target"]
    assert entry["capabilities"] == NO_SOLVERS and entry["declared"] == ["minimal", "nonlinear"]
    plain = _run(two_view).to_json()["target"]
    assert plain["capabilities"] == {"minimal": True, "nonlinear": True} and plain["declared"] == []
