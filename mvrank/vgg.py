"""The Oxford VGG multi-view data sets (Merton College I–III, University Library, Wadham College, Model House,
Corridor) read as data, and their tracks written as ``mvrank-scene/1`` documents.

A set is one flat folder (``vgg-corridor``, …) of files ``[prefix]###.P`` (a 3×4 camera), ``[prefix]###.corners``
(``x y`` per line), ``[prefix]###.lines`` (segment endpoints ``x0 y0 x1 y1``, sometimes followed by extra columns,
which are ignored), ``[prefix]nview-corners`` / ``[prefix]nview-lines`` (one row per 3-D feature, one 0-based index
per view, ``*`` = not seen) and ``[prefix]p3d`` / ``[prefix]l3d`` (the reconstructed 3-D points and segment
endpoints, row-aligned with the match files). The prefix is ``bt.`` (Corridor), ``house.`` (Model House) or empty;
the view order is the order of the view numbers. Image coordinates are pixels ((0, 0) the top-left pixel, x right,
y down), as in the files; cameras are taken as they are (some have det < 0 in their first 3×3 block).

Numbers are read token by token with `float` (never evaluated); every problem raises
`mvrank.errors.InputError` whose field names the file and line, e.g. ``bt.003.corners:17``.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from mvrank.errors import InputError
from mvrank.features import line_through

FORMAT = "mvrank-scene/1"
_NUMBERED = re.compile(r"^(.*?)(\d+)\.(P|corners|lines)$")
_INDEX = re.compile(r"^\d+$")
_MATCH_FILES = ("nview-corners", "nview-lines", "p3d", "l3d")


@dataclass(frozen=True)
class DataSet:
    """One VGG set as in its files.

    `cameras[v]` is view v's 3×4 matrix, `corners[v]` its (n_v, 2) corners, `segments[v]` its (s_v, 2, 2) segment
    endpoints; `point_tracks` (T, V) and `line_tracks` (L, V) hold per 3-D feature the 0-based index of its image in
    each view, -1 where it is not seen; `points3d` (T, 3) and `lines3d` (L, 2, 3) are the reconstruction (None
    when the file is absent). `view_numbers` are the numbers of the file names (``bt.003.P`` → 3), in view order.
    """

    name: str
    path: Path
    prefix: str
    view_numbers: list[int]
    cameras: list[np.ndarray]
    corners: list[np.ndarray]
    segments: list[np.ndarray]
    point_tracks: np.ndarray
    line_tracks: np.ndarray
    points3d: np.ndarray | None
    lines3d: np.ndarray | None

    @property
    def views(self) -> int:
        """The number of views V."""
        return len(self.cameras)

    def file(self, kind: str, view: int | None = None) -> str:
        """The file name of `kind` (``"P"``, ``"corners"``, ``"lines"``, ``"nview-corners"``, …), of view `view`
        (0-based position in view order) for the per-view kinds."""
        if view is None:
            return f"{self.prefix}{kind}"
        return f"{self.prefix}{self.view_numbers[view]:03d}.{kind}"


# ---------------------------------------------------------------------------------------------------- reading


def _number(token: str, field: str) -> float:
    if "_" in token:  # float() accepts digit separators; the files never have them
        raise InputError(field, f"expected a number, got {token!r}")
    try:
        value = float(token)
    except ValueError:
        raise InputError(field, f"expected a number, got {token!r}") from None
    if not math.isfinite(value):
        raise InputError(field, f"expected a finite number, got {token!r}")
    return value


def _rows(path: Path, label: str) -> list[tuple[int, list[str]]]:
    """(line number from 1, tokens) of every non-blank line of a text file."""
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(label, f"not a text file ({exc.reason} at byte {exc.start})") from None
    except OSError as exc:
        raise InputError(label, f"cannot read: {exc.strerror or exc}") from None
    return [(n, line.split()) for n, line in enumerate(text.splitlines(), start=1) if line.strip()]


def _table(path: Path, label: str, columns: int, what: str, at_least: bool = False) -> np.ndarray:
    """The numbers of a file of `columns` numbers a line (`at_least`: that many or more, the same count on
    every line, only the first `columns` read), as a (rows, columns) float64 array."""
    rows = _rows(path, label)
    out = np.empty((len(rows), columns), dtype=np.float64)
    width = len(rows[0][1]) if rows else columns
    for i, (n, tokens) in enumerate(rows):
        field = f"{label}:{n}"
        if len(tokens) < columns or (not at_least and len(tokens) != columns):
            raise InputError(field, f"expected {columns}{' or more' if at_least else ''} numbers ({what}), "
                                    f"got {len(tokens)}")
        if at_least and len(tokens) != width:
            raise InputError(field, f"expected {width} columns like line {rows[0][0]}, got {len(tokens)}")
        out[i] = [_number(t, field) for t in tokens[:columns]]
    return out


def _camera(path: Path, label: str) -> np.ndarray:
    rows = _rows(path, label)
    if len(rows) != 3:
        raise InputError(label, f"a camera is 3×4: expected 3 rows of 4 numbers, got {len(rows)} rows")
    P = np.empty((3, 4), dtype=np.float64)
    for i, (n, tokens) in enumerate(rows):
        if len(tokens) != 4:
            raise InputError(f"{label}:{n}", f"a camera is 3×4: expected 4 numbers in row {i + 1}, "
                                             f"got {len(tokens)}")
        P[i] = [_number(t, f"{label}:{n}") for t in tokens]
    s = np.linalg.svd(P, compute_uv=False)
    if not s[0] > 0 or s[2] <= 1e-12 * s[0]:
        raise InputError(label, f"the camera has rank < 3 (singular values {', '.join(f'{v:.3g}' for v in s)})")
    return P


def _matches(path: Path, label: str, views: int, counts: list[int], files: list[str], what: str) -> np.ndarray:
    """An ``nview-*`` file as a (rows, views) int64 array, -1 for ``*``; each index must be < counts[view]."""
    rows = _rows(path, label)
    out = np.full((len(rows), views), -1, dtype=np.int64)
    for i, (n, tokens) in enumerate(rows):
        field = f"{label}:{n}"
        if len(tokens) != views:
            raise InputError(field, f"expected {views} entries (one per view: an index or *), got {len(tokens)}")
        for v, tok in enumerate(tokens):
            if tok == "*":
                continue
            if not _INDEX.match(tok):
                raise InputError(field, f"view {v} entry {tok!r} is neither a 0-based index nor *")
            k = int(tok)
            if k >= counts[v]:
                raise InputError(field, f"view {v} index {k} is beyond the {counts[v]} {what} of {files[v]}")
            out[i, v] = k
    return out


def load_vgg(path: str | os.PathLike[str]) -> DataSet:
    """Read one VGG set from its folder (prefix and views are found from the ``###.P`` / ``.corners`` files).

    Required: a ``.P`` and a ``.corners`` file for every view and ``nview-corners``. Optional: ``.lines`` (a view
    without one has no segments), ``nview-lines`` (absent: no line tracks, a (0, V) array), ``p3d`` and ``l3d``
    (absent: `points3d` / `lines3d` None; present, they must have one row per row of the match file). Raises
    `InputError` (field ``FILE`` or ``FILE:LINE``) for a missing file, a row with the wrong number of columns,
    a non-number, NaN or infinity, a camera not 3×4 or of rank < 3, a match index out of range, a set mixing
    prefixes, and a 3-D file not row-aligned with its match file.
    """
    root = Path(path)
    if not root.is_dir():
        raise InputError(str(path), "not a folder" if root.exists() else "no such folder")
    found: dict[str, dict[int, dict[str, str]]] = {}
    for entry in sorted(p.name for p in root.iterdir() if p.is_file()):
        m = _NUMBERED.match(entry)
        if m:
            found.setdefault(m.group(1), {}).setdefault(int(m.group(2)), {})[m.group(3)] = entry
    if not found:
        raise InputError(str(path), "no VGG files here (expected ###.P and ###.corners files)")
    if len(found) > 1:
        raise InputError(str(path), f"files of several prefixes: {', '.join(repr(p) for p in sorted(found))}")
    prefix, by_view = next(iter(found.items()))
    numbers = sorted(by_view)
    for number in numbers:
        have = by_view[number]
        for kind in ("P", "corners"):
            if kind not in have:
                other = next(iter(have.values()))
                raise InputError(f"{prefix}{number:03d}.{kind}", f"missing file ({other} exists)")

    def per_view(n: int, kind: str) -> str:
        return by_view[n].get(kind, f"{prefix}{n:03d}.{kind}")

    cameras = [_camera(root / per_view(n, "P"), per_view(n, "P")) for n in numbers]
    corners = [_table(root / per_view(n, "corners"), per_view(n, "corners"), 2, "x y") for n in numbers]
    segments = []
    for n in numbers:
        if "lines" in by_view[n]:
            s = _table(root / by_view[n]["lines"], by_view[n]["lines"], 4, "x0 y0 x1 y1", at_least=True)
            segments.append(s.reshape(-1, 2, 2))
        else:
            segments.append(np.empty((0, 2, 2), dtype=np.float64))
    V = len(numbers)

    def optional(name: str) -> Path | None:
        p = root / f"{prefix}{name}"
        return p if p.is_file() else None

    nc = optional("nview-corners")
    if nc is None:
        raise InputError(f"{prefix}nview-corners", "missing file (the corner matches)")
    point_tracks = _matches(nc, nc.name, V, [len(c) for c in corners], [per_view(n, "corners") for n in numbers],
                            "corners")
    nl = optional("nview-lines")
    if nl is None:
        line_tracks = np.empty((0, V), dtype=np.int64)
    else:
        line_files = [by_view[n].get("lines", f"{prefix}{n:03d}.lines (absent)") for n in numbers]
        line_tracks = _matches(nl, nl.name, V, [len(s) for s in segments], line_files, "segments")

    def reconstruction(name: str, columns: int, what: str, tracks: np.ndarray, match: str) -> np.ndarray | None:
        p = optional(name)
        if p is None:
            return None
        table = _table(p, p.name, columns, what)
        if len(table) != len(tracks):
            have = f"{len(tracks)} rows of {prefix}{match}" if (root / f"{prefix}{match}").is_file() \
                else f"no {prefix}{match}"
            raise InputError(p.name, f"{len(table)} rows, but there are {have}; the rows must correspond")
        return table

    points3d = reconstruction("p3d", 3, "X Y Z", point_tracks, "nview-corners")
    l3 = reconstruction("l3d", 6, "X0 Y0 Z0 X1 Y1 Z1", line_tracks, "nview-lines")
    return DataSet(name=root.resolve().name, path=root, prefix=prefix, view_numbers=numbers, cameras=cameras,
                   corners=corners, segments=segments, point_tracks=point_tracks, line_tracks=line_tracks,
                   points3d=points3d, lines3d=None if l3 is None else l3.reshape(-1, 2, 3))


# --------------------------------------------------------------------------------------------------- scenes


def _floats(a: Any) -> Any:
    """A nested list of Python floats (JSON floats) from an array."""
    return np.asarray(a, dtype=np.float64).tolist()


def _scene(ds: DataSet, kind: str, t: int, tracks: np.ndarray | None, name_suffix: str | None,
           donor: int | None) -> dict[str, Any]:
    true = ds.point_tracks if kind == "point" else ds.line_tracks
    rows = true if tracks is None else np.asarray(tracks)
    if rows.ndim != 2 or rows.shape[1] != ds.views:
        raise ValueError(f"tracks must be (N, {ds.views}), got {rows.shape}")
    if not 0 <= t < len(rows):
        raise IndexError(f"track {t} is not a row of the {len(rows)} tracks")
    row = rows[t]
    seen = [int(v) for v in np.flatnonzero(row >= 0)]
    if len(seen) < 2:
        raise ValueError(f"{kind} track {t} is seen in {len(seen)} view(s); a scene needs at least 2")
    changed = t < len(true) and not np.array_equal(row, true[t])
    suffix = ("/twin" if changed else "") if name_suffix is None else name_suffix
    match_file = ds.file("nview-corners" if kind == "point" else "nview-lines")
    feature = "corner" if kind == "point" else "segment"
    desc = (f"Oxford VGG {ds.name}, {kind} track {t} (row {t + 1} of {match_file}), "
            f"views {' '.join(map(str, seen))} (0-based)")
    if changed:
        parts = []
        for v in np.flatnonzero(row != true[t]):
            old, new = int(true[t, v]), int(row[v])
            u = donor
            if u is None:
                owners = np.flatnonzero(true[:, v] == new)
                u = int(owners[0]) if len(owners) else None
            by = f" (that of track {u})" if u is not None else ""
            was = f"{feature} {old}" if old >= 0 else "no feature"
            parts.append(f"view {v}'s {was} replaced by {feature} {new}{by}")
        desc += "; mismatched twin: " + ", ".join(parts)
    cameras = [{"P": _floats(ds.cameras[v])} for v in seen]
    views: list[dict[str, Any]] = []
    gt: dict[str, Any] = {}
    if kind == "point":
        for v in seen:
            x, y = ds.corners[v][row[v]]
            views.append({"points": {"p": [float(x), float(y), 1.0]}})
        pattern = {"D1": "point:p", "rows": [["point:p"] for _ in seen[1:]]}
        if ds.points3d is not None and not changed and t < len(ds.points3d):
            gt = {"points": {"p": _floats(ds.points3d[t])}}
    else:
        for v in seen:
            (x0, y0), (x1, y1) = ds.segments[v][row[v]]
            views.append({"lines": {"L": coimage(x0, y0, x1, y1)},
                          "segments": {"L": [[float(x0), float(y0)], [float(x1), float(y1)]]}})
        pattern = {"D1": "line:L", "rows": [["line:L"] for _ in seen[1:]]}
        if ds.lines3d is not None and not changed and t < len(ds.lines3d):
            gt = {"lines": {"L": [_floats(X) for X in ds.lines3d[t]]}}
    doc: dict[str, Any] = {"format": FORMAT, "name": f"{ds.name}/{kind}/{t}{suffix}", "description": desc,
                           "cameras": cameras, "views": views, "pattern": pattern}
    if gt:
        doc["ground_truth"] = gt
    return doc


def coimage(x0: float, y0: float, x1: float, y1: float) -> list[float]:
    """The coimage l = (x0, y0, 1) × (x1, y1, 1) of the line through two image points, as floats."""
    return line_through([float(x0), float(y0), 1.0], [float(x1), float(y1), 1.0])


def point_scene(ds: DataSet, t: int, tracks: np.ndarray | None = None, *, name_suffix: str | None = None,
                donor: int | None = None) -> dict[str, Any]:
    """The ``mvrank-scene/1`` document (a plain dict for `json.dumps`) of point track `t`: row t of `tracks`
    (default ``ds.point_tracks``; a mismatched copy such as `mvrank.numeric.twins.mismatched_twins` makes is fine).

    Only the views where the track is seen, in view order (the first is view 1 of the scene); cameras as ``{P}``,
    images ``[x, y, 1.0]``, pattern D1 = x_1 and one x̂ row group per further view; ground truth from ``p3d`` when
    the row is the true track. A row that differs from the true track is a twin: its name gets `name_suffix`
    (default ``"/twin"``) and its description says which view's corner was replaced by which track's (`donor`,
    or else the first true track with that corner in that view).
    """
    return _scene(ds, "point", t, tracks, name_suffix, donor)


def line_scene(ds: DataSet, t: int, tracks: np.ndarray | None = None, *, name_suffix: str | None = None,
               donor: int | None = None) -> dict[str, Any]:
    """The ``mvrank-scene/1`` document of line track `t`, as `point_scene`: per view the coimage
    ``lines.L`` = (x0, y0, 1) × (x1, y1, 1) and the segment's endpoints ``segments.L``; pattern D1 = l̂_1 and one
    lᵀ row per further view; ground truth ``lines.L`` = the two endpoints of ``l3d`` for the true track."""
    return _scene(ds, "line", t, tracks, name_suffix, donor)


def scenes(ds: DataSet, kind: str = "points", min_views: int = 3, tracks: np.ndarray | None = None,
           donors: np.ndarray | None = None) -> Iterator[dict[str, Any]]:
    """The scene of every track (``kind`` ``"points"`` or ``"lines"``) seen in at least `min_views` views, in
    row order. With `donors` (the third array of `mismatched_twins`) only the rows that have a twin (donor ≥ 0)."""
    if kind not in ("points", "lines"):
        raise ValueError(f"kind must be 'points' or 'lines', got {kind!r}")
    if min_views < 2:
        raise ValueError("a scene needs at least 2 views")
    make = point_scene if kind == "points" else line_scene
    rows = (ds.point_tracks if kind == "points" else ds.line_tracks) if tracks is None else np.asarray(tracks)
    counts = seen_counts(rows)
    for t in np.flatnonzero(counts >= min_views):
        if donors is not None and donors[t] < 0:
            continue
        yield make(ds, int(t), tracks, donor=None if donors is None else int(donors[t]))


def seen_counts(tracks: np.ndarray) -> np.ndarray:
    """The number of views each track is seen in."""
    return (np.asarray(tracks) >= 0).sum(axis=1)


# ---------------------------------------------------------------------------------------------------- finding


def find_sets(root: str | os.PathLike[str]) -> list[Path]:
    """The ``vgg-*`` folders directly under `root`, sorted by name."""
    base = Path(root)
    if not base.is_dir():
        return []
    return sorted(p for p in base.iterdir() if p.is_dir() and p.name.startswith("vgg-"))


def default_data_root() -> Path | None:
    """Where the data sets are: ``$MVRANK_DATA`` if set, else the first folder that exists of ``shared/data``
    beside the checkout this package was loaded from (found from the package, so from any current folder),
    ``../shared/data`` relative to the current folder, ``/work/shared/data``; else None."""
    env = os.environ.get("MVRANK_DATA")
    if env:
        return Path(env)
    beside = Path(__file__).resolve().parents[2] / "shared" / "data"
    for candidate in (beside, Path.cwd().parent / "shared" / "data", Path("/work/shared/data")):
        if candidate.is_dir():
            return candidate
    return None
