"""mvrank.schemas: the shipped schemas are valid and cached; errors become one ``(field path, message)``."""

import json

import jsonschema
import pytest

from mvrank import schemas

# the scene files, and every JSON output (polynomials.schema.json among them; tests/test_output_formats.py)
SHIPPED = [("mvrank", "scene.schema.json"), *schemas.OUTPUTS.values()]


@pytest.mark.parametrize("package, name", SHIPPED)
def test_shipped_schemas_pass_check_schema(package, name):
    schema = schemas.load_schema(package, name)
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    jsonschema.Draft202012Validator.check_schema(schema)
    v = schemas.validator(package, name)
    assert isinstance(v, jsonschema.Draft202012Validator)
    assert schemas.validator(package, name) is v  # built (and checked) once


def test_load_schema_gives_a_fresh_copy():
    a = schemas.load_schema("mvrank", "scene.schema.json")
    a["properties"].clear()
    assert schemas.load_schema("mvrank", "scene.schema.json")["properties"]


def test_a_broken_schema_is_refused(monkeypatch):
    monkeypatch.setattr(schemas, "load_schema", lambda package, name: {
        "$schema": "https://json-schema.org/draft/2020-12/schema", "type": 3})
    with pytest.raises(jsonschema.SchemaError):
        schemas.validator.__wrapped__("mvrank", "broken.schema.json")


POLYNOMIALS = schemas.validator("mvrank.symbolic", "polynomials.schema.json")


def _document(**changes):
    doc = {"format": "mvrank-polynomials/1", "family": "f", "equation": "e", "symbols": ["a"],
           "polynomials": [{"rows": [0], "cols": [0], "views": [2], "terms": [[[1], "-3/7"]]}]}
    doc.update(changes)
    return doc


def test_a_valid_document_has_no_error():
    assert schemas.first_error(POLYNOMIALS, _document()) is None


@pytest.mark.parametrize("doc, path, message", [
    ({k: v for k, v in _document().items() if k != "symbols"}, "$", 'missing required field "symbols"'),
    (_document(polynomials=[{"rows": [], "cols": [], "views": []}]), "polynomials[0]",
     'missing required field "terms"'),
    (_document(colour="blue"), "$", 'unknown field "colour"'),
    (_document(polynomials=[{"rows": [], "cols": [], "views": [], "terms": [], "x\ny": 1}]), "polynomials[0]",
     'unknown field "x\\ny"'),
    (_document(family=3), "family", "expected a string, got a number"),
    (_document(symbols="a"), "symbols", "expected an array, got a string"),
    (_document(polynomials=[{"rows": [0, "1"], "cols": [], "views": [], "terms": []}]), "polynomials[0].rows[1]",
     "expected an integer, got a string"),
    (_document(pattern={"d1": "point", "rows": [], "plane": "yes"}), "pattern.plane",
     "expected a boolean, got a string"),
    (_document(format="mvrank-polynomials/2"), "format",
     'expected "mvrank-polynomials/1", got "mvrank-polynomials/2"'),
    # x-expected wins over type, pattern, enum and the item counts
    (_document(ring="GF(7)"), "ring", 'expected "ZZ" or "QQ", got "GF(7)"'),
    (_document(symbols=["1a"]), "symbols[0]", 'expected an identifier [A-Za-z][A-Za-z0-9_]*, got "1a"'),
    (_document(polynomials=[{"rows": [], "cols": [], "views": [], "terms": [[[1]]]}]),
     "polynomials[0].terms[0]", "expected [exponent vector, coefficient string], got an array"),
    (_document(polynomials=[{"rows": [], "cols": [], "views": [], "terms": [[[1], 2]]}]),
     "polynomials[0].terms[0][1]", 'expected an exact number string like "-3/7", got 2'),
    # bounds
    (_document(size=0), "size", "expected a number ≥ 1, got 0"),
    (_document(polynomials=[{"rows": [], "cols": [], "views": [], "terms": [[[10**7], "1"]]}]),
     "polynomials[0].terms[0][0][0]", "expected a number between 0 and 1000000, got 10000000"),
])
def test_errors_name_the_field_path_and_what_was_wrong(doc, path, message):
    assert schemas.first_error(POLYNOMIALS, doc) == (path, message)


def test_the_root_path_is_named_by_the_caller():
    doc = {k: v for k, v in _document().items() if k != "family"}
    assert schemas.first_error(POLYNOMIALS, doc, root="document") == ("document", 'missing required field "family"')
    error = next(iter(POLYNOMIALS.iter_errors(doc)))
    assert schemas.schema_error(error) == ("$", 'missing required field "family"')


def test_the_scene_schema_messages():
    scene = schemas.validator("mvrank", "scene.schema.json")
    doc = json.loads(json.dumps({"format": "mvrank-scene/1", "cameras": [{"R": [[1, 0, 0]] * 3, "T": [0, 0]}] * 2,
                                 "views": [{}, {}], "pattern": {"D1": "point:p", "rows": [[]]}}))
    assert schemas.first_error(scene, doc, root="scene") == ("cameras[0].T", "expected 3 entries, got 2")
    doc["cameras"][0]["T"] = [0, 0, "abc"]
    assert schemas.first_error(scene, doc, root="scene") == (
        "cameras[0].T[2]", 'expected a number (an integer, or a string like "-3/7", "0.125", "1e-30"), got "abc"')


def test_rejected_tokens_report_the_readers_reason_or_the_schema_message():
    why = schemas.Rejected("NaN", "NaN is not a finite number")
    assert schemas.first_error(POLYNOMIALS, _document(family=why)) == ("family", "NaN is not a finite number")
    assert schemas.first_error(POLYNOMIALS, _document(size=schemas.Rejected("2.0"))) == (
        "size", "expected an integer, got 2.0")
    assert schemas.show(schemas.Rejected("1e999")) == schemas.json_type(schemas.Rejected("1e999")) == "1e999"


def test_json_type_and_show():
    assert [schemas.json_type(v) for v in (None, True, 3, 0.5, "s", [], {})] == [
        "null", "a boolean", "a number", "a number", "a string", "an array", "an object"]
    assert [schemas.show(v) for v in (None, True, 3, "a\nb", [1], {"a": 1})] == [
        "null", "true", "3", '"a\\nb"', "an array", "an object"]
