"""Two views under the noise model: one constraint (the epipolar one, eq. 18; Lemma 1 for m = 2), decided.

A two-view point track has 4 measured components and 3 fitted (X): one degree of freedom. A wrong corner can be
seen only across its epipolar line: along it a new X on the ray of the other corner absorbs it. So `holds` says
what it covers (a mismatch ≥ detect_px across the epipolar line), `violated` comes from a displacement across,
a displacement along the line is not seen (and the reading says so), and a corner at the epipole is `undecided`.
"""

from __future__ import annotations

import numpy as np
import pytest
from pixel_rig import K, calibrated, rig

from mvrank.checking import check_scene
from mvrank.numeric.measured import NoiseModel
from mvrank.scene import build_scene
from mvrank.testing import assert_rank_conditions

MODEL = NoiseModel(1.0)


def _two(X: np.ndarray, shift: np.ndarray | None = None, noise: float = 0.3, seed: int = 2):
    """Cameras K[R|T] (views 0 and 1 of the rig), the pixel track of X, view 1's corner moved by `shift` px."""
    Rs, Ts, _, _ = rig(m=2)
    rng = np.random.default_rng(seed)
    Ps = [K @ np.hstack([R, T[:, None]]) for R, T in zip(Rs, Ts, strict=True)]
    track = [(K @ calibrated(R, T, X, noise, rng))[:2] for R, T in zip(Rs, Ts, strict=True)]
    if shift is not None:
        track[1] = track[1] + shift
    return Ps, track


def _epipolar_line(Ps: list[np.ndarray], u0: np.ndarray) -> np.ndarray:
    """The direction (unit, 2-D) of view 1's epipolar line of u0 in view 0."""
    c0 = np.linalg.svd(Ps[0])[2][-1]
    e = Ps[1] @ c0
    ray = np.linalg.pinv(Ps[0]) @ np.array([*u0, 1.0])
    x = Ps[1] @ ray
    d = x[:2] / x[2] - e[:2] / e[2]
    return d / np.linalg.norm(d)


def _report(Ps, track):
    doc = {"format": "mvrank-scene/1", "cameras": [{"P": P.tolist()} for P in Ps],
           "views": [{"points": {"p": [*map(float, u), 1.0]}} for u in track],
           "pattern": {"D1": "point:p", "rows": [["point:p"]]}}
    return check_scene(build_scene(doc), noise=MODEL)


X = np.array([0.2, -0.1, 0.3])


def test_a_true_two_view_track_holds_with_finite_detection_power():
    report = _report(*_two(X))
    ev = report["evidence"]
    assert report["verdict"] == "holds", report["reading"]
    assert ev["dof"] == 1
    assert all(b is not None and b < MODEL.detect for b in ev["detectable_px"]), ev["detectable_px"]
    assert "epipolar line" in report["reading"] and "eq. 18" in report["reading"]


@pytest.mark.parametrize("size", [8.0, 40.0])
def test_a_mismatch_across_the_epipolar_line_is_violated(size):
    Ps, track = _two(X)
    d = _epipolar_line(Ps, track[0])
    report = _report(*_two(X, size * np.array([-d[1], d[0]])))
    assert report["verdict"] == "violated", report["reading"]


def test_a_mismatch_along_the_epipolar_line_is_not_seen_and_the_reading_says_why():
    Ps, track = _two(X)
    d = _epipolar_line(Ps, track[0])
    report = _report(*_two(X, 40.0 * d))
    assert report["verdict"] == "holds"
    assert "along the epipolar line cannot be seen in two views" in report["reading"]
    # the third view decides it: the same 40 px along view 1's epipolar line, with view 2 added, is violated
    Rs, Ts, _, _ = rig(m=3)
    rng = np.random.default_rng(2)
    Ps3 = [K @ np.hstack([R, T[:, None]]) for R, T in zip(Rs, Ts, strict=True)]
    track3 = [(K @ calibrated(R, T, X, 0.3, rng))[:2] for R, T in zip(Rs, Ts, strict=True)]
    track3[1] = track3[1] + 40.0 * _epipolar_line(Ps3[:2], track3[0])
    with pytest.raises(AssertionError, match="violated"):
        assert_rank_conditions(Ps3, [track3], noise_px=1.0)


def test_a_corner_whose_partner_is_at_its_epipole_is_undecided_in_the_words_of_the_geometry():
    """X a millimetre in front of camera 0: its image in view 1 is at the epipole, where the epipolar constraint
    x_1ᵀ F x_0 hardly depends on x_0 (Fᵀx_1 ≈ 0): a wrong corner in view 0 could not be seen."""
    Rs, Ts, _, _ = rig(m=2)
    c0 = -Rs[0].T @ Ts[0]
    report = _report(*_two(c0 + 0.001 * np.array([0.05, 0.02, 1.0])))
    assert report["verdict"] == "undecided", report["reading"]
    assert report["evidence"]["weakest_observation"] == 0
    assert "view 1 lies near its epipole" in report["reading"]
    assert report["evidence"]["detectable_px"][0] > MODEL.detect > report["evidence"]["detectable_px"][1]


def test_the_readme_two_view_example_passes():
    Ps, track = _two(X)
    reports = assert_rank_conditions(Ps, [track], noise_px=1.0)
    assert reports[0]["verdict"] == "holds"


def test_two_views_of_a_line_have_no_constraint_and_say_so():
    doc = {"format": "mvrank-scene/1", "cameras": [{"P": (K @ np.hstack([R, T[:, None]])).tolist()}
                                                   for R, T in zip(*rig(m=2)[:2], strict=True)],
           "views": [{"lines": {"L": [1.0, 2.0, -500.0]}, "segments": {"L": [[100.0, 200.0], [300.0, 100.0]]}},
                     {"lines": {"L": [1.0, -1.0, -50.0]}, "segments": {"L": [[100.0, 50.0], [200.0, 150.0]]}}],
           "pattern": {"D1": "line:L", "rows": [["line:L"]]}}
    report = check_scene(build_scene(doc), noise=MODEL)
    assert report["verdict"] == "undecided"
    assert "two image lines are always the images of one line" in report["reading"]
