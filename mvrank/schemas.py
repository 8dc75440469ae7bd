"""JSON Schemas shipped in mvrank's packages, and their errors as one line ``(field path, message)``.

`validator(package, name)` loads ``name`` from ``package`` (`importlib.resources`, so it works from a
wheel), checks the schema itself once and caches the validator. `first_error(validator, obj)` gives the
first error jsonschema reports, rendered by `schema_error`: the path of the bad field
(``cameras[2].R[1][0]``; `root` for the document itself) and a short message quoting the user's value.

`known_valid(package, name, obj)` is the fast yes: the same schema compiled by jsonschema-rs (about a
hundred times faster than jsonschema on a scene file). It only says yes or "not known valid"; every message
still comes from jsonschema (`first_error`), so a document it refuses is worded exactly as before. It is meant
for documents parsed from JSON text (jsonschema-rs takes a Python tuple for an array, jsonschema does not);
`tests/test_loader.py` checks that the two agree on thousands of valid and broken scene files. jsonschema
itself is imported only when a message has to be worded.

A schema may carry ``"x-expected": "<what belongs here>"``: any error of that (sub)schema other than a
missing or unknown field is then written ``expected <what belongs here>, got <value>``. A reader that
refuses a JSON token (NaN, a float that overflows, ...) can leave a `Rejected` in its place: no schema
type matches it, and the error that lands on it reports the reader's reason (or, without one, the
schema's own message, quoting the token as written).

`OUTPUTS` names the schema of every JSON output of the commands by its ``format`` tag, and
`output_validator(tag)` gives its validator: ``output_validator(doc["format"]).is_valid(doc)``.
"""

from __future__ import annotations

import functools
import json
from importlib import resources
from typing import TYPE_CHECKING, Any

from mvrank.errors import field_path
from mvrank.numbers import describe

if TYPE_CHECKING:
    import jsonschema


class Rejected:
    """Stands in for the JSON token `text` a reader refused; `why` is the message reported for it (None: the
    message of the schema error, with the token shown as written)."""

    def __init__(self, text: str, why: str | None = None) -> None:
        self.text, self.why = text, why

    def __repr__(self) -> str:
        return self.text


#: every JSON output of `mvrank`: its format tag → (package, schema file), the file beside the module that writes it
OUTPUTS: dict[str, tuple[str, str]] = {
    "mvrank-check/1": ("mvrank", "check.schema.json"),  # check --json: JSON Lines, one object per scene
    "mvrank-tracks/1": ("mvrank", "tracks.schema.json"),  # tracks --json FILE: JSON Lines, one object per track
    "mvrank-sweep/1": ("mvrank.numeric", "sweep.schema.json"),  # sweep --out FILE
    "mvrank-section-7/1": ("mvrank.numeric", "section-7.schema.json"),  # reproduce section-7: DIR/section-7.json
    "mvrank-ideals/1": ("mvrank.symbolic", "ideals.schema.json"),  # ideals --json
    "mvrank-verify/1": ("mvrank.proofs", "verify.schema.json"),  # verify --json
    "mvrank-polynomials/1": ("mvrank.symbolic", "polynomials.schema.json"),  # derive --format json
    "mvrank-validate/2": ("mvrank.reference", "validate.schema.json"),  # validate --json
}


def output_validator(tag: str) -> jsonschema.protocols.Validator:
    """The validator of the JSON output whose ``format`` is `tag` (`OUTPUTS`); `KeyError` for an unknown tag."""
    return validator(*OUTPUTS[tag])


def load_schema(package: str, name: str) -> dict[str, Any]:
    """The JSON Schema file `name` shipped in `package` (a fresh copy on each call)."""
    return json.loads(resources.files(package).joinpath(name).read_text("utf-8"))


@functools.cache
def validator(package: str, name: str) -> jsonschema.protocols.Validator:
    """A validator for the schema `name` of `package`, of the draft its ``$schema`` names; the schema is
    checked against its metaschema (`SchemaError` if it is not valid) once, then the validator is cached."""
    import jsonschema

    schema = load_schema(package, name)
    cls = jsonschema.validators.validator_for(schema)
    cls.check_schema(schema)
    return cls(schema)


@functools.cache
def fast_validator(package: str, name: str) -> Any:
    """The schema `name` of `package` compiled by jsonschema-rs (cached): a fast yes/no, no messages."""
    import jsonschema_rs

    return jsonschema_rs.validator_for(load_schema(package, name))


def known_valid(package: str, name: str, obj: Any) -> bool:
    """True when `obj` (parsed from JSON text) is valid against the schema, decided by jsonschema-rs.

    False means only "not known valid": `first_error` words the problem, or finds none (then the object is
    valid after all: for instance a `Rejected` token, which jsonschema-rs cannot take, under a field that
    accepts anything). Never True for an object jsonschema would refuse (`tests/test_loader.py`).
    """
    try:
        return bool(fast_validator(package, name).is_valid(obj))
    except (ValueError, TypeError, OverflowError):  # a Rejected token, a non-string key, ...: not for the fast path
        return False


def json_type(value: Any) -> str:
    """What kind of JSON value `value` is, for a message: ``a string``, ``an array``, ``null``, ..."""
    if isinstance(value, Rejected):
        return repr(value)
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, int | float):
        return "a number"
    if isinstance(value, str):
        return "a string"
    return "an array" if isinstance(value, list) else "an object"


def show(value: Any) -> str:
    """A user's value for a message: scalars as short JSON, arrays and objects by their kind."""
    if isinstance(value, Rejected):
        return repr(value)
    return json_type(value) if isinstance(value, list | dict) else describe(value)


_TYPE_NAMES = {"object": "an object", "array": "an array", "string": "a string", "integer": "an integer",
               "number": "a number", "boolean": "a boolean", "null": "null"}


def schema_error(error: jsonschema.ValidationError, root: str = "$") -> tuple[str, str]:
    """``(field path, message)`` for a jsonschema `ValidationError`; `root` is the path of the document."""
    path = field_path(error.absolute_path) if error.absolute_path else root
    inst = error.instance
    if isinstance(inst, Rejected) and inst.why is not None:
        return path, inst.why
    sch = error.schema if isinstance(error.schema, dict) else {}
    v = error.validator
    if v == "required":
        missing = [k for k in error.validator_value if k not in inst]
        return path, f"missing required field {describe(missing[0])}"
    if v == "additionalProperties":
        known = set(sch.get("properties", {}))
        extra = [k for k in inst if k not in known]
        return path, f"unknown field {describe(extra[0])}"
    if "x-expected" in sch:
        return path, f"expected {sch['x-expected']}, got {show(inst)}"
    if v == "const":
        return path, f"expected {json.dumps(error.validator_value)}, got {show(inst)}"
    if v == "enum":
        return path, f"expected one of {', '.join(map(json.dumps, error.validator_value))}, got {show(inst)}"
    if v == "type":
        want = error.validator_value
        return path, f"expected {_TYPE_NAMES.get(want, want) if isinstance(want, str) else want}, got {json_type(inst)}"
    if v in ("minItems", "maxItems"):
        lo, hi = sch.get("minItems"), sch.get("maxItems")
        want = f"{lo}" if lo == hi else (f"at least {lo}" if v == "minItems" else f"at most {hi}")
        return path, f"expected {want} entries, got {len(inst)}"
    if v == "maxLength":
        return path, f"string longer than {error.validator_value} characters"
    if v in ("minimum", "maximum"):
        lo, hi = sch.get("minimum"), sch.get("maximum")
        want = f"between {lo} and {hi}" if lo is not None and hi is not None else (
            f"≥ {lo}" if v == "minimum" else f"≤ {hi}")
        return path, f"expected a number {want}, got {show(inst)}"
    return path, error.message


def first_error(validator: jsonschema.protocols.Validator, obj: Any, root: str = "$") -> tuple[str, str] | None:
    """The first error `validator` finds in `obj` as ``(field path, message)`` (`schema_error`), or None."""
    error = next(iter(validator.iter_errors(obj)), None)
    return None if error is None else schema_error(error, root)


__all__ = ["OUTPUTS", "Rejected", "fast_validator", "first_error", "json_type", "known_valid", "load_schema",
           "output_validator", "schema_error", "show", "validator"]
