"""The degenerate configurations the paper names, built exactly (Corollaries 1, 2 and 4, Lemma 4, Sections 3.2,
3.3.3, 5.1 and 5.2).

Each construction places the centres o_i = −R_iᵀT_i, the point and the line so that the degeneracy holds by
construction; the expected rank follows from the geometry stated in the note, not from computing it. Two of them
test the paper's wording rather than follow it:

- ``m-lp-rank-one``: Section 5.2 says rank(M_lp) = 1 iff the R_i⁻¹x_i are parallel and orthogonal to l_1 and the
  R_i⁻¹T_i are orthogonal to l_1. With n = d × l_1 (d the common direction), view i's rows span
  [|l_1|² dᵀ, nᵀc_i]: rank 1 needs in addition nᵀc_i equal for all i ≥ 2, i.e. o_2, …, o_m and p on one line
  parallel to d — all rays of views 2..m are one line in the preimage plane of l_1.
- ``m-lp-paper-reading``: the paper's conditions only (the point at infinity along d, the centres on the plane
  but not on one line parallel to d): rank 2, a counterexample to the "iff".
"""

from __future__ import annotations

import random

from flint import fmpq

from mvrank.features import Line3
from mvrank.geometry import Camera, cayley_rotation
from mvrank.linalg import Vector, cross, dot
from mvrank.numeric.scenes import (
    Construction,
    affine,
    camera_at,
    centre_of,
    coimages,
    images,
    is_zero,
    line_feature,
    misses_o1,
    moving_cameras,
    off_baseline,
    parallel,
    point,
    point_feature,
    rational,
    reference,
    register,
    vector,
)


def _rotation(rng: random.Random):
    return cayley_rotation(vector(rng, 3, nonzero=False))


def _distinct(rng: random.Random, n: int, exclude: tuple = ()) -> list[fmpq]:
    """n distinct random rationals, none of them in `exclude`."""
    out: list[fmpq] = []
    while len(out) < n:
        t = rational(rng)
        if t not in out and t not in exclude:
            out.append(t)
    return out


def _combo(a, u: Vector, b=None, v: Vector | None = None) -> Vector:
    """a·u, or a·u + b·v."""
    if v is None:
        return [a * p for p in u]
    return [a * p + b * q for p, q in zip(u, v, strict=True)]


def _two_directions(rng: random.Random) -> tuple[Vector, Vector]:
    while True:
        u, v = vector(rng, 3), vector(rng, 3)
        if not parallel(u, v):
            return u, v


def _points_scene(cams: list[Camera], X: Vector):
    xs = images(cams, X)
    return point_feature(xs[0]), [[point_feature(x)] for x in xs[1:]], xs


@register("point-on-baseline", "degenerate", 2)
def point_on_baseline(rng: random.Random, m: int) -> Construction:
    d = vector(rng, 3)
    *ts, t = _distinct(rng, m, exclude=(fmpq(0),))
    cams = [reference()] + [camera_at(_rotation(rng), _combo(s, d)) for s in ts]
    X = affine(_combo(t, d))
    d1, rows, _ = _points_scene(cams, X)
    return Construction(d1, rows, cams[1:], 0,
                        "p and all centres on one line through o_1: every x̂_iR_ix_1 = x̂_iT_i = 0, rank(M_p) = 0 "
                        "(Corollary 2, Fig. 2)", truth={"points": {"p": X}, "line": d})


@register("line-coplanar-centres", "degenerate", 2)
def line_coplanar_centres(rng: random.Random, m: int) -> Construction:
    u, v = _two_directions(rng)
    while True:
        centres = [_combo(rational(rng), u, rational(rng), v) for _ in range(m - 1)]
        A, B = (affine(_combo(rational(rng), u, rational(rng), v)) for _ in range(2))
        if any(is_zero(c) for c in centres) or len({tuple(c) for c in centres}) < m - 1 or A == B:
            continue
        cams = [reference()] + [camera_at(_rotation(rng), c) for c in centres]
        L = Line3(A, B)
        ls = coimages(cams, L)
        if not any(is_zero(l) for l in ls):  # L misses every centre
            break
    return Construction(line_feature(ls[0]), [[line_feature(l)] for l in ls[1:]], cams[1:], 0,
                        "L and all centres in one plane through o_1: every preimage plane is that plane, "
                        "rank(M_l) = 0 (Corollary 4, Fig. 3)", truth={"lines": {"L": L}, "plane": cross(u, v)})


@register("baseline-two-views", "degenerate", 3)
def baseline_two_views(rng: random.Random, m: int) -> Construction:
    while True:
        d = vector(rng, 3)
        t2, t = _distinct(rng, 2, exclude=(fmpq(0),))
        cams = moving_cameras(rng, m)
        cams[1] = camera_at(_rotation(rng), _combo(t2, d))
        X = affine(_combo(t, d))
        d1, rows, xs = _points_scene(cams, X)
        if not any(is_zero(x) for x in xs) and any(off_baseline(c, x) for c, x in zip(cams[2:], xs[2:], strict=True)):
            break
    return Construction(d1, rows, cams[1:], 1,
                        "p on the baseline o_1o_2 only (Corollary 1 (2), i = j): x̂_2T_2 = x̂_2R_2x_1 = 0, so the rows "
                        "of view 2 are zero and (19) with i = j is trivial; the other views still give rank(M_p) = 1",
                        truth={"points": {"p": X}, "line": d})


@register("line-parallel-translation", "degenerate", 3)
def line_parallel_translation(rng: random.Random, m: int) -> Construction:
    while True:
        cams = moving_cameras(rng, m)
        c2 = centre_of(cams[1])
        L = Line3(point(rng), [*c2, fmpq(0)])  # direction: the baseline o_1 o_2, i.e. R_2ᵀT_2
        ls = coimages(cams, L)
        if not any(is_zero(l) for l in ls) and any(misses_o1(c, l) for c, l in zip(cams[2:], ls[2:], strict=True)):
            break
    return Construction(line_feature(ls[0]), [[line_feature(l)] for l in ls[1:]], cams[1:], 1,
                        "L parallel to the translation of view 2 (the baseline o_1o_2): l_2ᵀT_2 = 0, and as the "
                        "preimage planes of l_1 and l_2 coincide the whole row of view 2 is zero, so (25) and (26) "
                        "with view 2 read 0 = 0; rank(M_l) = 1 from the other views (Section 3.2)",
                        truth={"lines": {"L": L}})


@register("plane-through-o1", "degenerate", 2)
def plane_through_o1(rng: random.Random, m: int) -> Construction:
    while True:
        cams = moving_cameras(rng, m)
        n = vector(rng, 3)
        w = vector(rng, 3)
        s = dot(n, w) / dot(n, n)
        X = affine([a - s * b for a, b in zip(w, n, strict=True)])  # nᵀX = 0: X on π = [n, 0]
        d1, rows, xs = _points_scene(cams, X)
        if not any(is_zero(x) for x in xs) and off_baseline(cams[1], xs[1]):
            break
    return Construction(d1, rows, cams[1:], 1,
                        "π through o_1 (π² = 0) with the plane row: π¹x_1 = 0 too (π is seen edge-on from o_1), so "
                        "the row [π¹x_1, π²] is zero; (45) reduces to x̂_iT_i π¹x_1 = 0 and holds, the homography "
                        "(46) (a division by π²) is undefined; rank 1 from M_p (Corollary 5)", plane=[*n, fmpq(0)],
                        truth={"points": {"p": X}})


def _lp_frame(rng: random.Random) -> tuple[Vector, Vector, Vector]:
    """l_1, a direction d ⊥ l_1 and n = d × l_1: an orthogonal frame, d and n spanning the preimage plane of l_1."""
    while True:
        l1, w = vector(rng, 3), vector(rng, 3)
        d = cross(l1, w)
        if not is_zero(d):
            return l1, d, cross(d, l1)


def _lp_scene(l1: Vector, cams: list[Camera], X: Vector):
    xs = images(cams, X)
    return line_feature(l1), [[point_feature(x)] for x in xs[1:]]


@register("m-lp-rank-one", "degenerate", 2)
def m_lp_rank_one(rng: random.Random, m: int) -> Construction:
    l1, d, n = _lp_frame(rng)
    b = rational(rng)
    at_infinity = rng.random() < 0.5
    while True:
        *ts, t = _distinct(rng, m)
        centres = [_combo(s, d, b, n) for s in ts]  # the line K = {b n + s d}: nᵀc_i = b |n|² for every i
        if not any(is_zero(c) for c in centres):
            break
    cams = [reference()] + [camera_at(_rotation(rng), c) for c in centres]
    X = [*d, fmpq(0)] if at_infinity else affine(_combo(t, d, b, n))
    d1, rows = _lp_scene(l1, cams, X)
    where = "at infinity along" if at_infinity else "on"
    return Construction(d1, rows, cams[1:], 1,
                        f"p {where} a line K in the preimage plane of l_1 that holds o_2..o_m: the R_i⁻¹x_i are "
                        "parallel and ⊥ l_1, the centres on that plane, and nᵀc_i (n = d × l_1) is the same for all "
                        "views: rank(M_lp) = 1 (Section 5.2 case (b), with the condition the paper omits)",
                        truth={"points": {"p": X}, "l1": l1, "direction": d, "n": n})


@register("m-lp-paper-reading", "degenerate", 3)
def m_lp_paper_reading(rng: random.Random, m: int) -> Construction:
    l1, d, n = _lp_frame(rng)
    while True:
        a, b = _distinct(rng, m - 1), [rational(rng) for _ in range(m - 1)]
        centres = [_combo(p, d, q, n) for p, q in zip(a, b, strict=True)]
        if len(set(b)) > 1 and not any(is_zero(c) for c in centres):
            break
    cams = [reference()] + [camera_at(_rotation(rng), c) for c in centres]
    X = [*d, fmpq(0)]
    d1, rows = _lp_scene(l1, cams, X)
    return Construction(d1, rows, cams[1:], 2,
                        "the paper's conditions for rank(M_lp) = 1 hold (R_i⁻¹x_i ∥ d ⊥ l_1, R_i⁻¹T_i ⊥ l_1: p at "
                        "infinity, centres on the preimage plane of l_1) but nᵀc_i differs between views: "
                        "rank(M_lp) = 2, a counterexample to the 'iff' of Section 5.2",
                        truth={"points": {"p": X}, "l1": l1, "direction": d, "n": n})


@register("eq59-degenerate", "degenerate", 5)
def eq59_degenerate(rng: random.Random, m: int) -> Construction:
    """Fig. 10 worked out: rank 1 for the pattern of (59) iff the rays of x_2, x_3, x_4 are one line K in the
    preimage plane P_1 of l_1 and every line view's preimage plane contains K, i.e. L = K or its centre is in P_1."""
    l1, d, n = _lp_frame(rng)
    b = rational(rng)
    while b == 0:  # K misses o_1
        b = rational(rng)
    *ts, t = _distinct(rng, 4)
    K_is_L = rng.random() < 0.5
    X = affine(_combo(t, d, b, n))
    while True:
        if K_is_L:
            L = Line3(X, affine(_combo(t + 1, d, b, n)))
            line_centres = [vector(rng, 3) for _ in range(m - 4)]
        else:
            w = _combo(rational(rng), d, rational(rng), n)
            L = Line3(X, affine([x + y for x, y in zip(X[:3], w, strict=True)]))
            line_centres = [_combo(rational(rng), d, rational(rng), n) for _ in range(m - 4)]
        centres = [_combo(s, d, b, n) for s in ts] + line_centres
        if any(is_zero(c) for c in centres) or len({tuple(c) for c in centres}) < m - 1:
            continue
        cams = [reference()] + [camera_at(_rotation(rng), c) for c in centres]
        ls = coimages(cams, L)
        if not any(is_zero(v) for v in [ls[0], *ls[4:]]):  # L misses o_1 and the centres of the line views
            break
    xs = images(cams, X)
    rows = [[point_feature(x)] for x in xs[1:4]] + [[line_feature(v)] for v in ls[4:]]
    how = "L = K" if K_is_L else "the line views' centres in P_1"
    return Construction(line_feature(ls[0]), rows, cams[1:], 1,
                        "Fig. 10 (eq. 59): o_2, o_3, o_4 and p on one line K in the preimage plane P_1 of l_1 and the "
                        f"preimage plane of l_5 holding K ({how}): rank 1 (Section 5.2 case (b))",
                        truth={"points": {"p": X}, "lines": {"L": L}, "l1": l1, "direction": d, "n": n,
                               "K_is_L": K_is_L})


@register("coincident-centres", "degenerate", 2)
def coincident_centres(rng: random.Random, m: int) -> Construction:
    zero = [fmpq(0)] * 3
    cams = [reference()] + [Camera(_rotation(rng), list(zero)) for _ in range(m - 1)]
    X = point(rng)
    d1, rows, _ = _points_scene(cams, X)
    return Construction(d1, rows, cams[1:], 0,
                        "all T_i = 0 (every centre at o_1, pure rotations): x̂_iR_ix_1 = x̂_iT_i = 0, rank(M_p) = 0; "
                        "the depth of p is not determined (Corollary 2)", truth={"points": {"p": X}})


@register("pure-rotation", "degenerate", 3)
def pure_rotation(rng: random.Random, m: int) -> Construction:
    j = rng.randint(2, m)
    while True:
        cams = moving_cameras(rng, m)
        cams[j - 1] = Camera(cams[j - 1].R, [fmpq(0)] * 3)
        X = point(rng)
        d1, rows, xs = _points_scene(cams, X)
        others = [i for i in range(1, m) if i != j - 1]
        if not any(is_zero(x) for x in xs) and any(off_baseline(cams[i], xs[i]) for i in others):
            break
    return Construction(d1, rows, cams[1:], 1,
                        f"view {j} a pure rotation (T_{j} = 0): its rows x̂_{j}R_{j}x_1, x̂_{j}T_{j} vanish, the other "
                        "views still give rank(M_p) = 1 (Lemma 1)", truth={"points": {"p": X}})


@register("eq55-degenerate", "degenerate", 6)
def eq55_degenerate(rng: random.Random, m: int) -> Construction:
    u, v = _two_directions(rng)  # K = span(u) through o_1; Σ = span(u, v)
    *ts, a = _distinct(rng, m - 3, exclude=(fmpq(0),))  # o_5..o_m and p on K
    p = _combo(a, u)
    alpha, beta = rational(rng), rational(rng)
    while beta == 0:
        beta = rational(rng)
    L = Line3(affine(p), affine([x + y for x, y in zip(p, _combo(alpha, u, beta, v), strict=True)]))
    while True:
        line_centres = [_combo(rational(rng), u, rational(rng), v) for _ in range(3)]
        centres = line_centres + [_combo(s, u) for s in ts]
        if any(is_zero(c) for c in centres) or len({tuple(c) for c in centres}) < m - 1:
            continue
        cams = [reference()] + [camera_at(_rotation(rng), c) for c in centres]
        ls = coimages(cams, L)
        if not any(is_zero(l) for l in ls[1:4]):  # L misses o_2, o_3, o_4
            break
    xs = images(cams, affine(p))
    rows = [[line_feature(l)] for l in ls[1:4]] + [[point_feature(x)] for x in xs[4:]]
    more = "" if m == 6 else f" (views 7..{m}: further point views with centres on K)"
    return Construction(point_feature(xs[0]), rows, cams[1:], 0,
                        f"Fig. 8{more}: o_1, o_5, o_6 and p on one line K, o_2, o_3, o_4 and L (through p) in one "
                        "plane Σ ⊃ K: every row of the pattern of eq. (55) vanishes, rank 0 (Section 5.1 case (b))",
                        truth={"points": {"p": affine(p)}, "lines": {"L": L}, "line": u, "plane": cross(u, v)})


@register("m-pl-rank-zero", "degenerate", 2)
def m_pl_rank_zero(rng: random.Random, m: int) -> Construction:
    while True:
        cams = moving_cameras(rng, m)
        X = point(rng)
        if all(not parallel(centre_of(c), X[:3]) for c in cams[1:]):
            break
    rows, lines = [], {}
    for i, cam in enumerate(cams[1:], start=2):
        c = centre_of(cam)
        while True:  # a line through p in the plane spanned by o_1, o_i and p, missing o_i
            Y = affine(_combo(rational(rng), c, rational(rng), X[:3]))
            K = Line3(X, Y)
            l = coimages([cam], K)[0]
            if Y != X and not is_zero(l):
                break
        rows.append([line_feature(l)])
        lines[f"L{i}"] = K
    return Construction(point_feature(X[:3]), rows, cams[1:], 0,
                        "each line through p lies in the plane of o_1, o_i and p, so every preimage plane holds o_1 "
                        "and the ray of x_1: rank(M_pl) = 0 (Lemma 4, Section 5.1 case (b))",
                        truth={"points": {"p": X}, "lines": lines})
