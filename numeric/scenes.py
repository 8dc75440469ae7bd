"""Seeded exact scenes: rational cameras (Cayley rotations), points and lines, and a registry of named kinds.

Low level: every helper takes a `random.Random`, so the same seed gives the same numbers. Images are exact
projections of the ground truth (eqs. 8, 9), so every rank is known; `mismatch` perturbs one image to make the
features stop corresponding (Remark 2).

High level: ``generate(kind, seed, m, **params)`` returns a `GeneratedScene`: features, cameras (view 1 is
[I, 0], eq. 15), an optional plane, the rank the construction guarantees and a one-line note naming the
configuration and the statement. Equal arguments give equal scenes in every process (the RNG is seeded from the
text of the arguments, never from the salted ``hash``). Numbers are python-flint rationals throughout; rotations
are Cayley transforms of rational vectors. Every kind works for m from its minimum up to `MAX_VIEWS` = 8
(default m: max(minimum, 4)); the near kinds take ``k`` (1 … 60, default 30).

    kind                        group       min m  expected rank
    points                      generic     2      1   M_p (16), Lemma 1
    lines                       generic     2      1   M_l (23), Lemma 2
    point-on-line               generic     2      2   M_lp (33), Lemma 3
    lines-through-point         generic     2      1   M_pl (39), 1-3 lines per view, Lemma 4
    planar-points               generic     2      1   M_p with the plane row (44), Corollary 5
    planar-lines                generic     2      1   M_l with the plane row (44), Corollary 5
    mixed-55                    generic     6      1   eq. (55) (m = 6; more views add points)
    mixed-59                    generic     5      2   eq. (59) (m = 5; more views add lines)
    occluded-points             generic     3      1   M_p with empty stacks, Remark 2
    occluded-lines              generic     3      1   M_l with empty stacks, Remark 2
    points-at-infinity          generic     2      1   Remark 1
    lines-at-infinity           generic     2      1   Remark 1
    mixed-random                generic     2      1/2 random pattern: theorem_case(pattern).upper
    point-on-baseline           degenerate  2      0   Corollary 2, Fig. 2
    line-coplanar-centres       degenerate  2      0   Corollary 4, Fig. 3
    baseline-two-views          degenerate  3      1   Corollary 1 (2), i = j: rows of view 2 zero
    line-parallel-translation   degenerate  3      1   Section 3.2: row of view 2 zero, (26) trivial
    plane-through-o1            degenerate  2      1   π² = 0: plane row zero, (46) undefined
    m-lp-rank-one               degenerate  2      1   Section 5.2 (b), with nᵀc_i constant
    m-lp-paper-reading          degenerate  3      2   Section 5.2 (b) as written: not sufficient
    coincident-centres          degenerate  2      0   all T_i = 0
    pure-rotation               degenerate  3      1   one T_j = 0
    eq55-degenerate             degenerate  6      0   Fig. 8
    eq59-degenerate             degenerate  5      1   Fig. 10, worked out
    m-pl-rank-zero              degenerate  2      0   Lemma 4, Section 5.1 (b)
    mismatched-points           mismatch    2      2   (18) fails, Remark 2
    mismatched-lines            mismatch    3      2   a coimage plane misses L
    mismatched-point-on-line    mismatch    3      3   two skew rays
    mismatched-plane            mismatch    2      2   the point off π
    near-point-on-baseline      near        2      1   (0 unmoved) p 10⁻ᵏ off the baseline
    near-line-coplanar-centres  near        2      1   (0 unmoved) L 10⁻ᵏ off the plane of the centres
    near-coincident-centres     near        2      1   (0 unmoved) every centre 10⁻ᵏ from o_1
    near-m-lp-rank-one          near        2      2   (1 unmoved) o_2 10⁻ᵏ off the plane of l_1
    near-eq55-degenerate        near        6      1   (0 unmoved) p and L 10⁻ᵏ off Σ
    moved-points                near        2      2   (1 unmoved) one image coordinate + 10⁻ᵏ
    moved-lines                 near        3      2   (1 unmoved) one coimage coordinate + 10⁻ᵏ
    moved-point-on-line         near        3      3   (2 unmoved) one image coordinate + 10⁻ᵏ

The builders live in `mvrank.numeric.generic` (generic and mismatch), `mvrank.numeric.degenerate` and
`mvrank.numeric.near`; `KINDS_BY_GROUP` lists the kinds of each group for sweeps.
"""

from __future__ import annotations

import math
import random
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from flint import fmpq

from mvrank.features import Line3, project_line, project_point
from mvrank.geometry import Camera, cayley_rotation
from mvrank.linalg import Matrix, Vector, cross, dot, matvec, transpose
from mvrank.matrix import Feature, Pattern, multiple_view_matrix, pattern_of
from mvrank.numbers import to_fraction_text
from mvrank.scene import FORMAT
from mvrank.theorem import theorem_case

# --- random exact numbers -----------------------------------------------------------------------------


def rational(rng: random.Random, bound: int = 5, den: int = 7) -> fmpq:
    """A random rational p/q with |p| ≤ bound·q, 1 ≤ q ≤ den."""
    q = rng.randint(1, den)
    return fmpq(rng.randint(-bound * q, bound * q), q)


def vector(rng: random.Random, n: int, nonzero: bool = True) -> Vector:
    while True:
        v = [rational(rng) for _ in range(n)]
        if not nonzero or any(c != 0 for c in v):
            return v


def camera(rng: random.Random) -> Camera:
    """[R, T] with R = cayley(s) for a random rational s (an exact rotation) and a random T."""
    return Camera(cayley_rotation(vector(rng, 3, nonzero=False)), vector(rng, 3, nonzero=False))


def reference() -> Camera:
    """Π₁ = [I, 0] (eq. 15)."""
    one, zero = fmpq(1), fmpq(0)
    return Camera([[one if i == j else zero for j in range(3)] for i in range(3)], [zero] * 3)


def cameras(rng: random.Random, m: int) -> list[Camera]:
    """Π₁ = [I, 0] and m − 1 random cameras."""
    return [reference()] + [camera(rng) for _ in range(m - 1)]


def point(rng: random.Random, at_infinity: bool = False) -> Vector:
    """A homogeneous 3-D point [X, Y, Z, 1], or [v, 0] at infinity (Remark 1)."""
    return vector(rng, 3) + [fmpq(0) if at_infinity else fmpq(1)]


def line(rng: random.Random) -> Line3:
    """The line through two random finite points."""
    while True:
        A, B = point(rng), point(rng)
        if A != B:
            return Line3(A, B)


def images(cams: list[Camera], X: Vector) -> list[Vector]:
    """x_i = Π_i X for every camera (eq. 8)."""
    return [project_point(c, X) for c in cams]


def coimages(cams: list[Camera], L: Line3) -> list[Vector]:
    """l_i = (Π_i A) × (Π_i B) for every camera (eq. 9)."""
    return [project_line(c, L) for c in cams]


def mismatch(rng: random.Random, v: Vector) -> Vector:
    """`v` plus a random nonzero rational perturbation (a feature of some other point or line)."""
    while True:
        w = [a + rational(rng) for a in v]
        if any(c != 0 for c in w):
            return w


# --- geometry helpers shared by the generators ------------------------------------------------------------


def camera_at(R: Matrix, centre: Vector) -> Camera:
    """The camera with rotation R and optical centre c: Π = [R, −Rc] (so Π [c, 1] = 0)."""
    return Camera([list(r) for r in R], [-t for t in matvec(R, centre)])


def centre_of(cam: Camera) -> Vector:
    """c = −R⁻¹T for a rotation R (R⁻¹ = Rᵀ): the optical centre in the frame of view 1."""
    return [-t for t in matvec(transpose(cam.R), cam.T)]


def is_zero(v: Vector) -> bool:
    return all(c == 0 for c in v)


def parallel(u: Vector, v: Vector) -> bool:
    """u ∥ v (or one of them is zero), for 3-vectors."""
    return is_zero(cross(u, v))


def affine(X: Vector) -> Vector:
    """A finite 3-D point as [X, Y, Z, 1]."""
    return [*X, fmpq(1)]


def primitive(v: Vector) -> Vector:
    """The same homogeneous vector scaled to coprime integers (images and coimages are defined up to scale)."""
    den = math.lcm(*(int(c.q) for c in v))
    ints = [int(c.p) * (den // int(c.q)) for c in v]
    g = math.gcd(*ints) or 1
    return [fmpq(i // g) for i in ints]


def moving_cameras(rng: random.Random, m: int) -> list[Camera]:
    """[I, 0] and m − 1 cameras with random Cayley rotations and distinct random centres other than o_1."""
    centres: list[Vector] = []
    while len(centres) < m - 1:
        c = vector(rng, 3)
        if c not in centres:
            centres.append(c)
    return [reference()] + [camera_at(cayley_rotation(vector(rng, 3, nonzero=False)), c) for c in centres]


def off_baseline(cam: Camera, x: Vector) -> bool:
    """x̂_i T_i ≠ 0: the point with image x in this view is off the baseline o_1 o_i."""
    return not parallel(x, cam.T)


def misses_o1(cam: Camera, l: Vector) -> bool:
    """l_iᵀT_i ≠ 0: the preimage plane of l in this view does not contain o_1."""
    return dot(l, cam.T) != 0


def leaves_plane(cam: Camera, x: Vector, l1: Vector) -> bool:
    """l_1ᵀ R_i⁻¹ x_i ≠ 0: the ray of x_i is not parallel to the preimage plane of l_1 (block (56) has rank 2)."""
    return dot(l1, matvec(transpose(cam.R), x)) != 0


def point_feature(x: Vector) -> Feature:
    return Feature("point", primitive(x))


def line_feature(l: Vector) -> Feature:
    return Feature("line", primitive(l))


# --- the generated scene ------------------------------------------------------------------------------

@dataclass(frozen=True)
class Construction:
    """What a generator builds; `generate` adds the kind, seed, m and params."""

    d1: Feature
    rows: list[list[Feature]]
    motions: list[Camera]
    expected_rank: int
    note: str
    plane: list | None = None
    truth: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class GeneratedScene:
    """An exact scene of a named kind, with the rank its construction guarantees.

    `motions[k]` is (R_{k+2}, T_{k+2}) (view 1 is [I, 0], eq. 15); `rows[k]` the stack D_{k+2}^⊥ (empty for an
    occluded view, Remark 2); `plane` is π in the frame of view 1 (eq. 53). `truth` holds the 3-D construction
    (homogeneous points and `Line3` lines by name, the directions and normals of the degenerate sets, and for the
    near kinds what moved, along which unit vector and how far) — for checks and for reading, not part of M.
    """

    kind: str
    seed: int
    m: int
    d1: Feature
    rows: list[list[Feature]]
    motions: list[Camera]
    plane: list | None
    expected_rank: int
    params: dict[str, Any]
    note: str
    truth: dict[str, Any] = field(default_factory=dict)

    @property
    def pattern(self) -> Pattern:
        return pattern_of(self.d1, self.rows, self.plane is not None)

    @property
    def cameras(self) -> list[Camera]:
        """All m cameras, Π₁ = [I, 0] first."""
        return [reference(), *self.motions]

    @property
    def expected_verdict(self) -> str:
        """``holds`` / ``violated`` / ``degenerate``: the expected rank against Theorem 1's upper bound."""
        upper = theorem_case(self.pattern).upper
        if self.expected_rank > upper:
            return "violated"
        return "holds" if self.expected_rank == upper else "degenerate"

    def matrix(self) -> Matrix:
        """M of eq. (50), with the plane row (53) when the scene has a plane."""
        return multiple_view_matrix(self.d1, self.rows, self.motions, self.plane)

    def to_json(self) -> dict[str, Any]:
        """The scene as a ``mvrank-scene/1`` document (exact number strings, features named per view).

        In every view the point is ``p`` and the lines are ``L1``, ``L2``, … in the order of the stack (view 1:
        D_1); names label features within a view, not 3-D objects across views.
        """
        views: list[dict[str, dict[str, list[str]]]] = [{} for _ in range(self.m)]

        def put(view: int, stack: list[Feature]) -> list[str]:
            refs, n_lines = [], 0
            for f in stack:
                if f.kind == "point":
                    name = "p"
                else:
                    n_lines += 1
                    name = f"L{n_lines}"
                views[view].setdefault("points" if f.kind == "point" else "lines", {})[name] = _texts(f.vector)
                refs.append(f"{f.kind}:{name}")
            return refs

        d1 = put(0, [self.d1])[0]
        rows = [put(i, stack) for i, stack in enumerate(self.rows, start=1)]
        params = "".join(f", {k} = {v}" for k, v in sorted(self.params.items()))
        out: dict[str, Any] = {
            "format": FORMAT,
            "name": f"{self.kind} (seed {self.seed}, m = {self.m}{params})",
            "description": self.note,
            "cameras": [{"R": [_texts(r) for r in c.R], "T": _texts(c.T)} for c in self.cameras],
            "views": views,
            "pattern": {"D1": d1, "rows": rows},
        }
        if self.plane is not None:
            out["plane"] = _texts(self.plane)
        out["expect"] = {"rank": self.expected_rank, "verdict": self.expected_verdict}
        return out


def _texts(v: Vector) -> list[str]:
    return [to_fraction_text(fmpq(c)) for c in v]


# --- the registry -------------------------------------------------------------------------------------

MAX_VIEWS = 8
GROUPS = ("generic", "degenerate", "mismatch", "near")
Builder = Callable[..., Construction]


@dataclass(frozen=True)
class KindSpec:
    """A registered kind: its group, minimum number of views, builder and parameters (with defaults)."""

    kind: str
    group: str
    min_m: int
    build: Builder  # build(rng, m, **params) -> Construction
    params: Mapping[str, Any]
    unseeded: tuple[str, ...] = ()  # parameters that do not enter the RNG seed (k: the draw is the same for all k)

    @property
    def default_m(self) -> int:
        return max(self.min_m, 4)


KINDS: dict[str, KindSpec] = {}
GENERATORS: dict[str, Builder] = {}
KINDS_BY_GROUP: dict[str, list[str]] = {g: [] for g in GROUPS}


def register(kind: str, group: str, min_m: int, unseeded: tuple[str, ...] = (), **params: Any):
    """Decorator: register `build(rng, m, **params)` as `kind` (the parameters' defaults given here)."""
    if group not in GROUPS:
        raise ValueError(f"unknown group {group!r}")

    def wrap(build: Builder) -> Builder:
        if kind in KINDS:
            raise ValueError(f"kind {kind!r} registered twice")
        KINDS[kind] = KindSpec(kind, group, min_m, build, dict(params), unseeded)
        GENERATORS[kind] = build
        KINDS_BY_GROUP[group].append(kind)
        return build

    return wrap


def all_kinds() -> list[str]:
    """Every kind, group by group in the order of `GROUPS`."""
    return [k for g in GROUPS for k in KINDS_BY_GROUP[g]]


def min_views(kind: str) -> int:
    return _spec(kind).min_m


def _spec(kind: str) -> KindSpec:
    if kind not in KINDS:
        raise ValueError(f"unknown scene kind {kind!r}; known kinds: {', '.join(all_kinds())}")
    return KINDS[kind]


def resolve(kind: str, m: int | None, params: Mapping[str, Any]) -> tuple[KindSpec, int, dict[str, Any]]:
    """Check the arguments of `generate` and fill in the defaults; raises `ValueError` naming the problem."""
    spec = _spec(kind)
    if m is None:
        m = spec.default_m
    if isinstance(m, bool) or not isinstance(m, int) or not spec.min_m <= m <= MAX_VIEWS:
        raise ValueError(f"{kind}: m must be an integer from {spec.min_m} to {MAX_VIEWS}, got {m!r}")
    unknown = sorted(set(params) - set(spec.params))
    if unknown:
        allowed = ", ".join(spec.params) or "none"
        raise ValueError(f"{kind}: unknown parameter(s) {', '.join(unknown)} (allowed: {allowed})")
    return spec, m, {**spec.params, **params}


def rng_for(kind: str, seed: int, m: int, params: Mapping[str, Any]) -> random.Random:
    """The RNG of one scene, seeded from the text of its arguments (stable across processes and platforms)."""
    spec = _spec(kind)
    seeded = sorted((k, v) for k, v in params.items() if k not in spec.unseeded)
    return random.Random(f"mvrank-scene:{kind}:{seed}:{m}:{seeded}")


def generate(kind: str, seed: int, m: int | None = None, **params: Any) -> GeneratedScene:
    """The scene of `kind` for `seed` with `m` views (default: max(minimum, 4)); equal arguments, equal scenes."""
    if isinstance(seed, bool) or not isinstance(seed, int):
        raise ValueError(f"seed must be an integer, got {seed!r}")
    spec, m, params = resolve(kind, m, params)
    built = spec.build(rng_for(kind, seed, m, params), m, **params)
    return assemble(kind, seed, m, params, built)


def assemble(kind: str, seed: int, m: int, params: dict[str, Any], built: Construction) -> GeneratedScene:
    """Wrap a `Construction` after checking its shape (a failed check is a bug in the generator)."""
    if len(built.rows) != m - 1 or len(built.motions) != m - 1 or not any(built.rows):
        raise RuntimeError(f"{kind}: generator built {len(built.rows)} stacks / {len(built.motions)} motions "
                           f"for m = {m}")
    for f in [built.d1, *(f for stack in built.rows for f in stack)]:
        if is_zero(f.vector) or not all(isinstance(c, fmpq) for c in f.vector):
            raise RuntimeError(f"{kind}: generator built a zero or non-rational feature {f}")
    return GeneratedScene(kind, seed, m, built.d1, built.rows, built.motions, built.plane, built.expected_rank,
                          dict(params), built.note, built.truth)


def table() -> list[tuple[str, str, int, str]]:
    """(kind, group, minimum m, expected rank at the default m) for every kind."""
    rows = []
    for kind in all_kinds():
        spec = KINDS[kind]
        ranks = sorted({generate(kind, s, spec.default_m).expected_rank for s in range(6)})
        rows.append((kind, spec.group, spec.min_m, "/".join(map(str, ranks))))
    return rows


# The generator modules register their kinds on import (they import the helpers above).
from mvrank.numeric import degenerate, generic, near  # noqa: E402, F401
