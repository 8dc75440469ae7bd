"""Geometry hub: hat/unhat, Cayley rotations, cameras, the change of frame of eq. (15), features."""

import random

import pytest
from flint import fmpq
from hypothesis import given
from hypothesis import strategies as st

from mvrank.features import Line3, incidence, meet, on_plane, plane_through, project_line, project_point
from mvrank.geometry import Camera, cayley_rotation, hat, normalize_cameras, reference_frame, unhat
from mvrank.linalg import cross, det3, identity, inverse, matmul, matvec, transpose
from mvrank.numeric import scenes

rationals = st.fractions(max_denominator=50, min_value=-20, max_value=20).map(
    lambda f: fmpq(f.numerator, f.denominator))
vec3 = st.lists(rationals, min_size=3, max_size=3)


@given(vec3, vec3)
def test_hat_is_the_cross_product(u, w):
    assert matvec(hat(u), w) == cross(u, w)
    assert unhat(hat(u)) == u
    assert transpose(hat(u)) == [[-e for e in row] for row in hat(u)]


def test_unhat_rejects_non_skew():
    with pytest.raises(ValueError, match="skew"):
        unhat([[0, 1, 0], [1, 0, 0], [0, 0, 0]])


@given(vec3)
def test_cayley_rotation_is_exactly_orthogonal(s):
    R = cayley_rotation(s)
    assert matmul(R, transpose(R)) == identity(3, fmpq(1))
    assert det3(R) == 1
    # (I − ŝ) R = I + ŝ: the Cayley transform itself
    S = hat(s)
    eye = identity(3, fmpq(1))
    lhs = matmul([[eye[i][j] - S[i][j] for j in range(3)] for i in range(3)], R)
    assert lhs == [[eye[i][j] + S[i][j] for j in range(3)] for i in range(3)]


def _random_P(rng):
    return [[scenes.rational(rng) for _ in range(4)] for _ in range(3)]


@given(st.integers(0, 10**6))
def test_normalisation_brings_camera_1_to_reference_and_keeps_images(seed):
    rng = random.Random(seed)
    cams = [Camera.from_P(_random_P(rng)) for _ in range(3)]
    X = scenes.point(rng)
    plane = scenes.vector(rng, 4)
    try:
        normalized, frame = normalize_cameras(cams)
    except ValueError:
        return  # a random 3×4 of rank < 3 (probability ~0)
    assert normalized[0].P == [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]
    assert matmul(frame.G, frame.H) == identity(4, fmpq(1))
    Xn = frame.point(X)
    for before, after in zip(cams, normalized, strict=True):
        assert project_point(after, Xn) == project_point(before, X)  # images do not change
    # incidence with a plane is preserved: (πH)(GX) = πX
    assert on_plane(frame.plane(plane), Xn) == on_plane(plane, X)


def test_normalisation_of_a_camera_whose_left_block_is_singular():
    """Π₁ = [A, a] with A singular (an affine/at-infinity centre) still has rank 3: another e_k completes it."""
    P = [[fmpq(v) for v in row] for row in [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 0, 1]]]
    frame = reference_frame(Camera.from_P(P))
    assert matmul(P, frame.H) == [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]


def test_normalisation_refuses_rank_deficient_first_camera():
    P = [[fmpq(v) for v in row] for row in [[1, 0, 0, 0], [2, 0, 0, 0], [0, 0, 1, 0]]]
    with pytest.raises(ValueError, match="rank < 3"):
        reference_frame(Camera.from_P(P))


def test_inverse_and_singular():
    A = [[fmpq(2), fmpq(1)], [fmpq(1), fmpq(1)]]
    assert matmul(A, inverse(A)) == identity(2, fmpq(1))
    with pytest.raises(ZeroDivisionError):
        inverse([[fmpq(1), fmpq(2)], [fmpq(2), fmpq(4)]])


@given(st.integers(0, 10**6))
def test_projection_incidence(seed):
    """Eq. (10): the image of a point of L lies on the coimage of L; eq. (48): meet of two image lines."""
    rng = random.Random(seed)
    cam = scenes.camera(rng)
    L = scenes.line(rng)
    X = L.point(scenes.rational(rng), fmpq(1))
    assert incidence(project_line(cam, L), project_point(cam, X)) == 0
    L2 = Line3(X, scenes.point(rng))
    x = meet(project_line(cam, L), project_line(cam, L2))
    assert cross(x, project_point(cam, X)) == [0, 0, 0]


def test_line_from_point_direction_and_plane_through():
    L = Line3.from_point_direction([fmpq(1), fmpq(2), fmpq(3), fmpq(1)], [fmpq(1), fmpq(0), fmpq(0)])
    assert L.B == [1, 0, 0, 0]
    pts = [[fmpq(1), fmpq(0), fmpq(0), fmpq(1)], [fmpq(0), fmpq(1), fmpq(0), fmpq(1)],
           [fmpq(0), fmpq(0), fmpq(1), fmpq(1)]]
    pi = plane_through(*pts)
    assert all(on_plane(pi, p) == 0 for p in pts) and any(c != 0 for c in pi)
    assert on_plane(pi, [fmpq(0), fmpq(0), fmpq(0), fmpq(1)]) != 0
