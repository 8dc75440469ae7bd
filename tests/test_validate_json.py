"""`mvrank validate --json`: one ``mvrank-validate/2`` object whatever the number of targets, valid against the
JSON Schema shipped in the package (``mvrank/reference/validate.schema.json``), and strict JSON."""

from __future__ import annotations

import copy
import json
from importlib import resources
from pathlib import Path

import jsonschema
import pytest

from mvrank.cli import main
from mvrank.reference import corpus, runner
from mvrank.reference.loader import Target

TARGET = str(Path(__file__).with_name("test_validate_eight_point.py"))


@pytest.fixture(scope="module")
def check():
    schema = json.loads(resources.files("mvrank.reference").joinpath("validate.schema.json").read_text("utf-8"))
    cls = jsonschema.validators.validator_for(schema)
    cls.check_schema(schema)
    return cls(schema, format_checker=cls.FORMAT_CHECKER)


def _strict(text: str):
    def refuse(token):
        raise ValueError(f"non-standard JSON token {token}")

    return json.loads(text, parse_constant=refuse)


def _run(capsys, *args: str) -> tuple[int, dict]:
    status = main(["validate", *args, "--json"])
    return status, _strict(capsys.readouterr().out)


def test_one_target_is_one_object_with_a_list_of_one(check, capsys):
    status, doc = _run(capsys, "exact", "--families", "planes")
    assert status == 0
    assert not list(check.iter_errors(doc)), next(iter(check.iter_errors(doc)))
    assert doc["format"] == "mvrank-validate/2" and doc["failed"] is False
    assert [t["target"]["name"] for t in doc["targets"]] == ["exact"]
    assert doc["corpus"] == [{"family": "planes", "version": corpus.VERSION, "seed": 0,
                              "numberOfTests": corpus.family("planes")["numberOfTests"]}]


def test_two_targets_are_the_same_shape(check, capsys):
    status, doc = _run(capsys, "exact", "--callable", "broken_targets:h33_normalised", "--callable", TARGET,
                       "--families", "two-view", "planes")
    assert status == 1  # h33_normalised fails its vector
    errors = list(check.iter_errors(doc))
    assert not errors, errors[0]
    assert set(doc) == {"format", "schema", "generator", "corpus", "failed", "targets"} and doc["failed"] is True
    names = [t["target"]["name"] for t in doc["targets"]]
    assert names == ["exact", "broken_targets:h33_normalised", TARGET]
    outcomes = {r["outcome"] for t in doc["targets"] for r in t["results"]}
    assert outcomes == {"passed", "failed", "declined-as-declared", "not-applicable"}  # every kind is covered
    eight = doc["targets"][2]
    assert eight["totals"]["declined_as_declared"] == 6 and eight["totals"]["failed"] == 0
    assert all(r["evidence"]["declared"] in ("minimal", "nonlinear") for r in eight["results"]
               if r["outcome"] == "declined-as-declared")
    one_status, one = _run(capsys, "exact", "--families", "two-view", "planes")
    assert one_status == 0
    assert one["targets"][0] == doc["targets"][0]  # a target's entry does not depend on its company


def test_the_out_file_is_the_same_document(tmp_path, capsys):
    out = tmp_path / "r.json"
    assert main(["validate", "exact", "--families", "planes", "--out", str(out)]) == 0
    capsys.readouterr()
    _, doc = _run(capsys, "exact", "--families", "planes")
    assert _strict(out.read_text()) == doc


def test_an_unavailable_library_validates(check):
    docs = [corpus.family("planes")]
    missing = Target("poselib", "", {}, missing="poselib is not installed (No module named 'poselib')")
    doc = runner.document([runner.validate(missing, docs, progress=False)])
    assert not list(check.iter_errors(doc))
    entry = doc["targets"][0]
    assert entry["target"]["available"] is False and entry["target"]["reason"].startswith("poselib is not")
    assert entry["totals"]["not_applicable"] == docs[0]["numberOfTests"]


def test_non_finite_numbers_are_written_as_text(check):
    docs = [corpus.family("planes")]
    nan = runner.from_object("nan", {"homography": lambda x1, x2: [[float("nan")] * 3] * 3})
    text = runner.dumps([runner.validate(nan, docs, progress=False)])
    doc = _strict(text)
    assert not list(check.iter_errors(doc))
    assert any(r["returned"] and "nan" in json.dumps(r["returned"]) for r in doc["targets"][0]["results"])


def test_the_schema_refuses_what_is_not_a_report(check, capsys):
    _, doc = _run(capsys, "exact", "--families", "planes")
    for path, value in ((("format",), "mvrank-validate/1"), (("targets",), []),
                        (("targets", 0, "totals", "failed"), -1),
                        (("targets", 0, "results", 0, "outcome"), "skipped"),
                        (("targets", 0, "target", "capabilities", "minimal"), "no")):
        bad = copy.deepcopy(doc)
        node = bad
        for key in path[:-1]:
            node = node[key]
        node[path[-1]] = value
        assert list(check.iter_errors(bad)), path
    bad = copy.deepcopy(doc)
    del bad["targets"][0]["totals"]["declined_as_declared"]
    assert list(check.iter_errors(bad))
    bad = copy.deepcopy(doc)
    bad["targets"][0]["summary"][0]["extra"] = 1
    assert list(check.iter_errors(bad))
