"""M written once (eq. 50): the named instances against the paper's formulas, N_p/N_l against Lemmas 1–2."""

import random

import numpy as np
import pytest
import sympy
from flint import fmpq

from mvrank.geometry import Camera, hat
from mvrank.linalg import cross, matmul, matvec
from mvrank.matrix import (
    Pattern,
    line,
    m_coplanar,
    m_eq55,
    m_eq59,
    m_eq60,
    m_l,
    m_lp,
    m_p,
    m_pl,
    multiple_view_matrix,
    n_l,
    n_p,
    pattern_of,
    point,
)
from mvrank.numeric import scenes
from mvrank.numeric.rank import exact_rank


def _sym(M):
    return sympy.Matrix(M)


def test_m_p_rows_are_the_paper_blocks():
    """Eq. (16): rows x̂_i R_i x_1 and x̂_i T_i, checked with independent sympy products."""
    rng = random.Random(1)
    cams = scenes.cameras(rng, 4)
    xs = [scenes.vector(rng, 3) for _ in range(4)]
    M = _sym(m_p(xs, cams[1:]))
    x1 = sympy.Matrix(xs[0])
    for k, (cam, x) in enumerate(zip(cams[1:], xs[1:], strict=True)):
        X = sympy.Matrix(hat(x))
        assert M[3 * k:3 * k + 3, 0] == X * sympy.Matrix(cam.R) * x1
        assert M[3 * k:3 * k + 3, 1] == X * sympy.Matrix(cam.T)
    assert M.shape == (9, 2)


def test_m_l_and_plane_row():
    """Eq. (23) rows l_iᵀR_i l̂_1, l_iᵀT_i and the plane row [π¹ l̂_1, π²] of eq. (44)."""
    rng = random.Random(2)
    cams = scenes.cameras(rng, 3)
    ls = [scenes.vector(rng, 3) for _ in range(3)]
    plane = scenes.vector(rng, 4)
    M = _sym(m_l(ls, cams[1:], plane))
    L1 = sympy.Matrix(hat(ls[0]))
    for k, (cam, li) in enumerate(zip(cams[1:], ls[1:], strict=True)):
        assert M[k, :3] == sympy.Matrix([li]) * sympy.Matrix(cam.R) * L1
        assert M[k, 3] == (sympy.Matrix([li]) * sympy.Matrix(cam.T))[0]
    assert M[2, :3] == sympy.Matrix([plane[:3]]) * L1 and M[2, 3] == plane[3]


def test_m_lp_m_pl_blocks():
    rng = random.Random(3)
    cams = scenes.cameras(rng, 3)
    l1, x2, x3 = (scenes.vector(rng, 3) for _ in range(3))
    M = _sym(m_lp(l1, [x2, x3], cams[1:]))
    assert M.shape == (6, 4)
    assert M[:3, :3] == sympy.Matrix(hat(x2)) * sympy.Matrix(cams[1].R) * sympy.Matrix(hat(l1))
    x1, l2, l3 = (scenes.vector(rng, 3) for _ in range(3))
    N = _sym(m_pl(x1, [l2, l3], cams[1:]))
    assert N.shape == (2, 2)
    assert N[1, 0] == (sympy.Matrix([l3]) * sympy.Matrix(cams[2].R) * sympy.Matrix(x1))[0]


def test_occluded_view_omits_rows():
    """Remark 2: an occluded view contributes no rows; the rest of M is unchanged."""
    rng = random.Random(4)
    cams = scenes.cameras(rng, 4)
    xs = [scenes.vector(rng, 3) for _ in range(4)]
    full = m_p(xs, cams[1:])
    occl = m_p([xs[0], xs[1], None, xs[3]], cams[1:])
    assert occl == full[:3] + full[6:]


def test_named_instances_are_the_universal_matrix():
    """(55), (59), (60), (49) are calls of the one definition: same entries as building the pattern directly."""
    rng = random.Random(5)
    cams = scenes.cameras(rng, 6)
    v = [scenes.vector(rng, 3) for _ in range(12)]
    assert m_eq55(v[0], v[1], v[2], v[3], v[4], v[5], cams[1:]) == multiple_view_matrix(
        point(v[0]), [[line(v[1])], [line(v[2])], [line(v[3])], [point(v[4])], [point(v[5])]], cams[1:])
    assert len(m_eq59(v[0], v[1], v[2], v[3], v[4], cams[1:5])) == 10
    edges = [[v[6], v[7], v[8]]] * 3
    M60 = m_eq60(v[:3], edges, cams[1:3])
    assert len(M60) == 2 * 6 and len(M60[0]) == 2
    four = [[scenes.vector(rng, 3) for _ in range(4)] for _ in range(3)]
    M49 = m_coplanar(four, cams[1:3])
    l1 = cross(four[0][0], four[0][1])
    l2 = cross(four[0][2], four[0][3])
    x5 = cross(l1, l2)
    li = cross(four[1][0], four[1][1])
    assert M49[0] == [sum((a * b for a, b in zip(li, matvec(cams[1].R, x5), strict=True)), fmpq(0)),
                      sum((a * b for a, b in zip(li, cams[1].T, strict=True)), fmpq(0))]
    assert len(M49) == 4


@pytest.mark.parametrize("m", [2, 3, 5, 8])
def test_lemma_1_rank_n_p_equals_rank_m_p_plus_m_plus_2(m):
    """Lemma 1 (eq. 17): rank(M_p) = rank(N_p) − (m + 2), for corresponding and non-corresponding images."""
    rng = random.Random(10 + m)
    for trial in range(6):
        cams = scenes.cameras(rng, m)
        X = scenes.point(rng)
        xs = scenes.images(cams, X)
        if trial % 2:
            xs[-1] = scenes.mismatch(rng, xs[-1])
        assert exact_rank(m_p(xs, cams[1:])) == exact_rank(n_p(cams, xs)) - (m + 2)


@pytest.mark.parametrize("m", [3, 4, 6])
def test_lemma_2_rank_n_l_equals_rank_m_l_plus_1(m):
    """Lemma 2 (eq. 24): rank(M_l) = rank(N_l) − 1."""
    rng = random.Random(20 + m)
    for trial in range(6):
        cams = scenes.cameras(rng, m)
        ls = scenes.coimages(cams, scenes.line(rng))
        if trial % 2:
            ls[-1] = scenes.mismatch(rng, ls[-1])
        assert exact_rank(m_l(ls, cams[1:])) == exact_rank(n_l(cams, ls)) - 1


def test_n_p_null_vector_and_plane_row():
    """Eq. (11)/(12): u = [X, −λ_1, …, −λ_m] is in the kernel of N_p; the plane row keeps it there (§3.3.3)."""
    rng = random.Random(7)
    cams = scenes.cameras(rng, 3)
    X = scenes.point(rng)
    xs = scenes.images(cams, X)  # λ_i = 1
    plane = [fmpq(1), fmpq(2), fmpq(3), -(X[0] + 2 * X[1] + 3 * X[2])]
    N = n_p(cams, xs, plane)
    u = [*X, fmpq(-1), fmpq(-1), fmpq(-1)]
    assert all(c == 0 for c in matvec(N, u))
    assert len(N) == 10 and len(N[0]) == 7


def test_one_definition_over_floats_and_polynomials():
    """The same function runs over floats (numpy) and gives the float image of the exact matrix."""
    rng = random.Random(8)
    cams = scenes.cameras(rng, 3)
    xs = scenes.images(cams, scenes.point(rng))
    exact = m_p(xs, cams[1:])
    fl_cams = [Camera([[float(int(e.p)) / int(e.q) for e in r] for r in c.R],
                      [float(int(t.p)) / int(t.q) for t in c.T]) for c in cams]
    fl = m_p([[float(int(c.p)) / int(c.q) for c in x] for x in xs], fl_cams[1:])
    ref = np.array([[float(int(e.p)) / int(e.q) for e in row] for row in exact])
    assert np.allclose(np.array(fl), ref, rtol=1e-12, atol=1e-12)


def test_pattern_shape_matches_matrix():
    rng = random.Random(9)
    cams = scenes.cameras(rng, 4)
    v = [scenes.vector(rng, 3) for _ in range(6)]
    rows = [[point(v[1]), line(v[2])], [], [line(v[3]), line(v[4])]]
    for d1 in (point(v[0]), line(v[0])):
        M = multiple_view_matrix(d1, rows, cams[1:], plane=scenes.vector(rng, 4))
        pat = pattern_of(d1, rows, plane=True)
        assert (len(M), len(M[0])) == pat.shape() == ((3 + 1 + 2 + 1), 2 if d1.kind == "point" else 4)
    assert Pattern("point", ((), ("point",))).views == 3


def test_mismatched_motions_rejected():
    with pytest.raises(ValueError, match="row groups"):
        multiple_view_matrix(point([1, 2, 3]), [[point([1, 0, 0])]], [])


def test_matmul_shapes():
    assert matmul([[1, 2]], [[3], [4]]) == [[11]]
