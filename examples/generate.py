"""Regenerate the bundled example scenes from their ground truth: ``python examples/generate.py``.

Every image is computed exactly (rationals) from a 3-D point or line and rational cameras
(Cayley rotations), so each example's rank is known; each file carries its expected result.
`tests/test_examples.py` checks that this script reproduces the committed files byte for byte. The scenes of
``examples/measured/`` are float pixels with noise, for the noise model (`measured`).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

from flint import fmpq

from mvrank.features import Line3, plane_through, project_line, project_point
from mvrank.geometry import Camera, cayley_rotation
from mvrank.linalg import matvec
from mvrank.numbers import to_fraction_text

HERE = Path(__file__).resolve().parent
Q = fmpq


def num(q: Any) -> int | str:
    q = Q(q)
    return int(q.p) if q.q == 1 else to_fraction_text(q)


def vec(v) -> list:
    return [num(c) for c in v]


def integral(v: list) -> list:
    """Rescale a homogeneous vector to coprime integers (images are defined up to scale)."""
    from math import gcd, lcm

    den = lcm(*(int(Q(c).q) for c in v))
    ints = [int(Q(c) * den) for c in v]
    g = gcd(*ints) or 1
    return [Q(i // g) for i in ints]


def cam_json(c: dict) -> dict:
    return {"cayley": vec(c["s"]), "T": vec(c["T"])} if "s" in c else {"R": [vec(r) for r in c["R"]],
                                                                        "T": vec(c["T"])}


def camera(c: dict) -> Camera:
    R = cayley_rotation([Q(x) for x in c["s"]]) if "s" in c else [[Q(x) for x in r] for r in c["R"]]
    return Camera(R, [Q(t) for t in c["T"]])


IDENTITY = {"R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "T": [0, 0, 0]}
GENERIC = [IDENTITY,
           {"s": [Q(1, 3), 0, Q(1, 5)], "T": [1, 0, Q(1, 2)]},
           {"s": [0, Q(-1, 4), Q(1, 7)], "T": [-1, Q(1, 3), 0]},
           {"s": [Q(1, 6), Q(1, 2), 0], "T": [Q(1, 2), -1, Q(1, 4)]},
           {"s": [Q(-1, 5), Q(1, 3), Q(1, 2)], "T": [Q(2, 3), Q(1, 2), -1]},
           {"s": [Q(1, 2), Q(1, 7), Q(-1, 3)], "T": [-1, -1, Q(1, 5)]}]


def centred(s: list, centre: list) -> dict:
    """A camera with rotation cayley(s) and optical centre `centre`: T = −R c."""
    R = cayley_rotation([Q(x) for x in s])
    return {"s": s, "T": [-t for t in matvec(R, [Q(c) for c in centre])]}


def scene(name: str, description: str, cams: list[dict], views: list[dict], pattern: dict, expect: dict,
          plane=None, truth=None) -> dict:
    out: dict = {"format": "mvrank-scene/1", "name": name, "description": description,
                 "cameras": [cam_json(c) for c in cams], "views": views, "pattern": pattern}
    if plane is not None:
        out["plane"] = vec(plane)
    if truth is not None:
        out["ground_truth"] = truth
    out["expect"] = expect
    return out


def point_views(cams: list[dict], X: list, name: str = "p") -> list[dict]:
    return [{"points": {name: vec(integral(project_point(camera(c), X)))}} for c in cams]


def point_pattern(m: int, name: str = "p") -> dict:
    return {"D1": f"point:{name}", "rows": [[f"point:{name}"] for _ in range(m - 1)]}


def examples() -> dict[str, dict]:
    ex: dict[str, dict] = {}
    X = [Q(1, 2), Q(-1, 3), Q(4), Q(1)]
    cams4 = GENERIC[:4]
    views = point_views(cams4, X)
    ex["points-4view"] = scene(
        "generic 4-view point", "Four exact images of one point: M_p (eq. 16) has rank 1 (Lemma 1).",
        cams4, views, point_pattern(4), {"rank": 1, "verdict": "holds"}, truth={"points": {"p": vec(X)}})

    moved = json.loads(json.dumps(views))
    x4 = moved[3]["points"]["p"]
    x4[0] = f"{x4[0]}.000000000000000000000000000001"
    ex["points-4view-moved-1e-30"] = scene(
        "4-view point, last image moved by 1e-30",
        "The generic 4-view point scene with x_4's first coordinate moved by exactly 1e-30: the images no "
        "longer correspond, rank(M_p) = 2 (Remark 2). Floats cannot see this; exact rationals do.",
        cams4, moved, point_pattern(4), {"rank": 2, "verdict": "violated"})

    on_axis = [IDENTITY, centred([Q(1, 3), 0, Q(1, 5)], [2, 0, 0]), centred([0, Q(-1, 4), Q(1, 7)], [-3, 0, 0]),
               centred([Q(1, 6), Q(1, 2), 0], [Q(7, 2), 0, 0])]
    Xb = [Q(5), Q(0), Q(0), Q(1)]
    ex["point-on-baseline"] = scene(
        "point on the line through all camera centres",
        "All four centres on the X-axis and the point on it too: M_p = 0 (Corollary 2, Fig. 2).",
        on_axis, point_views(on_axis, Xb), point_pattern(4), {"rank": 0, "verdict": "degenerate"},
        truth={"points": {"p": vec(Xb)}})

    A, B = [Q(1), Q(2), Q(5), Q(1)], [Q(-1), Q(1, 2), Q(3), Q(1)]
    L = Line3(A, B)
    line_views = [{"lines": {"L": vec(integral(project_line(camera(c), L)))}} for c in cams4]
    ex["line-4view"] = scene(
        "generic 4-view line", "Four exact coimages of one line: M_l (eq. 23) has rank 1 (Lemma 2).",
        cams4, line_views, {"D1": "line:L", "rows": [["line:L"]] * 3}, {"rank": 1, "verdict": "holds"},
        truth={"lines": {"L": [vec(A), vec(B)]}})

    coplanar_centres = [IDENTITY, centred([Q(1, 3), 0, Q(1, 5)], [2, 1, 0]),
                        centred([0, Q(-1, 4), Q(1, 7)], [-1, 3, 0]), centred([Q(1, 6), Q(1, 2), 0], [1, -2, 0])]
    Lz = Line3([Q(1), Q(2), Q(0), Q(1)], [Q(3), Q(-1), Q(0), Q(1)])
    ex["line-coplanar-centres"] = scene(
        "line coplanar with all camera centres",
        "All centres and the line in the plane Z = 0: M_l = 0 (Corollary 4, Fig. 3).",
        coplanar_centres,
        [{"lines": {"L": vec(integral(project_line(camera(c), Lz)))}} for c in coplanar_centres],
        {"D1": "line:L", "rows": [["line:L"]] * 3}, {"rank": 0, "verdict": "degenerate"})

    P = L.point(Q(2, 3), Q(1, 3))  # a point of L
    cams3 = GENERIC[:3]
    lp_views = [{"lines": {"L": vec(integral(project_line(camera(cams3[0]), L)))}}] + [
        {"points": {"p": vec(integral(project_point(camera(c), P)))}} for c in cams3[1:]]
    ex["point-on-line"] = scene(
        "point on a line, 3 views",
        "The line's coimage l_1 in view 1 and images x_2, x_3 of a point on it: M_lp (eq. 33) has rank 2 "
        "(Lemma 3, case (51) of Theorem 1).",
        cams3, lp_views, {"D1": "line:L", "rows": [["point:p"], ["point:p"]]}, {"rank": 2, "verdict": "holds"})

    plane = plane_through([Q(0), Q(0), Q(3), Q(1)], [Q(1), Q(0), Q(4), Q(1)], [Q(0), Q(1), Q(5), Q(1)])
    Xp = [Q(2), Q(1), Q(0), Q(1)]
    Xp[2] = -(plane[0] * Xp[0] + plane[1] * Xp[1] + plane[3]) / plane[2]
    ex["coplanar-plane-row"] = scene(
        "point on a known plane, with the plane row",
        "M_p with the row [π¹x_1, π²] appended (eq. 44, Corollary 5): still rank 1 for a point on the plane.",
        cams4, point_views(cams4, Xp), point_pattern(4), {"rank": 1, "verdict": "holds"}, plane=plane,
        truth={"points": {"p": vec(Xp)}})
    Xoff = [Xp[0], Xp[1], Xp[2] + 1, Q(1)]
    ex["point-off-plane"] = scene(
        "point off the plane, with the plane row",
        "As coplanar-plane-row but the point is one unit off the plane: the plane row raises the rank to 2.",
        cams4, point_views(cams4, Xoff), point_pattern(4), {"rank": 2, "verdict": "violated"}, plane=plane)

    # lines through a point (M_pl, eq. 39, two lines per view as in (49)/(60))
    Xq = [Q(1, 3), Q(1, 2), Q(6), Q(1)]
    dirs = [[Q(1), Q(0), Q(1, 2), Q(0)], [Q(0), Q(1), Q(-1, 3), Q(0)], [Q(1), Q(1), Q(1), Q(0)]]
    pl_views = [{"points": {"p": vec(integral(project_point(camera(cams4[0]), Xq)))}}]
    for k, c in enumerate(cams4[1:]):
        lines = {f"L{j}": vec(integral(project_line(camera(c), Line3(Xq, dirs[(k + j) % 3])))) for j in range(2)}
        pl_views.append({"lines": lines})
    ex["lines-through-point"] = scene(
        "point in view 1, two lines through it in each other view",
        "M_pl (eq. 39) with two coimages per view (the lines need not be the same 3-D line): rank 1 (Lemma 4).",
        cams4, pl_views, {"D1": "point:p", "rows": [["line:L0", "line:L1"]] * 3}, {"rank": 1, "verdict": "holds"})

    # eq. (55): point-line-line-line-point-point, m = 6
    L55 = Line3(Xq, [Q(1), Q(-2), Q(1, 2), Q(0)])
    v55 = [{"points": {"p": vec(integral(project_point(camera(GENERIC[0]), Xq)))}}]
    v55 += [{"lines": {"L": vec(integral(project_line(camera(c), L55)))}} for c in GENERIC[1:4]]
    v55 += [{"points": {"p": vec(integral(project_point(camera(c), Xq)))}} for c in GENERIC[4:6]]
    ex["mixed-eq55"] = scene(
        "the mixed matrix of eq. (55)",
        "x_1; l_2, l_3, l_4 of a line through the point; x_5, x_6: a 9×2 universal M of rank 1 (case (52)).",
        GENERIC, v55, {"D1": "point:p", "rows": [["line:L"]] * 3 + [["point:p"]] * 2},
        {"rank": 1, "verdict": "holds"})

    # eq. (59): line-point-point-point-line, m = 5
    v59 = [{"lines": {"L": vec(integral(project_line(camera(GENERIC[0]), L)))}}]
    v59 += [{"points": {"p": vec(integral(project_point(camera(c), P)))}} for c in GENERIC[1:4]]
    v59 += [{"lines": {"L": vec(integral(project_line(camera(GENERIC[4]), L)))}}]
    ex["mixed-eq59"] = scene(
        "the mixed matrix of eq. (59)",
        "l_1; x_2, x_3, x_4 of a point on the line; l_5: a 10×4 universal M of rank 2 (case (51)).",
        GENERIC[:5], v59, {"D1": "line:L", "rows": [["point:p"]] * 3 + [["line:L"]]},
        {"rank": 2, "verdict": "holds"})

    # Remark 1: a point at infinity; Remark 2: an occluded view
    Xinf = [Q(1), Q(2), Q(3), Q(0)]
    ex["point-at-infinity"] = scene(
        "a point at infinity", "X = [1, 2, 3, 0]: the rank condition is the same (Remark 1): rank(M_p) = 1.",
        cams4, point_views(cams4, Xinf), point_pattern(4), {"rank": 1, "verdict": "holds"})
    occluded = point_views(cams4, X)
    occluded[2] = {}
    ex["points-occluded"] = scene(
        "a point occluded in view 3", "View 3's rows are omitted (Remark 2): rank(M_p) = 1 from views 1, 2, 4.",
        cams4, occluded, {"D1": "point:p", "rows": [["point:p"], [], ["point:p"]]},
        {"rank": 1, "verdict": "holds"})

    # general 3×4 cameras K[R|T] in a world frame that is not camera 1's (normalised by eq. 15)
    K = [[Q(800), Q(1, 2), Q(320)], [Q(0), Q(780), Q(240)], [Q(0), Q(0), Q(1)]]
    world = [{"s": [Q(1, 9), Q(-1, 8), Q(1, 4)], "T": [Q(1, 5), Q(-1), Q(3)]}] + GENERIC[1:4]
    Ps = []
    for c in world:
        cam = camera(c)
        Ps.append([[sum((K[i][k] * cam.P[k][j] for k in range(3)), Q(0)) for j in range(4)] for i in range(3)])
    Xw = [Q(1, 4), Q(1, 3), Q(2), Q(1)]
    general = scene(
        "general 3×4 cameras", "Cameras K[R, T] in a world frame; mvrank moves them to Π₁ = [I, 0] (eq. 15).",
        world, [{"points": {"p": vec(integral(matvec(P_, Xw)))}} for P_ in Ps], point_pattern(4),
        {"rank": 1, "verdict": "holds"}, truth={"points": {"p": vec(Xw)}})
    general["cameras"] = [{"P": [vec(r) for r in P_]} for P_ in Ps]
    ex["points-general-cameras"] = general

    floats = json.loads(json.dumps(ex["points-4view"]))
    floats["name"] = "generic 4-view point, float data"
    floats["description"] = "The generic 4-view point scene written with JSON floats: a float verdict."
    for cam in floats["cameras"]:
        for key in cam:
            cam[key] = _floatify(cam[key])
    for view in floats["views"]:
        view["points"]["p"] = _floatify(view["points"]["p"])
    del floats["ground_truth"]
    ex["points-4view-float"] = floats
    return ex


def _floatify(v):
    if isinstance(v, list):
        return [_floatify(x) for x in v]
    q = Q(v) if isinstance(v, int) else Q(*map(int, v.split("/"))) if "/" in v else Q(int(v))
    return int(q.p) / int(q.q)


def render(obj: Any, indent: str = "") -> str:
    """JSON with one vector or small matrix per line, so that a person can read the file."""
    inner = indent + "  "
    if isinstance(obj, dict):
        items = [f"{inner}{json.dumps(k)}: {render(v, inner)}" for k, v in obj.items()]
        return "{\n" + ",\n".join(items) + "\n" + indent + "}" if items else "{}"
    if isinstance(obj, list) and obj and all(not isinstance(x, dict) for x in obj):
        return json.dumps(obj, ensure_ascii=False)
    if isinstance(obj, list) and obj:
        return "[\n" + ",\n".join(inner + render(x, inner) for x in obj) + "\n" + indent + "]"
    return json.dumps(obj, ensure_ascii=False)


# --- measured images: pixels, noise, and the ways to say what a pixel is (examples/measured/) -----------------

K_PX = [[800, 0, 320], [0, 800, 240], [0, 0, 1]]  # OpenCV's cameraMatrix: fx = fy = 800 px, centre (320, 240)
MEASURED_CAMERAS = [([0.0, 0.0, 0.0], [0.0, 0.0, 5.0]), ([0.02, 0.11, -0.01], [-0.6, 0.05, 5.1]),
                    ([-0.04, -0.09, 0.02], [0.55, -0.1, 4.9]), ([0.08, 0.03, 0.05], [0.1, 0.5, 5.2])]


def _rt(k: int) -> tuple[list[list[float]], list[float]]:
    s, T = MEASURED_CAMERAS[k]
    return [[float(e) for e in row] for row in cayley_rotation(s)], T


def _calibrated(k: int, X: list[float]) -> list[float]:
    R, T = _rt(k)
    y = [sum(R[i][j] * X[j] for j in range(3)) + T[i] for i in range(3)]
    return [y[0] / y[2], y[1] / y[2]]


def _pixel(k: int, X: list[float], rng: Any, sigma: float = 0.5) -> list[float]:
    """The pixel image of X in view k with Gaussian noise of `sigma` px, rounded to 1/1000 px (as a detector
    reports it)."""
    x, y = _calibrated(k, X)
    return [round(800 * x + 320 + rng.gauss(0, sigma), 3), round(800 * y + 240 + rng.gauss(0, sigma), 3)]


def _krt(k: int) -> dict:
    R, T = _rt(k)
    return {"K": K_PX, "R": [[round(e, 12) for e in row] for row in R], "T": T}


def _pixel_P(k: int) -> dict:
    R, T = _rt(k)
    Rt = [R[i] + [T[i]] for i in range(3)]
    return {"P": [[round(sum(K_PX[i][j] * Rt[j][c] for j in range(3)), 9) for c in range(4)] for i in range(3)]}


def measured() -> dict[str, dict]:
    """Float scenes as measured images come: pixels with ~0.5 px of noise, for ``mvrank check --noise-px 1``.
    Their verdicts are in their descriptions (and in `tests/test_units.py`); they carry no `expect` block, which
    states the plain check's result (the float64 tolerance model calls every measured track violated)."""
    import random

    rng = random.Random(20261222)
    X, Y = [0.2, -0.1, 0.3], [0.6, 0.2, 0.1]
    out: dict[str, dict] = {}
    four = {"D1": "point:p", "rows": [["point:p"]] * 3}
    out["krt-points"] = {
        "format": "mvrank-scene/1", "name": "krt-points",
        "description": "A point seen in four views as OpenCV holds them: intrinsics K, rotation R, translation T, "
                       "corners in pixels (noise 0.5 px). mvrank check --noise-px 1: holds.",
        "cameras": [_krt(k) for k in range(4)],
        "views": [{"points": {"p": [*_pixel(k, X, rng), 1]}} for k in range(4)], "pattern": four}
    mismatched = json.loads(json.dumps(out["krt-points"]))
    mismatched["name"] = "krt-points-mismatched"
    mismatched["description"] = ("The same track with view 3's corner replaced by the image of another point. "
                                 "mvrank check --noise-px 1: violated.")
    mismatched["views"][2]["points"]["p"] = [*_pixel(2, Y, rng), 1]
    out["krt-points-mismatched"] = mismatched
    out["two-view-points"] = {
        "format": "mvrank-scene/1", "name": "two-view-points",
        "description": "Two views (K[R|T] as P, in pixels): the epipolar constraint (eq. 18) is the one check. "
                       "mvrank check --noise-px 1: holds, for a mismatch across the epipolar line.",
        "cameras": [_pixel_P(k) for k in range(2)],
        "views": [{"points": {"p": [*_pixel(k, X, rng), 1]}} for k in range(2)],
        "pattern": {"D1": "point:p", "rows": [["point:p"]]}}
    out["calibrated-with-pixels"] = {
        "format": "mvrank-scene/1", "name": "calibrated-with-pixels",
        "description": "{R, T} cameras and calibrated points (K^-1 u): each view's pixels = K says what a pixel is. "
                       "mvrank check --noise-px 1: holds.",
        "cameras": [{"R": _krt(k)["R"], "T": _krt(k)["T"]} for k in range(4)],
        "views": [{"points": {"p": [round(c, 12) for c in _inverse_K(_pixel(k, X, rng))]}, "pixels": K_PX}
                  for k in range(4)],
        "pattern": four}
    no_scale = json.loads(json.dumps(out["calibrated-with-pixels"]))
    for view in no_scale["views"]:
        del view["pixels"]
    no_scale["name"] = "calibrated-no-pixels"
    no_scale["description"] = ("The same calibrated points without pixels: their size in pixels is unknown. "
                               "mvrank check --noise-px 1: refused (exit 2), naming cameras[0].K and "
                               "views[0].pixels.")
    out["calibrated-no-pixels"] = no_scale
    A, B = [0.1, -0.6, 0.3], [-0.05, 0.6, 0.1]  # across the baselines: preimage planes at wide angles
    views = []
    for k, (t0, t1) in enumerate([(0.05, 0.9), (0.2, 0.95), (0.0, 0.7)]):
        ends = [_pixel(k, [A[i] + t * (B[i] - A[i]) for i in range(3)], rng) for t in (t0, t1)]
        a, b = [*ends[0], 1.0], [*ends[1], 1.0]
        coimage = [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
        views.append({"lines": {"L": coimage}, "segments": {"L": ends}})
    out["line-segments"] = {
        "format": "mvrank-scene/1", "name": "line-segments",
        "description": "A line seen in three views as detected segments (endpoints in pixels, noise 0.5 px), cameras "
                       "P = K[R|T] in pixels; the coimage is the cross product of the endpoints. M_l (eq. 23). "
                       "mvrank check --noise-px 1: holds.",
        "cameras": [_pixel_P(k) for k in range(3)], "views": views,
        "pattern": {"D1": "line:L", "rows": [["line:L"], ["line:L"]]}}
    return out


def _inverse_K(u: list[float]) -> list[float]:
    return [(u[0] - 320) / 800, (u[1] - 240) / 800, 1.0]


def main() -> int:
    for name, obj in examples().items():
        (HERE / f"{name}.json").write_text(render(obj) + "\n", encoding="utf-8")
        print(f"wrote examples/{name}.json", file=sys.stderr)
    (HERE / "measured").mkdir(exist_ok=True)
    for name, obj in measured().items():
        (HERE / "measured" / f"{name}.json").write_text(render(obj) + "\n", encoding="utf-8")
        print(f"wrote examples/measured/{name}.json", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
