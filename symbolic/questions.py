"""The ideal-theoretic questions the paper raises, each answered by Singular for exact cameras (`mvrank ideals`).

A question compares ideals built in `mvrank.symbolic.multiview` and reports, per comparison, ``equal``,
``equal-after-saturation by …``, ``strictly-contained`` (with a generator of the larger ideal that the smaller
one lacks) or ``incomparable`` (`mvrank.symbolic.ideals.compare`). Saturations tried, in order: the irrelevant
ideal ⟨·₁⟩ of view 1, the irrelevant ideals of all views, and — for the questions where the paper's proofs use
xᵀx > 0 or lᵀl > 0 (true over ℝ, false in a polynomial ring) — those quadrics as well.

| question              | compares                                                       | statements                 |
|-----------------------|----------------------------------------------------------------|----------------------------|
| points-minors         | I₂(M_p) (16) vs J (multiview ideal)                            | corollary-1                |
| points-paper          | (18) + (19) as written vs J                                     | corollary-1                |
| points-pairs-triples  | (18) + (19) of every pair and triple vs J                       | corollary-1 (APT 2019)     |
| points-bilinear       | the bilinear (2-focal) ideal vs J, and their zero sets          | corollary-1 (APT 2019)     |
| points-focals         | 2-, 3-, 4-focals vs J; a Gröbner basis in several orders?       | AST 2013                   |
| points-quadrilinear   | 2+3-focals vs 2+3+4-focals (m ≥ 4)                              | theorem-1, HA 1997         |
| lemma-1               | I_{m+4}(N_p) (11) vs I₂(M_p) (16)                               | lemma-1                    |
| lines-minors          | I₂(M_l) (23) vs I₃(N_l) (13)                                    | lemma-2, corollary-3       |
| lines-paper           | (25) + (26) as written vs I₃(N_l)                               | corollary-3                |
| lines-multiview       | I₃(N_l) vs J_l (vanishing ideal of line coimages)               | lemma-2                    |
| inclusion             | I₃(M_lp) (33) vs J_lp; factors; multilinear generators?         | lemma-3                    |
| point-line-line       | I₂(M_pl) (39) and (41) vs J_pl                                  | eq-41, corollary-6         |
| quadrilinear          | M_lp's ≤ 2-view minors vs all; J_lp vs its three-view parts     | theorem-1, section-3.3.1   |
| planar                | I₂(M_p with plane row (44)) and (45) vs J_π                     | corollary-5, corollary-7   |
"""

from __future__ import annotations

import functools
import random
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from itertools import combinations
from typing import Any

import flint

from mvrank.symbolic import multiview as mv
from mvrank.symbolic.families import derive
from mvrank.symbolic.ideals import (
    Comparison,
    Ideal,
    Saturation,
    compare,
    eliminate,
    is_groebner_basis,
    minimal_generators,
    saturate,
)
from mvrank.symbolic.structure import group_of, structure
from mvrank.symbolic.symbols import camera_values

P, L = "point", "line"


@dataclass
class Answer:
    """One question answered: its comparisons (role → `Comparison`) and other facts, for one camera set."""

    question: str
    views: int
    cameras: str
    seed: int
    statements: tuple[str, ...]
    comparisons: list[tuple[str, Comparison]] = field(default_factory=list)
    facts: dict[str, Any] = field(default_factory=dict)
    seconds: float = 0.0

    def comparison(self, role: str) -> Comparison:
        for r, c in self.comparisons:
            if r == role:
                return c
        raise KeyError(f"{self.question}: no comparison {role!r}")

    def as_json(self, timings: bool = False) -> dict[str, Any]:
        out: dict[str, Any] = {"question": self.question, "views": self.views, "cameras": self.cameras,
                               "seed": self.seed, "statements": list(self.statements),
                               "comparisons": [{"role": r, **c.as_json()} for r, c in self.comparisons],
                               "facts": self.facts}
        if timings:
            out["seconds"] = round(self.seconds, 3)
        return out


@dataclass(frozen=True)
class Question:
    name: str
    title: str
    statements: tuple[str, ...]
    min_views: int
    run: Callable[[Sequence[Any], Answer, random.Random], None]
    symbolic: int = 0  # the largest m answered with symbolic cameras (0: none; see SYMBOLIC)


SYMBOLIC = ("With symbolic cameras (every entry of R_i, T_i a parameter: QQ(R, T), R_i ∈ GL(3) generic) only the "
            "line questions are within reach: eliminating the point and the depths for the multiview ideal J over "
            "QQ(R_2, T_2, R_3, T_3) (m = 3) did not finish in 300 s, nor with Cayley-parametrised rotations; deciding "
            "I₂(M_p) ⊆ I₇(N_p) over QQ(R, T) for m = 3 did not finish in 120 s; the line questions for m = 4 did not "
            "finish in 290 s; and with rotations as parameters "
            "even I₂(M_l) against I₃(N_l) did not finish in 600 s (Singular, this 2-core machine). Use exact "
            "cameras (generic, collinear, coplanar, coincident) with several seeds.")


# --- saturations ---------------------------------------------------------------------------------------------


def _bases(kinds: Sequence[str]) -> list[str]:
    return [("x" if k == P else "l") + str(i) for i, k in enumerate(kinds, start=1)]


def saturations(kinds: Sequence[str], norms: bool = False, cams: Any = None) -> list[Saturation]:
    """⟨view 1⟩, then ⟨view 1⟩·…·⟨view m⟩, then (with `norms`) also every ⟨vᵀv⟩ of the views (in the ring of
    `cams`: with symbolic cameras their parameters are part of it)."""
    ring, params = mv.ring_of(kinds, cams)
    bases = _bases(kinds)
    irr = tuple(mv.irrelevant(ring, b, params) for b in bases)
    out = [Saturation(f"⟨{bases[0]}⟩", irr[:1]),
           Saturation(f"⟨{bases[0]}⟩·…·⟨{bases[-1]}⟩ (all views' irrelevant ideals)", irr)]
    if norms:
        quad = tuple(mv.norm(ring, b, params) for b in bases)
        out.append(Saturation(f"the irrelevant ideals and ⟨{bases[0]}ᵀ{bases[0]}⟩ … ⟨{bases[-1]}ᵀ{bases[-1]}⟩",
                              irr + quad))
    return out


# --- the questions -----------------------------------------------------------------------------------------------


def _points_minors(cams, ans, rng) -> None:
    J = mv.multiview_ideal(cams)
    ans.comparisons.append(("I₂(M_p) vs J", compare(mv.point_minors(cams), J, saturations([P] * len(cams)))))


def _points_paper(cams, ans, rng) -> None:
    J = mv.multiview_ideal(cams)
    ans.comparisons.append(("(18)+(19) as written vs J",
                            compare(mv.paper_point_forms(cams), J, saturations([P] * len(cams)))))


def _points_pairs_triples(cams, ans, rng) -> None:
    J = mv.multiview_ideal(cams)
    ans.comparisons.append(("(18)+(19) of all pairs and triples vs J",
                            compare(mv.pairs_and_triples_forms(cams), J, saturations([P] * len(cams)))))


def _points_bilinear(cams, ans, rng) -> None:
    J = mv.multiview_ideal(cams)
    sats = saturations([P] * len(cams))[1:]
    ans.comparisons.append(("2-focals (bilinear) vs J", compare(mv.focal_ideal(cams, (2,)), J, sats,
                                                                   zero_sets=True)))


def _points_focals(cams, ans, rng) -> None:
    J = mv.multiview_ideal(cams)
    F = mv.focal_ideal(cams)
    ans.comparisons.append(("2,3,4-focals vs J", compare(F, J)))
    weights = ",".join(str(rng.randint(1, 9)) for _ in F.ring)
    orders = ("dp", "lp", "rp", f"wp({weights})")
    ans.facts["focals_groebner_basis_in"] = {o: is_groebner_basis(F, o) for o in orders}
    ans.facts["focals"] = len(F.gens)


def _points_quadrilinear(cams, ans, rng) -> None:
    bitri = mv.focal_ideal(cams, (2, 3))
    every = mv.focal_ideal(cams, (2, 3, 4))
    ans.comparisons.append(("2+3-focals vs 2+3+4-focals", compare(bitri, every, saturations([P] * len(cams)))))
    ans.comparisons.append(("2+3-focals vs J", compare(bitri, mv.multiview_ideal(cams))))


def _lemma_1(cams, ans, rng) -> None:
    kinds = [P] * len(cams)
    ans.comparisons.append(("I₂(M_p) vs I_{m+4}(N_p)",
                            compare(mv.point_minors(cams), mv.n_p_ideal(cams), saturations(kinds, norms=True))))


def _exact(cams: Any) -> bool:
    """Exact cameras; with symbolic ones the saturations by the quadrics lᵀl are left out (out of reach: the
    saturation by ⟨l1ᵀl1⟩ … over QQ(R, T), m = 3, did not finish in 40 s)."""
    return not isinstance(cams, mv.SymbolicCameras)


def _lines_minors(cams, ans, rng) -> None:
    kinds = [L] * len(cams)
    ans.comparisons.append(("I₂(M_l) vs I₃(N_l)",
                            compare(mv.line_minors(cams), mv.n_l_ideal(cams), saturations(kinds, _exact(cams), cams),
                                    zero_sets=True)))


def _lines_paper(cams, ans, rng) -> None:
    kinds = [L] * len(cams)
    ans.comparisons.append(("(25)+(26) as written vs I₃(N_l)",
                            compare(mv.paper_line_forms(cams), mv.n_l_ideal(cams),
                                    saturations(kinds, _exact(cams), cams), zero_sets=True)))


def _lines_multiview(cams, ans, rng) -> None:
    ans.comparisons.append(("I₃(N_l) vs J_l", compare(mv.n_l_ideal(cams), mv.line_multiview_ideal(cams),
                                                      saturations([L] * len(cams)))))


def _multidegree(g: dict, ring: Sequence[str]) -> tuple[tuple[str, int], ...]:
    groups: dict[str, list[int]] = {}
    for k, n in enumerate(ring):
        groups.setdefault(group_of(n), []).append(k)
    degs = {}
    for name, idx in groups.items():
        ds = {sum(e[k] for k in idx) for e in g}
        degs[name] = ds.pop() if len(ds) == 1 else -1  # -1: not homogeneous in that group
    return tuple(sorted(degs.items()))


def _generator_shapes(I: Ideal) -> dict[str, Any]:
    shapes: dict[str, int] = {}
    multilinear = True
    for g in I.gens:
        md = _multidegree(g, I.ring)
        multilinear &= all(0 <= d <= 1 for _, d in md)
        key = " ".join(f"{n}:{d}" for n, d in md if d)
        shapes[key] = shapes.get(key, 0) + 1
    return {"count": len(I.gens), "multidegrees": dict(sorted(shapes.items())), "all_multilinear": multilinear}


def _factor_shapes(cams) -> dict[str, int]:
    cs = derive("inclusion", views=len(cams), fixed=camera_values(list(cams)))
    shapes: dict[str, int] = {}
    for mn in cs.minors:
        s = structure(mn.poly, cs.names)
        key = " · ".join(
            ("[" + " ".join(f"{g}:{d}" for g, d in sorted(f.image_degrees.items())) + "]")
            + (f"^{f.exponent}" if f.exponent > 1 else "") for f in s.factors)
        shapes[key] = shapes.get(key, 0) + 1
    return dict(sorted(shapes.items(), key=lambda kv: -kv[1]))


def _inclusion(cams, ans, rng) -> None:
    m = len(cams)
    kinds = [L] + [P] * (m - 1)
    I = mv.inclusion_minors(cams)
    sats = saturations(kinds, norms=True)
    ans.comparisons.append(("I₃(M_lp) vs J_lp", compare(I, mv.line_point_ideal(cams), sats)))
    ans.facts["minor_factorisations"] = _factor_shapes(cams)
    saturated = saturate(I, sats[1].by)
    ans.facts["minimal_generators_after_saturation"] = {"by": sats[1].label,
                                                        **_generator_shapes(minimal_generators(saturated))}


def _point_line_line(cams, ans, rng) -> None:
    kinds = [P] + [L] * (len(cams) - 1)
    J = mv.point_line_ideal(cams)
    sats = saturations(kinds, norms=True)
    ans.comparisons.append(("I₂(M_pl) vs J_pl", compare(mv.point_line_minors(cams), J, sats)))
    ans.comparisons.append(("(41) as written vs J_pl", compare(mv.paper_point_line_forms(cams), J, sats)))


def _three_view_parts(J: Ideal, kinds: Sequence[str]) -> Ideal:
    """Σ over three-view subsets S of J ∩ QQ[the variables of S]."""
    bases = _bases(kinds)
    gens: list = []
    for keep in combinations(range(len(kinds)), 3):
        drop = [f"{bases[v]}_{c}" for v in range(len(kinds)) if v not in keep for c in (1, 2, 3)]
        part = eliminate(J, drop)
        where = {n: k for k, n in enumerate(J.ring)}
        for g in part.gens:  # back into the full ring
            gens.append({tuple(_embed(e, part.ring, where, len(J.ring))): c for e, c in g.items()})
    return Ideal(J.ring, tuple(gens), "the three-view parts of J (Σ J ∩ QQ[views i, j, k])")


def _embed(e: tuple[int, ...], ring: Sequence[str], where: dict[str, int], n: int) -> list[int]:
    full = [0] * n
    for k, a in enumerate(e):
        full[where[ring[k]]] = a
    return full


def _quadrilinear(cams, ans, rng) -> None:
    kinds = [L] + [P] * (len(cams) - 1)
    low = mv.inclusion_minors(cams, four_view=False)
    every = mv.inclusion_minors(cams)
    ans.facts["four_view_minors"] = len(mv.inclusion_minors(cams, four_view=True).gens)
    ans.comparisons.append(("≤ 2-view minors of M_lp vs all 3×3 minors", compare(low, every, saturations(kinds))))
    J = mv.line_point_ideal(cams)
    ans.comparisons.append(("three-view parts of J_lp vs J_lp", compare(_three_view_parts(J, kinds), J)))


def plane(rng: random.Random) -> list:
    """A random rational plane (π¹, π²) with π² ≠ 0 (it misses o_1)."""
    coords = [flint.fmpq(rng.randint(-4, 4), rng.randint(1, 3)) for _ in range(3)]
    return coords + [flint.fmpq(rng.choice([-3, -2, -1, 1, 2, 3]))]


def _planar(cams, ans, rng) -> None:
    pi = plane(rng)
    ans.facts["plane"] = [str(c) for c in pi]
    J = mv.planar_multiview_ideal(cams, pi)
    sats = saturations([P] * len(cams))
    ans.comparisons.append(("I₂(M_p + plane row) vs J_π", compare(mv.planar_minors(cams, pi), J, sats)))
    ans.comparisons.append(("(45) as written vs J_π", compare(mv.paper_homography_forms(cams, pi), J, sats)))


QUESTIONS: dict[str, Question] = {q.name: q for q in (
    Question("points-minors", "the 2×2 minors of M_p against the multiview ideal", ("corollary-1", "eq-16"), 2,
             _points_minors),
    Question("points-paper", "(18) + (19) as the paper writes them against the multiview ideal",
             ("corollary-1", "eq-18", "eq-19"), 3, _points_paper),
    Question("points-pairs-triples", "(18) + (19) of every pair and triple of views against the multiview ideal",
             ("corollary-1",), 3, _points_pairs_triples),
    Question("points-bilinear", "the bilinear constraints alone against the multiview ideal", ("corollary-1",), 3,
             _points_bilinear),
    Question("points-focals", "the 2-, 3-, 4-focals (Aholt–Sturmfels–Thomas) against the multiview ideal",
             ("corollary-1", "theorem-1"), 2, _points_focals),
    Question("points-quadrilinear", "are the 4-focals in the ideal of the 2- and 3-focals?", ("theorem-1",), 4,
             _points_quadrilinear),
    Question("lemma-1", "the maximal minors of N_p against the 2×2 minors of M_p", ("lemma-1",), 2, _lemma_1),
    Question("lines-minors", "the 2×2 minors of M_l against the 3×3 minors of N_l", ("lemma-2", "corollary-3"), 3,
             _lines_minors, symbolic=3),
    Question("lines-paper", "(25) + (26) as written against the 3×3 minors of N_l",
             ("corollary-3", "eq-25", "eq-26"), 3, _lines_paper, symbolic=3),
    Question("lines-multiview", "the 3×3 minors of N_l against the vanishing ideal of line coimages",
             ("lemma-2",), 3, _lines_multiview),
    Question("inclusion", "the 3×3 minors of M_lp: factors, saturation, multilinear generators", ("lemma-3",), 3,
             _inclusion),
    Question("point-line-line", "the 2×2 minors of M_pl and (41) against the incidence ideal",
             ("eq-41", "corollary-6"), 3, _point_line_line),
    Question("quadrilinear", "are the four-view minors of M_lp in the ideal of the others?",
             ("theorem-1", "lemma-3"), 4, _quadrilinear),
    Question("planar", "the minors of M_p with the plane row and (45) against the planar multiview ideal",
             ("corollary-5", "corollary-7", "eq-45"), 2, _planar),
)}


def ask(name: str, views: int = 3, cameras: str = "generic", seed: int = 0) -> Answer:
    """Answer question `name` for `views` exact cameras of kind `cameras` (`multiview.CAMERA_SETS`)."""
    if name not in QUESTIONS:
        raise ValueError(f"unknown question {name!r}; one of: {', '.join(QUESTIONS)}")
    q = QUESTIONS[name]
    if views < q.min_views:
        raise ValueError(f"question {name!r} needs at least {q.min_views} views, got {views}")
    if cameras == "symbolic" and views > q.symbolic:
        reach = f"up to m = {q.symbolic}" if q.symbolic else "not"
        raise ValueError(f"question {name!r} is answered with symbolic cameras {reach}. {SYMBOLIC}")
    cams = mv.cameras(cameras, views, seed)
    ans = Answer(name, views, cameras, seed, q.statements)
    start = time.perf_counter()
    q.run(cams, ans, random.Random(f"mvrank-question:{name}:{views}:{cameras}:{seed}"))
    ans.seconds = time.perf_counter() - start
    return ans


@functools.lru_cache(maxsize=64)
def ask_once(name: str, views: int = 3, cameras: str = "generic", seed: int = 0) -> Answer:
    """`ask`, computed once per process for the same arguments (several claims read one answer; do not mutate it)."""
    return ask(name, views, cameras, seed)
