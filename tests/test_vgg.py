"""The Oxford VGG loader (`mvrank.vgg`), the mismatched twins (`mvrank.numeric.twins`) and ``mvrank import``.

The data tests read the seven sets under `default_data_root()` ($MVRANK_DATA, /work/shared/data or
../shared/data) and are skipped when there is none; the error tests and the import command use a small synthetic
set written to tmp_path, so they always run.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from mvrank import import_command
from mvrank.errors import InputError
from mvrank.numeric.twins import mismatched_twins
from mvrank.scene import parse_scene
from mvrank.vgg import (
    default_data_root,
    find_sets,
    line_scene,
    load_vgg,
    point_scene,
    scenes,
    seen_counts,
)

ROOT = default_data_root()
SETS = find_sets(ROOT) if ROOT is not None else []
needs_data = pytest.mark.skipif(not SETS, reason="no VGG data: set $MVRANK_DATA to the folder holding vgg-*")

# per set: (point rows, point tracks seen in >= 2 views, in >= 3), the same for lines
COUNTS = {
    "vgg-corridor": ((737, 737, 737), (69, 69, 69)),
    "vgg-merton-college-1": ((717, 717, 241), (295, 295, 295)),
    "vgg-merton-college-2": ((475, 475, 167), (302, 302, 302)),
    "vgg-merton-college-3": ((575, 566, 137), (177, 177, 177)),
    "vgg-model-house": ((672, 672, 672), (30, 30, 30)),
    "vgg-university-library": ((667, 667, 82), (253, 253, 253)),
    "vgg-wadham-college": ((1331, 1331, 279), (380, 380, 380)),
}


@pytest.fixture(scope="module")
def datasets():
    return {p.name: load_vgg(p) for p in SETS}


# ------------------------------------------------------------------------------------------ the real data


@needs_data
def test_counts_per_set_and_total(datasets):
    assert sorted(datasets) == sorted(COUNTS)
    for name, ds in datasets.items():
        pc, lc = seen_counts(ds.point_tracks), seen_counts(ds.line_tracks)
        got = ((len(pc), int((pc >= 2).sum()), int((pc >= 3).sum())),
               (len(lc), int((lc >= 2).sum()), int((lc >= 3).sum())))
        assert got == COUNTS[name], name
        assert ds.points3d is not None and ds.points3d.shape == (len(pc), 3)
        assert ds.lines3d is not None and ds.lines3d.shape == (len(lc), 2, 3)
        assert all(P.shape == (3, 4) and P.dtype == np.float64 for P in ds.cameras)
        assert all(c.shape[1:] == (2,) for c in ds.corners) and all(s.shape[1:] == (2, 2) for s in ds.segments)
        assert len(ds.cameras) == ds.views == ds.point_tracks.shape[1] == ds.line_tracks.shape[1]
    # the numbers: tracks seen in at least 3 views over the seven sets
    assert sum(sum(1 for _ in scenes(ds, "points", 3)) for ds in datasets.values()) == 2315
    assert sum(sum(1 for _ in scenes(ds, "lines", 3)) for ds in datasets.values()) == 1506


@needs_data
def test_prefixes_and_view_order(datasets):
    assert datasets["vgg-corridor"].prefix == "bt." and datasets["vgg-corridor"].view_numbers == list(range(11))
    assert datasets["vgg-model-house"].prefix == "house." and datasets["vgg-model-house"].views == 10
    assert datasets["vgg-wadham-college"].prefix == "" and datasets["vgg-wadham-college"].view_numbers == [1, 2, 3,
                                                                                                          4, 5]


@needs_data
def test_point_scenes_parse(datasets):
    for ds in datasets.values():
        for doc in scenes(ds, "points", min_views=2):
            scene = parse_scene(json.dumps(doc))
            assert not scene.exact and scene.m == len(doc["views"]) >= 2


@needs_data
def test_line_scenes_parse(datasets):
    for ds in datasets.values():
        for doc in scenes(ds, "lines", min_views=2):
            scene = parse_scene(json.dumps(doc))
            assert scene.m == len(doc["views"])


@needs_data
def test_point_scene_layout(datasets):
    ds = datasets["vgg-corridor"]
    t = int(np.flatnonzero(seen_counts(ds.point_tracks) == 3)[0])
    seen = np.flatnonzero(ds.point_tracks[t] >= 0)
    doc = point_scene(ds, t)
    assert doc["format"] == "mvrank-scene/1" and doc["name"] == f"vgg-corridor/point/{t}"
    assert f"row {t + 1} of bt.nview-corners" in doc["description"]
    assert f"views {' '.join(map(str, seen))} (0-based)" in doc["description"]
    assert [c["P"] for c in doc["cameras"]] == [ds.cameras[v].tolist() for v in seen]
    for view, v in zip(doc["views"], seen, strict=True):
        x, y = ds.corners[v][ds.point_tracks[t, v]]
        assert view == {"points": {"p": [x, y, 1.0]}}
    assert doc["pattern"] == {"D1": "point:p", "rows": [["point:p"]] * (len(seen) - 1)}
    assert doc["ground_truth"] == {"points": {"p": ds.points3d[t].tolist()}}
    text = json.dumps(doc)
    assert json.loads(text) == doc
    floats = [doc["cameras"], doc["views"], doc["ground_truth"]]
    while floats:  # every number is a JSON float
        v = floats.pop()
        if isinstance(v, dict):
            floats.extend(v.values())
        elif isinstance(v, list):
            floats.extend(v)
        else:
            assert isinstance(v, float)


@needs_data
def test_origin_ground_truth_is_a_point(datasets):
    # University Library's p3d row 508 is exactly (0, 0, 0) (and reprojects onto its corners): the origin, which the
    # scene reader must take for a point (only a homogeneous [0, 0, 0, 0] is the zero vector)
    ds = datasets["vgg-university-library"]
    assert not ds.points3d[507].any()
    doc = point_scene(ds, 507)
    assert doc["ground_truth"]["points"]["p"] == [0.0, 0.0, 0.0]
    scene = parse_scene(json.dumps(doc))
    X = scene.frame.point([0.0, 0.0, 0.0, 1.0])
    assert scene.ground_truth_points["p"] == X
    doc["ground_truth"]["points"]["p"] = [0.0, 0.0, 0.0, 0.0]
    with pytest.raises(InputError, match=r"ground_truth\.points\.p: zero vector"):
        parse_scene(json.dumps(doc))


@needs_data
def test_coimage_is_orthogonal_to_both_endpoints(datasets):
    n = 0
    for ds in datasets.values():
        for doc in scenes(ds, "lines", min_views=2):
            for view in doc["views"]:
                l = np.array(view["lines"]["L"])
                for e in view["segments"]["L"]:
                    e = np.array([*e, 1.0])
                    assert abs(l @ e) <= 1e-12 * np.linalg.norm(l) * np.linalg.norm(e)
                    n += 1
            assert doc["pattern"]["D1"] == "line:L"
    assert n > 0


@needs_data
def test_line_scene_layout(datasets):
    ds = datasets["vgg-model-house"]
    doc = line_scene(ds, 0)
    seen = np.flatnonzero(ds.line_tracks[0] >= 0)
    assert len(doc["views"]) == len(seen)
    for view, v in zip(doc["views"], seen, strict=True):
        assert view["segments"]["L"] == ds.segments[v][ds.line_tracks[0, v]].tolist()
    assert doc["ground_truth"] == {"lines": {"L": ds.lines3d[0].tolist()}}


@needs_data
def test_negative_determinant_cameras_load(datasets):
    negative = [(name, v) for name, ds in datasets.items() for v, P in enumerate(ds.cameras)
                if np.linalg.det(P[:, :3]) < 0]
    assert negative  # every Corridor and Model House camera has det < 0
    assert {name for name, _ in negative} == {"vgg-corridor", "vgg-model-house"}
    ds = datasets["vgg-corridor"]
    parse_scene(json.dumps(point_scene(ds, 0)))


@needs_data
def test_reprojection_of_p3d(datasets):
    """Row alignment: P·X of p3d lands on the matched corners. Measured medians over every (track, view):
    Corridor 0.28 px, Merton I 0.13, II 0.15, III 0.14, Model House 0.26, Library 0.14, Wadham 0.14."""
    for name, ds in datasets.items():
        errors = []
        for v in range(ds.views):
            rows = np.flatnonzero(ds.point_tracks[:, v] >= 0)
            X = np.c_[ds.points3d[rows], np.ones(len(rows))]
            x = X @ ds.cameras[v].T
            errors.append(np.linalg.norm(x[:, :2] / x[:, 2:] - ds.corners[v][ds.point_tracks[rows, v]], axis=1))
        e = np.concatenate(errors)
        assert np.median(e) < 2.0, (name, np.median(e))
        assert (e < 2.0).mean() > 0.95, name


# --------------------------------------------------------------------------------------------------- twins


def _random_tracks(seed: int = 1, T: int = 60, V: int = 5) -> np.ndarray:
    rng = np.random.default_rng(seed)
    tracks = np.stack([rng.permutation(T) for _ in range(V)], axis=1)
    tracks[rng.random((T, V)) < 0.35] = -1
    return tracks


def _check_twins(tracks: np.ndarray, twins, replaced, donor, min_views: int) -> int:
    made = 0
    for t in range(len(tracks)):
        diff = np.flatnonzero(twins[t] != tracks[t])
        if (tracks[t] >= 0).sum() < min_views:
            assert replaced[t] == donor[t] == -1 and len(diff) == 0
            continue
        if donor[t] < 0:
            assert replaced[t] == -1 and len(diff) == 0
            continue
        v, u = replaced[t], donor[t]
        assert list(diff) == [v]  # exactly one view differs
        assert u != t and tracks[u, v] >= 0 and twins[t, v] == tracks[u, v] != tracks[t, v]
        made += 1
    return made


def test_twins_protocol_on_synthetic_tracks():
    tracks = _random_tracks()
    before = tracks.copy()
    twins, replaced, donor = mismatched_twins(tracks, seed=7)
    assert np.array_equal(tracks, before)  # the input is not modified
    assert twins.shape == tracks.shape and replaced.shape == donor.shape == (len(tracks),)
    assert _check_twins(tracks, twins, replaced, donor, 3) > 0
    again = mismatched_twins(tracks, seed=7)
    assert all(np.array_equal(a, b) for a, b in zip((twins, replaced, donor), again, strict=True))
    other = mismatched_twins(tracks, seed=8)
    assert not np.array_equal(twins, other[0])
    two = mismatched_twins(tracks, seed=7, min_views=4)
    _check_twins(tracks, *two, min_views=4)


def test_twins_need_a_different_feature():
    # the only other track in view 0 has the same index there (a duplicate): no twin from view 0
    tracks = np.array([[5, -1, 1], [5, -1, -1], [-1, 2, 3]])
    twins, replaced, donor = mismatched_twins(tracks, seed=0, min_views=2)
    assert replaced[1] == donor[1] == -1  # track 1 is seen in one view
    if replaced[0] == 0:
        assert donor[0] == -1 and np.array_equal(twins[0], tracks[0])
    else:
        assert replaced[0] == 2 and donor[0] == 2 and twins[0, 2] == 3


@needs_data
def test_twins_on_the_data(datasets):
    for ds in datasets.values():
        for tracks in (ds.point_tracks, ds.line_tracks):
            twins, replaced, donor = mismatched_twins(tracks, seed=0)
            made = _check_twins(tracks, twins, replaced, donor, 3)
            assert made == int((seen_counts(tracks) >= 3).sum())  # every set has a donor for every track
    ds = datasets["vgg-corridor"]
    twins, replaced, donor = mismatched_twins(ds.point_tracks, seed=0)
    docs = list(scenes(ds, "points", 3, twins, donor))
    assert len(docs) == 737
    doc = docs[17]
    assert doc["name"] == "vgg-corridor/point/17/twin" and "ground_truth" not in doc
    v, u = int(replaced[17]), int(donor[17])
    assert (f"view {v}'s corner {ds.point_tracks[17, v]} replaced by corner {ds.point_tracks[u, v]} "
            f"(that of track {u})") in doc["description"]
    parse_scene(json.dumps(doc))
    lt, _, ld = mismatched_twins(ds.line_tracks, seed=0)
    parse_scene(json.dumps(line_scene(ds, 0, lt, donor=int(ld[0]))))


# ------------------------------------------------------------------------------ errors, on a synthetic set


def _write_set(folder: Path, prefix: str = "", views: int = 3, points: int = 8, lines: int = 4) -> Path:
    """A small consistent set in VGG layout: cameras looking at random points and segments."""
    rng = np.random.default_rng(3)
    folder.mkdir(parents=True, exist_ok=True)
    X = rng.uniform(-1, 1, (points, 3)) + [0, 0, 6]
    L = rng.uniform(-1, 1, (lines, 2, 3)) + [0, 0, 6]
    K = np.array([[500.0, 0, 320], [0, 500, 240], [0, 0, 1]])
    for v in range(views):
        a = 0.1 * v
        R = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])
        P = K @ np.c_[R, [-0.5 * v, 0, 0]]
        name = f"{prefix}{v + 1:03d}"
        (folder / f"{name}.P").write_text("".join(" ".join(f"{e:.17g}" for e in row) + "\n" for row in P))
        x = np.c_[X, np.ones(points)] @ P.T
        (folder / f"{name}.corners").write_text("".join(f"{a:.6f} {b:.6f}\n" for a, b in x[:, :2] / x[:, 2:]))
        ends = np.c_[L.reshape(-1, 3), np.ones(2 * lines)] @ P.T
        ends = (ends[:, :2] / ends[:, 2:]).reshape(lines, 4)
        (folder / f"{name}.lines").write_text("".join(" ".join(f"{e:.6f}" for e in row) + "\n" for row in ends))
    rows = [" ".join("*" if (t + v) % 4 == 3 else str(t) for v in range(views)) for t in range(points)]
    (folder / f"{prefix}nview-corners").write_text("\n".join(rows) + "\n")
    (folder / f"{prefix}nview-lines").write_text("".join(" ".join([str(t)] * views) + "\n" for t in range(lines)))
    (folder / f"{prefix}p3d").write_text("".join(" ".join(map(str, p)) + "\n" for p in X))
    (folder / f"{prefix}l3d").write_text("".join(" ".join(map(str, s.ravel())) + "\n" for s in L))
    return folder


def _edit(path: Path, line: int, text: str) -> None:
    lines = path.read_text().splitlines()
    lines[line - 1] = text
    path.write_text("\n".join(lines) + "\n")


def _error(folder: Path) -> InputError:
    with pytest.raises(InputError) as info:
        load_vgg(folder)
    return info.value


def test_synthetic_set_loads(tmp_path):
    ds = load_vgg(_write_set(tmp_path / "vgg-tiny", prefix="t."))
    assert ds.name == "vgg-tiny" and ds.prefix == "t." and ds.views == 3
    assert ds.point_tracks.shape == (8, 3) and ds.line_tracks.shape == (4, 3) and ds.lines3d.shape == (4, 2, 3)
    assert ds.point_tracks.dtype == np.int64 and (ds.point_tracks == -1).sum() == 6
    for doc in [*scenes(ds, "points", 2), *scenes(ds, "lines", 2)]:
        parse_scene(json.dumps(doc))


def test_extra_line_columns_and_optional_files(tmp_path):
    folder = _write_set(tmp_path / "s")
    lines = folder / "002.lines"
    lines.write_text("".join(row + " 24.7 1.36\n" for row in lines.read_text().splitlines()))
    for name in ("p3d", "l3d", "nview-lines", "001.lines", "002.lines", "003.lines"):
        if name != "002.lines":
            (folder / name).unlink()
        ds = load_vgg(folder)
        assert ds.points3d is None and ds.segments[1].shape == (4, 2, 2)
    assert ds.lines3d is None and ds.line_tracks.shape == (0, 3) and ds.segments[0].shape == (0, 2, 2)
    assert "ground_truth" not in point_scene(ds, 0)


@pytest.mark.parametrize(("file", "line", "text", "field", "message"), [
    ("003.corners", 5, "12.5", "003.corners:5", "expected 2 numbers (x y), got 1"),
    ("003.corners", 2, "12.5 abc", "003.corners:2", "expected a number, got 'abc'"),
    ("002.corners", 3, "nan 4", "002.corners:3", "expected a finite number, got 'nan'"),
    ("002.corners", 3, "1 -inf", "002.corners:3", "expected a finite number, got '-inf'"),
    ("001.corners", 1, "1_000 4", "001.corners:1", "expected a number, got '1_000'"),
    ("nview-corners", 5, "4 900 4", "nview-corners:5", "view 1 index 900 is beyond the 8 corners of 002.corners"),
    ("nview-corners", 2, "1 1", "nview-corners:2", "expected 3 entries (one per view: an index or *), got 2"),
    ("nview-corners", 2, "1 -1 1", "nview-corners:2", "view 1 entry '-1' is neither a 0-based index nor *"),
    ("nview-lines", 4, "3 3 9", "nview-lines:4", "view 2 index 9 is beyond the 4 segments of 003.lines"),
    ("001.lines", 2, "1 2 3", "001.lines:2", "expected 4 or more numbers (x0 y0 x1 y1), got 3"),
    ("001.lines", 2, "1 2 3 4 5", "001.lines:2", "expected 4 columns like line 1, got 5"),
    ("p3d", 3, "1 2", "p3d:3", "expected 3 numbers (X Y Z), got 2"),
    ("l3d", 1, "1 2 3 4 5 x", "l3d:1", "expected a number, got 'x'"),
    ("002.P", 2, "1 2 3", "002.P:2", "a camera is 3×4: expected 4 numbers in row 2, got 3"),
    ("002.P", 3, "1e400 0 0 1", "002.P:3", "expected a finite number, got '1e400'"),
])
def test_errors_name_file_and_line(tmp_path, file, line, text, field, message):
    folder = _write_set(tmp_path / "s")
    _edit(folder / file, line, text)
    err = _error(folder)
    assert (err.field, err.message) == (field, message)
    assert str(err) == f"{field}: {message}"


def test_three_by_three_camera(tmp_path):
    folder = _write_set(tmp_path / "s")
    (folder / "002.P").write_text("1 0 0\n0 1 0\n0 0 1\n")
    err = _error(folder)
    assert (err.field, err.message) == ("002.P:1", "a camera is 3×4: expected 4 numbers in row 1, got 3")
    (folder / "002.P").write_text("1 0 0 0\n0 1 0 0\n")
    assert _error(folder).message == "a camera is 3×4: expected 3 rows of 4 numbers, got 2 rows"


def test_rank_deficient_camera(tmp_path):
    folder = _write_set(tmp_path / "s")
    (folder / "003.P").write_text("1 0 0 0\n0 1 0 0\n1 1 0 0\n")
    err = _error(folder)
    assert err.field == "003.P" and err.message.startswith("the camera has rank < 3")


def test_missing_files(tmp_path):
    folder = _write_set(tmp_path / "s")
    (folder / "002.P").unlink()
    assert str(_error(folder)) == "002.P: missing file (002.corners exists)"
    folder = _write_set(tmp_path / "t", prefix="bt.")
    (folder / "bt.003.corners").unlink()
    assert str(_error(folder)) == "bt.003.corners: missing file (bt.003.P exists)"
    folder = _write_set(tmp_path / "u")
    (folder / "nview-corners").unlink()
    assert str(_error(folder)) == "nview-corners: missing file (the corner matches)"
    assert str(_error(tmp_path / "nothing")) == f"{tmp_path / 'nothing'}: no such folder"
    (tmp_path / "empty").mkdir()
    assert _error(tmp_path / "empty").message.startswith("no VGG files here")


def test_missing_lines_file_referenced_by_matches(tmp_path):
    folder = _write_set(tmp_path / "s")
    (folder / "002.lines").unlink()
    assert str(_error(folder)) == ("nview-lines:1: view 1 index 0 is beyond the 0 segments of 002.lines (absent)")


def test_reconstruction_rows_must_match(tmp_path):
    folder = _write_set(tmp_path / "s")
    with (folder / "p3d").open("a") as fh:
        fh.write("1 2 3\n")
    assert str(_error(folder)) == "p3d: 9 rows, but there are 8 rows of nview-corners; the rows must correspond"
    folder = _write_set(tmp_path / "t")
    (folder / "nview-lines").unlink()
    assert str(_error(folder)) == "l3d: 4 rows, but there are no nview-lines; the rows must correspond"


def test_mixed_prefixes(tmp_path):
    folder = _write_set(tmp_path / "s")
    (folder / "x.004.P").write_text((folder / "001.P").read_text())
    assert _error(folder).message == "files of several prefixes: '', 'x.'"


def test_default_data_root(monkeypatch, tmp_path):
    monkeypatch.setenv("MVRANK_DATA", str(tmp_path))
    assert default_data_root() == tmp_path
    _write_set(tmp_path / "vgg-b")
    _write_set(tmp_path / "vgg-a")
    (tmp_path / "other").mkdir()
    assert find_sets(tmp_path) == [tmp_path / "vgg-a", tmp_path / "vgg-b"]
    assert find_sets(tmp_path / "missing") == []


# ------------------------------------------------------------------------------------------ mvrank import


def _run_import(*argv: str) -> int:
    parser = argparse.ArgumentParser(prog="mvrank")
    import_command.add_parser(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(["import", *argv])
    return args.run(args)


def test_import_writes_json_lines_atomically(tmp_path, capsys):
    folder = _write_set(tmp_path / "vgg-tiny")
    out = tmp_path / "out" / "tiny.jsonl"
    out.parent.mkdir()
    assert _run_import("vgg", str(folder), "--out", str(out)) == 0
    ds = load_vgg(folder)
    n_points, n_lines = int((seen_counts(ds.point_tracks) >= 2).sum()), len(ds.line_tracks)
    assert capsys.readouterr().err == f"wrote {out}: {n_points} point scenes, {n_lines} line scenes\n"
    lines = out.read_text().splitlines()
    assert len(lines) == n_points + n_lines
    assert [json.loads(line)["name"] for line in lines[:2]] == ["vgg-tiny/point/0", "vgg-tiny/point/1"]
    for line in lines:
        parse_scene(line, field="line")
    assert sorted(p.name for p in out.parent.iterdir()) == ["tiny.jsonl"]  # no temporary file left
    mask = os.umask(0)
    os.umask(mask)
    assert out.stat().st_mode & 0o777 == 0o666 & ~mask  # the usual permissions, not a temporary file's 0600

    assert _run_import("vgg", str(folder), "--out", str(out), "--kind", "lines", "--min-views", "3") == 0
    assert len(out.read_text().splitlines()) == n_lines
    assert capsys.readouterr().err == f"wrote {out}: 0 point scenes, {n_lines} line scenes\n"


def test_import_to_standard_output(tmp_path, capsys):
    folder = _write_set(tmp_path / "vgg-tiny")
    assert _run_import("vgg", str(folder), "--kind", "points", "--min-views", "3") == 0
    captured = capsys.readouterr()
    ds = load_vgg(folder)
    assert len(captured.out.splitlines()) == int((seen_counts(ds.point_tracks) >= 3).sum())
    assert captured.err == ""


def test_import_bad_input_writes_nothing(tmp_path, capsys):
    folder = _write_set(tmp_path / "vgg-tiny")
    _edit(folder / "003.corners", 5, "12.5")
    out = tmp_path / "tiny.jsonl"
    out.write_text("old\n")
    assert _run_import("vgg", str(folder), "--out", str(out)) == 2
    assert capsys.readouterr().err == "mvrank import: 003.corners:5: expected 2 numbers (x y), got 1\n"
    assert out.read_text() == "old\n" and sorted(p.name for p in tmp_path.iterdir()) == ["tiny.jsonl", "vgg-tiny"]
    assert _run_import("vgg", str(folder)) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.startswith("mvrank import: 003.corners:5: ")
    assert _run_import("vgg", str(folder), "--min-views", "1") == 2
    assert capsys.readouterr().err.startswith("mvrank import: --min-views: 1 is below 2")


@needs_data
def test_import_line_count_equals_track_count(tmp_path, capsys):
    out = tmp_path / "house.jsonl"
    assert _run_import("vgg", str(ROOT / "vgg-model-house"), "--out", str(out), "--min-views", "3") == 0
    assert len(out.read_text().splitlines()) == 672 + 30
    assert capsys.readouterr().err == f"wrote {out}: 672 point scenes, 30 line scenes\n"


def test_import_command_does_not_load_numpy():
    code = "import sys, mvrank.import_command; assert 'numpy' not in sys.modules, 'numpy imported'"
    subprocess.run([sys.executable, "-c", code], check=True)
