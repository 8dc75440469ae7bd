"""Generic and mismatched scenes: exact images of one point on one line, for every feature pattern of Theorem 1.

Generic kinds have rank = Theorem 1's upper bound: the upper bound because the features are exact images of one
configuration (Lemmas 1–4, Corollaries 5 and 7, Remarks 1 and 2), the lower bound of that rank because each draw
is checked against one explicit geometric condition that excludes the rank-dropping degeneracies, and redrawn
when it fails (random small rationals do hit them now and then):

- a point row group x̂_i[R_i x_1, T_i] is nonzero when p is off the baseline o_1 o_i (x_i ∦ T_i, Corollary 1);
- a line row [l_iᵀR_i D_1, l_iᵀT_i] is nonzero when the preimage plane of l_i misses o_1 (l_iᵀT_i ≠ 0);
- a block (56) x̂_i R_i l̂_1 has rank 2 when the ray of x_i leaves the preimage plane of l_1 (l_1ᵀR_i⁻¹x_i ≠ 0).

Mismatched kinds perturb one feature of one view so that a stated constraint fails (the epipolar constraint (18),
a coimage plane missing the line, two skew rays), which forces the rank above the bound (Remark 2).
"""

from __future__ import annotations

import random

from flint import fmpq

from mvrank.features import Line3, project_line, project_point
from mvrank.geometry import Camera
from mvrank.linalg import Vector, cross, dot, matvec, transpose
from mvrank.matrix import Feature, pattern_of
from mvrank.numeric.scenes import (
    Construction,
    affine,
    centre_of,
    coimages,
    images,
    is_zero,
    leaves_plane,
    line,
    line_feature,
    mismatch,
    misses_o1,
    moving_cameras,
    off_baseline,
    parallel,
    point,
    point_feature,
    primitive,
    rational,
    register,
    vector,
)
from mvrank.theorem import theorem_case


def _points(rng: random.Random, m: int, at_infinity: bool = False):
    """Cameras, a point X and its images, with X off the baseline o_1 o_2 (so row group 2 of M_p is nonzero)."""
    while True:
        cams = moving_cameras(rng, m)
        X = point(rng, at_infinity)
        xs = images(cams, X)
        if not any(is_zero(x) for x in xs) and off_baseline(cams[1], xs[1]):
            return cams, X, xs


def _lines(rng: random.Random, m: int, at_infinity: bool = False):
    """Cameras, a line L and its coimages, with the preimage plane of l_2 missing o_1 (row 2 of M_l nonzero)."""
    while True:
        cams = moving_cameras(rng, m)
        if at_infinity:
            u, v = vector(rng, 3), vector(rng, 3)
            if parallel(u, v):
                continue
            L = Line3([*u, fmpq(0)], [*v, fmpq(0)])
        else:
            L = line(rng)
        ls = coimages(cams, L)
        if not any(is_zero(l) for l in ls) and misses_o1(cams[1], ls[1]):
            return cams, L, ls


def _point_on_line(rng: random.Random, m: int, point_views: range):
    """Cameras, a line L, a finite point X on it, l_1 and the images, with some ray of `point_views` leaving
    the preimage plane of l_1 (so M has rank 2 in case (51))."""
    while True:
        cams = moving_cameras(rng, m)
        L = line(rng)
        t = rational(rng)
        X = L.point(1 - t, t)
        ls, xs = coimages(cams, L), images(cams, X)
        if any(is_zero(v) for v in ls + xs[1:]):
            continue
        if any(leaves_plane(cams[i], xs[i], ls[0]) for i in point_views):
            return cams, L, X, ls, xs


def _points_row(xs: list[Vector]) -> list[list[Feature]]:
    return [[point_feature(x)] for x in xs]


def _lines_row(ls: list[Vector]) -> list[list[Feature]]:
    return [[line_feature(l)] for l in ls]


# --- generic ------------------------------------------------------------------------------------------


@register("points", "generic", 2)
def points(rng: random.Random, m: int) -> Construction:
    cams, X, xs = _points(rng, m)
    return Construction(point_feature(xs[0]), _points_row(xs[1:]), cams[1:], 1,
                        "m exact images of one point: rank(M_p) = 1 (Lemma 1, eq. 16)", truth={"points": {"p": X}})


@register("lines", "generic", 2)
def lines(rng: random.Random, m: int) -> Construction:
    cams, L, ls = _lines(rng, m)
    return Construction(line_feature(ls[0]), _lines_row(ls[1:]), cams[1:], 1,
                        "m exact coimages of one line: rank(M_l) = 1 (Lemma 2, eq. 23)", truth={"lines": {"L": L}})


@register("point-on-line", "generic", 2)
def point_on_line(rng: random.Random, m: int) -> Construction:
    cams, L, X, ls, xs = _point_on_line(rng, m, range(1, m))
    return Construction(line_feature(ls[0]), _points_row(xs[1:]), cams[1:], 2,
                        "l_1 of a line and x_2..x_m of a point on it: rank(M_lp) = 2 (Lemma 3, eq. 33, case (51))",
                        truth={"points": {"p": X}, "lines": {"L": L}})


def _line_through(rng: random.Random, cam: Camera, X: Vector, avoid: list[Vector]) -> tuple[Line3, Vector]:
    """A random line through X whose coimage in `cam` is nonzero and not parallel to any of `avoid`."""
    while True:
        K = Line3(X, point(rng))
        l = project_line(cam, K)
        if not is_zero(l) and K.A != K.B and not any(parallel(l, a) for a in avoid):
            return K, l


@register("lines-through-point", "generic", 2)
def lines_through_point(rng: random.Random, m: int) -> Construction:
    while True:
        cams = moving_cameras(rng, m)
        X = point(rng)
        if not any(is_zero(x) for x in images(cams, X)):
            break
    rows, truth_lines = [], {}
    for i, cam in enumerate(cams[1:], start=2):
        stack: list[Vector] = []
        for j in range(1, rng.randint(1, 3) + 1):
            while True:
                K, l = _line_through(rng, cam, X, stack)
                if i > 2 or j > 1 or misses_o1(cam, l):  # the first line of view 2 makes M nonzero
                    break
            stack.append(l)
            truth_lines[f"L{i}_{j}"] = K
        rows.append([line_feature(l) for l in stack])
    return Construction(point_feature(X[:3]), rows, cams[1:], 1,
                        "x_1 and 1-3 coimages per view of different lines through the point (Fig. 4): "
                        "rank(M_pl) = 1 (Lemma 4, eq. 39)", truth={"points": {"p": X}, "lines": truth_lines})


def _plane(rng: random.Random) -> Vector:
    """A random plane π = [π¹, π²] with π² ≠ 0 (it misses o_1)."""
    n = vector(rng, 3)
    d = rational(rng)
    while d == 0:
        d = rational(rng)
    return [*n, d]


def _on_plane(rng: random.Random, plane: Vector) -> Vector:
    """A random finite point of π (a random point moved along π¹ onto it)."""
    n, d = plane[:3], plane[3]
    v = vector(rng, 3, nonzero=False)
    s = (dot(n, v) + d) / dot(n, n)
    return affine([a - s * b for a, b in zip(v, n, strict=True)])


def _planar_point(rng: random.Random, m: int, plane: Vector | None = None):
    while True:
        cams = moving_cameras(rng, m)
        pi = plane if plane is not None else _plane(rng)
        X = _on_plane(rng, pi)
        xs = images(cams, X)
        if not any(is_zero(x) for x in xs) and off_baseline(cams[1], xs[1]):
            return cams, pi, X, xs


@register("planar-points", "generic", 2)
def planar_points(rng: random.Random, m: int) -> Construction:
    cams, pi, X, xs = _planar_point(rng, m)
    return Construction(point_feature(xs[0]), _points_row(xs[1:]), cams[1:], 1,
                        "images of a point on the plane π (π² ≠ 0) with the plane row [π¹x_1, π²]: rank 1 "
                        "(Corollary 5, eq. 44)", plane=pi, truth={"points": {"p": X}})


@register("planar-lines", "generic", 2)
def planar_lines(rng: random.Random, m: int) -> Construction:
    while True:
        cams = moving_cameras(rng, m)
        pi = _plane(rng)
        L = Line3(_on_plane(rng, pi), _on_plane(rng, pi))
        ls = coimages(cams, L)
        if L.A != L.B and not any(is_zero(l) for l in ls):
            break
    return Construction(line_feature(ls[0]), _lines_row(ls[1:]), cams[1:], 1,
                        "coimages of a line on the plane π (π² ≠ 0, so the plane row [π¹l̂_1, π²] is nonzero) with "
                        "the plane row: rank 1 (Corollary 5, eq. 44)", plane=pi, truth={"lines": {"L": L}})


@register("mixed-55", "generic", 6)
def mixed_55(rng: random.Random, m: int) -> Construction:
    while True:
        cams = moving_cameras(rng, m)
        X, Y = point(rng), point(rng)
        if X == Y:
            continue
        L = Line3(X, Y)
        xs, ls = images(cams, X), coimages(cams, L)
        if not any(is_zero(v) for v in xs + ls) and off_baseline(cams[4], xs[4]):
            break
    rows = _lines_row(ls[1:4]) + _points_row(xs[4:])
    more = "" if m == 6 else f"; views 7..{m} add point images"
    return Construction(point_feature(xs[0]), rows, cams[1:], 1,
                        f"x_1, l_2, l_3, l_4, x_5, x_6 of a point on a line (eq. 55{more}): rank 1 (Theorem 1, "
                        "case (52))", truth={"points": {"p": X}, "lines": {"L": L}})


@register("mixed-59", "generic", 5)
def mixed_59(rng: random.Random, m: int) -> Construction:
    cams, L, X, ls, xs = _point_on_line(rng, m, range(1, 4))
    rows = _points_row(xs[1:4]) + _lines_row(ls[4:])
    more = "" if m == 5 else f"; views 6..{m} add coimages of the line"
    return Construction(line_feature(ls[0]), rows, cams[1:], 2,
                        f"l_1, x_2, x_3, x_4, l_5 of a point on a line (eq. 59{more}): rank 2 (Theorem 1, "
                        "case (51))", truth={"points": {"p": X}, "lines": {"L": L}})


def _occlude(rng: random.Random, rows: list[list[Feature]], keep: int) -> tuple[list[list[Feature]], list[int]]:
    """Empty the stacks of a random nonempty set of views other than `keep` (a 0-based index into `rows`)."""
    while True:
        hidden = [k for k in range(len(rows)) if k != keep and rng.random() < 0.5]
        if hidden:
            return [[] if k in hidden else stack for k, stack in enumerate(rows)], [k + 2 for k in hidden]


@register("occluded-points", "generic", 3)
def occluded_points(rng: random.Random, m: int) -> Construction:
    cams, X, xs = _points(rng, m)
    rows, hidden = _occlude(rng, _points_row(xs[1:]), keep=0)
    return Construction(point_feature(xs[0]), rows, cams[1:], 1,
                        f"M_p with views {hidden} occluded (their rows omitted): rank still 1 (Remark 2)",
                        truth={"points": {"p": X}})


@register("occluded-lines", "generic", 3)
def occluded_lines(rng: random.Random, m: int) -> Construction:
    cams, L, ls = _lines(rng, m)
    rows, hidden = _occlude(rng, _lines_row(ls[1:]), keep=0)
    return Construction(line_feature(ls[0]), rows, cams[1:], 1,
                        f"M_l with views {hidden} occluded (their rows omitted): rank still 1 (Remark 2)",
                        truth={"lines": {"L": L}})


@register("points-at-infinity", "generic", 2)
def points_at_infinity(rng: random.Random, m: int) -> Construction:
    cams, X, xs = _points(rng, m, at_infinity=True)
    return Construction(point_feature(xs[0]), _points_row(xs[1:]), cams[1:], 1,
                        "images x_i = R_i v of the point at infinity [v, 0]: rank(M_p) = 1 (Remark 1)",
                        truth={"points": {"p": X}})


@register("lines-at-infinity", "generic", 2)
def lines_at_infinity(rng: random.Random, m: int) -> Construction:
    cams, L, ls = _lines(rng, m, at_infinity=True)
    return Construction(line_feature(ls[0]), _lines_row(ls[1:]), cams[1:], 1,
                        "coimages of a line in the plane at infinity: rank(M_l) = 1 (Remark 1)",
                        truth={"lines": {"L": L}})


def _random_stacks(rng: random.Random, m: int, d1: str) -> list[tuple[bool, int]]:
    """(has the point, number of other lines) for views 2..m: nonempty for at least one view."""
    while True:
        stacks = []
        for _ in range(m - 1):
            if rng.random() < 0.15:
                stacks.append((False, 0))  # occluded (Remark 2)
            else:
                has_point, n = rng.random() < 0.5, rng.randint(0, 2)
                stacks.append((has_point, n) if has_point or n else (False, 1))
        if not any(p or n for p, n in stacks):
            continue
        if d1 == "line" and not any(p for p, _ in stacks):  # an M_l: every line must be L itself
            stacks = [(False, min(n, 1)) for _, n in stacks]
        return stacks


@register("mixed-random", "generic", 2)
def mixed_random(rng: random.Random, m: int) -> Construction:
    """D_1 the point or a line L through it; each view a random stack of the point and lines through it."""
    d1_kind = rng.choice(["point", "line"])
    stacks = _random_stacks(rng, m, d1_kind)
    with_points = any(p for p, _ in stacks)
    while True:
        cams = moving_cameras(rng, m)
        X, Y = point(rng), point(rng)
        L = Line3(X, Y)
        xs, ls = images(cams, X), coimages(cams, L)
        if X == Y or any(is_zero(v) for v in xs + ls):
            continue
        rows, truth_lines, nonzero, rank2 = [], {"L": L}, False, False
        for i, ((has_point, n), cam) in enumerate(zip(stacks, cams[1:], strict=True), start=2):
            stack: list[Feature] = []
            if has_point:
                stack.append(point_feature(xs[i - 1]))
                nonzero |= off_baseline(cam, xs[i - 1])
                rank2 |= d1_kind == "line" and leaves_plane(cam, xs[i - 1], ls[0])
            coimages_here: list[Vector] = []
            for j in range(1, n + 1):
                if d1_kind == "line" and (not with_points or (j == 1 and rng.random() < 0.5)):
                    l = ls[i - 1]  # L itself (always, when M is an M_l)
                else:
                    K, l = _line_through(rng, cam, X, coimages_here)
                    truth_lines[f"L{i}_{j}"] = K
                coimages_here.append(l)
                stack.append(line_feature(l))
                nonzero |= misses_o1(cam, l)
            rows.append(stack)
        d1 = point_feature(xs[0]) if d1_kind == "point" else line_feature(ls[0])
        case = theorem_case(pattern_of(d1, rows))
        if any(rows) and (rank2 if case.upper == 2 else nonzero):
            break
    text = pattern_of(d1, rows).text()
    return Construction(d1, rows, cams[1:], case.upper,
                        f"random pattern {text} of a point on a line L (other lines through the point allowed "
                        f"beside points): rank {case.upper} (Theorem 1, case ({case.equation[3:]}))",
                        truth={"points": {"p": X}, "lines": truth_lines})


# --- mismatches ---------------------------------------------------------------------------------------


@register("mismatched-points", "mismatch", 2)
def mismatched_points(rng: random.Random, m: int) -> Construction:
    while True:
        cams, X, xs = _points(rng, m)
        j = rng.randint(2, m)
        cam = cams[j - 1]
        e = cross(cam.T, matvec(cam.R, xs[0]))  # the epipolar line T̂_j R_j x_1 of x_1 in view j
        if not is_zero(e):
            break
    x = primitive(xs[j - 1])
    while dot(x, e) == 0:
        x = mismatch(rng, x)
    rows = _points_row(xs[1:])
    rows[j - 2] = [point_feature(x)]
    return Construction(point_feature(xs[0]), rows, cams[1:], 2,
                        f"x_{j} perturbed off the epipolar line of x_1 (eq. 18 fails): rank(M_p) = 2 > 1 (Remark 2)",
                        truth={"points": {"p": X}})


@register("mismatched-lines", "mismatch", 3)
def mismatched_lines(rng: random.Random, m: int) -> Construction:
    while True:
        cams, L, ls = _lines(rng, m)
        j = rng.randint(2, m)
        if any(misses_o1(cams[i - 1], ls[i - 1]) for i in range(2, m + 1) if i != j):
            break
    a, b = project_point(cams[j - 1], L.A), project_point(cams[j - 1], L.B)
    l = primitive(ls[j - 1])
    while dot(l, a) == 0 and dot(l, b) == 0:
        l = mismatch(rng, l)
    rows = _lines_row(ls[1:])
    rows[j - 2] = [line_feature(l)]
    return Construction(line_feature(ls[0]), rows, cams[1:], 2,
                        f"l_{j} perturbed so that its preimage plane misses the line (rank(N_l) = 3): "
                        "rank(M_l) = 2 > 1 (Lemma 2, Remark 2)", truth={"lines": {"L": L}})


@register("mismatched-point-on-line", "mismatch", 3)
def mismatched_point_on_line(rng: random.Random, m: int) -> Construction:
    while True:
        cams, L, X, ls, xs = _point_on_line(rng, m, range(1, m))
        i, j = rng.sample(range(2, m + 1), 2)
        ci, cj = centre_of(cams[i - 1]), centre_of(cams[j - 1])
        normal = cross([p - q for p, q in zip(cj, ci, strict=True)], matvec(transpose(cams[i - 1].R), xs[i - 1]))
        if not is_zero(normal):  # o_j is off the ray of view i
            break
    x = primitive(xs[j - 1])
    while dot(normal, matvec(transpose(cams[j - 1].R), x)) == 0:
        x = mismatch(rng, x)
    rows = _points_row(xs[1:])
    rows[j - 2] = [point_feature(x)]
    return Construction(line_feature(ls[0]), rows, cams[1:], 3,
                        f"x_{j} perturbed so that its ray and the ray of x_{i} are skew: rank(M_lp) = 3 > 2 "
                        "(Lemma 3, Remark 2)", truth={"points": {"p": X}, "lines": {"L": L}})


@register("mismatched-plane", "mismatch", 2)
def mismatched_plane(rng: random.Random, m: int) -> Construction:
    cams, pi, X, xs = _planar_point(rng, m)
    e = rational(rng)
    while e == 0:
        e = rational(rng)
    moved = [*pi[:3], pi[3] + e]
    return Construction(point_feature(xs[0]), _points_row(xs[1:]), cams[1:], 2,
                        f"the plane row of a plane π' with π'X = {e} ≠ 0 (the point is off it): rank 2 > 1 "
                        "(Corollary 5)", plane=moved, truth={"points": {"p": X}})
