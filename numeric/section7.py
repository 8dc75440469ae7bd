"""Section 7.1's simulation: four cubes, four views, point and line noise, four methods compared.

The setup follows the paper's text: field of view 90° on 500 × 500 images (focal length f = 250 px, everything in
units of f); four cubes of edge 30, 40, 60 and 80 whose corners lie at depths 75 … 350; views 2, 3, 4 relative to
view 1 by an XX-motion (translation along X, rotation about X) of −10° and 20 units, a YY-motion of 10°/20 and a
YY-motion of −10°/20; Gaussian noise of σ px on every image point and a rotation of every line's coimage by a
Gaussian angle of σ_l degrees about a random axis orthogonal to it ("perturbed in a random direction of a random
angle"), in every view; point noise 0 … 5 px with line noise 0 … 1° in proportion (the text; Fig. 13's caption pairs
5 px with 0.5°, see `LINE_DEG_AT_5PX`).

What the text leaves open, chosen here and stated: the cubes' placement and orientation (`CUBES`, one fixed
orientation, checked to keep every corner in every image), the sign of each translation (+20 along the axis),
(R_i, T_i) as the paper's Π_i = [R_i, T_i] (X_i = R_i X + T_i), the line images as the coimages of the cube edges
(each edge observed once per view and shared by its two corners, so each corner has three incident lines), and α as
the vector of depths λ_1^j / λ_1^1 (the scale Algorithm 1 fixes).

Methods (`METHODS`), all from the same initialisation (the eight-point motion of views 1, 2 and its depths α_0):
``eight-point`` (pairwise 1–i for the motions, views 1–2 for the structure), ``points`` (Algorithm 1 without line
rows), ``mixed`` (Algorithm 1), ``bundle`` (`mvrank.numeric.bundle`: reprojection error of points and of the edges'
corner endpoints to the observed lines, started from α_0 and the first round of Algorithm 1's points-only motions).

Each trial draws its noise from its own generator, seeded by (seed, level, trial): the results do not depend on the
number of workers or on the order trials run in.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from mvrank.errors import InputError
from mvrank.numeric.bundle import bundle_adjust
from mvrank.numeric.eightpoint import eight_point
from mvrank.numeric.reconstruct import Features, algorithm_1_batch, features, initial_depths

FOCAL_PX = 250.0  # 500 px across a 90° field of view: f = 250 / tan 45°
HALF_WIDTH_PX = 250.0
LEVELS_PX = (0.0, 1.0, 2.0, 3.0, 4.0, 5.0)
LINE_DEG_AT_5PX = 1.0  # "noise level on the point features from 0 pixel to 5 pixels and ... line features from 0
# degree to 1 degrees"; Fig. 13's caption shows 5 px with 0.5°: the text's pairing is the default
METHODS = ("eight-point", "points", "mixed", "bundle")
MEASURES = ("rotation", "translation", "structure")
FORMAT = "mvrank-section-7/1"

#: (edge, centre) of the four cubes, in units of the focal length; every cube is turned by `CUBE_ROTATION`
CUBES: tuple[tuple[float, tuple[float, float, float]], ...] = (
    (30.0, (-22.0, -18.0, 0.0)),
    (40.0, (38.0, -30.0, 0.0)),
    (60.0, (-62.0, 42.0, 0.0)),
    (80.0, (75.0, 55.0, 0.0)),
)
NEAREST, FARTHEST = 75.0, 350.0


def rotation(axis: str, degrees: float) -> np.ndarray:
    """The rotation by `degrees` about the X, Y or Z axis."""
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    return {"X": np.array([[1, 0, 0], [0, c, -s], [0, s, c]]),
            "Y": np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
            "Z": np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])}[axis].astype(float)


CUBE_ROTATION = rotation("Y", 25.0) @ rotation("X", 20.0)

#: (name, rotation axis, degrees, translation axis, units) of views 2, 3, 4 relative to view 1
MOTIONS = (("XX", "X", -10.0, 0, 20.0), ("YY", "Y", 10.0, 1, 20.0), ("YY", "Y", -10.0, 1, 20.0))

#: the 12 edges of a cube whose corners are numbered by bits (x, y, z) = (k & 1, k >> 1 & 1, k >> 2 & 1)
CUBE_EDGES = tuple((a, a | bit) for a in range(8) for bit in (1, 2, 4) if not a & bit)


@dataclass(frozen=True)
class Scene:
    """The true structure and motion: corners X (n × 3, frame of view 1), motions (R_i, T_i) of views 2 … m,
    edges as pairs of corner indices, and each corner's incident edges."""

    corners: np.ndarray
    motions: tuple[tuple[np.ndarray, np.ndarray], ...]
    edges: tuple[tuple[int, int], ...]
    incidence: tuple[tuple[int, ...], ...]

    @property
    def depths(self) -> np.ndarray:
        """α: λ_1^j / λ_1^1 (depths in view 1, scale of the first corner)."""
        z = self.corners[:, 2]
        return z / z[0]

    def camera_points(self, i: int) -> np.ndarray:
        """The corners in the frame of view i (1-based)."""
        if i == 1:
            return self.corners
        R, T = self.motions[i - 2]
        return self.corners @ R.T + T

    def images(self) -> np.ndarray:
        """x_i^j = X_i / Z_i (m × n × 3)."""
        return np.stack([(X := self.camera_points(i)) / X[:, 2:3] for i in range(1, len(self.motions) + 2)])

    def coimages(self, x: np.ndarray | None = None) -> np.ndarray:
        """The edges' coimages x_a × x_b, unit length (m × edges × 3), from the true images (or `x`)."""
        x = self.images() if x is None else x
        a, b = np.array(self.edges).T
        l = np.cross(x[:, a], x[:, b])
        return l / np.linalg.norm(l, axis=-1, keepdims=True)


def setup() -> dict[str, Any]:
    """The experiment's fixed parameters, for the JSON."""
    scene = paper_scene()
    return {"focal_px": FOCAL_PX, "image_px": 2 * HALF_WIDTH_PX, "field_of_view_deg": 90.0,
            "cubes": [{"edge": e, "centre": list(map(float, c))} for e, c in CUBES],
            "cube_rotation": CUBE_ROTATION.tolist(), "depth_range": [float(scene.corners[:, 2].min()),
                                                                     float(scene.corners[:, 2].max())],
            "motions": [{"name": name, "rotation_axis": ra, "rotation_deg": deg, "translation": t.tolist()}
                        for (name, ra, deg, _, _), (_, t) in zip(MOTIONS, scene.motions, strict=True)],
            "epsilon": EPSILON, "max_iterations": MAX_ITERATIONS, "bundle_tolerance": BUNDLE_TOLERANCE,
            "bundle_evaluations": BUNDLE_EVALUATIONS,
            "points": len(scene.corners), "lines_per_view": len(scene.edges)}


def paper_scene() -> Scene:
    """The four cubes and three motions of Section 7.1 (corner depths exactly 75 … 350, every corner in view)."""
    unit = np.array([[(k & 1) - 0.5, (k >> 1 & 1) - 0.5, (k >> 2 & 1) - 0.5] for k in range(8)]) @ CUBE_ROTATION.T
    blocks = []
    for edge, (cx, cy, _) in CUBES:
        blocks.append(unit * edge + [cx, cy, 0.0])
    z_near = NEAREST - blocks[0][:, 2].min()
    z_far = FARTHEST - blocks[-1][:, 2].max()
    zs = np.linspace(z_near, z_far, len(blocks))
    corners = np.concatenate([b + [0.0, 0.0, z] for b, z in zip(blocks, zs, strict=True)])
    edges, incidence = [], [[] for _ in range(len(corners))]
    for c in range(len(CUBES)):
        for a, b in CUBE_EDGES:
            incidence[8 * c + a].append(len(edges))
            incidence[8 * c + b].append(len(edges))
            edges.append((8 * c + a, 8 * c + b))
    motions = []
    for _, raxis, deg, taxis, units in MOTIONS:
        T = np.zeros(3)
        T[taxis] = units
        motions.append((rotation(raxis, deg), T))
    scene = Scene(corners, tuple(motions), tuple(edges), tuple(tuple(i) for i in incidence))
    x = scene.images()
    worst = float(np.abs(x[..., :2]).max() * FOCAL_PX)
    if worst > HALF_WIDTH_PX or scene.corners[:, 2].min() < NEAREST - 1e-9:
        raise ValueError(f"the cubes leave the image ({worst:.0f} px from the centre): change CUBES")
    return scene


def observe(scene: Scene, point_px: float, line_deg: float, rng: np.random.Generator) -> Features:
    """Noisy observations: x + (n_u, n_v, 0)/f with n ~ N(0, point_px²), and each coimage l tilted towards a
    uniformly random direction w ⊥ l by an angle θ ~ N(0, line_deg²): l' = cos θ l + sin θ w."""
    x = scene.images()
    noisy = x.copy()
    noisy[..., :2] += rng.normal(0.0, point_px, size=x[..., :2].shape) / FOCAL_PX
    l = scene.coimages(x)
    g = rng.normal(size=l.shape)
    w = g - np.sum(g * l, axis=-1, keepdims=True) * l
    w /= np.linalg.norm(w, axis=-1, keepdims=True)
    theta = np.radians(rng.normal(0.0, line_deg, size=l.shape[:-1]))[..., None]
    return features(noisy, np.cos(theta) * l + np.sin(theta) * w, scene.incidence)


# --- error measures (Section 7.1) ------------------------------------------------------------------------------


def rotation_error(R: np.ndarray, R_hat: np.ndarray) -> float:
    """arccos((tr(R R̂ᵀ) − 1)/2) in degrees, computed as 2 arcsin(‖R − R̂‖_F / (2√2)) — the same angle
    (‖R − R̂‖_F² = 2(3 − tr(R R̂ᵀ)) = 8 sin²(θ/2)), without arccos's loss of half the digits near 0."""
    return math.degrees(2.0 * math.asin(min(1.0, float(np.linalg.norm(R - R_hat)) / (2.0 * math.sqrt(2.0)))))


def translation_error(T: np.ndarray, T_hat: np.ndarray) -> float:
    """The angle between T and T̂ in degrees (atan2(‖T × T̂‖, T · T̂): accurate near 0 and 180°)."""
    return math.degrees(math.atan2(float(np.linalg.norm(np.cross(T, T_hat))), float(T @ T_hat)))


def structure_error(alpha: np.ndarray, alpha_hat: np.ndarray) -> float:
    """‖α − α̂‖ / ‖α‖ in percent."""
    return float(100.0 * np.linalg.norm(alpha - alpha_hat) / np.linalg.norm(alpha))


def errors(scene: Scene, motions: Sequence[tuple[np.ndarray, np.ndarray]], depths: np.ndarray) -> dict[str, Any]:
    """The three measures for estimated motions of views 2 … m and depths α̂ (λ_1^1 = 1); an estimate with a
    non-finite entry raises `InputError` (it is recorded as a failure, not as an error value)."""
    if not (np.all(np.isfinite(depths)) and all(np.all(np.isfinite(R)) and np.all(np.isfinite(T)) for R, T in motions)):
        raise InputError("estimate", "the method returned non-finite numbers")
    return {"rotation": [rotation_error(R, Rh) for (R, _), (Rh, _) in zip(scene.motions, motions, strict=True)],
            "translation": [translation_error(T, Th) for (_, T), (_, Th) in zip(scene.motions, motions, strict=True)],
            "structure": structure_error(scene.depths, np.asarray(depths) / depths[0])}


# --- one trial --------------------------------------------------------------------------------------------------


#: in the experiment: Algorithm 1's stopping rule ε (step 5) and round cap; the bundle adjustment's tolerance and cap
EPSILON, MAX_ITERATIONS, BUNDLE_TOLERANCE, BUNDLE_EVALUATIONS = 1e-6, 200, 1e-6, 30


def run_methods(scene: Scene, observed: Sequence[Features], methods: Sequence[str] = METHODS,
                epsilon: float = EPSILON, max_iterations: int = MAX_ITERATIONS) -> list[dict[str, dict[str, Any]]]:
    """Every method on each set of observations (Algorithm 1 batched over them); a method that fails on one records
    the reason (``failed``) there."""
    unknown = [name for name in methods if name not in METHODS]
    if unknown:
        raise ValueError(f"unknown method {unknown[0]!r}; choose from {', '.join(METHODS)}")
    out: list[dict[str, dict[str, Any]]] = [{} for _ in observed]
    starts: dict[int, tuple[Any, np.ndarray]] = {}
    for k, f in enumerate(observed):
        try:
            init = eight_point(f.points[0], f.points[1])
            starts[k] = (init, initial_depths(f, init))
        except InputError as exc:
            out[k] = {name: {"failed": f"initialisation: {exc}"} for name in methods}
    ok = sorted(starts)
    batches = {name: [(observed[k], name == "mixed", starts[k][1]) for k in ok] for name in ("points", "mixed")
               if name in methods}
    if "bundle" in methods:  # its start: α_0 and the first round of Algorithm 1 on the points (steps 2–4 once)
        first = algorithm_1_batch([(observed[k], False, starts[k][1]) for k in ok], max_iterations=1)
    solved = {name: algorithm_1_batch(problems, epsilon=epsilon, max_iterations=max_iterations)
              for name, problems in batches.items()}
    for pos, k in enumerate(ok):
        f, (init, alpha0) = observed[k], starts[k]
        for name in methods:
            try:
                if name == "eight-point":
                    pair = [init] + [eight_point(f.points[0], f.points[i]) for i in range(2, f.views)]
                    rec: dict[str, Any] = errors(scene, [(p.R, p.T) for p in pair], alpha0)
                elif name in ("points", "mixed"):
                    r = solved[name][pos]
                    if isinstance(r, InputError):
                        raise r
                    rec = errors(scene, r.motions, r.depths)
                    rec.update(iterations=r.iterations, converged=r.converged)
                else:
                    start = first[pos]
                    if isinstance(start, InputError):
                        raise start
                    b = bundle_adjust(f, start.motions, start.depths, BUNDLE_EVALUATIONS, BUNDLE_TOLERANCE)
                    rec = errors(scene, b.motions, b.depths)
                    rec.update(iterations=b.evaluations, converged=b.converged)
            except InputError as exc:
                rec = {"failed": str(exc)}
            out[k][name] = rec
    return out


def line_noise(point_px: float, line_deg_at_5px: float = LINE_DEG_AT_5PX) -> float:
    return point_px / 5.0 * line_deg_at_5px


def trial(seed: int, level: int, index: int, levels: Sequence[float] = LEVELS_PX,
          line_deg_at_5px: float = LINE_DEG_AT_5PX, methods: Sequence[str] = METHODS,
          scene: Scene | None = None) -> dict[str, Any]:
    """Trial `index` at noise level `levels[level]`, with the generator seeded by (seed, level, index)."""
    return trials(seed, [(level, index)], levels, line_deg_at_5px, methods, scene)[0]


def trials(seed: int, pairs: Sequence[tuple[int, int]], levels: Sequence[float] = LEVELS_PX,
           line_deg_at_5px: float = LINE_DEG_AT_5PX, methods: Sequence[str] = METHODS,
           scene: Scene | None = None) -> list[dict[str, Any]]:
    """The trials (level, index) of `pairs`, each with its own generator seeded by (seed, level, index): the
    record of a trial does not depend on which other trials run beside it."""
    scene = paper_scene() if scene is None else scene
    observed, meta = [], []
    for level, index in pairs:
        px = float(levels[level])
        rng = np.random.default_rng([seed, level, index])
        observed.append(observe(scene, px, line_noise(px, line_deg_at_5px), rng))
        meta.append({"level": level, "trial": index, "point_px": px, "line_deg": line_noise(px, line_deg_at_5px)})
    return [{**m, "methods": r} for m, r in zip(meta, run_methods(scene, observed, methods), strict=True)]


def _chunk(job: tuple[int, Sequence[tuple[int, int]], Sequence[float], float, Sequence[str]]) -> list[dict[str, Any]]:
    from threadpoolctl import threadpool_limits

    seed, pairs, levels, line_deg, methods = job
    with threadpool_limits(1):  # small matrices: BLAS threads only contend (several times slower with 2 workers)
        return trials(seed, pairs, levels, line_deg, methods)


def run(trials: int, seed: int = 0, workers: int = 1, levels: Sequence[float] = LEVELS_PX,
        line_deg_at_5px: float = LINE_DEG_AT_5PX, methods: Sequence[str] = METHODS,
        progress: Callable[[int], None] | None = None, chunk: int = 25) -> list[dict[str, Any]]:
    """`trials` trials at every level, in (level, trial) order whatever `workers` is; `progress(k)` after each
    finished chunk of k trials."""
    if trials < 1:
        raise ValueError(f"trials must be at least 1, got {trials}")
    if workers < 1:
        raise ValueError(f"workers must be at least 1, got {workers}")
    pairs = [(lv, t) for lv in range(len(levels)) for t in range(trials)]
    jobs = [(seed, pairs[k:k + chunk], tuple(levels), line_deg_at_5px, tuple(methods))
            for k in range(0, len(pairs), chunk)]
    results: list[dict[str, Any]] = []
    if workers == 1:
        for job in jobs:
            results += _chunk(job)
            if progress:
                progress(len(job[1]))
        return results
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn")) as pool:
        for part, job in zip(pool.map(_chunk, jobs), jobs, strict=True):
            results += part
            if progress:
                progress(len(job[1]))
    return results


# --- summaries ------------------------------------------------------------------------------------------------


def series(records: Iterable[dict[str, Any]], method: str, measure: str, motion: int | None = None,
           level: int | None = None) -> np.ndarray:
    """The values of one measure of one method (motion index 0 = views 1–2 for rotation/translation)."""
    out = []
    for r in records:
        if level is not None and r["level"] != level:
            continue
        rec = r["methods"].get(method, {})
        if "failed" in rec or measure not in rec:
            continue
        v = rec[measure]
        out.append(v[motion or 0] if isinstance(v, list) else v)
    return np.array(out, dtype=float)


def summary(records: Sequence[dict[str, Any]], levels: Sequence[float] = LEVELS_PX,
            methods: Sequence[str] = METHODS) -> dict[str, Any]:
    """Median and quartiles of every measure per method and level (rotation and translation per motion 1–i),
    with the count of failed and of unconverged runs."""
    m = len(paper_scene().motions)
    out: dict[str, Any] = {}
    for name in methods:
        per: list[dict[str, Any]] = []
        for lv in range(len(levels)):
            rows = [r for r in records if r["level"] == lv]
            cell: dict[str, Any] = {"point_px": levels[lv], "trials": len(rows),
                                    "failed": sum("failed" in r["methods"][name] for r in rows),
                                    "unconverged": sum(r["methods"][name].get("converged") is False for r in rows)}
            for measure in MEASURES:
                motions = range(m) if measure != "structure" else [None]
                for k in motions:
                    v = series(rows, name, measure, k)
                    key = measure if k is None else f"{measure}-1-{k + 2}"
                    quartiles = [float(q) for q in np.percentile(v, [25, 50, 75])] if len(v) else None
                    cell[key] = dict(zip(("q1", "median", "q3"), quartiles, strict=True)) if quartiles else None
            per.append(cell)
        out[name] = per
    return out
