"""Export a `ConstraintSet` (the minors of eq. 51/52) to text, LaTeX, sympy, JSON, Macaulay2, Singular,
NumPy and C.

Every writer takes a `ConstraintSet`, or the `PolynomialData` that `from_json` returns (so a saved JSON
file converts to every other format). Terms are always written in one fixed order — total degree
descending, then exponent vector descending — so the same set gives byte-identical output. Coefficients
stay exact everywhere except in C (double precision): ``p`` or ``(p/q)`` in the computer-algebra formats,
``"p"``/``"p/q"`` strings in JSON (read back with `mvrank.numbers.parse_number`, never `eval`/`sympify`),
``Fraction(p, q)`` in the generated Python module.

Identifiers. mvrank's symbol names (``x1_1``, ``l3k2_1``, ``R2_11``, ``T2_1``, ``pi1_1``, ``pi2``, see
`mvrank.symbolic.symbols`) are written unchanged in text, JSON, Singular (whose identifiers may hold
``_``), Python and C. Macaulay2 reads ``x1_1`` as the subscripted variable ``x1_(1)``, so there every
``_`` is written ``u``: ``x1_1`` → ``x1u1``, ``R2_11`` → ``R2u11``, ``pi1_1`` → ``pi1u1``, ``pi2`` → ``pi2``.
The map is injective on its domain — names matching ``[A-Za-z][A-Za-z0-9_]*`` without the letter ``u``
(all of mvrank's names) — since replacing ``u`` by ``_`` inverts it; a name outside that domain is
refused with a `ValueError`. The Macaulay2 output lists the mapping in a comment.
"""

from __future__ import annotations

import builtins
import json
import keyword
import math
import re
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import TYPE_CHECKING, Any

import flint

from mvrank import schemas
from mvrank.matrix import Pattern
from mvrank.numbers import NumberError, parse_number
from mvrank.symbolic.minors import ConstraintSet

if TYPE_CHECKING:
    import sympy  # imported where sympy objects are made: the rest runs on python-flint alone

FORMAT = "mvrank-polynomials/1"

Exponents = tuple[int, ...]
Terms = dict[Exponents, Fraction]


class PolynomialFormatError(ValueError):
    """A JSON polynomial file is malformed; the message starts with the path of the bad field."""


@dataclass(frozen=True)
class PolynomialData:
    """Polynomials with exact rational coefficients over named symbols (what `from_json` returns).

    ``polynomials[i]`` maps exponent vectors (one entry per symbol) to nonzero `Fraction` coefficients.
    ``rows[i]``, ``cols[i]`` and ``views[i]`` say which minor of M it is; ``scales[i]`` is the factor with
    det M[rows, cols] = scale · polynomial (None when unknown). Unpacks as ``symbols, polynomials = data``.
    """

    symbols: list[str]
    polynomials: list[Terms]
    family: str = ""
    equation: str = ""
    ring: str = "QQ"  # "ZZ" or "QQ": the python-flint ring the polynomials live in
    size: int | None = None
    pattern: Pattern | None = None
    rows: list[tuple[int, ...]] = field(default_factory=list)
    cols: list[tuple[int, ...]] = field(default_factory=list)
    views: list[tuple[int, ...]] = field(default_factory=list)
    scales: list[Fraction | None] = field(default_factory=list)

    def __iter__(self) -> Iterator[Any]:
        return iter((self.symbols, self.polynomials))


Source = ConstraintSet | PolynomialData


# --- the common intermediate form ---------------------------------------------------------------------------


def _fraction(c: Any) -> Fraction:
    q = flint.fmpq(c)
    return Fraction(int(q.p), int(q.q))


def polynomial_data(cs: Source) -> PolynomialData:
    """The polynomials of a `ConstraintSet` as exact `PolynomialData` (a `PolynomialData` is returned as is)."""
    if isinstance(cs, PolynomialData):
        return cs
    ring = "ZZ" if isinstance(cs.ctx, flint.fmpz_mpoly_ctx) else "QQ"
    return PolynomialData(
        symbols=list(cs.names),
        polynomials=[{tuple(int(e) for e in k): _fraction(c) for k, c in m.poly.to_dict().items()} for m in cs.minors],
        family=cs.family, equation=cs.equation, ring=ring, size=cs.size, pattern=cs.pattern,
        rows=[tuple(m.rows) for m in cs.minors], cols=[tuple(m.cols) for m in cs.minors],
        views=[tuple(m.views) for m in cs.minors], scales=[_fraction(m.scale) for m in cs.minors])


def _sorted_terms(terms: Terms) -> list[tuple[Exponents, Fraction]]:
    """Total degree descending, then exponent vector descending (independent of the ring's ordering)."""
    return sorted(terms.items(), key=lambda t: (sum(t[0]), t[0]), reverse=True)


def _meta(data: PolynomialData, i: int) -> str:
    parts = []
    if i < len(data.rows):
        parts.append(f"rows {list(data.rows[i])}")
    if i < len(data.cols):
        parts.append(f"cols {list(data.cols[i])}")
    if i < len(data.views):
        parts.append(f"views {list(data.views[i])}")
    return f"[{i}] " + ", ".join(parts) if parts else f"[{i}]"


def _safe(text: str) -> str:
    """One ASCII line, safe inside any comment: control and non-ASCII characters escaped as in JSON."""
    return json.dumps(text)[1:-1]


def _pattern_text(data: PolynomialData) -> str:
    return repr(data.pattern) if data.pattern is not None else "unknown"


def _header(data: PolynomialData, prefix: str, generated: bool = True) -> list[str]:
    first = ["Generated by mvrank (mvrank.symbolic.export) -- do not edit."] if generated else []
    size = f", {data.size}x{data.size} minors" if data.size else ""
    lines = first + [
        f"family: {data.family}",
        f"equation: {data.equation}",
        f"pattern: {_pattern_text(data)}",
        f"ring: {data.ring}, {len(data.polynomials)} polynomials{size} (each = 0)",
        f"symbols: {', '.join(data.symbols)}",
    ]
    return [f"{prefix} {_safe(line)}".rstrip() for line in lines]


def _format_poly(terms: Sequence[tuple[Exponents, Fraction]], names: Sequence[str],
                 monomial: Callable[[Exponents, Sequence[str]], str], coeff: Callable[[Fraction], str]) -> str:
    """``c1*m1 + c2*m2 - …`` with `coeff` writing a positive coefficient and `monomial` a monomial."""
    out = []
    for i, (exp, c) in enumerate(terms):
        mono, a = monomial(exp, names), abs(c)
        body = coeff(a) if not mono else mono if a == 1 else f"{coeff(a)}*{mono}"
        if i == 0:
            out.append(f"-{body}" if c < 0 else body)
        else:
            out.append(f" {'-' if c < 0 else '+'} {body}")
    return "".join(out) or "0"


def _power_monomial(op: str) -> Callable[[Exponents, Sequence[str]], str]:
    def monomial(exp: Exponents, names: Sequence[str]) -> str:
        return "*".join(n if e == 1 else f"{n}{op}{e}" for n, e in zip(names, exp, strict=True) if e)

    return monomial


def _cas_coeff(a: Fraction) -> str:
    return str(a.numerator) if a.denominator == 1 else f"({a.numerator}/{a.denominator})"


_IDENT = re.compile(r"[A-Za-z][A-Za-z0-9_]*")


def _check_names(names: Sequence[str], system: str, reserved: Sequence[str] = ()) -> None:
    for n in names:
        if not _IDENT.fullmatch(n):
            raise ValueError(f"{system}: symbol name {_safe(n)!r} is not an identifier [A-Za-z][A-Za-z0-9_]*")
        if n in reserved:
            raise ValueError(f"{system}: symbol name {n!r} clashes with the name of the ring or ideal")


# --- text, LaTeX, sympy --------------------------------------------------------------------------------------


def to_text(cs: Source) -> str:
    """One polynomial per line (``x1_1*x2_2^2 - (1/3)*T2_1``), after ``#`` lines naming the set."""
    data = polynomial_data(cs)
    mono = _power_monomial("^")
    lines = _header(data, "#", generated=False)
    lines += [_format_poly(_sorted_terms(p), data.symbols, mono, _cas_coeff) for p in data.polynomials]
    return "\n".join(lines) + "\n"


_LATEX_RULES: list[tuple[re.Pattern[str], Callable[[re.Match[str]], str]]] = [
    (re.compile(r"([xl])([0-9]+)_([0-9]+)"), lambda m: f"{m[1]}_{{{m[2]},{m[3]}}}"),
    (re.compile(r"([xl])([0-9]+)k([0-9]+)_([0-9]+)"), lambda m: f"{m[1]}^{{({m[3]})}}_{{{m[2]},{m[4]}}}"),
    (re.compile(r"([RT])([0-9]+)_([0-9]+)"), lambda m: f"{m[1]}_{{{m[2]},{m[3]}}}"),
    (re.compile(r"pi1_([0-9]+)"), lambda m: f"\\pi^{{1}}_{{{m[1]}}}"),
    (re.compile(r"pi2"), lambda m: "\\pi^{2}"),
]


def latex_symbol(name: str) -> str:
    """LaTeX for one symbol: ``x1_1`` → ``x_{1,1}``, ``l3k2_1`` → ``l^{(2)}_{3,1}`` (the 2nd line of view 3),
    ``R2_11`` → ``R_{2,11}``, ``pi1_1`` → ``\\pi^{1}_{1}``, ``pi2`` → ``\\pi^{2}``; other names as sympy writes them."""
    import sympy

    for pattern, render in _LATEX_RULES:
        m = pattern.fullmatch(name)
        if m:
            return render(m)
    return sympy.latex(sympy.Symbol(name))


def _sympy_exprs(data: PolynomialData) -> tuple[list[sympy.Symbol], list[sympy.Expr]]:
    import sympy

    gens = [sympy.Symbol(n) for n in data.symbols]
    exprs = []
    for p in data.polynomials:
        terms = {e: sympy.Rational(c.numerator, c.denominator) for e, c in p.items()}
        exprs.append(sympy.Poly.from_dict(terms, *gens, domain="QQ").as_expr() if terms else sympy.Integer(0))
    return gens, exprs


def to_latex(cs: Source) -> str:
    """An ``align*`` environment, one ``… &= 0`` line per polynomial; ``%`` comments name the set."""
    import sympy

    data = polynomial_data(cs)
    gens, exprs = _sympy_exprs(data)
    names = {g: latex_symbol(g.name) for g in gens}
    lines = _header(data, "%", generated=False) + ["\\begin{align*}"]
    for i, e in enumerate(exprs):
        end = " \\\\" if i < len(exprs) - 1 else ""
        lines += [f"  % {_meta(data, i)}", f"  {sympy.latex(e, symbol_names=names)} &= 0{end}"]
    lines.append("\\end{align*}")
    return "\n".join(lines) + "\n"


def to_srepr(cs: Source) -> str:
    """``sympy.srepr`` of the list of polynomials as sympy expressions (no comments: it must read back)."""
    import sympy

    return sympy.srepr(_sympy_exprs(polynomial_data(cs))[1]) + "\n"


# --- JSON ------------------------------------------------------------------------------------------------------


def _coeff_text(c: Fraction) -> str:
    return str(c.numerator) if c.denominator == 1 else f"{c.numerator}/{c.denominator}"


def to_json(cs: Source) -> str:
    """The ``mvrank-polynomials/1`` JSON document: exact coefficient strings, sorted terms, one polynomial
    per line; deterministic (the same set always gives the same bytes)."""
    data = polynomial_data(cs)

    def dump(value: Any) -> str:
        return json.dumps(value, separators=(", ", ": "))

    head: dict[str, Any] = {"format": FORMAT, "family": data.family, "equation": data.equation}
    if data.pattern is not None:
        p = data.pattern
        head["pattern"] = {"d1": p.d1, "rows": [list(v) for v in p.rows], "plane": p.plane}
    head["ring"] = data.ring
    if data.size is not None:
        head["size"] = data.size
    head["symbols"] = list(data.symbols)
    lines = ["{"] + [f"  {dump(k)}: {dump(v)}," for k, v in head.items()] + ['  "polynomials": [']
    for i, poly in enumerate(data.polynomials):
        entry: dict[str, Any] = {}
        for key, seq in (("rows", data.rows), ("cols", data.cols), ("views", data.views)):
            entry[key] = list(seq[i]) if i < len(seq) else []
        if i < len(data.scales) and data.scales[i] is not None:
            entry["scale"] = _coeff_text(data.scales[i])  # type: ignore[arg-type]
        body = dump(entry)[:-1]
        terms = json.dumps([[list(e), _coeff_text(c)] for e, c in _sorted_terms(poly)], separators=(",", ":"))
        comma = "," if i < len(data.polynomials) - 1 else ""
        lines.append(f'    {body}, "terms": {terms}}}{comma}')
    lines += ["  ]", "}"]
    return "\n".join(lines) + "\n"


def _reject_constant(name: str) -> Any:
    raise PolynomialFormatError(f"invalid JSON: {name} is not a number mvrank reads")


def _no_duplicates(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in pairs:
        if k in out:
            raise PolynomialFormatError(f"invalid JSON: duplicate key {_safe(k)!r} in an object")
        out[k] = v
    return out


def _fail(path: str, message: str) -> PolynomialFormatError:
    return PolynomialFormatError(f"{path}: {message}")


def _exact(text: str, path: str) -> Fraction:
    """A coefficient string (already checked to be a string by the schema), read by `parse_number`."""
    try:
        q = parse_number(text)
    except NumberError as err:
        raise _fail(path, str(err)) from None
    if not isinstance(q, flint.fmpq):  # parse_number gives Inexact only for JSON floats; kept as a guard
        raise _fail(path, "coefficient is not exact")
    return Fraction(int(q.p), int(q.q))


def from_json(text: str | bytes) -> PolynomialData:
    """Read and validate an ``mvrank-polynomials/1`` document (inverse of `to_json`).

    The structure is checked against the shipped JSON Schema ``polynomials.schema.json``, then here what a
    schema cannot say (see its description). Raises `PolynomialFormatError` (a `ValueError`) whose message
    starts with the bad field's path, e.g. ``polynomials[3].terms[0]: exponent vector has 5 entries,
    expected 24``. Coefficients are read exactly by `mvrank.numbers.parse_number` (a regular expression,
    never `eval`).
    """
    try:  # no JSON float belongs in this format, and JSON Schema would count 1.0 as an integer
        doc = json.loads(text, object_pairs_hook=_no_duplicates, parse_float=schemas.Rejected,
                         parse_constant=_reject_constant)
    except PolynomialFormatError:
        raise
    except (ValueError, TypeError) as err:
        raise PolynomialFormatError(f"invalid JSON: {err}") from None
    error = schemas.first_error(schemas.validator("mvrank.symbolic", "polynomials.schema.json"), doc)
    if error is not None:
        raise _fail(*error)
    symbols: list[str] = doc["symbols"]
    seen: set[str] = set()
    for i, s in enumerate(symbols):
        if s in seen:
            raise _fail(f"symbols[{i}]", f"duplicate symbol {s!r}")
        seen.add(s)
    p = doc.get("pattern")
    pattern = None if p is None else Pattern(p["d1"], tuple(tuple(v) for v in p["rows"]), p.get("plane", False))
    ring, size, n = doc.get("ring"), doc.get("size"), len(symbols)
    polys: list[Terms] = []
    rows, cols, views, scales = [], [], [], []
    for i, obj in enumerate(doc["polynomials"]):
        path = f"polynomials[{i}]"
        r, c = tuple(obj["rows"]), tuple(obj["cols"])
        if len(r) != len(c):
            raise _fail(f"{path}.cols", f"has {len(c)} entries but rows has {len(r)}")
        if size is not None and len(r) != size:
            raise _fail(f"{path}.rows", f"has {len(r)} entries, expected size {size}")
        terms: Terms = {}
        for j, (exps, coefficient) in enumerate(obj["terms"]):
            tpath = f"{path}.terms[{j}]"
            if len(exps) != n:
                raise _fail(tpath, f"exponent vector has {len(exps)} entries, expected {n}")
            coeff = _exact(coefficient, tpath)
            if coeff == 0:
                raise _fail(tpath, "coefficient is zero")
            if ring == "ZZ" and coeff.denominator != 1:
                raise _fail(tpath, f'coefficient {_coeff_text(coeff)} is not an integer, but ring is "ZZ"')
            if tuple(exps) in terms:
                raise _fail(tpath, "repeats the exponent vector of an earlier term")
            terms[tuple(exps)] = coeff
        polys.append(terms)
        rows.append(r)
        cols.append(c)
        views.append(tuple(obj["views"]))
        scales.append(_exact(obj["scale"], f"{path}.scale") if "scale" in obj else None)
    if ring is None:
        ring = "ZZ" if all(c.denominator == 1 for p in polys for c in p.values()) else "QQ"
    return PolynomialData(symbols, polys, doc["family"], doc["equation"], ring, size, pattern, rows, cols, views,
                          scales)


def to_flint(data: PolynomialData, ctx: Any = None) -> tuple[Any, list[Any]]:
    """(ctx, polynomials) in python-flint: `ctx` given (its names must be ``data.symbols``), or the degrevlex
    ``fmpz_mpoly_ctx``/``fmpq_mpoly_ctx`` (after ``data.ring``) in those names — the ring `flint_matrix` uses."""
    names = tuple(data.symbols)
    if ctx is None:
        ctx = (flint.fmpz_mpoly_ctx if data.ring == "ZZ" else flint.fmpq_mpoly_ctx).get(names, "degrevlex")
    elif tuple(ctx.names()) != names:
        raise ValueError(f"to_flint: the context's names {tuple(ctx.names())} are not the symbols {names}")
    integral = isinstance(ctx, flint.fmpz_mpoly_ctx)
    polys = []
    for i, p in enumerate(data.polynomials):
        if integral and any(c.denominator != 1 for c in p.values()):
            raise ValueError(f"to_flint: polynomials[{i}] has a non-integral coefficient; use a QQ context")
        conv = (lambda c: flint.fmpz(c.numerator)) if integral else (lambda c: flint.fmpq(c.numerator, c.denominator))
        polys.append(ctx.from_dict({e: conv(c) for e, c in p.items()}))
    return ctx, polys


# --- Macaulay2 and Singular --------------------------------------------------------------------------------------


def macaulay2_name(name: str) -> str:
    """The Macaulay2 identifier of a symbol: every ``_`` written ``u`` (``x1_1`` → ``x1u1``); injective on
    names ``[A-Za-z][A-Za-z0-9_]*`` without ``u`` (the inverse writes ``u`` back as ``_``)."""
    if not _IDENT.fullmatch(name) or "u" in name:
        raise ValueError(f"Macaulay2: cannot map symbol name {_safe(name)!r} injectively (it must match "
                         "[A-Za-z][A-Za-z0-9_]* and not contain 'u', which stands for '_')")
    return name.replace("_", "u")


def _ideal_lines(data: PolynomialData, names: Sequence[str], comment: str) -> list[str]:
    mono = _power_monomial("^")
    out = []
    for i, p in enumerate(data.polynomials):
        sep = "," if i < len(data.polynomials) - 1 else ""
        out += [f"  {comment} {_meta(data, i)}", f"  {_format_poly(_sorted_terms(p), names, mono, _cas_coeff)}{sep}"]
    return out


def to_macaulay2(cs: Source) -> str:
    """``R = QQ[...];`` and ``I = ideal(...);`` for Macaulay2 (symbols renamed by `macaulay2_name`)."""
    data = polynomial_data(cs)
    names = [macaulay2_name(n) for n in data.symbols]
    if "R" in names or "I" in names:
        raise ValueError("Macaulay2: a symbol is named R or I, the names of the ring and the ideal")
    lines = [*_header(data, "--"),
             "-- Macaulay2 identifiers cannot contain '_' (x1_1 would mean the subscripted x1_(1)),",
             "-- so each '_' of a symbol is written 'u'. Macaulay2 name = mvrank name:"]
    lines += [f"--   {m} = {n}" for m, n in zip(names, data.symbols, strict=True)]
    lines.append(f"R = QQ[{', '.join(names)}];")
    if data.polynomials:
        lines += ["I = ideal(", *_ideal_lines(data, names, "--"), "  );"]
    else:
        lines.append("I = ideal(map(R^1, R^0, 0));")
    return "\n".join(lines) + "\n"


def to_singular(cs: Source) -> str:
    """``ring r = 0, (...), dp;`` and ``ideal I = ...;`` for Singular (names unchanged: Singular identifiers
    may contain ``_``)."""
    data = polynomial_data(cs)
    _check_names(data.symbols, "Singular", reserved=("r", "I"))
    lines = [*_header(data, "//"), f"ring r = 0, ({', '.join(data.symbols)}), dp;"]
    if data.polynomials:
        lines += ["ideal I =", *_ideal_lines(data, data.symbols, "//"), "  ;"]
    else:
        lines.append("ideal I;")
    return "\n".join(lines) + "\n"


# --- NumPy / Python ------------------------------------------------------------------------------------------------

_CHUNK = 40  # terms per statement in generated code (keeps Python's compiler and C compilers happy)
_PY_RESERVED = {"Fraction", "SYMBOLS", "FAMILY", "EQUATION", "PATTERN", "evaluate"}


def _python_locals(names: Sequence[str]) -> list[str]:
    out = []
    for i, n in enumerate(names):
        ok = n.isidentifier() and n.isascii() and not keyword.iskeyword(n) and not n.startswith("_")
        out.append(n if ok and n not in _PY_RESERVED and not hasattr(builtins, n) else f"_s{i}")
    return out


def _py_coeff(a: Fraction) -> str:
    return str(a.numerator) if a.denominator == 1 else f"Fraction({a.numerator}, {a.denominator})"


_NUMPY_TEMPLATE = '''\
{header}
"""Polynomials exported by mvrank: `evaluate(values)` computes them at one point or, with NumPy arrays,
at many points at once (broadcasting).

Only +, -, * and integer powers are used. With int/`fractions.Fraction` inputs the values are exact
(coefficients are `Fraction`s); with any other input (floats, NumPy arrays) the rational coefficients are
used as floats p / q.
"""

from fractions import Fraction

FAMILY = {family}
EQUATION = {equation}
PATTERN = {pattern}
SYMBOLS = [
{symbols}
]

_FRACTION = Fraction


def _float_ratio(p, q):
    return p / q


def _unpack(values):
    if hasattr(values, "keys"):
        missing = [name for name in SYMBOLS if name not in values]
        if missing:
            raise KeyError(f"evaluate: no value for {{', '.join(missing)}}")
        return [values[name] for name in SYMBOLS]
    values = list(values)
    if len(values) != len(SYMBOLS):
        raise ValueError(f"evaluate: got {{len(values)}} values, expected {{len(SYMBOLS)}} (in SYMBOLS order)")
    return values


def evaluate(values):
    """The {count} polynomials at `values`: a mapping symbol name -> value, or a sequence in SYMBOLS order.

    Values are scalars or NumPy arrays (broadcast together); returns a list with one value per polynomial.
    """
    _v = _unpack(values)
    Fraction = _FRACTION if all(isinstance(_a, (int, _FRACTION)) for _a in _v) else _float_ratio
{unpack}
    _out = []
{body}
    return _out
'''


def to_numpy(cs: Source) -> str:
    """The source of a Python module defining ``SYMBOLS`` and ``evaluate(values)`` (NumPy-compatible)."""
    data = polynomial_data(cs)
    local = _python_locals(data.symbols)
    mono = _power_monomial("**")
    body: list[str] = []
    for i, p in enumerate(data.polynomials):
        terms = _sorted_terms(p)
        body.append(f"    # {_safe(_meta(data, i))}")
        chunks = [terms[k:k + _CHUNK] for k in range(0, len(terms), _CHUNK)] or [[]]
        for k, chunk in enumerate(chunks):
            text = _format_poly(chunk, local, mono, _py_coeff)
            body.append(f"    _p = {text}" if k == 0 else f"    _p = _p + ({text})")
        body.append("    _out.append(_p)")
    unpack = []
    if local:
        groups = [local[k:k + 8] for k in range(0, len(local), 8)]
        unpack = ["    (", *[f"        {', '.join(g)}," for g in groups], "    ) = _v"]
    header = "\n".join(_header(data, "#"))
    text = _NUMPY_TEMPLATE.format(
        header=header, family=repr(data.family), equation=repr(data.equation), pattern=repr(_pattern_text(data)),
        symbols="\n".join(f"    {n!r}," for n in data.symbols), count=len(data.polynomials),
        unpack="\n".join(unpack) if unpack else "    del _v", body="\n".join(body) if body else "    pass")
    return text


# --- C -----------------------------------------------------------------------------------------------------------

_C_KEYWORDS = set(
    "auto break case char const continue default do double else enum extern float for goto if inline int long "
    "register restrict return short signed sizeof static struct switch typedef union unsigned void volatile while "
    "_Bool _Complex _Imaginary v out acc".split())
_C_IDENT = re.compile(r"[A-Za-z][A-Za-z0-9_]*")


def _c_locals(names: Sequence[str]) -> list[str]:
    return [n if _C_IDENT.fullmatch(n) and n not in _C_KEYWORDS and not n.startswith("mvrank_") else f"mvrank_s{i}"
            for i, n in enumerate(names)]


def _c_double(q: Fraction) -> str:
    """A C double literal for q (correctly rounded: p.0/q.0 when both are exact doubles)."""
    limit = 2**53
    if abs(q.numerator) <= limit and q.denominator <= limit:
        if q.denominator == 1:
            return f"{q.numerator}.0"
        return f"({q.numerator}.0 / {q.denominator}.0)"
    try:
        value = q.numerator / q.denominator
    except OverflowError:
        raise ValueError(f"C: coefficient {_coeff_text(q)} is outside the double range") from None
    if not math.isfinite(value):
        raise ValueError(f"C: coefficient {_coeff_text(q)} is outside the double range")
    return repr(value)


def _c_string(text: str) -> str:
    """A C string literal: letters, digits, ``_`` and blanks as they are, every other byte as an octal escape."""
    safe = (chr(b) if chr(b).isascii() and (chr(b).isalnum() or chr(b) in "_ ") else f"\\{b:03o}"
            for b in text.encode("utf-8"))
    return '"' + "".join(safe) + '"'


def _c_monomial(exp: Exponents, names: Sequence[str]) -> str:
    return "*".join("*".join([n] * e) for n, e in zip(names, exp, strict=True) if e)


def to_c(cs: Source) -> str:
    """C99 source of ``void mvrank_eval(const double *v, double *out)``: the polynomials in double precision
    at ``v`` (in the order of ``mvrank_symbols``), written to ``out[0 … mvrank_npolys-1]``."""
    data = polynomial_data(cs)
    local = _c_locals(data.symbols)
    used = sorted({k for p in data.polynomials for e in p for k, x in enumerate(e) if x})
    header = "\n".join(_header(data, " *")).replace("*/", "*\\/")
    lines = ["/*", header, " *",
             " * mvrank_eval(v, out): v[k] is the value of symbol k (the order of mvrank_symbols):"]
    lines += [f" *   v[{k}] = {n}" for k, n in enumerate(data.symbols)]
    lines += [f" * out[i] receives polynomial i, i = 0 ... {len(data.polynomials) - 1}, in double precision.",
              " */", "", "#include <stddef.h>", "",
              f"#define MVRANK_NSYMBOLS {len(data.symbols)}", f"#define MVRANK_NPOLYS {len(data.polynomials)}", "",
              f"const size_t mvrank_nsymbols = {len(data.symbols)};",
              f"const size_t mvrank_npolys = {len(data.polynomials)};",
              "const char *const mvrank_symbols[] = {"]
    lines += [f"    {_c_string(n)}," for n in data.symbols] or ['    ""']
    lines += ["};", "", "void mvrank_eval(const double *v, double *out)", "{"]
    lines += [f"    const double {local[k]} = v[{k}];" for k in used]
    if not used:
        lines.append("    (void)v;")
    if not data.polynomials:
        lines.append("    (void)out;")
    else:
        lines.append("    double acc;")
    for i, p in enumerate(data.polynomials):
        terms = _sorted_terms(p)
        lines.append(f"    /* {_safe(_meta(data, i))} */")
        chunks = [terms[k:k + _CHUNK] for k in range(0, len(terms), _CHUNK)] or [[]]
        for k, chunk in enumerate(chunks):
            text = _format_poly(chunk, local, _c_monomial, _c_double) if chunk else "0.0"
            lines.append(f"    acc = {text};" if k == 0 else f"    acc += {text};")
        lines.append(f"    out[{i}] = acc;")
    lines.append("}")
    return "\n".join(lines) + "\n"


FORMATS: dict[str, Callable[[Source], str]] = {
    "text": to_text,
    "latex": to_latex,
    "json": to_json,
    "srepr": to_srepr,
    "m2": to_macaulay2,
    "singular": to_singular,
    "numpy": to_numpy,
    "c": to_c,
}


def cas_polynomial(terms: Terms, names: Sequence[str]) -> str:
    """One polynomial {exponents: Fraction} as Macaulay2/Singular text (``^`` powers, ``(p/q)`` coefficients),
    its terms in the fixed order of every writer here; `names` are the target system's identifiers."""
    return _format_poly(_sorted_terms(terms), names, _power_monomial("^"), _cas_coeff)
