"""The reference checks (issue 11): the corpus, the judge, the runner, the CLI and `mvrank.testing`.

Every claimed property is exercised where it could fail: the exact reference passes every vector; the NumPy
reference (a correct float64 implementation) meets the stated tolerance on every vector it answers; each
deliberately broken callable fails at least one vector that the correct one passes; bad corpus files and bad
targets are clear errors."""

from __future__ import annotations

import copy
import json
import sys
from fractions import Fraction

import numpy as np
import pytest
from broken_targets import BROKEN

from mvrank.cli import main
from mvrank.reference import corpus, runner
from mvrank.reference.commands import CorpusFileError, read_corpus
from mvrank.reference.flags import NOTES
from mvrank.reference.judge import judge
from mvrank.reference.protocol import FAMILIES, TASKS
from mvrank.schemas import validator
from mvrank.testing import Case, assert_rank_conditions, check_case, reference_cases


@pytest.fixture(scope="module")
def docs():
    return list(corpus.corpus(0))


@pytest.fixture(scope="module")
def numpy_report(docs):
    return runner.validate(runner.load_target("mvrank.reference.numpy_reference"), docs, progress=False)


def _failed_ids(report):
    return {(r.family, r.vector["tcId"]) for r in report.failed}


# --- the corpus ------------------------------------------------------------------------------------------------

def test_same_seed_byte_identical_and_another_seed_differs(tmp_path):
    a, b, c = tmp_path / "a", tmp_path / "b", tmp_path / "c"
    corpus.write_corpus(a, 3)
    corpus.write_corpus(b, 3)
    corpus.write_corpus(c, 4)
    names = sorted(p.name for p in a.iterdir())
    assert names == sorted([*(f"{f}.json" for f in FAMILIES), "vectors.schema.json"])
    for n in names:
        assert (a / n).read_bytes() == (b / n).read_bytes(), n
    assert any((a / f"{f}.json").read_bytes() != (c / f"{f}.json").read_bytes() for f in FAMILIES)


def test_schema_validates_every_file_and_rejects_a_broken_one(tmp_path, docs):
    check = validator("mvrank.reference", "vectors.schema.json")
    for d in docs:
        assert not list(check.iter_errors(d)), d["family"]
    bad = copy.deepcopy(docs[1])
    bad["testGroups"][0]["tests"][0]["result"] = "maybe"
    assert list(check.iter_errors(bad))
    bad = copy.deepcopy(docs[1])
    bad["testGroups"][0]["tests"][0]["input"]["x1"][0][0] = "1.5"  # not an exact rational string
    assert list(check.iter_errors(bad))


def test_every_vector_is_well_formed(docs):
    seen_tasks = set()
    for d in docs:
        ids = [v["tcId"] for g in d["testGroups"] for v in g["tests"]]
        assert ids == list(range(1, len(ids) + 1)) and d["numberOfTests"] == len(ids)
        for g in d["testGroups"]:
            assert TASKS[g["task"]].family == d["family"]
            seen_tasks.add(g["task"])
            for v in g["tests"]:
                assert v["flags"] and all(f in d["notes"] and f in NOTES for f in v["flags"])
                assert set(v["float"]) <= set(v["input"])
                for k, val in v["float"].items():  # the float rendering is the correctly rounded exact value
                    ex = np.vectorize(lambda s: float(Fraction(s)))(np.array(v["input"][k], dtype=object))
                    assert np.array_equal(np.array(val, dtype=float), ex.astype(float)), (d["family"], k)
    assert seen_tasks == set(TASKS)


def test_results_cover_valid_invalid_acceptable(docs):
    results = {v["result"] for d in docs for g in d["testGroups"] for v in g["tests"]}
    assert results == {"valid", "invalid", "acceptable"}


def test_expected_ranks_are_the_paper_s(docs):
    by = {(d["family"], g["task"], tuple(v["flags"])): v for d in docs for g in d["testGroups"] for v in g["tests"]}
    baseline = next(v for k, v in by.items() if k[1] == "essential" and "point-on-baseline" in k[2])
    assert baseline["expected"]["rank"]["ranks"][0] == 0 and set(baseline["expected"]["rank"]["ranks"][1:]) == {1}
    mism = [v for k, v in by.items() if k[1] == "point_track" and "mismatched" in k[2]]
    assert mism and all(v["expected"]["rank"]["rank"] == 2 and v["result"] == "invalid" for v in mism)
    coplanar = next(v for k, v in by.items() if k[1] == "line_track" and "line-coplanar-centres" in k[2])
    assert coplanar["expected"]["rank"]["rank"] == 0 and coplanar["result"] == "valid"
    tri = [v for k, v in by.items() if k[1] == "triangulate" and "point-on-baseline" in k[2]]
    assert tri[0]["expected"]["kernel_dimension"] == 2 and tri[0]["result"] == "acceptable"


def test_vectors_command_is_fast_enough_to_run_here(tmp_path, capsys):
    assert main(["vectors", "--out", str(tmp_path / "v"), "--seed", "1"]) == 0
    out = capsys.readouterr().out
    assert out.count("wrote ") == len(FAMILIES) + 1
    assert json.loads((tmp_path / "v" / "two-view.json").read_text())["seed"] == 1


# --- the references --------------------------------------------------------------------------------------------

def test_exact_reference_passes_every_vector(docs):
    report = runner.validate(runner.load_target("exact"), docs, progress=False)
    assert not report.failed, report.table()
    assert all(r.judgement.outcome == "passed" for r in report.rows)
    answered = [r for r in report.rows if r.judgement.residual is not None and r.vector["result"] != "invalid"]
    assert answered and all(r.judgement.residual == 0.0 for r in answered)  # exact answers: residual exactly 0
    assert len(report.rows) == sum(d["numberOfTests"] for d in docs)


def test_numpy_reference_meets_the_tolerance_where_it_answers(numpy_report):
    """A correct float64 implementation passes every vector but the minimal and sub-linear samples, which it
    declines as it declares (CAPABILITIES: no minimal, no nonlinear solvers): nothing fails."""
    assert not numpy_report.failed, numpy_report.table()
    declined = numpy_report.declined_as_declared
    assert len(declined) == 13
    for r in declined:
        assert {"minimal-sample", "nonlinear-sample"} & set(r.vector["flags"]), r.to_json()
        assert r.vector["result"] == "valid" and r.judgement.reason.startswith("declined"), r.to_json()
    assert numpy_report.totals == {"passed": 136, "declined-as-declared": 13}
    answered = [r for r in numpy_report.rows if r.judgement.residual is not None and r.vector["result"] == "valid"
                and r.task != "trifocal"]
    assert answered and max(r.judgement.residual for r in answered) < 1e-10


@pytest.mark.parametrize("name", sorted(BROKEN))
def test_each_broken_callable_is_caught(name, docs, numpy_report):
    report = runner.validate(runner.from_object(name, BROKEN[name]), docs, progress=False)
    assert not numpy_report.failed
    caught = _failed_ids(report) - _failed_ids(numpy_report)
    assert caught, f"{name} passed every vector the correct implementation passes"
    # caught by its mistake, not by declining a sample it declares it cannot solve
    assert not [r for r in report.failed if {"minimal-sample", "nonlinear-sample"} & set(r.vector["flags"])
                and r.judgement.reason.startswith("declined")], name


def test_which_flags_catch_which_mistake(docs):
    def flags(name):
        rep = runner.validate(runner.from_object(name, BROKEN[name]), docs, progress=False)
        return {f for r in rep.failed for f in r.vector["flags"]}

    assert "baseline-two-views" in flags("drops_a_view")
    assert "h33-zero" in flags("h33_normalised")
    assert "cheirality" in flags("sign_flipped_t")
    assert "four-fold" in flags("two_of_four")
    assert {"mismatched", "moved"} <= flags("always_true")
    assert "generic" in flags("transposed_essential")


# --- the judge -------------------------------------------------------------------------------------------------

def _vector(docs, task, flag="generic"):
    return next((d["family"], v) for d in docs for g in d["testGroups"] if g["task"] == task for v in g["tests"]
                if flag in v["flags"])


def test_judge_refuses_non_finite_and_malformed(docs):
    _, v = _vector(docs, "homography")
    H = np.eye(3)  # a homography, but not this plane's
    assert judge("homography", v, np.full((3, 3), np.nan)).outcome == "failed"
    assert "non-finite" in judge("homography", v, np.full((3, 3), np.nan)).reason
    assert "shape" in judge("homography", v, np.zeros((3, 4))).reason
    assert judge("homography", v, H).outcome == "failed"


def test_judge_accepts_the_expected_answer_at_any_scale(docs):
    _, v = _vector(docs, "essential")
    E = np.array([[float(Fraction(e)) for e in row] for row in v["expected"]["E"]])
    for s in (1.0, -3.5, 1e-6):
        assert judge("essential", v, [s * E]).outcome == "passed"
    assert judge("essential", v, [E + 1e-6]).outcome == "failed"


def test_declining_a_valid_vector_fails_and_an_acceptable_one_passes(docs):
    target = runner.Target("decliner", "", {"homography": lambda x1, x2: None})
    fam, valid = _vector(docs, "homography")
    _, acceptable = _vector(docs, "homography", "collinear-points")
    assert runner.run_vector(target, fam, "homography", valid).judgement.outcome == "failed"
    assert runner.run_vector(target, fam, "homography", acceptable).judgement.outcome == "passed"
    raiser = runner.Target("raiser", "", {"homography": lambda x1, x2: 1 / 0})
    row = runner.run_vector(raiser, fam, "homography", valid)
    assert row.judgement.outcome == "failed" and "ZeroDivisionError" in row.exception


def test_a_singular_h_on_collinear_points_fails(docs):
    _, v = _vector(docs, "homography", "collinear-points")
    rank_one = np.outer([1.0, 2.0, 3.0], [0.5, -1.0, 2.0])
    j = judge("homography", v, rank_one)
    assert j.outcome == "failed" and "singular H" in j.reason


# --- targets and the CLI ---------------------------------------------------------------------------------------

def test_missing_library_is_reported_not_applicable(monkeypatch, docs):
    real = __import__("importlib").import_module

    def fake(name, *a, **k):
        if name == "mvrank.reference.targets.poselib":
            raise ImportError("No module named 'poselib'")
        return real(name, *a, **k)

    monkeypatch.setattr("importlib.import_module", fake)
    t = runner.load_target("poselib")
    assert t.missing and "not installed" in t.missing
    rep = runner.validate(t, docs, progress=False)
    assert {r.judgement.outcome for r in rep.rows} == {"not-applicable"}
    assert "not installed" in rep.table()


def test_callable_errors_are_clear(capsys):
    assert main(["validate", "--callable", "no_such_module_xyz:f"]) == 2
    assert "--callable no_such_module_xyz:f: no module named 'no_such_module_xyz'" in capsys.readouterr().err
    assert main(["validate", "--callable", "json"]) == 2
    assert "--callable json: module json offers none of the protocol's tasks" in capsys.readouterr().err
    assert main(["validate", "--callable", "json:dumps"]) == 2
    assert "--callable json:dumps: the function dumps() is not a task of the protocol" in capsys.readouterr().err
    assert main(["validate", "nonsense"]) == 2
    assert "unknown target 'nonsense'" in capsys.readouterr().err
    assert main(["validate"]) == 2


def test_validate_cli_exit_status_and_json(tmp_path, capsys):
    out = tmp_path / "r.json"
    n = corpus.family("planes")["numberOfTests"]
    assert main(["validate", "exact", "--families", "planes", "--out", str(out)]) == 0
    assert f"total: {n} passed, 0 failed" in capsys.readouterr().out
    rep = json.loads(out.read_text())
    assert rep["format"] == "mvrank-validate/2" and len(rep["targets"]) == 1
    assert rep["targets"][0]["totals"] == {"passed": n, "failed": 0, "declined_as_declared": 0, "not_applicable": 0}
    assert main(["validate", "--callable", "broken_targets:h33_normalised", "--families", "planes", "--json"]) == 1
    data = json.loads(capsys.readouterr().out)
    failed = [r for r in data["targets"][0]["results"] if r["outcome"] == "failed"]
    assert len(failed) == 1 and failed[0]["flags"] == ["h33-zero"] and "ZeroDivisionError" in failed[0]["exception"]


def test_validate_reads_a_written_corpus_and_rejects_a_corrupted_one(tmp_path, capsys):
    d = tmp_path / "v"
    corpus.write_corpus(d, 0, ("planes",))
    assert main(["validate", "exact", "--vectors", str(d)]) == 0
    capsys.readouterr()
    doc = json.loads((d / "planes.json").read_text())
    doc["testGroups"][0]["tests"][2]["tolerance"] = -1
    (d / "planes.json").write_text(json.dumps(doc))
    with pytest.raises(CorpusFileError, match=r"planes.json: testGroups\[0\].tests\[2\].tolerance: -1 is less than"):
        read_corpus(d)
    assert main(["validate", "exact", "--vectors", str(d)]) == 2
    assert "planes.json" in capsys.readouterr().err
    (d / "planes.json").write_text("{not json")
    assert main(["validate", "exact", "--vectors", str(d)]) == 2
    assert "cannot read" in capsys.readouterr().err


def test_markdown_table_has_a_column_per_target(docs):
    reps = [runner.validate(runner.load_target(s), docs, ("planes",), progress=False)
            for s in ("exact", "broken_targets:h33_normalised")]
    md = runner.markdown(reps)
    assert md.splitlines()[0].count("|") == 3 + 2 + 1
    assert "| planes | `homography` | h33-zero | 1 pass | 0 pass, **1 fail** |" in md


@pytest.mark.parametrize("library", runner.LIBRARIES)
def test_library_runs_cover_every_vector(library, docs):
    pytest.importorskip({"opencv": "cv2"}.get(library, library))
    target = runner.load_target(library)
    rep = runner.validate(target, docs, progress=False)
    assert len(rep.rows) == sum(d["numberOfTests"] for d in docs)
    assert not [r for r in rep.failed if r.judgement.reason.startswith("malformed")], "adapter shape bug"
    for r in rep.rows:
        if r.judgement.outcome == "not-applicable":
            assert r.judgement.reason


# --- mvrank.testing --------------------------------------------------------------------------------------------

_CAMS = [[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]], [[1, 0, 0, -1], [0, 1, 0, 0], [0, 0, 1, 0]],
         [[1, 0, 0, 0], [0, 1, 0, -1], [0, 0, 1, Fraction(1, 2)]]]


def _proj(P, X):
    x = [sum(Fraction(P[i][j]) * X[j] for j in range(4)) for i in range(3)]
    return [x[0] / x[2], x[1] / x[2]]


def test_assert_rank_conditions_exact_float_and_noise():
    X, Y = [Fraction(1, 3), Fraction(2, 5), 4, 1], [-1, Fraction(1, 7), 5, 1]
    t1, t2 = [_proj(P, X) for P in _CAMS], [_proj(P, Y) for P in _CAMS]
    reports = assert_rank_conditions(_CAMS, [t1, t2, {0: t1[0], 2: t1[2]}, [t1[0], None, t1[2]]])
    assert [r["verdict"] for r in reports] == ["holds"] * 4 and reports[0]["exact"]
    with pytest.raises(AssertionError, match=r"track 1 .*violated.*rank=2"):
        assert_rank_conditions(_CAMS, [t1, [t1[0], t2[1], t1[2]]])
    fc = np.array(_CAMS, dtype=float)
    assert_rank_conditions(fc, [np.array(t1, float), np.array(t2, float)])
    with pytest.raises(AssertionError, match="violated"):
        assert_rank_conditions(fc, [np.array([t1[0], t2[1], t1[2]], float)])
    K = np.array([[500, 0, 320], [0, 500, 240], [0, 0, 1.0]])
    pc = [K @ np.array(P, float) for P in _CAMS]
    rng = np.random.default_rng(0)
    px = [[(K @ np.append(np.array(p, float), 1))[:2] + rng.normal(0, 0.5, 2) for p in t] for t in (t1, t2)]
    assert_rank_conditions(pc, px, noise_px=1.0, allow_undecided=True)
    with pytest.raises(AssertionError, match="do not correspond"):
        assert_rank_conditions(pc, [[px[0][0], px[1][1], px[0][2]]], noise_px=1.0)


def test_assert_rank_conditions_bad_input():
    with pytest.raises(ValueError, match=r"tracks\[0\]: seen in 1 view"):
        assert_rank_conditions(_CAMS, [{0: [0, 0]}])
    with pytest.raises(ValueError, match=r"tracks\[0\]: view 5 is not one of the 3 cameras"):
        assert_rank_conditions(_CAMS, [{0: [0, 0], 5: [1, 1]}])
    with pytest.raises(ValueError, match=r"tracks\[0\]\[1\]: an image point"):
        assert_rank_conditions(_CAMS, [{0: [0, 0], 1: [1, 1, 1, 1]}])
    with pytest.raises(ValueError, match="kind"):
        assert_rank_conditions(_CAMS, [], kind="planes")


def test_reference_cases_parametrise_over_the_corpus():
    cases = reference_cases(families=["planes"])
    assert len(cases) == corpus.family("planes")["numberOfTests"] and all(isinstance(c, Case) for c in cases)
    assert str(cases[0]).startswith("planes/homography/1-")
    with pytest.raises(ValueError, match="unknown family"):
        reference_cases(families=["nope"])


_EXAMPLE = reference_cases(families=["structure", "planes"])


@pytest.mark.parametrize("case", _EXAMPLE, ids=str)
def test_documented_example_runs_the_numpy_reference(case):
    from mvrank.reference import numpy_reference

    check_case(numpy_reference, case)


def test_check_case_fails_with_evidence_and_skips_what_is_not_offered():
    case = next(c for c in reference_cases(families=["planes"]) if "h33-zero" in c.vector["flags"])
    with pytest.raises(AssertionError, match=r"h33-zero.*(ZeroDivisionError|declined)"):
        check_case(BROKEN["h33_normalised"], case)
    tri = reference_cases(families=["structure"])[0]
    with pytest.raises(pytest.skip.Exception, match="offers no triangulate"):
        check_case(BROKEN["h33_normalised"], tri)


def test_protocol_documents_every_task():
    import mvrank.reference.protocol as protocol

    for name in TASKS:
        assert name in (protocol.__doc__ or ""), name
    assert sys.modules["mvrank.reference.protocol"] is protocol


def test_conventions_are_mapped_not_assumed(docs, capsys):
    """A correct camera-to-world / xyzw implementation passes with --poses/--rotation and fails without them."""
    from mvrank.reference.conventions import Conventions, matrix_to_quaternion, quaternion_to_matrix

    rng = np.random.default_rng(5)
    for _ in range(20):
        q = rng.normal(size=4)
        R = quaternion_to_matrix(*q)
        assert np.allclose(R @ R.T, np.eye(3)) and np.isclose(np.linalg.det(R), 1)
        assert np.allclose(quaternion_to_matrix(*matrix_to_quaternion(R)), R, atol=1e-14)
        c = Conventions("world-to-camera", "rotvec")
        assert np.allclose(c.rotation_out(c.rotation_in(R)), R, atol=1e-13)
    fams = ["two-view", "absolute-pose"]
    spec = "broken_targets:camera_to_world_xyzw"

    def failures(*flags):
        status = main(["validate", "--callable", spec, "--families", *fams, "--json", *flags])
        rows = json.loads(capsys.readouterr().out)["targets"][0]["results"]
        return status, [r for r in rows if r["outcome"] == "failed"], [r for r in rows if r["outcome"] == "passed"]

    status, failed, passed = failures("--poses", "camera-to-world", "--rotation", "xyzw")
    assert len(passed) >= 10 and not failed and status == 0  # the pose tasks; P3P samples declined as declared
    status, failed, passed = failures()
    assert status == 1
    assert not [r for r in passed if r["result"] == "valid"]  # only declines of invalid vectors pass
    assert any("malformed answer: R has shape (4,)" in r["reason"] for r in failed)
    assert main(["validate", "exact", "--poses", "camera-to-world"]) == 2
    assert "describe a --callable" in capsys.readouterr().err


def test_readme_table_is_what_the_libraries_do_now(docs):
    """The README's table of OpenCV / pycolmap / PoseLib results equals a fresh run (versions pinned in [test])."""
    import re
    from pathlib import Path

    for module in ("cv2", "pycolmap", "poselib"):
        pytest.importorskip(module)
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text("utf-8")
    m = re.search(r"<!-- validate-table: mvrank validate (.*?) --families (.*?) --markdown -->\n(.*?)\n"
                  r"<!-- /validate-table -->", readme, re.S)
    assert m, "README lacks the validate-table block"
    targets, families, table = m.group(1).split(), tuple(m.group(2).split()), m.group(3)
    loaded = [runner.load_target(t) for t in targets]
    header = table.splitlines()[0]
    if not all(f"{t.name} {t.version}" in header for t in loaded):
        pytest.skip(f"the README table is for other versions than the installed {[t.version for t in loaded]}")
    reports = [runner.validate(t, docs, families, progress=False) for t in loaded]
    assert runner.markdown(reports) == table
