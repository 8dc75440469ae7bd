"""The noise verdict on measured images (`mvrank.numeric.measured`), its χ² law (`mvrank.numeric.chisquare`),
``mvrank check --noise-px`` and ``mvrank tracks``.

Synthetic scenes with known Gaussian noise test the calibration (the false-alarm rate is α), the power (mismatches
are violated) and the degenerate geometry (undecided); the seven Oxford VGG sets (skipped without the data) test
the issue's rates and the invariance of every verdict to the image coordinates and to the world frame.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys

import mpmath
import numpy as np
import pytest

from mvrank.cli import main
from mvrank.errors import InputError
from mvrank.numeric import chisquare
from mvrank.numeric.measured import NoiseModel, fit, track_of_scene
from mvrank.scene import parse_scene
from mvrank.tracks_command import auc, check_set, summarise
from mvrank.vgg import coimage, default_data_root, find_sets, line_scene, load_vgg, point_scene, seen_counts

ROOT = default_data_root()
SETS = find_sets(ROOT) if ROOT is not None else []
needs_data = pytest.mark.skipif(not SETS, reason="no VGG data: set $MVRANK_DATA to the folder holding vgg-*")

K = np.array([[800.0, 0.0, 320.0], [0.0, 800.0, 240.0], [0.0, 0.0, 1.0]])


# --- the χ² law ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("k", [1, 2, 3, 4, 7, 18])
@pytest.mark.parametrize("x", [0.01, 1.0, 6.5, 40.0, 300.0])
def test_tail_matches_mpmath(k, x):
    want = mpmath.gammainc(mpmath.mpf(k) / 2, mpmath.mpf(x) / 2, regularized=True)
    assert chisquare.sf(x, k) == pytest.approx(float(want), rel=1e-12)
    assert chisquare.log10_sf(x, k) == pytest.approx(float(mpmath.log10(want)), rel=1e-10, abs=1e-12)


def test_far_tail_and_quantiles():
    assert chisquare.sf(5000.0, 3) == 0.0
    assert chisquare.log10_sf(5000.0, 3) == pytest.approx(-1083.9847, abs=1e-3)  # finite where the float underflows
    assert chisquare.isf(0.05, 1) == pytest.approx(3.841458820694124, rel=1e-12)
    assert chisquare.isf(0.001, 2) == pytest.approx(-2 * math.log(0.001), rel=1e-12)
    # Baarda's λ₀ for α = 0.05, power 0.8, one degree of freedom: 7.85 (the textbook value)
    assert chisquare.noncentrality(0.05, 1, 0.8) == pytest.approx(7.8489, abs=1e-3)
    with pytest.raises(ValueError, match="degrees of freedom"):
        chisquare.sf(1.0, 0)


# --- synthetic measured scenes ------------------------------------------------------------------------------


def _camera(rng: np.random.Generator, centre: np.ndarray) -> np.ndarray:
    """A pixel camera K[R | −Rc] at `centre` looking at the origin (R with a small random roll)."""
    z = -centre / np.linalg.norm(centre)
    x = np.cross([0.0, 1.0, 0.0], z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    R = np.stack([x, y, z])
    a = rng.normal(scale=0.05)
    roll = np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])
    R = roll @ R
    return K @ np.hstack([R, (-R @ centre)[:, None]])


def _project(P: np.ndarray, X: np.ndarray) -> np.ndarray:
    y = P @ np.append(X, 1.0)
    return y[:2] / y[2]


def _rig(rng, m: int, kind: str = "generic") -> list[np.ndarray]:
    if kind == "collinear":  # forward motion: centres on the z axis
        centres = [np.array([0.0, 0.0, -20.0 - 2.0 * i]) for i in range(m)]
        return [K @ np.hstack([np.eye(3), (-c)[:, None]]) for c in centres]
    centres = [np.array([rng.uniform(-6, 6), rng.uniform(-3, 3), -20.0 + rng.uniform(-2, 2)]) for _ in range(m)]
    return [_camera(rng, c) for c in centres]


def point_doc(cams, X, rng, noise, shift=None):
    views = []
    for i, P in enumerate(cams):
        x = _project(P, X) + rng.normal(scale=noise, size=2)
        if shift is not None and i == shift[0]:
            x = x + shift[1]
        views.append({"points": {"p": [float(x[0]), float(x[1]), 1.0]}})
    return {"format": "mvrank-scene/1", "name": "synthetic point", "cameras": [{"P": P.tolist()} for P in cams],
            "views": views, "pattern": {"D1": "point:p", "rows": [["point:p"]] * (len(cams) - 1)}}


def line_doc(cams, A, B, rng, noise, shift=None):
    views = []
    for i, P in enumerate(cams):
        e0 = _project(P, A) + rng.normal(scale=noise, size=2)
        e1 = _project(P, B) + rng.normal(scale=noise, size=2)
        if shift is not None and i == shift[0]:  # off the line by |shift| pixels (along it, nothing changes)
            d = (e1 - e0) / np.linalg.norm(e1 - e0)
            off = np.linalg.norm(shift[1]) * np.array([-d[1], d[0]])
            e0, e1 = e0 + off, e1 + off
        views.append({"lines": {"L": coimage(*e0, *e1)},
                      "segments": {"L": [[float(e0[0]), float(e0[1])], [float(e1[0]), float(e1[1])]]}})
    return {"format": "mvrank-scene/1", "name": "synthetic line", "cameras": [{"P": P.tolist()} for P in cams],
            "views": views, "pattern": {"D1": "line:L", "rows": [["line:L"]] * (len(cams) - 1)}}


def _verdicts(docs, model):
    return [r.verdict for r in fit([track_of_scene(parse_scene(json.dumps(d))) for d in docs], model)]


def test_false_alarm_rate_is_alpha_for_points_and_lines():
    """Under the stated noise, true tracks are called violated at the rate α (binomial bounds, 5 σ)."""
    rng = np.random.default_rng(11)
    model = NoiseModel(noise_px=0.5, alpha=0.05)
    cams = _rig(rng, 4)
    points = [point_doc(cams, rng.uniform(-3, 3, 3), rng, 0.5) for _ in range(1500)]
    lines = []
    for _ in range(1500):
        A = rng.uniform(-3, 3, 3)
        lines.append(line_doc(cams, A, A + rng.normal(size=3) * 2, rng, 0.5))
    n = 1500
    width = 5 * math.sqrt(0.05 * 0.95 / n)
    for docs in (points, lines):
        rate = _verdicts(docs, model).count("violated") / n
        assert abs(rate - 0.05) < width, rate


def test_mismatches_are_violated():
    rng = np.random.default_rng(12)
    model = NoiseModel(noise_px=1.0)
    cams = _rig(rng, 3)
    # mismatches of 60 px (twice the default detect_px) in a random direction, in a random view
    shift = [(int(rng.integers(3)), 60 * np.array([math.cos(a), math.sin(a)])) for a in rng.uniform(0, 7, 300)]
    points = [point_doc(cams, rng.uniform(-3, 3, 3), rng, 1.0, s) for s in shift]
    lines = []
    for s in shift:
        A = rng.uniform(-3, 3, 3)
        lines.append(line_doc(cams, A, A + rng.normal(size=3) * 2, rng, 1.0, s))
    v = _verdicts(points, model)
    assert v.count("violated") >= 0.97 * len(v)
    v = _verdicts(lines, model)
    assert v.count("violated") + v.count("undecided") >= 0.97 * len(v)
    assert v.count("holds") <= 0.01 * len(v)


def test_noise_free_tracks_hold_and_the_fit_recovers_the_point():
    rng = np.random.default_rng(13)
    cams = _rig(rng, 5)
    X = np.array([0.5, -1.0, 1.5])
    doc = point_doc(cams, X, rng, 0.0)
    track = track_of_scene(parse_scene(json.dumps(doc)))
    result = fit([track])[0]
    assert result.verdict == "holds"
    assert result.statistic < 1e-18 and result.dof == 2 * 5 - 3
    # the estimate (in the track's canonical frame) projects onto the true images in every view
    for P_fit, P in zip(track.cameras, cams, strict=True):
        y = P_fit @ np.array(result.estimate[0])
        assert np.allclose(y[:2] / y[2], _project(P, X), atol=1e-9)


def test_degenerate_geometry_is_undecided():
    rng = np.random.default_rng(14)
    model = NoiseModel(noise_px=1.0)
    # a point near the baseline of views 1 and 2 (forward motion; its images there are near the epipoles): views
    # 1 and 2 do not fix its depth, so a mismatch in view 3 along the image of that baseline cannot be seen; away
    # from the baseline the same rig decides
    rig = [K @ np.hstack([np.eye(3), [[0.0], [0.0], [z]]]) for z in (20.0, 14.0)] + [_camera(rng, np.array(
        [8.0, 0.0, -20.0]))]
    near = point_doc(rig, np.array([0.01, 0.02, 0.0]), rng, 0.0)
    far = point_doc(rig, np.array([5.0, 3.5, 0.0]), rng, 0.0)
    v_near, v_far = _verdicts([near, far], model)
    assert (v_near, v_far) == ("undecided", "holds")
    r = fit([track_of_scene(parse_scene(json.dumps(near)))], model)[0]
    assert max(r.detectable_px) > model.detect and "near-degenerate" in r.reason
    cams = _rig(rng, 3, "collinear")
    # a line in a plane through all three (collinear) centres: its planes coincide, and L is not determined; with
    # 0.3 px of noise most such tracks are undecided (the redundancy is a local measure: at exactly degenerate
    # geometry a few fits land where it looks fine), and the same line turned away from that plane holds
    inside = [line_doc(cams, np.array([0.0, 1.0, 0.0]), np.array([0.0, 3.0, 5.0]), rng, 0.3) for _ in range(20)]
    assert _verdicts(inside, model).count("undecided") >= 14
    away = [line_doc(cams, np.array([0.0, 1.0, 0.0]), np.array([2.0, 3.0, 5.0]), rng, 0.3) for _ in range(20)]
    assert _verdicts(away, model) == ["holds"] * 20
    # two views of a line: no constraint at all (0 degrees of freedom)
    two = line_doc(_rig(rng, 2), np.array([0.0, 0.0, 0.0]), np.array([1.0, 2.0, 0.5]), rng, 0.3)
    r = fit([track_of_scene(parse_scene(json.dumps(two)))], model)[0]
    assert r.verdict == "undecided" and r.dof == 0 and "no constraint" in r.reason


def test_mixed_patterns_point_through_lines():
    """M_pl (39) and M_lp (33) under the noise model: lines through a point, a line and points on it."""
    rng = np.random.default_rng(15)
    cams = _rig(rng, 4)
    X = np.array([0.3, 0.2, -0.4])
    model = NoiseModel(noise_px=0.5)

    def doc(d1_kind, rows_kinds, shift=0.0):
        views = []
        for i, P in enumerate(cams):
            kind = d1_kind if i == 0 else rows_kinds[i - 1]
            x = _project(P, X) + rng.normal(scale=0.5, size=2) + (shift if i == 2 else 0.0)
            if kind == "x":
                views.append({"points": {"p": [float(x[0]), float(x[1]), 1.0]}})
            else:  # a segment through the image of X, in a random direction
                d = rng.normal(size=2)
                d *= 40 / np.linalg.norm(d)
                e0 = x - d + rng.normal(scale=0.5, size=2)
                e1 = x + 2 * d + rng.normal(scale=0.5, size=2)
                views.append({"lines": {"L": coimage(*e0, *e1)}, "segments": {"L": [list(e0), list(e1)]}})
        refs = {"x": "point:p", "l": "line:L"}
        return {"format": "mvrank-scene/1", "cameras": [{"P": P.tolist()} for P in cams], "views": views,
                "pattern": {"D1": refs[d1_kind], "rows": [[refs[k]] for k in rows_kinds]}}

    good = [doc("x", "lll"), doc("l", "xxx"), doc("x", "xlx")]
    bad = [doc("x", "lll", 60.0), doc("l", "xxx", 60.0), doc("x", "xlx", 60.0)]
    assert _verdicts(good, model) == ["holds"] * 3
    assert _verdicts(bad, model) == ["violated"] * 3


def test_noise_model_rejects_what_it_cannot_state():
    rng = np.random.default_rng(16)
    cams = _rig(rng, 3)
    doc = line_doc(cams, np.zeros(3), np.ones(3), rng, 0.0)
    del doc["views"][1]["segments"]
    with pytest.raises(InputError, match=r"views\[1\]\.segments\.L: missing"):
        track_of_scene(parse_scene(json.dumps(doc)))
    doc = point_doc(cams, np.zeros(3), rng, 0.0)
    doc["plane"] = [0.0, 0.0, 1.0, 0.0]
    with pytest.raises(InputError, match="plane: the noise model does not cover"):
        track_of_scene(parse_scene(json.dumps(doc)))
    for bad in ({"noise_px": 0.0}, {"alpha": 1.0}, {"detect_px": -1.0}, {"power": 1.5}):
        with pytest.raises(ValueError, match=next(iter(bad))):
            NoiseModel(**bad)


def test_segments_and_pixels_are_checked_by_the_scene_reader():
    rng = np.random.default_rng(17)
    doc = line_doc(_rig(rng, 3), np.zeros(3), np.ones(3), rng, 0.0)
    wrong = json.loads(json.dumps(doc))
    wrong["views"][0]["segments"] = {"M": wrong["views"][0]["segments"]["L"]}
    with pytest.raises(InputError, match=r"views\[0\]\.segments\.M: the view has no line 'M'"):
        parse_scene(json.dumps(wrong))
    wrong = json.loads(json.dumps(doc))
    wrong["views"][2]["segments"]["L"][1][0] += 5.0
    with pytest.raises(InputError, match=r"views\[2\]\.segments\.L: the endpoints do not lie on the coimage"):
        parse_scene(json.dumps(wrong))
    wrong = json.loads(json.dumps(doc))
    wrong["views"][2]["segments"]["L"][1] = wrong["views"][2]["segments"]["L"][0]
    with pytest.raises(InputError, match="the two endpoints coincide"):
        parse_scene(json.dumps(wrong))
    wrong = json.loads(json.dumps(doc))
    wrong["views"][1]["pixels"] = [[1.0, 2.0, 0.0], [2.0, 4.0, 0.0], [0.0, 0.0, 1.0]]
    with pytest.raises(InputError, match=r"views\[1\]\.pixels: singular matrix"):
        parse_scene(json.dumps(wrong))
    wrong = json.loads(json.dumps(doc))
    wrong["views"][1]["segments"]["L"] = [[1.0, 2.0]]
    with pytest.raises(InputError, match=r"views\[1\]\.segments\.L: expected two endpoints"):
        parse_scene(json.dumps(wrong))


# --- mvrank check --noise-px --------------------------------------------------------------------------------


def test_check_noise_px_reports_the_evidence(tmp_path, capsys):
    rng = np.random.default_rng(18)
    cams = _rig(rng, 4)
    good = tmp_path / "good.json"
    good.write_text(json.dumps(point_doc(cams, np.array([1.0, 0.5, 0.0]), rng, 0.5)))
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(point_doc(cams, np.array([1.0, 0.5, 0.0]), rng, 0.5, (2, np.array([25.0, -10.0])))))
    assert main(["check", "--noise-px", "1", "--json", str(good)]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["verdict"] == "holds" and report["rank"] == 1 and report["exact"] is False
    ev = report["evidence"]
    assert ev["method"] == "noise-model" and ev["dof"] == 5 and ev["noise_px"] == 1.0 and ev["alpha"] == 0.001
    assert ev["statistic"] <= ev["threshold"] and len(ev["detectable_px"]) == 4
    assert main(["check", "--noise-px", "1", "--json", str(bad)]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["verdict"] == "violated" and report["rank"] == 2 and report["evidence"]["log10_p"] < -10
    # without --noise-px the float tolerance model calls both violated: it knows nothing of pixels
    assert main(["check", "--json", str(good)]) == 0
    assert json.loads(capsys.readouterr().out)["verdict"] == "violated"


def test_check_noise_px_usage_errors(tmp_path, capsys):
    scene = tmp_path / "s.json"
    rng = np.random.default_rng(19)
    scene.write_text(json.dumps(point_doc(_rig(rng, 3), np.zeros(3), rng, 0.5)))
    assert main(["check", "--alpha", "0.01", str(scene)]) == 2
    assert "--alpha and --detect-px go with --noise-px" in capsys.readouterr().err
    assert main(["check", "--noise-px", "-1", str(scene)]) == 2
    assert "--noise-px: expected a positive number of pixels" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["check", "--noise-px", "1", "--dps", "30", str(scene)])
    capsys.readouterr()


def test_check_noise_px_on_exact_scenes_decides_exactly(capsys):
    assert main(["check", "--noise-px", "1", "--json", "examples/points-4view-moved-1e-30.json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["exact"] is True and report["rank"] == 2
    assert "--noise-px ignored" in report["notes"][0]


def test_check_noise_px_names_a_missing_segment(tmp_path, capsys):
    rng = np.random.default_rng(20)
    doc = line_doc(_rig(rng, 3), np.zeros(3), np.ones(3), rng, 0.0)
    del doc["views"][2]["segments"]
    path = tmp_path / "l.json"
    path.write_text(json.dumps(doc))
    assert main(["check", "--noise-px", "1", str(path)]) == 2
    assert "views[2].segments.L: missing" in capsys.readouterr().err


# --- the real data: rates, invariance, the commands ---------------------------------------------------------


@pytest.fixture(scope="module")
def all_rows():
    return {p.name: check_set(p, NoiseModel(), 0, 3, True) for p in SETS}


@needs_data
def test_the_issue_rates_on_all_seven_sets(all_rows):
    assert len(all_rows) == 7
    for name, rows in all_rows.items():
        for s in summarise(rows):
            tw = s["twins"]
            where = f"{name} {s['kind']}"
            assert s["violated_rate"] <= 0.02, where  # the noise model is honest
            assert tw["caught_rate"] >= (0.98 if s["kind"] == "points" else 0.95), where
            assert tw["decided_violated_rate"] >= 0.97, where
            assert tw["auc_decided"] >= 0.99, where
            if s["kind"] == "points":
                assert tw["auc"] >= 0.99, where
            else:  # measured 0.9725-1.0: twins that the rank condition cannot see (a line through a centre)
                assert tw["auc"] >= 0.97, where


def _rq(A: np.ndarray) -> np.ndarray:
    """K of A = K R (K upper triangular with a positive diagonal)."""
    _, r = np.linalg.qr(np.flipud(A).T)
    Kf = np.flipud(np.fliplr(r.T))
    return Kf @ np.diag(np.sign(np.diag(Kf)))


def _to_normalised(doc: dict) -> dict:
    """The same scene in calibrated coordinates K⁻¹x (K of each camera), with ``pixels`` = K."""
    out = json.loads(json.dumps(doc))
    for cam, view in zip(out["cameras"], out["views"], strict=True):
        P = np.array(cam["P"])
        A = _rq(P[:, :3])
        Ai = np.linalg.inv(A)
        cam["P"] = (Ai @ P).tolist()
        view["pixels"] = A.tolist()
        for name, x in view.get("points", {}).items():
            view["points"][name] = (Ai @ np.array(x)).tolist()
        for name, ends in view.get("segments", {}).items():
            e = [Ai @ np.array([*end, 1.0]) for end in ends]
            e = [v[:2] / v[2] for v in e]
            view["segments"][name] = [v.tolist() for v in e]
            view["lines"][name] = coimage(*e[0], *e[1])
    out.pop("ground_truth", None)
    return out


def _to_frame(doc: dict, G: np.ndarray) -> dict:
    out = json.loads(json.dumps(doc))
    for cam in out["cameras"]:
        cam["P"] = (np.array(cam["P"]) @ G).tolist()
    out.pop("ground_truth", None)
    return out


@needs_data
def test_verdicts_are_invariant_to_image_coordinates_and_world_frame(all_rows):
    """Every track and twin of the seven sets: the same verdict in pixels, in calibrated coordinates and after a
    random projective change of world frame — for every true track but one (Wadham line 205). Twins can have several
    local minima, and the fit (local, from M's kernel) may end in another one: up to 3% of a set's twins differ
    (`tests/test_measured.py`), and only between undecided and violated."""
    from mvrank.numeric.twins import mismatched_twins

    rng = np.random.default_rng(21)
    for p in SETS:
        ds = load_vgg(p)
        G = np.eye(4) + 0.3 * rng.normal(size=(4, 4))
        docs = []
        for tracks, make in ((ds.point_tracks, point_scene), (ds.line_tracks, line_scene)):
            keep = [int(t) for t in np.flatnonzero(seen_counts(tracks) >= 3)]
            twins, _, donor = mismatched_twins(tracks, 0, 3)
            docs += [make(ds, t) for t in keep] + [make(ds, t, twins, donor=int(donor[t])) for t in keep]
        rows = [r for r in all_rows[p.name] if r.kind == "points"] + [r for r in all_rows[p.name] if r.kind == "lines"]
        for transform in (_to_normalised, lambda d, G=G: _to_frame(d, G)):
            got = _verdicts([transform(d) for d in docs], NoiseModel())
            differ = [(r, v) for r, v in zip(rows, got, strict=True) if r.result.verdict != v]
            # measured: one true track differs (Wadham line 205, holds in pixels: its fit ends elsewhere)
            assert sum(not r.twin for r, _ in differ) <= 2, p.name
            assert len(differ) <= 0.05 * sum(r.twin for r in rows), (p.name, [(r.scene, r.result.verdict, v)
                                                                            for r, v in differ])
            assert all({r.result.verdict, v} == {"undecided", "violated"} for r, v in differ if r.twin), p.name


@needs_data
def test_negative_determinant_cameras_are_normalised(all_rows):
    ds = load_vgg(next(p for p in SETS if p.name == "vgg-corridor"))
    assert all(np.linalg.det(P[:, :3]) < 0 for P in ds.cameras)
    verdicts = [r.result.verdict for r in all_rows["vgg-corridor"] if not r.twin]
    assert verdicts.count("holds") >= 0.95 * len(verdicts)


def test_auc_counts_ties_as_half():
    assert auc([0.0, 1.0], [2.0, 3.0]) == 1.0
    assert auc([1.0], [1.0]) == 0.5
    assert auc([0.0, 2.0], [1.0]) == 0.5
    assert auc([], [1.0]) is None


@needs_data
def test_tracks_command_writes_table_json_and_plot(tmp_path, capsys):
    folder = next(p for p in SETS if p.name == "vgg-merton-college-3")
    out, png = tmp_path / "t.jsonl", tmp_path / "roc.png"
    assert main(["tracks", str(folder), "--json", str(out), "--plot", str(png), "--seed", "3"]) == 0
    table = capsys.readouterr().out
    assert "vgg-merton-college-3" in table and "AUC" in table
    rows = [json.loads(line) for line in out.read_text().splitlines()]
    assert len(rows) == 2 * (137 + 177)
    assert {r["verdict"] for r in rows} <= {"holds", "violated", "undecided"}
    assert all(r["evidence"]["method"] == "noise-model" for r in rows)
    assert png.stat().st_size > 10_000
    first = out.read_bytes()
    assert main(["tracks", str(folder), "--json", str(out), "--seed", "3"]) == 0
    assert out.read_bytes() == first  # the same seed, the same bytes
    capsys.readouterr()


@needs_data
def test_import_then_check_noise_px_agrees_with_tracks(tmp_path, capsys, all_rows):
    folder = next(p for p in SETS if p.name == "vgg-university-library")
    jsonl = tmp_path / "lib.jsonl"
    assert main(["import", "vgg", str(folder), "--out", str(jsonl), "--min-views", "3"]) == 0
    assert main(["check", "--noise-px", "1", "--json", str(jsonl)]) == 0
    reports = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    want = [r.result.verdict for r in all_rows["vgg-university-library"] if not r.twin]
    assert [r["verdict"] for r in reports] == want
    # and `mvrank tracks` reads the same JSON Lines file (no twins for scene files)
    assert main(["tracks", str(jsonl)]) == 0
    capsys.readouterr()


def test_tracks_command_bad_input(tmp_path, capsys):
    assert main(["tracks", str(tmp_path / "missing")]) == 2
    assert "no such file or folder" in capsys.readouterr().err
    assert main(["tracks", str(tmp_path)]) == 2
    assert "neither VGG data" in capsys.readouterr().err
    assert main(["tracks", str(tmp_path), "--min-views", "1"]) == 2
    capsys.readouterr()


def test_commands_start_without_numpy():
    code = ("import sys; from mvrank import cli; cli.parser(); "
            "print('numpy' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"
