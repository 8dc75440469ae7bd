"""Scene files (format ``mvrank-scene/1``): JSON read as data, checked by the shipped JSON Schema.

The way through: file → `load_scene` → `Scene` → `Scene.matrix()` (eq. 50) → verdict → report.

A scene holds m cameras (each as ``{R, T}``, a general ``{P}`` or ``{cayley, T}``), per view the image
points x and line coimages l by name (optionally a line's measured endpoints, ``segments``, and the matrix taking
the view's image coordinates to pixels, ``pixels``: what the noise model of `mvrank.numeric.measured` needs), the
pattern (``D1`` is ``"point:NAME"`` or ``"line:NAME"`` of
view 1; ``rows[k]`` lists the features of view k+2 stacked into D_{k+2}^⊥; ``[]`` omits the view, as for
an occlusion, Remark 2), an optional plane π (eq. 53), optional ground truth by feature name and an
optional expected result. Cameras are brought to the frame Π₁ = [I, 0] (eq. 15); the plane and the
ground truth are carried into that frame with them. Numbers are read by `mvrank.numbers` — nothing
is ever evaluated. Every problem raises `InputError` naming the field path. Files and JSON text
(`load_scene`, `parse_scene`) are checked by the schema compiled with jsonschema-rs and, only when it
does not accept them, by jsonschema, which words the error; `build_scene` (any Python object) always
uses jsonschema.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from itertools import accumulate
from pathlib import Path
from typing import Any

from mvrank import schemas
from mvrank.errors import InputError, PixelScaleError
from mvrank.features import Line3, project_point
from mvrank.geometry import Camera, Frame, NormalizationError, cayley_rotation, intrinsics, normalize_cameras
from mvrank.linalg import Matrix, Scalar, Vector, cross, det3, dot, matmul, matvec
from mvrank.matrix import Feature, Pattern, multiple_view_matrix, pattern_of
from mvrank.numbers import MAX_DIGITS, Inexact, NumberError, describe, parse_number, to_float
from mvrank.schemas import Rejected

FORMAT = "mvrank-scene/1"
MAX_FILE_BYTES = 50 * 2**20
MAX_DEPTH = 32
# Below this focal length (in image units) a metric camera is taken to map to calibrated or normalised coordinates,
# not pixels (`Scene.pixel_scale_problem`): real cameras have hundreds to thousands of pixels, calibrated ones 1.
MIN_PIXEL_FOCAL = 10.0


@dataclass(frozen=True)
class Scene:
    """A checked scene, cameras already in the reference frame of view 1."""

    name: str
    exact: bool
    cameras: list[Camera]  # Π_1 = [I, 0], Π_2 = [R_2, T_2], … (eq. 15)
    frame: Frame  # how the given cameras were brought there
    d1: Feature
    rows: list[list[Feature]]
    plane: Vector | None
    ground_truth_points: dict[str, Vector] = field(default_factory=dict)
    ground_truth_lines: dict[str, Line3] = field(default_factory=dict)
    views: list[dict[str, dict[str, Vector]]] = field(default_factory=list)
    expect: dict[str, Any] = field(default_factory=dict)
    segments: list[dict[str, tuple[Vector, Vector]]] = field(default_factory=list)  # per view: line name → endpoints
    pixels: list[Matrix | None] = field(default_factory=list)  # per view: image coordinates → pixels (None: identity)
    d1_name: str = ""  # the names of the pattern's features: D_1's, and each stack's (for the noise model)
    row_names: list[list[str]] = field(default_factory=list)
    # per view, how its camera was given ("K" with intrinsics, "P", "R" for {R, T} and {cayley, T}) and its first
    # 3×3 block as given (before the change of frame): what says whether its image coordinates are pixels
    camera_forms: list[str] = field(default_factory=list)
    given_blocks: list[Matrix] = field(default_factory=list)

    def pixel_scale_problem(self, view: int) -> InputError | None:
        """Why view `view`'s image coordinates cannot be read in pixels, or None when they can.

        They can when the view states its map to pixels (``views[i].pixels``) or its camera carries its intrinsics
        (``cameras[i].K``, the features then in pixels). Otherwise the camera's own intrinsics decide
        (`mvrank.geometry.intrinsics` of its first 3×3 block), never a guess in the direction of "pixels":

        - an {R, T} or {cayley, T} camera maps to calibrated coordinates (K⁻¹u) when R is a rotation (focal length
          1): refused below a focal length of `MIN_PIXEL_FOCAL`. Cameras in pixels have hundreds or thousands;
        - a {P} camera is read in pixels (as OpenCV's P = K[R|t] and projective reconstructions are), except when it
          is metric-looking (no skew, square pixels) with a focal length below `MIN_PIXEL_FOCAL`: P = [R|t] with
          calibrated or normalised points, the classic mix-up. (In a projective frame nothing in P tells its units.)
        """
        if self.pixels and self.pixels[view] is not None:
            return None
        form = self.camera_forms[view] if self.camera_forms else "P"
        if form == "K" or not self.given_blocks:
            return None
        k = intrinsics(self.given_blocks[view])
        fix = (f"give views[{view}].pixels, the map from these image coordinates to pixels (K for calibrated "
               "coordinates; the identity confirms that they are pixels)")
        if form == "R":
            if k is not None and min(k[0], k[1]) >= MIN_PIXEL_FOCAL:
                return None
            shown = "a singular block" if k is None else f"focal length {min(k[0], k[1]):.3g}"
            return PixelScaleError(f"cameras[{view}]", f"an {{R, T}} camera ({shown}) maps to calibrated image "
                                                       "coordinates, whose size in pixels is unknown, so a noise "
                                                       "model in pixels cannot be applied",
                                   f"give its intrinsics cameras[{view}].K (with this view's features in pixels), "
                                   f"or {fix}")
        if k is None:
            return None
        fx, fy, skew, _, _ = k
        f = min(fx, fy)
        metric = abs(skew) <= 1e-6 * f and abs(fx - fy) <= 1e-6 * f
        if not metric or f >= MIN_PIXEL_FOCAL:
            return None
        return PixelScaleError(f"cameras[{view}].P", f"this camera is [R|t] up to intrinsics of focal length {f:.3g} "
                                                     "image units (no skew, square pixels), so its image coordinates "
                                                     "are calibrated or normalised, not pixels, and a noise model in "
                                                     "pixels cannot be applied", fix)

    @property
    def m(self) -> int:
        return len(self.cameras)

    @property
    def pattern(self) -> Pattern:
        return pattern_of(self.d1, self.rows, self.plane is not None)

    def matrix(self) -> Matrix:
        """M of eq. (50) (with the plane row 53 if the scene has a plane)."""
        return multiple_view_matrix(self.d1, self.rows, self.cameras[1:], self.plane)

    def ground_truth_mismatches(self) -> list[str]:
        """Features that are not images of the ground truth of the same name (exact scenes only).

        A point image x_i must be parallel to Π_i X (eq. 8); a coimage l_i must satisfy
        l_iᵀ Π_i A = l_iᵀ Π_i B = 0 for the two points spanning the line (eq. 9).
        """
        bad = []
        for i, (cam, view) in enumerate(zip(self.cameras, self.views, strict=True)):
            for name, x in view.get("points", {}).items():
                X = self.ground_truth_points.get(name)
                if X is not None and any(c != 0 for c in cross(x, project_point(cam, X))):
                    bad.append(f"views[{i}].points.{name}")
            for name, l in view.get("lines", {}).items():
                L = self.ground_truth_lines.get(name)
                if L is not None and (dot(l, project_point(cam, L.A)) != 0 or dot(l, project_point(cam, L.B)) != 0):
                    bad.append(f"views[{i}].lines.{name}")
        return bad


# --- reading the file ---------------------------------------------------------------------------------


def _parse_int(text: str) -> int | Rejected:
    digits = len(text.lstrip("-"))
    if digits > MAX_DIGITS:
        return Rejected(f"<integer of {digits} digits>", f"integer has {digits} digits, more than {MAX_DIGITS}")
    return int(text)


def _parse_float(text: str) -> float | Rejected:
    value = float(text)
    if not math.isfinite(value):
        shown = text if len(text) <= 40 else text[:37] + "..."
        return Rejected(shown, f"the float {shown} overflows float64; write it as an exact number string")
    return value


def _parse_constant(text: str) -> Rejected:
    return Rejected(text, f"{text} is not a finite number")


def read_json(path: str | Path) -> Any:
    """Read a JSON file as data, refusing NaN/Infinity, huge integers, deep nesting and oversize files."""
    return parse_json_text(read_bytes(path))


def read_bytes(path: str | Path) -> bytes:
    """The bytes of a scene file, refusing files over `MAX_FILE_BYTES` (`InputError` with field ``file``)."""
    p = Path(path)
    try:
        size = p.stat().st_size
        if size > MAX_FILE_BYTES:
            raise InputError("file", f"{size} bytes, more than the limit of {MAX_FILE_BYTES}")
        return p.read_bytes()
    except OSError as exc:
        raise InputError("file", f"cannot read {str(path)!r}: {exc.strerror or exc}") from None


def parse_json_text(raw: bytes | str, field: str = "file") -> Any:
    """Parse JSON text as data (numbers by `_parse_int`/`_parse_float`, NaN/Infinity refused, nesting limited).

    Problems raise `InputError` on `field`: ``file``, or ``line`` for one line of a JSON Lines file (whose
    messages give the column only).
    """
    return _parse(raw, field)[0]


def _parse(raw: bytes | str, field: str) -> tuple[Any, bool]:
    """`parse_json_text`, and whether the text holds any JSON float literal at all."""
    if isinstance(raw, bytes):
        try:
            raw = raw.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise InputError(field, f"not UTF-8 text (byte {exc.start})") from None
    if not raw.strip():
        raise InputError(field, f"empty {field}, expected a JSON object")
    depth = _nesting_depth(raw)
    if depth > MAX_DEPTH:
        raise InputError(field, f"JSON nested {depth} levels deep, more than the limit of {MAX_DEPTH}")
    floats: list[str] = []  # the float literals met (only whether there are any matters)

    def parse_float(text: str) -> float | Rejected:
        floats.append(text)
        return _parse_float(text)

    try:
        obj = json.loads(raw, parse_int=_parse_int, parse_float=parse_float, parse_constant=_parse_constant)
        return obj, bool(floats)
    except json.JSONDecodeError as exc:
        where = f"line {exc.lineno} column {exc.colno}" if field == "file" else f"column {exc.colno}"
        raise InputError(field, f"invalid JSON at {where}: {exc.msg}") from None


# _STRING: one JSON string (an unterminated one runs to the end of the text); _BRACKET: one bracket.
_STRING = re.compile(r'"[^"\\]*(?:\\[\s\S][^"\\]*)*(?:"|\\?\Z)')
_BRACKET = re.compile(r"[\[\]{}]")
_STEP = {"[": 1, "{": 1, "]": -1, "}": -1}


def _nesting_depth(text: str) -> int:
    """Bracket depth outside strings (checked before parsing so that no parser recursion can blow up).

    The deepest running count of openings minus closings, strings skipped (escapes included); the regular
    expressions do the scanning, so a 50 MB file costs well under a second.
    """
    steps = map(_STEP.__getitem__, _BRACKET.findall(_STRING.sub("", text)))
    return max(accumulate(steps, initial=0))


# --- schema -------------------------------------------------------------------------------------------


def schema() -> dict[str, Any]:
    """The JSON Schema of ``mvrank-scene/1`` shipped in the package."""
    return schemas.load_schema("mvrank", "scene.schema.json")


def validate(obj: Any) -> None:
    """Check `obj` against the schema; the first problem (in document order) raises `InputError`."""
    _check_format(obj)
    error = schemas.first_error(schemas.validator("mvrank", "scene.schema.json"), obj, root="scene")
    if error is not None:
        raise InputError(*error)


def _check_format(obj: Any) -> None:
    """A JSON object whose ``format`` is this one (checked first, so that other formats get a short message)."""
    if not isinstance(obj, dict):
        raise InputError("scene", f"expected a JSON object, got {schemas.json_type(obj)}")
    if "format" not in obj:
        raise InputError("format", f'missing; expected "{FORMAT}"')
    if obj["format"] != FORMAT:
        raise InputError("format", f'expected "{FORMAT}", got {schemas.show(obj["format"])}')


# --- from checked JSON to a Scene ---------------------------------------------------------------------


class _Reader:
    """Reads numbers exactly (rationals), or as floats when the scene holds any JSON float (`inexact`)."""

    def __init__(self, inexact: bool) -> None:
        self.inexact = inexact

    def _value(self, value: Any) -> Scalar:
        """One number; raises `NumberError` or `OverflowError` (`number` words them with the field path)."""
        q = parse_number(value)
        if isinstance(q, Inexact):
            return q.value
        if self.inexact:  # one float makes the whole scene inexact: compute in float64
            return to_float(q)
        return q

    def number(self, value: Any, path: str) -> Scalar:
        try:
            return self._value(value)
        except NumberError as exc:
            raise InputError(path, str(exc)) from None
        except OverflowError:
            raise InputError(path, "beyond the float64 range, and this scene holds floats, so it is computed "
                                   "in float64; write every number exactly") from None

    def vector(self, values: Sequence[Any], path: str, nonzero: str | None = None) -> Vector:
        try:
            v = list(map(self._value, values))
        except (NumberError, OverflowError):  # read again with the field paths, to name the first bad entry
            v = [self.number(x, f"{path}[{i}]") for i, x in enumerate(values)]
        if nonzero and all(c == 0 for c in v):
            raise InputError(path, f"zero vector: {nonzero}")
        return v

    def matrix(self, rows: Sequence[Sequence[Any]], path: str) -> Matrix:
        return [self.vector(r, f"{path}[{i}]") for i, r in enumerate(rows)]


def _camera(reader: _Reader, cam: dict[str, Any], path: str) -> Camera:
    if "K" in cam:  # intrinsics with {R, T} or {cayley, T}: Π = [K R, K T] (footnote 6), features in pixels
        rest = {k: v for k, v in cam.items() if k != "K"}
        if sorted(rest) not in (["R", "T"], ["T", "cayley"]):
            given = ", ".join(sorted(cam))
            raise InputError(path, f"K (intrinsics) goes with {{R, T}} or {{cayley, T}}; got {given} (a P camera "
                                   "already holds its intrinsics)")
        K = _intrinsics(reader, cam["K"], f"{path}.K")
        inner = _camera(reader, rest, path)
        return Camera(matmul(K, inner.R), matvec(K, inner.T))
    keys = sorted(cam)
    if keys == ["R", "T"]:
        R = reader.matrix(cam["R"], f"{path}.R")
        if _singular(R, reader.inexact):
            raise InputError(f"{path}.R", "singular matrix; R_i must be invertible (footnote 6)")
        return Camera(R, reader.vector(cam["T"], f"{path}.T"))
    if keys == ["T", "cayley"]:
        s = reader.vector(cam["cayley"], f"{path}.cayley")
        return Camera(cayley_rotation(s), reader.vector(cam["T"], f"{path}.T"))
    if keys == ["P"]:
        return Camera.from_P(reader.matrix(cam["P"], f"{path}.P"))
    given = ", ".join(keys) if keys else "nothing"
    raise InputError(path, f"give exactly one of {{R, T}}, {{P}} or {{cayley, T}} (the first and the last may add K, "
                           f"the intrinsics); got {given}")


def _intrinsics(reader: _Reader, rows: Any, path: str) -> Matrix:
    """K = [[f_x, s, c_x], [0, f_y, c_y], [0, 0, 1]] (OpenCV's cameraMatrix): upper triangular, invertible."""
    K = reader.matrix(rows, path)
    for i, j in ((1, 0), (2, 0), (2, 1)):
        if K[i][j] != 0:
            raise InputError(f"{path}[{i}][{j}]", "intrinsics are upper triangular [[fx, s, cx], [0, fy, cy], "
                                                  f"[0, 0, 1]]; this entry must be 0, got {K[i][j]}")
    if any(K[i][i] == 0 for i in range(3)):
        raise InputError(path, "singular intrinsics: fx, fy and K[2][2] must be nonzero")
    return K


def _has_float(value: Any) -> bool:
    """Whether a JSON float occurs anywhere in `value` (iterative: a scene holds a few hundred values)."""
    stack = [value]
    while stack:
        v = stack.pop()
        if isinstance(v, float):
            return True
        if isinstance(v, list):
            stack.extend(v)
        elif isinstance(v, dict):
            stack.extend(v.values())
    return False


def _zero_point(X: Sequence[Any]) -> str | None:
    """The message for a zero point: only a homogeneous [X, Y, Z, W] can be the zero vector ([0, 0, 0] is the
    origin)."""
    return "not a point (the homogeneous zero vector)" if len(X) == 4 else None


def _homogeneous(X: Vector) -> Vector:
    return X if len(X) == 4 else [*X, X[0] ** 0 if not isinstance(X[0], float) else 1.0]


def build_scene(obj: Any) -> Scene:
    """Validate `obj` (any Python object) against the schema with jsonschema and build the `Scene`.

    Raises `InputError` on the first problem. This is the reference path; files and JSON text take
    `parse_scene`, which gives the same scene or the same error, faster.
    """
    validate(obj)
    return _build(obj, any_float=True)


def parse_scene(text: bytes | str, field: str = "file") -> Scene:
    """The `Scene` of JSON text: a file's bytes, or (`field` = ``"line"``) one line of a JSON Lines file.

    The compiled schema (`schemas.known_valid`) says yes to a valid document in microseconds; anything it does
    not accept goes through `validate`, so every error is worded exactly as by `build_scene`.
    """
    obj, any_float = _parse(text, field)
    _check_format(obj)
    if not schemas.known_valid("mvrank", "scene.schema.json", obj):
        validate(obj)
    return _build(obj, any_float)


def _build(obj: dict[str, Any], any_float: bool) -> Scene:
    """The `Scene` of a document the schema accepts (the checks beyond the schema raise `InputError`).

    The scene is inexact when a JSON float occurs among its numbers; `any_float` False (the text holds no float
    literal at all) spares the search.
    """
    inexact = any_float and _has_float([obj.get(k) for k in ("cameras", "views", "plane", "ground_truth")])
    reader = _Reader(inexact=inexact)
    m = len(obj["cameras"])
    if len(obj["views"]) != m:
        raise InputError("views", f"{len(obj['views'])} views but {m} cameras; give one view per camera")
    rows_json = obj["pattern"]["rows"]
    if len(rows_json) != m - 1:
        raise InputError("pattern.rows", f"{len(rows_json)} row groups but {m} views; give one list for "
                                         f"each of views 2..{m} ([] omits a view)")
    cams = [_camera(reader, c, f"cameras[{i}]") for i, c in enumerate(obj["cameras"])]
    forms = ["K" if "K" in c else "P" if "P" in c else "R" for c in obj["cameras"]]
    for i, (form, view) in enumerate(zip(forms, obj["views"], strict=False)):
        if form == "K" and "pixels" in view:
            raise InputError(f"views[{i}].pixels", f"cameras[{i}].K already says that this view's features are in "
                                                   "pixels; give the intrinsics once (K, or pixels with an {R, T} "
                                                   "camera and calibrated features)")
    views: list[dict[str, dict[str, Vector]]] = []
    for i, view in enumerate(obj["views"]):
        views.append({
            kind: {name: reader.vector(vec, f"views[{i}].{kind}.{name}",
                                       nonzero="an image point x must be nonzero (eq. 8)" if kind == "points"
                                       else "a coimage l must be nonzero (eq. 9)")
                   for name, vec in view.get(kind, {}).items()}
            for kind in ("points", "lines")})
    segments = [_segments(reader, view, views[i], i) for i, view in enumerate(obj["views"])]
    pixels = [_pixels(reader, view, i) for i, view in enumerate(obj["views"])]
    plane = None
    if "plane" in obj:
        plane = reader.vector(obj["plane"], "plane", nonzero="a plane π must be nonzero (eq. 42)")
    gt = obj.get("ground_truth", {})
    gt_points = {n: _homogeneous(reader.vector(X, f"ground_truth.points.{n}", nonzero=_zero_point(X)))
                 for n, X in gt.get("points", {}).items()}
    gt_lines = {}
    for n, pair in gt.get("lines", {}).items():
        A, B = (_homogeneous(reader.vector(X, f"ground_truth.lines.{n}[{k}]", nonzero=_zero_point(X)))
                for k, X in enumerate(pair))
        gt_lines[n] = Line3(A, B)

    try:
        normalized, frame = normalize_cameras(cams)
    except NormalizationError:
        raise InputError("cameras[0]", "the first camera's 3×4 matrix has rank < 3, so it cannot be "
                                       "brought to [I, 0] (eq. 15)") from None
    for i, cam in enumerate(normalized[1:], start=1):
        if _singular(cam.R, reader.inexact):
            raise InputError(f"cameras[{i}]", "in the frame of camera 1 its R_i (first 3×3 block) is singular: "
                                              "its centre is at infinity there; the paper needs invertible R_i "
                                              "(footnote 6)")
    if plane is not None:
        plane = frame.plane(plane)
        if all(c == 0 for c in plane):
            raise InputError("plane", "zero vector after the change of frame")
    gt_points = {n: frame.point(X) for n, X in gt_points.items()}
    gt_lines = {n: Line3(frame.point(L.A), frame.point(L.B)) for n, L in gt_lines.items()}

    d1 = _feature(views, obj["pattern"]["D1"], 0, "pattern.D1")
    rows = []
    row_names = [[ref.split(":", 1)[1] for ref in refs] for refs in rows_json]
    for k, refs in enumerate(rows_json):
        seen = set()
        group = []
        for j, ref in enumerate(refs):
            if ref in seen:
                raise InputError(f"pattern.rows[{k}][{j}]",
                                 f"{describe(ref)} appears twice in the stack of view {k + 2}")
            seen.add(ref)
            group.append(_feature(views, ref, k + 1, f"pattern.rows[{k}][{j}]"))
        rows.append(group)
    if not any(rows):
        raise InputError("pattern.rows", "every view 2..m is omitted, so M would have no rows")
    return Scene(name=obj.get("name", ""), exact=not reader.inexact, cameras=normalized, frame=frame, d1=d1,
                 rows=rows, plane=plane, ground_truth_points=gt_points, ground_truth_lines=gt_lines,
                 views=views, expect=obj.get("expect", {}), segments=segments, pixels=pixels,
                 d1_name=obj["pattern"]["D1"].split(":", 1)[1], row_names=row_names, camera_forms=forms,
                 given_blocks=[c.R for c in cams])


def _segments(reader: _Reader, view: dict[str, Any], features: dict[str, dict[str, Vector]], i: int
              ) -> dict[str, tuple[Vector, Vector]]:
    """The measured endpoints of view i's lines: each names a line of the view, the two endpoints differ, and
    the coimage is their cross product up to scale (exactly for exact data, to 1e-9 in angle for floats)."""
    out = {}
    for name, ends in view.get("segments", {}).items():
        path = f"views[{i}].segments.{name}"
        if name not in features["lines"]:
            raise InputError(path, f"the view has no line {name!r} (views[{i}].lines) for these endpoints")
        e0, e1 = ([*reader.vector(e, f"{path}[{k}]"), reader.number(1, path)] for k, e in enumerate(ends))
        through = cross(e0, e1)
        if all(c == 0 for c in through):
            raise InputError(path, "the two endpoints coincide, so they do not span a line")
        if not _parallel(features["lines"][name], through, reader.inexact):
            raise InputError(path, f"the endpoints do not lie on the coimage views[{i}].lines.{name}: the coimage "
                                   "must be the cross product of the homogeneous endpoints, up to scale")
        out[name] = (e0, e1)
    return out


def _parallel(a: Vector, b: Vector, inexact: bool) -> bool:
    c = cross(a, b)
    if not inexact:
        return all(x == 0 for x in c)
    size = math.sqrt(dot(a, a)) * math.sqrt(dot(b, b))
    return math.sqrt(dot(c, c)) <= 1e-9 * size


def _pixels(reader: _Reader, view: dict[str, Any], i: int) -> Matrix | None:
    if "pixels" not in view:
        return None
    A = reader.matrix(view["pixels"], f"views[{i}].pixels")
    if _singular(A, reader.inexact):
        raise InputError(f"views[{i}].pixels", "singular matrix; the map from image coordinates to pixels must be "
                                               "invertible")
    return A


def _singular(R: Matrix, inexact: bool) -> bool:
    """det R = 0 exactly; for floats |det R| ≤ 1e-12 · ‖r₁‖‖r₂‖‖r₃‖ (Hadamard's bound), after scaling each row
    by its largest entry so that no scale of the data overflows or underflows."""
    if not inexact:
        return det3(R) == 0
    rows = []
    for row in R:
        big = max(abs(e) for e in row)
        if big == 0:
            return True
        rows.append([e / big for e in row])
    bound = math.prod(math.sqrt(sum(e * e for e in row)) for row in rows)
    return abs(det3(rows)) <= 1e-12 * bound


def _feature(views: list[dict[str, dict[str, Vector]]], ref: str, view: int, path: str) -> Feature:
    kind, name = ref.split(":", 1)
    table = views[view]["points" if kind == "point" else "lines"]
    if name not in table:
        have = sorted(f"{'point' if k == 'points' else 'line'}:{n}" for k, d in views[view].items() for n in d)
        raise InputError(path, f"{describe(ref)} is not a feature of view {view + 1} (views[{view}] has "
                               f"{', '.join(have) if have else 'no features'})")
    return Feature(kind, table[name])  # type: ignore[arg-type]


def load_scene(path: str | Path) -> Scene:
    """Read, validate and build a scene file (`parse_scene` of its bytes)."""
    return parse_scene(read_bytes(path))


__all__ = ["FORMAT", "Scene", "build_scene", "load_scene", "parse_json_text", "parse_scene", "read_bytes", "read_json",
           "schema", "validate"]
