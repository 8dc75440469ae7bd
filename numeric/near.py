"""Near-degenerate and near-correspondent families: a configuration moved by exactly δ = 10⁻ᵏ (k = 1 … 60).

- ``near-<degenerate kind>``: the degenerate configuration with one part moved off the degeneracy by δ, along a
  rational unit vector orthogonal to the degenerate set, so that the Euclidean distance is exactly δ (each note
  says what moved and from what); the expected rank is the generic one.
- ``moved-<kind>``: exact images of a generic configuration (primitive integer vectors) with one image
  coordinate moved by exactly δ; the expected rank is the bound + 1 (the features no longer correspond).

The random draw does not depend on k (it is seeded without it), so the scenes of one seed for k = 1 … 60 are
the same configuration moved less and less; `unperturbed(kind, seed, m)` is that configuration with δ = 0
(rank: the degenerate one, resp. the bound). Every other number is small — rotations are Cayley transforms of
s ∈ {0, ±½, ±1}³ (denominators ≤ 16), centres and points have denominators ≤ 2 — so that δ dominates the size
of the data. Unit vectors are columns of such rotations.
"""

from __future__ import annotations

import random
from collections.abc import Callable

from flint import fmpq

from mvrank.features import Line3, project_point
from mvrank.geometry import Camera, cayley_rotation
from mvrank.linalg import Matrix, Vector, cross, matvec, transpose
from mvrank.matrix import Feature
from mvrank.numeric.scenes import (
    Construction,
    GeneratedScene,
    affine,
    assemble,
    camera_at,
    centre_of,
    coimages,
    images,
    is_zero,
    leaves_plane,
    line_feature,
    misses_o1,
    off_baseline,
    parallel,
    point_feature,
    primitive,
    reference,
    register,
    resolve,
    rng_for,
)

DEFAULT_K = 30
MAX_K = 60
NearBuilder = Callable[[random.Random, int, fmpq, str], Construction]
BUILDERS: dict[str, NearBuilder] = {}


def near_kind(kind: str, min_m: int) -> Callable[[NearBuilder], NearBuilder]:
    """Register `build(rng, m, delta, size)` as `kind`, with parameter k (δ = 10⁻ᵏ; size is the text "10^-k")."""

    def wrap(build: NearBuilder) -> NearBuilder:
        def generator(rng: random.Random, m: int, k: int = DEFAULT_K) -> Construction:
            if isinstance(k, bool) or not isinstance(k, int) or not 1 <= k <= MAX_K:
                raise ValueError(f"{kind}: k must be an integer from 1 to {MAX_K}, got {k!r}")
            return build(rng, m, fmpq(1, 10**k), f"10^-{k}")

        register(kind, "near", min_m, unseeded=("k",), k=DEFAULT_K)(generator)
        BUILDERS[kind] = build
        return build

    return wrap


def unperturbed(kind: str, seed: int, m: int | None = None) -> GeneratedScene:
    """The scene of `generate(kind, seed, m, k=…)` before the move (δ = 0), with params {"k": None}."""
    if kind not in BUILDERS:
        raise ValueError(f"{kind!r} is not a near kind ({', '.join(BUILDERS)})")
    _, m, params = resolve(kind, m, {})
    built = BUILDERS[kind](rng_for(kind, seed, m, params), m, fmpq(0), "0")
    return assemble(kind, seed, m, {"k": None}, built)


# --- small exact numbers ------------------------------------------------------------------------------


def small_rotation(rng: random.Random) -> Matrix:
    """cayley(s), s ∈ {0, ±½, ±1}³ with at least two nonzero entries: entries p/q with q | 4 + |2s|² ≤ 16."""
    while True:
        s = [fmpq(rng.randint(-2, 2), 2) for _ in range(3)]
        if sum(1 for c in s if c != 0) >= 2:
            return cayley_rotation(s)


def unit_frame(rng: random.Random) -> list[Vector]:
    """Three rational orthonormal vectors: the columns of a small rotation."""
    return transpose(small_rotation(rng))


def small(rng: random.Random, bound: int = 4, nonzero: bool = False) -> fmpq:
    """p/2 with |p/2| ≤ bound."""
    while True:
        q = fmpq(rng.randint(-2 * bound, 2 * bound), 2)
        if q != 0 or not nonzero:
            return q


def small_integers(rng: random.Random, n: int, bound: int = 6, exclude: tuple = ()) -> list[fmpq]:
    """n distinct nonzero integers in [−bound, bound], none in `exclude`."""
    pool = [fmpq(t) for t in range(-bound, bound + 1) if t != 0 and fmpq(t) not in exclude]
    return rng.sample(pool, n)


def small_vector(rng: random.Random) -> Vector:
    while True:
        v = [small(rng) for _ in range(3)]
        if not is_zero(v):
            return v


def small_cameras(rng: random.Random, m: int) -> list[Camera]:
    """[I, 0] and m − 1 cameras with small rotations and distinct nonzero integer centres (|c_k| ≤ 3)."""
    centres: list[Vector] = []
    while len(centres) < m - 1:
        c = [fmpq(rng.randint(-3, 3)) for _ in range(3)]
        if not is_zero(c) and c not in centres:
            centres.append(c)
    return [reference()] + [camera_at(small_rotation(rng), c) for c in centres]


def _lin(*terms: tuple) -> Vector:
    """Σ a·v over (a, v) pairs."""
    out = [fmpq(0)] * 3
    for a, v in terms:
        out = [o + a * c for o, c in zip(out, v, strict=True)]
    return out


def _ranks(delta: fmpq, moved: int, unmoved: int) -> int:
    return moved if delta else unmoved


def _unmoved(size: str) -> str:
    return "" if size != "0" else "unmoved (δ = 0): "


# --- near-degenerate ----------------------------------------------------------------------------------


@near_kind("near-point-on-baseline", 2)
def near_point_on_baseline(rng: random.Random, m: int, delta: fmpq, size: str) -> Construction:
    e1, e2, _ = unit_frame(rng)
    d = primitive(e1)  # the baseline through o_1 and every centre
    *ts, t = small_integers(rng, m)
    cams = [reference()] + [camera_at(small_rotation(rng), _lin((s, d))) for s in ts]
    before = _lin((t, d))
    X = affine(_lin((1, before), (delta, e2)))
    xs = images(cams, X)
    return Construction(point_feature(xs[0]), [[point_feature(x)] for x in xs[1:]], cams[1:], _ranks(delta, 1, 0),
                        f"{_unmoved(size)}p moved off the line through all centres (point-on-baseline) by exactly "
                        f"{size} along a rational unit vector ⊥ that line (Euclidean distance {size}): rank(M_p) = "
                        f"{_ranks(delta, 1, 0)} (Corollary 2)",
                        truth={"points": {"p": X}, "line": d, "before": before, "unit": e2, "distance": delta})


@near_kind("near-line-coplanar-centres", 2)
def near_line_coplanar_centres(rng: random.Random, m: int, delta: fmpq, size: str) -> Construction:
    e1, e2, n = unit_frame(rng)
    U, V = primitive(e1), primitive(e2)  # Σ = span(U, V), unit normal n
    while True:
        centres = [_lin((fmpq(rng.randint(-3, 3)), U), (fmpq(rng.randint(-3, 3)), V)) for _ in range(m - 1)]
        A0, B0 = (_lin((small(rng), U), (small(rng), V)) for _ in range(2))
        w = [b - a for a, b in zip(A0, B0, strict=True)]
        if any(is_zero(c) for c in centres) or len({tuple(c) for c in centres}) < m - 1 or is_zero(w):
            continue
        if any(parallel([c - a for c, a in zip(o, A0, strict=True)], w) for o in [[fmpq(0)] * 3, *centres]):
            continue  # the unmoved line would pass through a centre
        if not parallel(centres[0], w):  # o_2 is off the line through o_1 parallel to L: row 2 of M_l nonzero
            break
    L = Line3(affine(_lin((1, A0), (delta, n))), affine(_lin((1, B0), (delta, n))))
    cams = [reference()] + [camera_at(small_rotation(rng), c) for c in centres]
    ls = coimages(cams, L)
    return Construction(line_feature(ls[0]), [[line_feature(l)] for l in ls[1:]], cams[1:], _ranks(delta, 1, 0),
                        f"{_unmoved(size)}L translated by exactly {size} along the unit normal of the plane Σ of all "
                        f"centres (line-coplanar-centres; every point of L at distance {size} from Σ): rank(M_l) = "
                        f"{_ranks(delta, 1, 0)} (Corollary 4)",
                        truth={"lines": {"L": L}, "unit": n, "distance": delta})


@near_kind("near-coincident-centres", 2)
def near_coincident_centres(rng: random.Random, m: int, delta: fmpq, size: str) -> Construction:
    units = [[rng.choice((1, -1)) * c for c in rng.choice(unit_frame(rng))] for _ in range(m - 1)]
    while True:
        X = affine(small_vector(rng))
        if not parallel(X[:3], units[0]):  # p off the baseline o_1 o_2 (its direction does not depend on δ)
            break
    cams = [reference()] + [camera_at(small_rotation(rng), _lin((delta, u))) for u in units]
    xs = images(cams, X)
    return Construction(point_feature(xs[0]), [[point_feature(x)] for x in xs[1:]], cams[1:], _ranks(delta, 1, 0),
                        f"{_unmoved(size)}every centre at distance exactly {size} from o_1 (c_i = {size}·u_i, u_i a "
                        f"rational unit vector; coincident-centres moved apart): rank(M_p) = {_ranks(delta, 1, 0)}",
                        truth={"points": {"p": X}, "units": units, "distance": delta})


@near_kind("near-m-lp-rank-one", 2)
def near_m_lp_rank_one(rng: random.Random, m: int, delta: fmpq, size: str) -> Construction:
    e1, e2, e3 = unit_frame(rng)
    d, n, l1 = primitive(e1), primitive(e2), primitive(e3)  # the preimage plane of l_1 is span(d, n)
    b = fmpq(rng.randint(-3, 3))
    *ts, t = small_integers(rng, m)
    centres = [_lin((b, n), (s, d)) for s in ts]  # on K = {b n + s d}, which holds p too
    centres[0] = _lin((1, centres[0]), (delta, e3))  # o_2 moved off the plane by δ
    cams = [reference()] + [camera_at(small_rotation(rng), c) for c in centres]
    X = affine(_lin((b, n), (t, d)))
    xs = images(cams, X)
    return Construction(line_feature(l1), [[point_feature(x)] for x in xs[1:]], cams[1:], _ranks(delta, 2, 1),
                        f"{_unmoved(size)}m-lp-rank-one with o_2 moved off the preimage plane of l_1 by exactly "
                        f"{size} along its unit normal: rank(M_lp) = {_ranks(delta, 2, 1)} (Section 5.2)",
                        truth={"points": {"p": X}, "unit": e3, "distance": delta})


@near_kind("near-eq55-degenerate", 6)
def near_eq55_degenerate(rng: random.Random, m: int, delta: fmpq, size: str) -> Construction:
    e1, e2, n = unit_frame(rng)
    U, V = primitive(e1), primitive(e2)  # K = span(U), Σ = span(U, V)
    *ts, a = small_integers(rng, m - 3)
    W = _lin((small(rng), U), (small(rng, nonzero=True), V))  # the direction of L, in Σ and off K
    p0 = _lin((a, U))
    while True:
        line_centres = [_lin((fmpq(rng.randint(-3, 3)), U), (fmpq(rng.randint(-3, 3)), V)) for _ in range(3)]
        centres = line_centres + [_lin((s, U)) for s in ts]
        if any(is_zero(c) for c in centres) or len({tuple(c) for c in centres}) < m - 1:
            continue
        if not any(parallel([c - q for c, q in zip(o, p0, strict=True)], W) for o in line_centres):
            break  # the unmoved L misses o_2, o_3, o_4
    p = _lin((1, p0), (delta, n))
    X = affine(p)
    L = Line3(X, affine(_lin((1, p), (1, W))))
    cams = [reference()] + [camera_at(small_rotation(rng), c) for c in centres]
    xs, ls = images(cams, X), coimages(cams, L)
    rows = [[line_feature(l)] for l in ls[1:4]] + [[point_feature(x)] for x in xs[4:]]
    return Construction(point_feature(xs[0]), rows, cams[1:], _ranks(delta, 1, 0),
                        f"{_unmoved(size)}eq55-degenerate with p and L translated together by exactly {size} along "
                        f"the unit normal of Σ (p at distance {size} from K and from Σ): rank {_ranks(delta, 1, 0)} "
                        "(eq. 55, Fig. 8)",
                        truth={"points": {"p": X}, "lines": {"L": L}, "line": U, "before": p0, "unit": n,
                               "distance": delta})


# --- moved image coordinates --------------------------------------------------------------------------


def _move(v: Vector, r: int, delta: fmpq) -> Vector:
    return [c + delta if i == r else c for i, c in enumerate(v)]


def _moved_truth(j: int, r: int, kind: str, delta: fmpq, **extra) -> dict:
    return {"moved": {"view": j, "feature": kind, "coordinate": r}, "distance": delta, **extra}


@near_kind("moved-points", 2)
def moved_points(rng: random.Random, m: int, delta: fmpq, size: str) -> Construction:
    j = rng.randint(2, m)
    while True:
        cams = small_cameras(rng, m)
        X = affine(small_vector(rng))
        xs = [primitive(x) for x in images(cams, X)]
        if not any(is_zero(x) for x in xs) and off_baseline(cams[j - 1], xs[j - 1]):
            break
    cam = cams[j - 1]
    e = cross(cam.T, matvec(cam.R, xs[0]))  # the epipolar line of x_1 in view j (nonzero: p is off o_1 o_j)
    r = rng.choice([i for i in range(3) if e[i] != 0])
    rows = [[point_feature(x)] for x in xs[1:]]
    if delta:  # not rescaled: the coordinate differs by exactly δ
        rows[j - 2] = [Feature("point", _move(xs[j - 1], r, delta))]
    return Construction(point_feature(xs[0]), rows, cams[1:], _ranks(delta, 2, 1),
                        f"{_unmoved(size)}exact images (primitive integer vectors) of one point with coordinate {r} "
                        f"of x_{j} moved by exactly {size}: (18) with view 1 fails by {size}·(T̂_{j}R_{j}x_1)_{r} ≠ 0, "
                        f"rank(M_p) = {_ranks(delta, 2, 1)} (Lemma 1, Remark 2)",
                        truth=_moved_truth(j, r, "point", delta, points={"p": X}))


@near_kind("moved-lines", 3)
def moved_lines(rng: random.Random, m: int, delta: fmpq, size: str) -> Construction:
    j = rng.randint(2, m)
    while True:
        cams = small_cameras(rng, m)
        A, B = affine(small_vector(rng)), affine(small_vector(rng))
        L = Line3(A, B)
        ls = coimages(cams, L)
        if A == B or any(is_zero(l) for l in ls):
            continue
        if any(misses_o1(cams[i - 1], ls[i - 1]) for i in range(2, m + 1) if i != j):
            break
    ls = [primitive(l) for l in ls]
    a, b = project_point(cams[j - 1], A), project_point(cams[j - 1], B)
    r = rng.choice([i for i in range(3) if a[i] != 0 or b[i] != 0])  # then l_jᵀa or l_jᵀb moves by δ·a_r, δ·b_r
    rows = [[line_feature(l)] for l in ls[1:]]
    if delta:
        rows[j - 2] = [Feature("line", _move(ls[j - 1], r, delta))]
    return Construction(line_feature(ls[0]), rows, cams[1:], _ranks(delta, 2, 1),
                        f"{_unmoved(size)}exact coimages (primitive integer vectors) of one line with coordinate {r} "
                        f"of l_{j} moved by exactly {size}: its preimage plane misses L, rank(M_l) = "
                        f"{_ranks(delta, 2, 1)} (Lemma 2, Remark 2)",
                        truth=_moved_truth(j, r, "line", delta, lines={"L": L}))


@near_kind("moved-point-on-line", 3)
def moved_point_on_line(rng: random.Random, m: int, delta: fmpq, size: str) -> Construction:
    i, j = rng.sample(range(2, m + 1), 2)
    while True:
        cams = small_cameras(rng, m)
        A, B = affine(small_vector(rng)), affine(small_vector(rng))
        if A == B:
            continue
        L = Line3(A, B)
        X = L.point(fmpq(1, 2), fmpq(1, 2))
        l1 = coimages(cams[:1], L)[0]
        xs = images(cams, X)
        if is_zero(l1) or any(is_zero(x) for x in xs[1:]):
            continue
        ci, cj = centre_of(cams[i - 1]), centre_of(cams[j - 1])
        normal = cross([p - q for p, q in zip(cj, ci, strict=True)], matvec(transpose(cams[i - 1].R), xs[i - 1]))
        if not is_zero(normal) and any(leaves_plane(cams[v - 1], xs[v - 1], l1) for v in range(2, m + 1)):
            break
    xs = [primitive(x) for x in xs[1:]]
    g = matvec(cams[j - 1].R, normal)  # moving x_j[r] by δ changes normalᵀR_jᵀx_j by δ·g_r
    r = rng.choice([c for c in range(3) if g[c] != 0])
    rows = [[point_feature(x)] for x in xs]
    if delta:
        rows[j - 2] = [Feature("point", _move(xs[j - 2], r, delta))]
    return Construction(line_feature(l1), rows, cams[1:], _ranks(delta, 3, 2),
                        f"{_unmoved(size)}l_1 and exact images (primitive integer vectors) of a point on the line with "
                        f"coordinate {r} of x_{j} moved by exactly {size}: the rays of x_{i} and x_{j} become skew, "
                        f"rank(M_lp) = {_ranks(delta, 3, 2)} (Lemma 3, Remark 2)",
                        truth=_moved_truth(j, r, "point", delta, points={"p": X}, lines={"L": L}))
