"""Units that cannot be mistaken: a noise model in pixels only where the scene says what a pixel is.

The case that was measured: {R, T} cameras, points in calibrated coordinates (K⁻¹u), no `pixels` map, one view
replaced by the image of another point. Read as pixels, the mismatch (hundreds of pixels) is a fraction of one
"pixel", and the noise model said `holds`. Now that scene is refused with the fix named; with the pixel scale
stated (views[i].pixels = K, or cameras[i].K with pixel points, or P = K[R|t]) the same track is `violated`.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from pixel_rig import K, calibrated, rig

from mvrank.checking import check_scene
from mvrank.cli import main
from mvrank.errors import InputError
from mvrank.geometry import intrinsics
from mvrank.numeric.measured import NoiseModel
from mvrank.scene import build_scene
from mvrank.testing import assert_rank_conditions


def _scene(form: str, mismatched: bool, noise: float = 0.3, seed: int = 1) -> dict:
    """The track of X in every view (view 2 sees Y instead when `mismatched`), with cameras given as `form`:
    ``RT`` (calibrated points, no pixels), ``RT+pixels`` (calibrated points, views' pixels = K), ``KRT`` (K, R, T
    and pixel points), ``P-calibrated`` ([R|T], calibrated points), ``P-pixels`` (K[R|T], pixel points),
    ``P-projective`` (K[R|T]·G⁻¹ for a projective G, pixel points)."""
    rng = np.random.default_rng(seed)
    Rs, Ts, X, Y = rig()
    G = np.eye(4) + 0.2 * np.random.default_rng(9).normal(size=(4, 4))
    cams, views = [], []
    for i, (R, T) in enumerate(zip(Rs, Ts, strict=True)):
        x = calibrated(R, T, Y if (mismatched and i == 2) else X, noise, rng)
        u = K @ x
        pixels = form in ("KRT", "P-pixels", "P-projective")
        view = {"points": {"p": (u if pixels else x).tolist()}}
        if form == "RT+pixels":
            view["pixels"] = K.tolist()
        views.append(view)
        Rt = np.hstack([R, T[:, None]])
        if form in ("RT", "RT+pixels"):
            cams.append({"R": R.tolist(), "T": T.tolist()})
        elif form == "KRT":
            cams.append({"K": K.tolist(), "R": R.tolist(), "T": T.tolist()})
        elif form == "P-calibrated":
            cams.append({"P": (2.5 * Rt).tolist()})
        elif form == "P-pixels":
            cams.append({"P": (K @ Rt).tolist()})
        else:
            cams.append({"P": (K @ Rt @ np.linalg.inv(G)).tolist()})
    return {"format": "mvrank-scene/1", "name": f"{form}{'-mismatched' if mismatched else ''}", "cameras": cams,
            "views": views, "pattern": {"D1": "point:p", "rows": [["point:p"]] * (len(cams) - 1)}}


MODEL = NoiseModel(1.0)


@pytest.mark.parametrize("form", ["RT", "P-calibrated"])
@pytest.mark.parametrize("mismatched", [False, True])
def test_calibrated_coordinates_under_a_pixel_noise_model_are_refused(form, mismatched):
    scene = build_scene(_scene(form, mismatched))
    with pytest.raises(InputError) as exc:
        check_scene(scene, noise=MODEL)
    assert exc.value.field.startswith("cameras[0]")
    assert "noise model in pixels cannot be applied" in exc.value.message
    assert "views[0].pixels" in exc.value.message  # the fix is named
    if form == "RT":
        assert "cameras[0].K" in exc.value.message


@pytest.mark.parametrize("form", ["RT+pixels", "KRT", "P-pixels", "P-projective"])
def test_with_the_pixel_scale_stated_a_mismatch_is_violated_and_a_true_track_holds(form):
    bad = check_scene(build_scene(_scene(form, True)), noise=MODEL)
    good = check_scene(build_scene(_scene(form, False)), noise=MODEL)
    assert bad["verdict"] == "violated", bad["reading"]
    assert good["verdict"] == "holds", good["reading"]
    assert bad["evidence"]["rms_px"] > 10  # the mismatch is tens of pixels, not a fraction of one


def test_the_refused_scene_is_the_one_a_guess_would_pass():
    """The control: declaring the calibrated coordinates to be pixels (pixels = I, the old silent guess) makes the
    mismatched track `holds` — which is why the toolkit refuses to guess."""
    doc = _scene("RT", True)
    for view in doc["views"]:
        view["pixels"] = np.eye(3).tolist()
    assert check_scene(build_scene(doc), noise=MODEL)["verdict"] == "holds"


def test_the_statistic_is_the_same_whichever_way_the_pixels_are_stated():
    stats = [check_scene(build_scene(_scene(form, False)), noise=MODEL)["evidence"]["statistic"]
             for form in ("RT+pixels", "KRT", "P-pixels", "P-projective")]
    assert np.allclose(stats, stats[0], rtol=1e-6), stats


def test_exact_scenes_are_still_decided_exactly_whatever_their_units():
    doc = {"format": "mvrank-scene/1", "cameras": [{"R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "T": [0, 0, 0]},
                                                   {"cayley": ["1/3", 0, "1/5"], "T": [1, 0, 0]}],
           "views": [{"points": {"p": [1, 2, 3]}}, {"points": {"p": [1, 0, 1]}}],
           "pattern": {"D1": "point:p", "rows": [["point:p"]]}}
    report = check_scene(build_scene(doc), noise=MODEL)
    assert (report["exact"] is True and "evidence" not in report) or report["evidence"].get("method") != "noise-model"


def test_cli_refuses_calibrated_coordinates_under_noise_px_and_names_the_fix(tmp_path, capsys):
    path = tmp_path / "calibrated.json"
    path.write_text(json.dumps(_scene("RT", True)), encoding="utf-8")
    assert main(["check", str(path), "--noise-px", "1"]) == 2
    out, err = capsys.readouterr()
    assert "holds" not in out
    assert err.startswith(f"{path}: cameras[0]: ") and "cameras[0].K" in err and "views[0].pixels" in err
    fixed = tmp_path / "k.json"
    fixed.write_text(json.dumps(_scene("KRT", True)), encoding="utf-8")
    assert main(["check", str(fixed), "--noise-px", "1", "--json"]) == 0
    out, _ = capsys.readouterr()
    assert json.loads(out.splitlines()[0])["verdict"] == "violated"


def test_intrinsics_read_from_a_camera_block():
    Rs, _, _, _ = rig()
    fx, fy, skew, cx, cy = intrinsics((-3.0 * K @ Rs[1]).tolist())
    assert np.allclose([fx, fy, skew, cx, cy], [800, 790, 0, 320, 240])
    assert np.allclose(intrinsics(Rs[2].tolist()), [1, 1, 0, 0, 0], atol=1e-12)
    assert intrinsics([[1, 0, 0], [0, 1, 0], [0, 0, 0]]) is None


def _with_pixels_too(doc: dict) -> None:
    doc["views"][1]["pixels"] = K.tolist()


def _with_K_on_P(doc: dict) -> None:
    doc["cameras"][1]["K"] = K.tolist()


@pytest.mark.parametrize(("form", "change", "field", "words"), [
    ("KRT", _with_pixels_too, "views[1].pixels", "give the intrinsics once"),  # ambiguous: K and pixels
    ("P-pixels", _with_K_on_P, "cameras[1]", "K (intrinsics) goes with {R, T}"),  # a P holds its intrinsics
])
def test_intrinsics_given_twice_are_refused(form, change, field, words):
    doc = _scene(form, False)
    change(doc)
    with pytest.raises(InputError) as exc:
        build_scene(doc)
    assert exc.value.field == field and words in exc.value.message


# --- mvrank.testing: the same rule, in a Python caller's words ------------------------------------------------


def _tracks(pixels: bool, mismatched: bool) -> tuple[list[np.ndarray], list[np.ndarray]]:
    Rs, Ts, X, Y = rig()
    rng = np.random.default_rng(3)
    track = []
    for i, (R, T) in enumerate(zip(Rs, Ts, strict=True)):
        x = calibrated(R, T, Y if (mismatched and i == 2) else X, 0.3, rng)
        track.append(((K @ x) if pixels else x)[:2])
    return [np.hstack([R, T[:, None]]) for R, T in zip(Rs, Ts, strict=True)], track


def test_assert_rank_conditions_refuses_calibrated_tracks_with_noise_px():
    cams, track = _tracks(pixels=False, mismatched=True)
    with pytest.raises(ValueError) as exc:
        assert_rank_conditions(cams, [track], noise_px=1.0)
    text = str(exc.value)
    assert text.startswith("tracks[0]: cameras[0]: ") and "intrinsics=" in text and "P = K[R|t]" in text
    assert "views[" not in text and "--noise-px" not in text  # a Python caller's words, not the scene file's


def test_assert_rank_conditions_with_intrinsics_catches_the_mismatch():
    cams, track = _tracks(pixels=True, mismatched=True)
    with pytest.raises(AssertionError, match="violated"):
        assert_rank_conditions(cams, [track], noise_px=1.0, intrinsics=[K] * len(cams))
    cams, track = _tracks(pixels=True, mismatched=False)
    reports = assert_rank_conditions(cams, [track], noise_px=1.0, intrinsics=[K] * len(cams))
    assert reports[0]["verdict"] == "holds"
    reports = assert_rank_conditions([K @ c for c in cams], [track], noise_px=1.0)  # P = K[R|t]
    assert reports[0]["verdict"] == "holds"


def test_assert_rank_conditions_bad_inputs_name_the_argument():
    cams, track = _tracks(pixels=True, mismatched=False)
    with pytest.raises(TypeError, match=r"tracks\[0\]: a track is a mapping"):
        assert_rank_conditions(cams, [1.5], noise_px=1.0)
    with pytest.raises(TypeError, match=r"tracks\[0\]\[1\]: an observation is a sequence"):
        assert_rank_conditions(cams, [[track[0], 2.0, track[2]]], noise_px=1.0)
    with pytest.raises(ValueError, match="intrinsics: 1 matrices for 4 cameras"):
        assert_rank_conditions(cams, [track], noise_px=1.0, intrinsics=[K])
    with pytest.raises(ValueError, match="noise_px: expected a positive number"):
        assert_rank_conditions(cams, [track], noise_px=-1.0)


def test_float_scenes_checked_without_a_noise_model_get_a_hint_on_stderr(capsys):
    from pathlib import Path

    ex = Path(__file__).resolve().parents[1] / "examples"
    assert main(["check", str(ex / "measured" / "krt-points.json")]) == 0
    out, err = capsys.readouterr()
    assert "violated" in out  # the tolerance model on measured data: what the hint is about
    assert "float64 tolerance model" in err and "--noise-px" in err
    assert main(["check", str(ex / "points-4view.json")]) == 0  # exact: no hint
    assert "--noise-px" not in capsys.readouterr().err
    assert main(["check", str(ex / "measured" / "krt-points.json"), "--noise-px", "1"]) == 0  # with it: none
    out, err = capsys.readouterr()
    assert "holds" in out and "--noise-px" not in err


def test_import_vgg_help_points_at_noise_px(capsys):
    with pytest.raises(SystemExit):
        main(["import", "--help"])
    assert "--noise-px" in capsys.readouterr().out


def test_assert_rank_conditions_asks_for_segments_in_its_own_words():
    cams, _ = _tracks(pixels=True, mismatched=False)
    P = [K @ c for c in cams]
    with pytest.raises(ValueError) as exc:
        assert_rank_conditions(P, [[[1.0, 2.0, -300.0], [1.0, 2.0, -310.0], [1.0, 2.5, -320.0]]], kind="lines",
                               noise_px=1.0)
    text = str(exc.value)
    assert text.startswith("tracks[0]: the observation in view 0 is a coimage") and "((x0, y0), (x1, y1))" in text
    assert "views[" not in text and "segments." not in text
