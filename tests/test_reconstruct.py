"""Algorithm 1 (numeric/reconstruct.py), the eight-point step (numeric/eightpoint.py) and bundle adjustment
(numeric/bundle.py): exact recovery on noise-free data, the pieces against the paper's equations, the refusals."""

from __future__ import annotations

import numpy as np
import pytest

from mvrank.errors import InputError
from mvrank.geometry import Camera
from mvrank.matrix import line, multiple_view_matrix, point
from mvrank.numeric import bundle, eightpoint, reconstruct
from mvrank.numeric.section7 import rotation


def scene(seed: int, m: int = 4, n: int = 12, lines_per_point: int = 2, planar: bool = False):
    """Noise-free float scene: points in front of view 1, m − 1 random motions, lines through every point."""
    rng = np.random.default_rng(seed)
    X = np.column_stack([rng.uniform(-2, 2, n), rng.uniform(-2, 2, n), rng.uniform(4, 9, n)])
    if planar:
        X[:, 2] = 6.0 + 0.3 * X[:, 0] - 0.2 * X[:, 1]
    motions = []
    for _ in range(m - 1):
        a = rng.uniform(-15, 15, 3)
        R = rotation("X", a[0]) @ rotation("Y", a[1]) @ rotation("Z", a[2])
        motions.append((R, np.array([rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-0.5, 0.5)])))
    images = np.stack([X / X[:, 2:3]] + [(Y := X @ R.T + T) / Y[:, 2:3] for R, T in motions])
    w = rng.normal(size=(n, lines_per_point, 3))
    L = np.stack([np.cross(images[i][:, None, :], w).reshape(n * lines_per_point, 3) for i in range(m)])
    incidence = [list(range(j * lines_per_point, (j + 1) * lines_per_point)) for j in range(n)]
    return X, motions, reconstruct.features(images, L, incidence)


def assert_recovers(X, motions, r, tol=1e-9):
    scale = X[0, 2]
    for (R, T), (Rh, Th) in zip(motions, r.motions, strict=True):
        assert np.abs(R - Rh).max() <= tol
        assert np.abs(T / scale - Th).max() <= tol
    assert np.abs(X[:, 2] / scale - r.depths).max() <= tol


# --- eight-point ------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("seed", range(5))
def test_eight_point_recovers_the_motion_of_noise_free_views(seed):
    X, motions, f = scene(seed, m=2)
    (R, T), = motions
    got = eightpoint.eight_point(f.points[0], f.points[1])
    assert np.abs(got.R - R).max() <= 1e-9
    assert np.abs(got.T - T / np.linalg.norm(T)).max() <= 1e-9
    assert np.abs(got.depths * np.linalg.norm(T) - X[:, 2]).max() <= 1e-8
    E = eightpoint.hat(T) @ R
    assert min(np.abs(got.E - s * E / np.linalg.norm(E)).max() for s in (1, -1)) <= 1e-9
    assert got.in_front == len(X)


def test_eight_point_agrees_with_opencv_on_exact_data():
    cv2 = pytest.importorskip("cv2")
    for seed in range(4):
        _, _motions, f = scene(seed, m=2, n=16)
        p1, p2 = f.points[0][:, :2].copy(), f.points[1][:, :2].copy()
        F, _ = cv2.findFundamentalMat(p1, p2, cv2.FM_8POINT)
        ours = eightpoint.essential_matrix(f.points[0], f.points[1])
        F = F / np.linalg.norm(F)
        # OpenCV normalises and solves in float64 here; its F is the essential matrix up to scale and sign
        assert min(np.abs(ours - s * F).max() for s in (1, -1)) <= 1e-6
        E = eightpoint.project_essential(ours)
        _, Rcv, tcv, _ = cv2.recoverPose(E, p1, p2, np.eye(3))
        got = eightpoint.eight_point(f.points[0], f.points[1])
        assert np.abs(Rcv - got.R).max() <= 1e-6
        assert np.abs(tcv.ravel() - got.T).max() <= 1e-6


def test_eight_point_refuses_bad_and_degenerate_input():
    _X, motions, f = scene(0, m=2)
    with pytest.raises(InputError, match="at least 8"):
        eightpoint.eight_point(f.points[0][:7], f.points[1][:7])
    with pytest.raises(InputError, match="x2: 11 points"):
        eightpoint.eight_point(f.points[0], f.points[1][:11])
    with pytest.raises(InputError, match="x1: expected an n × 3"):
        eightpoint.eight_point(f.points[0][:, :2], f.points[1])
    bad = f.points[1].copy()
    bad[3, 0] = np.nan
    with pytest.raises(InputError, match="NaN"):
        eightpoint.eight_point(f.points[0], bad)
    (R, _), = motions
    rotated = f.points[0] @ R.T
    with pytest.raises(InputError, match="pure rotation"):
        eightpoint.eight_point(f.points[0], rotated / rotated[:, 2:3])


# --- the pieces of Algorithm 1 against the paper's equations ------------------------------------------------------


def test_rows_are_the_one_m_of_eq_50():
    """The coefficient rows give M^j (eq. 60) at the true motion, entry by entry, and P_i [R⃗; T⃗] = 0 (eq. 62)."""
    X, motions, f = scene(1, m=3, n=8)
    rows = reconstruct.rank_condition_rows(f, lines=True, normalize=False)
    for j in range(f.n):
        stacks = [[point(f.points[i, j])] + [line(f.lines[i, k]) for k in f.incidence[j]] for i in range(1, 3)]
        M = np.array(multiple_view_matrix(point(f.points[0, j]), stacks,
                                          [Camera(R.tolist(), T.tolist()) for R, T in motions]), dtype=float)
        got = []
        for i in (2, 3):
            sel = (rows.point == j) & (rows.view == i)
            R, T = motions[i - 2]
            got += list(zip(rows.a[sel] @ R.reshape(9), rows.b[sel] @ T, strict=True))
        assert np.abs(np.array(got) - M).max() <= 1e-12
        assert np.abs(M @ np.array([X[j, 2], 1.0])).max() <= 1e-12  # α^j = [λ_1^j, 1]ᵀ in the kernel (61)
    work = reconstruct.Factorization([rows], 3, f.n)
    P = work.p_matrices(X[:, 2][None, :])
    for v, (R, T) in enumerate(motions):
        assert np.abs(P[v] @ np.concatenate([R.reshape(9), T])).max() <= 1e-12
        assert np.linalg.matrix_rank(P[v]) == 11


def test_projection_63_64_recovers_any_scaled_rotation_and_translation():
    rng = np.random.default_rng(3)
    for _ in range(20):
        a = rng.uniform(-90, 90, 3)
        R = rotation("Z", a[0]) @ rotation("Y", a[1]) @ rotation("X", a[2])
        T = rng.normal(size=3)
        c = rng.choice([-1, 1]) * rng.uniform(0.1, 10)
        Rs, Ts = reconstruct.project_motions((c * np.concatenate([R.reshape(9), T]))[None])
        assert np.abs(Rs[0] - R).max() <= 1e-12 and np.abs(Ts[0] - T).max() <= 1e-12
        assert abs(np.linalg.det(Rs[0]) - 1) <= 1e-12


# --- Algorithm 1 --------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("m", [2, 3, 4, 5])
@pytest.mark.parametrize("lines", [False, True])
def test_algorithm_1_recovers_noise_free_motion_and_structure(m, lines):
    for seed in range(3):
        X, motions, f = scene(10 * m + seed, m=m)
        r = reconstruct.algorithm_1(f, lines=lines)
        assert_recovers(X, motions, r)
        assert r.converged and r.iterations <= 3
        for s11, s12 in r.p_sigma:
            assert s12 <= 1e-12 * s11  # σ_12 ≈ 0, σ_11 > 0: the unique solution the paper states after (62)


def test_algorithm_1_with_occlusion_uses_the_lines_of_an_unseen_point():
    X, motions, f = scene(7, m=4, n=12, lines_per_point=2)
    seen = np.ones((4, 12), bool)
    seen[2, [1, 4, 8]] = False  # Remark 2: x̂ rows omitted, the lines through the point stay
    g = reconstruct.features(f.points, f.lines, f.incidence, seen)
    assert_recovers(X, motions, reconstruct.algorithm_1(g, lines=True))
    rows = reconstruct.rank_condition_rows(g, lines=True)
    assert np.sum((rows.view == 3) & (rows.point == 1)) == 2  # two line rows, no x̂ rows


def test_the_batch_gives_what_each_problem_gives_alone():
    problems, single = [], []
    for seed in range(4):
        _, _, f = scene(seed, m=3, n=10)
        noisy = reconstruct.features(f.points + np.random.default_rng(seed).normal(0, 2e-3, f.points.shape) *
                                     np.array([1, 1, 0]), f.lines, f.incidence)
        a0 = reconstruct.initial_depths(noisy)
        problems.append((noisy, seed % 2 == 0, a0))
        single.append(reconstruct.algorithm_1(noisy, lines=seed % 2 == 0, depths=a0))
    for got, want in zip(reconstruct.algorithm_1_batch(problems), single, strict=True):
        assert got.iterations == want.iterations and got.converged == want.converged
        assert np.abs(got.depths - want.depths).max() <= 1e-10
        for (R, T), (R2, T2) in zip(got.motions, want.motions, strict=True):
            assert np.abs(R - R2).max() <= 1e-10 and np.abs(T - T2).max() <= 1e-10


def test_stopping_rule_and_iteration_cap():
    _, _, f = scene(5, m=3, n=12)
    noisy = reconstruct.features(f.points + np.random.default_rng(0).normal(0, 3e-4, f.points.shape) *
                                 np.array([1, 1, 0]), f.lines, f.incidence)
    r = reconstruct.algorithm_1(noisy, epsilon=1e-9)
    assert r.converged and r.history[-1] <= 1e-9 < max(r.history)
    capped = reconstruct.algorithm_1(noisy, epsilon=1e-9, max_iterations=2)
    assert capped.iterations == 2 and not capped.converged


def test_algorithm_1_refuses_degenerate_input_naming_the_cause():
    X, motions, f = scene(2, m=3, n=10)
    with pytest.raises(InputError, match="at least 8"):
        reconstruct.algorithm_1(reconstruct.features(f.points[:, :5]))
    rotated = np.stack([f.points[0]] + [(Y := f.points[0] @ R.T) / Y[:, 2:3] for R, _ in motions])
    with pytest.raises(InputError, match="pure rotation"):
        reconstruct.algorithm_1(reconstruct.features(rotated))
    _, _, planar = scene(2, m=3, n=10, planar=True)
    with pytest.raises(InputError, match="rank"):
        reconstruct.algorithm_1(planar)
    # a good initial α but too few rows for P_3: five points, no lines
    with pytest.raises(InputError, match=r"view 2 gives 15 rows.*needs rank 11|P_2 has rank"):
        reconstruct.algorithm_1(reconstruct.features(f.points[:, :5]), depths=X[:5, 2])


@pytest.mark.parametrize("field,kwargs,message", [
    ("points", {"points": np.zeros((3, 4))}, "m × n × 3"),
    ("points", {"points": np.ones((1, 8, 3))}, "at least two views"),
    ("lines", {"points": np.ones((3, 8, 3)), "lines": np.ones((2, 4, 3))}, "m = 3"),
    ("incidence", {"points": np.ones((3, 8, 3)), "lines": np.ones((3, 2, 3)), "incidence": [[0]] * 7},
     "one list of lines per point"),
    ("incidence[2]", {"points": np.ones((3, 8, 3)), "lines": np.ones((3, 2, 3)),
                      "incidence": [[0], [1], [5]] + [[]] * 5}, "line 5 does not exist"),
    ("seen", {"points": np.ones((3, 8, 3)), "seen": np.ones((3, 7), bool)}, "shape"),
    ("seen", {"points": np.ones((3, 8, 3)), "seen": np.vstack([np.zeros((1, 8), bool), np.ones((2, 8), bool)])},
     "view 1 must see every point"),
    ("points", {"points": np.full((3, 8, 3), np.nan)}, "NaN"),
    ("lines", {"points": np.ones((3, 8, 3)), "lines": np.zeros((3, 1, 3))}, "zero vector"),
])
def test_features_name_the_bad_field(field, kwargs, message):
    with pytest.raises(InputError, match=message) as info:
        reconstruct.features(**kwargs)
    assert info.value.field == field


# --- bundle adjustment --------------------------------------------------------------------------------------------


def test_bundle_adjustment_recovers_noise_free_data_from_a_perturbed_start():
    X, motions, f = scene(4, m=4, n=12)
    rng = np.random.default_rng(1)
    start = [(R @ bundle.rodrigues(rng.normal(0, 0.02, (1, 3)))[0], T / X[0, 2] + rng.normal(0, 0.01, 3))
             for R, T in motions]
    depths = X[:, 2] / X[0, 2] * (1 + rng.normal(0, 0.02, len(X)))
    depths[0] = 1.0
    b = bundle.bundle_adjust(f, start, depths, max_evaluations=200, tolerance=1e-14)
    assert b.converged and b.rms <= 1e-12
    assert_recovers(X, motions, b)


def test_bundle_normal_equations_reach_the_minimum_scipy_reaches():
    X, motions, f = scene(6, m=3, n=10)
    rng = np.random.default_rng(2)
    noisy = reconstruct.features(f.points + rng.normal(0, 2e-3, f.points.shape) * np.array([1, 1, 0]),
                                 f.lines, f.incidence)
    start = [(R, T / X[0, 2]) for R, T in motions]
    ours = bundle.bundle_adjust(noisy, start, X[:, 2] / X[0, 2], tolerance=1e-12)
    ref = bundle.bundle_adjust(noisy, start, X[:, 2] / X[0, 2], tolerance=1e-12, solver="scipy",
                               max_evaluations=500)
    assert ours.converged
    assert ours.rms <= ref.rms * (1 + 1e-6)  # the same minimum or a lower one (scipy's LSMR steps stop earlier)
    assert abs(ours.rms - ref.rms) <= 1e-6 * ref.rms
    assert np.abs(ours.depths - ref.depths).max() <= 5e-4  # the cost is flat along the depths at this level
    with pytest.raises(ValueError, match="solver"):
        bundle.bundle_adjust(noisy, start, X[:, 2], solver="ceres")


def test_bundle_jacobian_matches_finite_differences(monkeypatch):
    """The analytic Jacobian, read through the scipy path's callback, against central differences."""
    import scipy.optimize

    X, motions, f = scene(8, m=3, n=8)
    seen = {}
    real = scipy.optimize.least_squares

    def spy(fun, x0, jac, **kw):
        seen.update(fun=fun, jac=jac, x0=x0)
        return real(fun, x0, jac=jac, **kw)

    monkeypatch.setattr(scipy.optimize, "least_squares", spy)
    bundle.bundle_adjust(f, [(R, T / X[0, 2]) for R, T in motions], X[:, 2] / X[0, 2], solver="scipy",
                         max_evaluations=3)
    x = seen["x0"] + np.random.default_rng(0).normal(0, 0.01, seen["x0"].shape)
    J = seen["jac"](x).toarray()
    h = 1e-6
    numeric = np.stack([(seen["fun"](x + h * e) - seen["fun"](x - h * e)) / (2 * h) for e in np.eye(len(x))], 1)
    assert np.abs(J - numeric).max() <= 1e-6 * max(1.0, np.abs(J).max())
