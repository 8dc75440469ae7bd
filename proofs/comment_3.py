"""Comment 3 (constraints on rotations).

    Eq. (25) imposes constraints on the camera rotations R_i only. […] However, rank(M_l) ≤ 1 obviously gives a
    more general presentation for all the constraints.

Main results, each a claim of `STATEMENT`:
- ``comment-3/rotation-only``: the polynomials of (25) (the minors of M_l in its first three columns,
  ``derive("line-rotation", m)``) involve no translation variable T_i: they constrain the R_i (and the coimages);
- ``comment-3/contained``: (25) follows from rank M_l ≤ 1 (each (25) times l_1k is a 2×2 minor of M_l), and the
  converse fails: an exact witness where every (25) vanishes and rank M_l = 2.
"""

from __future__ import annotations

import random
from typing import Any

from mvrank.linalg import matvec, transpose
from mvrank.matrix import m_l
from mvrank.proofs import configurations as cf
from mvrank.proofs.claims import Claim, Size, Statement
from mvrank.proofs.corollary_3 import eq25, to_ring
from mvrank.proofs.kernel import Degrees, Ring, Search, Step, Uses, Witness, evaluate
from mvrank.proofs.lemma_2 import free_coimages
from mvrank.symbolic.families import derive

QUOTE = ("Notice that Eq. (25) imposes constraints on the camera rotations R_i only. This type of constraints has been "
         "utilized in the literature for reconstruction using line segments, e.g. see Taylor and Kriegman (1995). "
         "However, rank(M_l) ≤ 1 obviously gives a more general presentation for all the constraints.")
QUOTE_ROTATION = "Notice that Eq. (25) imposes constraints on the camera rotations R_i only."
QUOTE_CONTAINED = "However, rank(M_l) ≤ 1 obviously gives a more general presentation for all the constraints."


def is_translation(name: str) -> bool:
    return name.startswith("T")


def family_polys(family: str, m: int) -> tuple[Ring, list[Any], tuple[str, ...]]:
    cs = derive(family, m)
    ring, _, _ = free_coimages(m)
    return ring, [to_ring(mn.poly, ring) for mn in cs.minors], cs.names


def rotation_step(m: int, family: str) -> Step:
    _, polys, names = family_polys(family, m)

    def predicate(ps) -> tuple[bool, str]:
        used = sorted({n for p in ps for n, d in zip(names, p.degrees(), strict=True) if d > 0 and is_translation(n)})
        if used:
            return False, f"translation variables occur: {', '.join(used[:6])}"
        used_r = sorted({n.split("_")[0] for p in ps for n, d in zip(names, p.degrees(), strict=True)
                         if d > 0 and n.startswith("R")})
        return True, f"{len(ps)} polynomials, no T_i variable; they involve the coimages and {', '.join(used_r)}"

    return Degrees(f"m = {m}: the minors of derive({family!r}, {m}) involve no T variable", polys, predicate)


def rotation_only(family: str = "line-rotation") -> Claim:
    def refute(size: Size) -> list[Step]:
        cache: dict[int, tuple[Ring, list[Any]]] = {}
        views = list(range(3, size.views("lines") + 1))

        def instance(rng: random.Random) -> tuple[bool, dict[str, Any]]:
            m = views[rng.randrange(len(views))]
            if m not in cache:
                ring, polys, _ = family_polys(family, m)
                cache[m] = (ring, polys)
            ring, polys = cache[m]
            point = cf.random_point(ring, rng)
            moved = dict(point, **{n: cf.rational(rng) for n in ring.names if is_translation(n)})
            before = evaluate([polys], ring, point)[0]
            after = evaluate([polys], ring, moved)[0]
            changed = [k for k, (a, b) in enumerate(zip(before, after, strict=True)) if a != b]
            return not changed, {"m": m, "changed": changed[:5], "point": {k: str(v) for k, v in sorted(point.items())}}

        return [Search(f"random exact coimages and cameras: the {family} polynomials do not change when every T_i is "
                       "resampled", instance, size.trials, size.seed)]

    return Claim(
        "comment-3/rotation-only", "(25) involves the rotations R_i, not the translations", QUOTE_ROTATION,
        f"For every m ≥ 3, the 2×2 minors of M_l in its first three columns (the polynomials of {family}, "
        "= ±l_1k·(25)) are polynomials in the coimages l_1, l_i, l_j and the R_i only: no T_i occurs.",
        ("field ℝ", "any coimages and cameras"),
        proof=lambda size: [rotation_step(m, family) for m in range(3, size.views("lines") + 1)],
        refute=refute,
        note="'On the camera rotations R_i only' means: no translation occurs; the coimages of course do. "
             "(25) alone constrains only R_i; with uncalibrated cameras (footnote 6) 'rotation' is the 3×3 part "
             "of Π_i.")


# --- comment-3/contained ------------------------------------------------------------------------------------------


def contained_witness(seed: int, parallel: bool = True) -> Witness:
    """m = 3, free coimages with R_3ᵀl_3 ∈ span(l_1, R_2ᵀl_2) (so (25) vanishes) and generic translations."""
    m = 3
    ring, l, motions = free_coimages(m)
    rng = random.Random(f"comment-3/contained:{seed}")
    point = cf.random_point(ring, rng)  # Cayley rotations: R_3⁻ᵀ = R_3
    if parallel:
        R2 = [[point[f"R2_{r}{c}"] for c in (1, 2, 3)] for r in (1, 2, 3)]
        R3 = [[point[f"R3_{r}{c}"] for c in (1, 2, 3)] for r in (1, 2, 3)]
        l1 = [point[f"l1_{k}"] for k in (1, 2, 3)]
        a2 = matvec(transpose(R2), [point[f"l2_{k}"] for k in (1, 2, 3)])
        alpha, beta = cf.rational(rng), cf.rational(rng)
        l3 = matvec(R3, [alpha * x + beta * y for x, y in zip(l1, a2, strict=True)])
        point.update({f"l3_{k}": l3[k - 1] for k in (1, 2, 3)})
    return Witness("m = 3, exact coimages with R_3ᵀl_3 = α l_1 + β R_2ᵀl_2 (R_3 a rotation): (25) for views 1, 2, 3 "
                   "vanishes, yet rank M_l = 2 (the T column is not proportional)", ring, point,
                   ranks=[("M_l", m_l(l, motions), 2)], zero=[("(25) for views 1, 2, 3", eq25(l, motions, 2, 3))])


def contained(parallel: bool = True) -> Claim:
    return Claim(
        "comment-3/contained", "rank M_l ≤ 1 implies (25), and says more", QUOTE_CONTAINED,
        "For every m ≥ 3 and coimages with l_1 ≠ 0: rank M_l ≤ 1 implies every (25) (each l_1k·(25) is a 2×2 minor "
        "of M_l, corollary-3/trilinear-forms); and there are coimages (m = 3) where every (25) vanishes but "
        "rank M_l = 2: (25) is strictly weaker than the rank condition.",
        ("field ℝ", "l_1 ≠ 0", "rotations R_i for the witness (exact Cayley rotations)"),
        proof=lambda size: [Uses("(25)·l_1k is a 2×2 minor of M_l", "corollary-3/trilinear-forms"),
                            contained_witness(size.seed, parallel)],
        note="'More general presentation' is read as: the constraints (25) are among the consequences of "
             "rank M_l ≤ 1 and do not imply it.")


STATEMENT = Statement("comment-3", "Constraints on rotations", QUOTE, (rotation_only(), contained()),
                      where="Section 3.2, Comment 3")
