"""The structure of a derived polynomial: factorisation, degrees, multidegree per image, terms, views.

The paper calls (18), (19), (25), (26), (41) multilinear and the minors of M_lp (Lemma 3) and of (49)
not. Here that is read off the polynomials, never copied: each minor is factored (python-flint), and each
irreducible factor's degree in every image group (the three coordinates of one x_i, x_i^j or l_i) is
computed from its exponent vectors. A factor is *monomial* when it has one term (a coordinate, π², …);
the other factors carry the constraint. The constraint is *multilinear* when every such factor has degree
≤ 1 in each image group, and it is called bilinear/trilinear/quadrilinear by the number of image groups
it involves.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from mvrank.symbolic.minors import ConstraintSet


def group_of(name: str) -> str:
    """``x2_3`` → ``x2``, ``l3k2_1`` → ``l3k2``, ``R2_11`` → ``R2``, ``pi1_2`` → ``pi1``, ``pi2`` → ``pi2``."""
    return name.split("_", 1)[0]


def is_image_group(group: str) -> bool:
    return group[0] in "xl"


@dataclass(frozen=True)
class Factor:
    poly: Any
    exponent: int
    multidegree: dict[str, int]  # degree in each group of symbols it involves

    @property
    def terms(self) -> int:
        return len(self.poly)

    @property
    def monomial(self) -> bool:
        return self.terms == 1

    @property
    def image_degrees(self) -> dict[str, int]:
        return {g: d for g, d in self.multidegree.items() if is_image_group(g)}


@dataclass(frozen=True)
class Structure:
    degree: int
    terms: int
    multidegree: dict[str, int]
    content: Any
    factors: list[Factor]

    @property
    def image_multidegree(self) -> dict[str, int]:
        return {g: d for g, d in self.multidegree.items() if is_image_group(g)}

    @property
    def essential(self) -> list[Factor]:
        """The non-monomial irreducible factors."""
        return [f for f in self.factors if not f.monomial]

    @property
    def multilinear(self) -> bool:
        return all(d <= 1 for f in self.essential for d in f.image_degrees.values())

    def kind(self) -> str:
        """bilinear / trilinear / quadrilinear / n-linear, or "non-multilinear (degree …)"."""
        images = sorted({g for f in self.essential for g in f.image_degrees})
        if self.multilinear:
            n = len(images)
            return {1: "linear", 2: "bilinear", 3: "trilinear", 4: "quadrilinear"}.get(n, f"{n}-linear")
        worst = max((d for f in self.essential for d in f.image_degrees.values()), default=0)
        return f"non-multilinear (degree {worst} in one image)"

    def shape(self) -> str:
        """E.g. ``x2_1 · [x1:1 x2:1 | 18 terms]``."""
        parts = []
        for f in self.factors:
            power = f"^{f.exponent}" if f.exponent > 1 else ""
            if f.monomial:
                parts.append(f"{f.poly}{power}")
            else:
                degs = " ".join(f"{g}:{d}" for g, d in sorted(f.image_degrees.items()))
                parts.append(f"[{degs} | {f.terms} terms]{power}")
        c = "" if self.content in (1, -1) else f"{self.content} · "
        return c + " · ".join(parts)


def multidegree(poly: Any, names: Sequence[str]) -> dict[str, int]:
    """Degree of `poly` in each group of symbols (max over terms of the sum of that group's exponents)."""
    groups: dict[str, list[int]] = {}
    for k, n in enumerate(names):
        groups.setdefault(group_of(n), []).append(k)
    out: dict[str, int] = {}
    for monom, _ in poly.terms():
        for g, idx in groups.items():
            d = sum(monom[k] for k in idx)
            if d > out.get(g, 0):
                out[g] = d
    return out


def structure(poly: Any, names: Sequence[str]) -> Structure:
    content, facs = poly.factor()
    factors = [Factor(f, e, multidegree(f, names)) for f, e in facs]
    factors.sort(key=lambda f: (not f.monomial, f.terms, str(f.poly)))
    return Structure(poly.total_degree(), len(poly), multidegree(poly, names), content, factors)


def structures(cs: ConstraintSet) -> list[Structure]:
    return [structure(m.poly, cs.names) for m in cs.minors]
