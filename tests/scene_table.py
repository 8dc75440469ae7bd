"""One table of scenes, each with the rank the paper predicts (used by test_backends.py).

Each entry builds (d1, rows, motions, plane) exactly from a seeded RNG and ground truth.
"""

from __future__ import annotations

import random

from flint import fmpq

from mvrank.geometry import Camera, cayley_rotation
from mvrank.linalg import cross, dot
from mvrank.matrix import line, point
from mvrank.numeric import scenes


def _centred(rng, centre):
    """A random rotation with optical centre `centre` (numeric.scenes.camera_at)."""
    return scenes.camera_at(cayley_rotation(scenes.vector(rng, 3, nonzero=False)), centre)


def generic_points(rng, m=4):
    cams = scenes.cameras(rng, m)
    xs = scenes.images(cams, scenes.point(rng))
    return point(xs[0]), [[point(x)] for x in xs[1:]], cams[1:], None, 1


def mismatched_points(rng, m=4):
    d1, rows, motions, _, _ = generic_points(rng, m)
    rows[-1] = [point(scenes.mismatch(rng, rows[-1][0].vector))]
    return d1, rows, motions, None, 2


def points_at_infinity(rng, m=5):
    cams = scenes.cameras(rng, m)
    xs = scenes.images(cams, scenes.point(rng, at_infinity=True))
    return point(xs[0]), [[point(x)] for x in xs[1:]], cams[1:], None, 1


def point_on_baseline(rng, m=4):
    """Fig. 2: all centres and the point on one line through o_1 → M_p = 0 (Corollary 2)."""
    d = scenes.vector(rng, 3)
    cams = [scenes.reference()] + [_centred(rng, [fmpq(k + 1) * c for c in d]) for k in range(m - 1)]
    X = [fmpq(-7, 3) * c for c in d] + [fmpq(1)]
    xs = scenes.images(cams, X)
    return point(xs[0]), [[point(x)] for x in xs[1:]], cams[1:], None, 0


def baseline_of_two_views(rng, m=4):
    """Corollary 1, i = j case: the point on the baseline o_1 o_2 only; the other views still give rank 1."""
    d = scenes.vector(rng, 3)
    cams = [scenes.reference(), _centred(rng, [2 * c for c in d])] + [scenes.camera(rng) for _ in range(m - 2)]
    X = [5 * c for c in d] + [fmpq(1)]
    xs = scenes.images(cams, X)
    return point(xs[0]), [[point(x)] for x in xs[1:]], cams[1:], None, 1


def coincident_centres(rng, m=3):
    """All T_i = 0 (pure rotation about o_1): every x̂_i T_i = 0 and x̂_i R_i x_1 = 0 → M_p = 0."""
    cams = [scenes.reference()] + [Camera(cayley_rotation(scenes.vector(rng, 3)), [fmpq(0)] * 3)
                                   for _ in range(m - 1)]
    xs = scenes.images(cams, scenes.point(rng))
    return point(xs[0]), [[point(x)] for x in xs[1:]], cams[1:], None, 0


def generic_line(rng, m=4):
    cams = scenes.cameras(rng, m)
    ls = scenes.coimages(cams, scenes.line(rng))
    return line(ls[0]), [[line(v)] for v in ls[1:]], cams[1:], None, 1


def mismatched_line(rng, m=4):
    d1, rows, motions, _, _ = generic_line(rng, m)
    rows[1] = [line(scenes.mismatch(rng, rows[1][0].vector))]
    return d1, rows, motions, None, 2


def line_coplanar_with_centres(rng, m=4):
    """Fig. 3: all centres and the line in one plane → M_l = 0 (Corollary 4)."""
    u, v = scenes.vector(rng, 3), scenes.vector(rng, 3)
    combo = lambda a, b: [a * p + b * q for p, q in zip(u, v, strict=True)]  # noqa: E731
    cams = [scenes.reference()] + [_centred(rng, combo(fmpq(k + 1), fmpq(2 - k))) for k in range(m - 1)]
    from mvrank.features import Line3

    L = Line3(combo(fmpq(1), fmpq(3)) + [fmpq(1)], combo(fmpq(-2), fmpq(1, 2)) + [fmpq(1)])
    ls = scenes.coimages(cams, L)
    return line(ls[0]), [[line(w)] for w in ls[1:]], cams[1:], None, 0


def point_on_line(rng, m=3):
    cams = scenes.cameras(rng, m)
    L = scenes.line(rng)
    X = L.point(fmpq(3, 5), fmpq(2, 5))
    l1 = scenes.coimages(cams[:1], L)[0]
    xs = scenes.images(cams, X)
    return line(l1), [[point(x)] for x in xs[1:]], cams[1:], None, 2


def _m_lp_special(rng, m, same_offset):
    """Centres c_i on the plane through o_1 ⊥ l_1 and images of a point at infinity in a direction d ⊥ l_1.

    This is the configuration Section 5.2 case (b) names for rank(M_lp) = 1. With n = d × l_1 the row space
    of view i's block is spanned by [nᵀl̂_1, −nᵀc_i], so the rank is 1 only when nᵀc_i is the same for all
    i ≥ 2 (`same_offset`); otherwise it is 2 although the paper's conditions hold.
    """
    l1 = scenes.vector(rng, 3)
    d = cross(l1, scenes.vector(rng, 3))  # ⊥ l_1
    n = cross(d, l1)  # ⊥ l_1 and ⊥ d
    centres = [[fmpq(k + 1) * p + (fmpq(1) if same_offset else fmpq(k + 2)) * q for p, q in zip(d, n, strict=True)]
               for k in range(m - 1)]
    cams = [scenes.reference()] + [_centred(rng, c) for c in centres]
    xs = scenes.images(cams, [*d, fmpq(0)])
    assert dot(l1, d) == 0 and all(dot(l1, c) == 0 for c in centres)
    return line(l1), [[point(x)] for x in xs[1:]], cams[1:], None


def m_lp_rank_one(rng, m=4):
    """Section 5.2 case (b): rank(M_lp) = 1 (with the extra condition that nᵀc_i is constant)."""
    return (*_m_lp_special(rng, m, same_offset=True), 1)


def m_lp_paper_reading_rank_two(rng, m=4):
    """The paper's conditions for rank(M_lp) = 1 hold, yet the rank is 2: they are not sufficient."""
    return (*_m_lp_special(rng, m, same_offset=False), 2)


def lines_through_point(rng, m=4):
    cams = scenes.cameras(rng, m)
    X = scenes.point(rng)
    from mvrank.features import Line3, project_line

    rows = []
    for c in cams[1:]:
        rows.append([line(project_line(c, Line3(X, scenes.point(rng)))) for _ in range(2)])
    return point(scenes.images(cams[:1], X)[0]), rows, cams[1:], None, 1


def m_pl_rank_zero(rng, m=3):
    """Every line plane contains o_1 and the ray of x_1 → M_pl = 0 (Lemma 4's degenerate case)."""
    cams = scenes.cameras(rng, m)
    X = scenes.point(rng)
    from mvrank.features import Line3, project_line

    origin = [fmpq(0), fmpq(0), fmpq(0), fmpq(1)]
    rows = [[line(project_line(c, Line3(origin, X)))] for c in cams[1:]]
    return point(X[:3]), rows, cams[1:], None, 0


def planar_point(rng, m=4):
    cams = scenes.cameras(rng, m)
    motions = cams[1:]
    X = scenes.point(rng)
    xs = scenes.images(cams, X)
    n = scenes.vector(rng, 3)
    plane = [*n, -dot(n, X[:3])]
    return point(xs[0]), [[point(x)] for x in xs[1:]], motions, plane, 1


def planar_point_off_plane(rng, m=4):
    d1, rows, motions, plane, _ = planar_point(rng, m)
    plane = [*plane[:3], plane[3] + 1]
    return d1, rows, motions, plane, 2


def mixed_eq55(rng, m=6):
    cams = scenes.cameras(rng, m)
    X = scenes.point(rng)
    from mvrank.features import Line3

    L = Line3(X, scenes.point(rng))
    xs, ls = scenes.images(cams, X), scenes.coimages(cams, L)
    rows = [[line(v)] for v in ls[1:4]] + [[point(x)] for x in xs[4:]]
    return point(xs[0]), rows, cams[1:], None, 1


def mixed_eq59(rng, m=5):
    cams = scenes.cameras(rng, m)
    L = scenes.line(rng)
    X = L.point(fmpq(1, 3), fmpq(2, 3))
    xs, ls = scenes.images(cams, X), scenes.coimages(cams, L)
    rows = [[point(x)] for x in xs[1:4]] + [[line(ls[4])]]
    return line(ls[0]), rows, cams[1:], None, 2


def mixed_eq59_point_off_line(rng, m=5):
    """(59) with the point off the line: the line row makes rank 3 > 2 (violated)."""
    cams = scenes.cameras(rng, m)
    L = scenes.line(rng)
    X = scenes.point(rng)
    xs, ls = scenes.images(cams, X), scenes.coimages(cams, L)
    rows = [[point(x)] for x in xs[1:4]] + [[line(ls[4])]]
    return line(ls[0]), rows, cams[1:], None, 3


TABLE = {f.__name__: f for f in (
    generic_points, mismatched_points, points_at_infinity, point_on_baseline, baseline_of_two_views,
    coincident_centres, generic_line, mismatched_line, line_coplanar_with_centres, point_on_line, m_lp_rank_one,
    m_lp_paper_reading_rank_two,
    lines_through_point, m_pl_rank_zero, planar_point, planar_point_off_plane, mixed_eq55, mixed_eq59,
    mixed_eq59_point_off_line)}


def build(name: str, seed: int):
    return TABLE[name](random.Random(seed))
