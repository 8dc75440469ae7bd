"""What `mvrank derive` prints besides the exports: size estimates, the summary table, the identities.

- `estimate(family, views, pattern)` bounds the work before any minor is expanded: the number of candidate
  minors C(rows, k)·C(cols, k) and, from the entries of M (built symbolically, cheap), at most k!·t^k terms
  per minor (t = the largest number of terms of an entry); `derive` refuses requests above a budget.
- `summary_rows()` is the multidegree and factorisation table of every family at its smallest m.
- `identity_lines(cs)` renders the classical-form identities of `mvrank.symbolic.classical`.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import comb, factorial

from mvrank.matrix import Pattern, multiple_view_matrix
from mvrank.symbolic.classical import match
from mvrank.symbolic.families import FAMILIES, coplanar_inputs, coplanar_names, derive
from mvrank.symbolic.minors import ConstraintSet
from mvrank.symbolic.structure import structures
from mvrank.symbolic.symbols import polynomial_ring, symbol_names, symbolic_inputs
from mvrank.theorem import theorem_case

BYTES_PER_TERM = 48  # coefficient + packed exponents in python-flint, measured roughly on these rings
SECONDS_PER_TERM = 1e-6  # ~0.5 µs per expanded term measured by benchmarks/bench_minors.py, doubled for safety


@dataclass(frozen=True)
class Estimate:
    minors: int
    max_terms_per_minor: int

    @property
    def terms(self) -> int:
        return self.minors * self.max_terms_per_minor

    @property
    def bytes(self) -> int:
        return self.terms * BYTES_PER_TERM

    @property
    def seconds(self) -> float:
        return self.terms * SECONDS_PER_TERM

    def text(self) -> str:
        return (f"about {self.minors:,} candidate minors of at most {self.max_terms_per_minor:,} terms each "
                f"(≤ {self.terms:,} terms, ≤ {self.bytes / 2**30:.1f} GiB, ≤ {self.seconds / 60:.0f} min)")


def estimate(family: str, views: int | None = None, pattern: Pattern | None = None) -> Estimate:
    """An upper bound on the work of `derive(family, views, pattern)` (builds M, expands no minor)."""
    fam = FAMILIES[family]
    m = views if views is not None else (pattern.views if pattern is not None else fam.min_views)
    pat = pattern if pattern is not None else fam.pattern(max(m, fam.min_views))
    if family == "planar":
        pat = Pattern(pat.d1, pat.rows, True)
    if family == "coplanar":
        _, make = polynomial_ring(coplanar_names(m))
        M = multiple_view_matrix(*coplanar_inputs(m, make))
    else:
        _, make = polynomial_ring(symbol_names(pat))
        M = multiple_view_matrix(*symbolic_inputs(pat, make))
    k = theorem_case(pat).upper + 1
    rows, cols = len(M), len(M[0])
    t = max(len(e) if hasattr(e, "__len__") else 1 for row in M for e in row)
    return Estimate(comb(rows, k) * comb(cols, k), factorial(k) * t**k)


def summary_rows() -> list[dict]:
    """One row per family at its smallest m: counts, degrees, image multidegrees, terms, shape, kind."""
    out = []
    for name, fam in FAMILIES.items():
        cs = derive(name)
        st = structures(cs)
        out.append({
            "family": name,
            "equation": fam.equation,
            "views": cs.pattern.views,
            "pattern": cs.pattern.text() + ("+plane" if cs.pattern.plane else ""),
            "size": cs.size,
            "minors": len(cs.minors),
            "zeros": cs.zeros,
            "duplicates": cs.duplicates,
            "degree": sorted({s.degree for s in st}),
            "image_multidegree": sorted({" ".join(f"{g}:{d}" for g, d in sorted(s.image_multidegree.items()))
                                         for s in st}),
            "terms": sorted({s.terms for s in st}),
            "factors": sorted({s.shape() for s in st}, key=lambda t: (len(t), t))[0],
            "kind": sorted({s.kind() for s in st}),
        })
    return out


def summary_table() -> str:
    rows = summary_rows()
    head = ["family", "eq", "m", "pattern", "k", "minors", "zero", "dup", "image multidegree", "terms", "kind",
            "factorisation (one minor)"]
    body = [[r["family"], r["equation"], str(r["views"]), r["pattern"], str(r["size"]), str(r["minors"]),
             str(r["zeros"]), str(r["duplicates"]), "; ".join(r["image_multidegree"]),
             ",".join(map(str, r["terms"])), "; ".join(r["kind"]), r["factors"]] for r in rows]
    widths = [max(len(h), *(len(b[i]) for b in body)) for i, h in enumerate(head)]
    lines = ["  ".join(h.ljust(w) for h, w in zip(head, widths, strict=True)),
             "  ".join("-" * w for w in widths)]
    lines += ["  ".join(c.ljust(w) for c, w in zip(b, widths, strict=True)) for b in body]
    return "\n".join(lines)


def _row_text(cs: ConstraintSet, n: int) -> str:
    m = cs.minors[n]
    rows = ", ".join("plane" if lab.kind == "plane" else
                     (f"x̂_{lab.view}[{lab.row + 1}]" if lab.kind == "point" else f"l_{lab.view}ᵀ") for lab in m.labels)
    return f"rows {rows}; cols {','.join(str(c + 1) for c in m.cols)}"


def identity_lines(cs: ConstraintSet) -> list[str]:
    """``minor 3 (rows …; cols …) = -x2_3 · x_2ᵀ T̂_2 R_2 x_1   [holds]`` for every matched minor."""
    gens = cs.symbols()
    lines = []
    for ident in match(cs):
        status = "holds" if ident.holds else "FAILS"
        factor = ident.factor_expr(gens)
        if ident.relation == "combination":
            lines.append(f"minor {ident.minor} ({_row_text(cs, ident.minor)}): {factor} · minor = "
                         f"{ident.classical}   [{status}]")
        else:
            lines.append(f"minor {ident.minor} ({_row_text(cs, ident.minor)}) = ({factor}) · {ident.classical}"
                         f"   [{status}]")
    return lines
