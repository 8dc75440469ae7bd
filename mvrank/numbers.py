"""Exact parsing of the numbers a scene file may hold (DESIGN.md, "Numbers").

A number is one of
- a JSON integer → exact rational;
- a string ``"-3/7"``, ``"0.125"``, ``"1e-30"``, ``"-2.5E+3"`` → exact rational, read by a regular
  expression (never by ``eval``/``sympify``/``parse_expr``);
- a JSON float → an inexact number (a Python float), which makes the whole scene inexact.

Limits keep a hostile file from costing unbounded time or memory: integers and number strings of at
most `MAX_DIGITS` digits, decimal exponents of magnitude at most `MAX_EXPONENT`.
"""

from __future__ import annotations

import functools
import json
import math
import re
from dataclasses import dataclass

import flint

MAX_DIGITS = 1000
MAX_EXPONENT = 1000
_SMALL = 10**18  # integers below this have far fewer than MAX_DIGITS digits: no need to count them

# ASCII digits and blanks only (Python's \d and \s would also take other scripts' digits and spaces).
_RATIONAL = re.compile(r"[ ]*([+-]?)([0-9]+)[ ]*/[ ]*([0-9]+)[ ]*")
_DECIMAL = re.compile(r"[ ]*([+-]?)([0-9]*)(?:\.([0-9]*))?(?:[eE]([+-]?[0-9]+))?[ ]*")
# JSON Schema pattern for number strings (the schema and this module must agree; tests check both).
# (?![\s\S]) ends the string in both ECMA-262 and Python regexes (Python's $ also matches before a final \n).
NUMBER_STRING_PATTERN = r"^[ ]*[+-]?([0-9]+[ ]*/[ ]*[0-9]+|([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?)[ ]*(?![\s\S])"


@dataclass(frozen=True)
class Inexact:
    """A JSON float: kept as the float it denotes, marked inexact."""

    value: float


class NumberError(ValueError):
    """The text is not a number mvrank reads; the message says why."""


def describe(value: object) -> str:
    """A short, one-line JSON rendering of a user's value for an error message."""
    try:
        text = json.dumps(value, ensure_ascii=False)
    except (TypeError, ValueError):
        text = repr(value)
    text = text.replace("\n", "\\n").replace("\r", "\\r")
    return text if len(text) <= 60 else text[:57] + "..."


def parse_number(value: object) -> flint.fmpq | Inexact:
    """Read one scene number exactly. Raises `NumberError` with a message fit for a field path."""
    if isinstance(value, str):  # the common case first: exact number strings
        return _parse_short(value) if len(value) <= _CACHED_LENGTH else _parse_string(value)
    if isinstance(value, bool):
        raise NumberError(f"expected a number, got {describe(value)}")
    if isinstance(value, int):
        if not -_SMALL < value < _SMALL and len(str(abs(value))) > MAX_DIGITS:
            raise NumberError(f"integer has more than {MAX_DIGITS} digits")
        return flint.fmpq(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise NumberError(f"expected a finite number, got {value!r}")
        return Inexact(value)
    raise NumberError(f"expected a number, got {describe(value)}")


# Scene files repeat their numbers (0, 1, the entries of a few rotations): short strings are parsed once per
# process. fmpq is immutable, so sharing one is safe; errors are raised anew each time (never cached).
_CACHED_LENGTH = 40


@functools.lru_cache(maxsize=1 << 16)
def _parse_short(text: str) -> flint.fmpq:
    return _parse_string(text)


def _parse_string(text: str) -> flint.fmpq:
    if len(text) > 2 * MAX_DIGITS + 20:
        raise NumberError(f"number string longer than {2 * MAX_DIGITS + 20} characters")
    match = _RATIONAL.fullmatch(text)
    if match:
        sign, num, den = match.groups()
        _check_digits(num, den)
        if int(den) == 0:
            raise NumberError(f'division by zero in "{text}"')
        q = flint.fmpq(int(num), int(den))
        return -q if sign == "-" else q
    match = _DECIMAL.fullmatch(text)
    if match and (match.group(2) or match.group(3)):
        sign, whole, frac, exp = match.groups()
        frac = frac or ""
        _check_digits(whole + frac, exp or "")
        exponent = int(exp) if exp else 0
        if abs(exponent) > MAX_EXPONENT:
            raise NumberError(f"exponent {exponent} outside ±{MAX_EXPONENT}")
        mantissa = int((whole or "0") + frac)
        shift = exponent - len(frac)
        q = flint.fmpq(mantissa * 10**shift) if shift >= 0 else flint.fmpq(mantissa, 10**-shift)
        return -q if sign == "-" else q
    raise NumberError(f"expected a number (integer, or a string like \"-3/7\", \"0.125\", \"1e-30\"), "
                      f"got {describe(text)}")


def _check_digits(*parts: str) -> None:
    for part in parts:
        if len(part) > MAX_DIGITS:
            raise NumberError(f"number string has a part of {len(part)} digits, more than {MAX_DIGITS}")


def to_float(q: object) -> float:
    """A float from an exact rational (or a float); large numerators and denominators are fine.

    Raises `OverflowError` when |q| is beyond the float64 range.
    """
    if isinstance(q, flint.fmpq):
        return int(q.p) / int(q.q)
    if isinstance(q, flint.fmpz):
        return float(int(q))
    return float(q)  # type: ignore[arg-type]


def to_fraction_text(q: flint.fmpq) -> str:
    """Exact text of a rational, ``"p/q"`` or ``"p"`` (the inverse of `parse_number` on strings)."""
    return str(q.p) if q.q == 1 else f"{q.p}/{q.q}"
