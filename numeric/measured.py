"""Verdicts on measured images: do these features correspond, within a stated image noise? (Remark 2)

On exact data the rank of M decides (Theorem 1). On measured images every M has full rank, and its singular
values depend on the image coordinates and on the world frame; they say nothing in pixels. So the test asks the
question in pixels: **how far must the measured features move for the rank condition to hold exactly?**

Rank deficiency of M has a geometric reading (M = W·B: the rows of M are the planes D_i^⊥Π_i through the
features, restricted by B = diag(D_1, 1) to the preimage of view 1's feature):

- D_1 = x_1, any rows (case 52), and D_1 = l̂_1 with a point row (case 51): rank(M) ≤ bound iff one point X
  (on the ray of x_1, or in the preimage plane of l_1) lies on every plane: each corner x_i is the image of X,
  and each line passes through the image of X;
- D_1 = l̂_1 with line rows only (case 52): iff one line L lies on every plane: each line is the image of L.

The **best rank-deficient fit** minimises the sum of squared pixel distances between the measurements and such
features: for a corner, its offset from the image of X (two components); for a segment (endpoints e_0, e_1) of a
line through the image of X, the distances of e_0 and e_1 to the best line through that image (two components,
one angle fitted); for a segment of the image of L, the distances of e_0 and e_1 to it (two components). The fit
starts from the kernel of M (Comment 1: [λ_1, 1]ᵀ gives the depth, X = (λ_1x_1, 1); for D_1 = l̂_1 the kernel
beyond [l_1, 0] gives the point, or two points of L) and is refined by Levenberg–Marquardt over all tracks of
the same shape at once (Jacobians by complex-step differentiation, exact to rounding).

**Noise model** (`NoiseModel`): every pixel coordinate of a corner and of a segment endpoint carries independent
Gaussian error of standard deviation σ = `noise_px`. Then the minimum divided by σ² follows, to first order, the
χ² law with n − p degrees of freedom (n measured components, p fitted parameters: 3 for X plus one angle per
segment, 4 for L). The verdict:

- `violated`: the statistic exceeds the upper-α quantile (α = `alpha`, the false-alarm level: a true track is
  called violated with probability α when the model is right);
- `holds`: it does not, and the geometry could have seen a mismatch: in every observation a displacement of
  `detect_px` pixels or more (in any direction the hypothesis does not absorb) would raise the statistic above
  the threshold with probability ≥ `power` (the minimal detectable bias of Baarda's reliability theory,
  σ·√(λ₀/ρ), ρ the redundancy of that observation's block of I − J(JᵀJ)⁻¹Jᵀ);
- `undecided`: it does not, and some observation's minimal detectable bias exceeds `detect_px` — near-degenerate
  geometry (a point near an epipole, lines whose planes meet at small angles, zero degrees of freedom), or a fit
  that did not converge. The evidence names the observation and its bias.

The statistic is a sum of squared pixel distances, so the verdict is the same in any image coordinates (given
the map to pixels, the scene's ``views[i].pixels``) and in any world frame (projective changes of frame move X
and the cameras together): up to rounding, and the tests check it to the last track.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from mvrank.errors import InputError
from mvrank.geometry import hat
from mvrank.numeric import chisquare

DEFAULT_NOISE_PX = 1.0
DEFAULT_ALPHA = 1e-3
DETECT_FACTOR = 30.0  # the default detect_px is this many noise_px
DEFAULT_POWER = 0.8
MAX_ITERATIONS = 2000
STEP = 1e-20  # the complex step
GTOL = 1e-7

Hypothesis = Literal["point", "line"]


@dataclass(frozen=True)
class NoiseModel:
    """The stated image noise and the test's levels (see the module docstring)."""

    noise_px: float = DEFAULT_NOISE_PX
    alpha: float = DEFAULT_ALPHA
    detect_px: float | None = None  # None: DETECT_FACTOR × noise_px
    power: float = DEFAULT_POWER

    def __post_init__(self) -> None:
        if not (math.isfinite(self.noise_px) and self.noise_px > 0):
            raise ValueError(f"noise_px: expected a positive number of pixels, got {self.noise_px!r}")
        if not 0 < self.alpha < 1:
            raise ValueError(f"alpha: expected a false-alarm level in (0, 1), got {self.alpha!r}")
        if self.detect_px is not None and not (math.isfinite(self.detect_px) and self.detect_px > 0):
            raise ValueError(f"detect_px: expected a positive number of pixels, got {self.detect_px!r}")
        if not 0 < self.power < 1:
            raise ValueError(f"power: expected a probability in (0, 1), got {self.power!r}")

    @property
    def detect(self) -> float:
        return DETECT_FACTOR * self.noise_px if self.detect_px is None else self.detect_px

    def to_json(self) -> dict[str, float]:
        return {"noise_px": self.noise_px, "alpha": self.alpha, "detect_px": self.detect, "power": self.power}

    @classmethod
    def from_options(cls, noise_px: float | None, alpha: float | None, detect_px: float | None) -> NoiseModel:
        """The model of the command-line options (None: the default); a bad value raises `ValueError` worded for
        the option, e.g. ``--noise-px: expected a positive number of pixels, got -1.0``."""
        try:
            return cls(DEFAULT_NOISE_PX if noise_px is None else noise_px,
                       DEFAULT_ALPHA if alpha is None else alpha, detect_px)
        except ValueError as exc:  # "noise_px: expected …" → "--noise-px: expected …"
            name, what = str(exc).split(": ", 1)
            raise ValueError(f"--{name.replace('_', '-')}: {what}") from None


@dataclass
class Track:
    """One set of measured features under one hypothesis, ready for the fit.

    `cameras[k]` is the pixel camera (3×4, the map to pixels times Π_i) of observation k, `kinds[k]` is
    ``"corner"`` or ``"segment"``, `data[k]` holds a corner in row 0 or a segment's endpoints in rows 0 and 1
    (pixels), `views[k]` the scene view (0-based) of observation k, `start` the fit's start from the kernel of M
    (a 4-vector X, or two 4-vectors spanning L) in the cameras' frame.
    """

    hypothesis: Hypothesis
    cameras: np.ndarray
    kinds: tuple[str, ...]
    data: np.ndarray
    views: tuple[int, ...]
    start: np.ndarray
    label: str = ""


@dataclass
class Result:
    """The verdict on one track and its evidence."""

    verdict: str
    statistic: float
    dof: int
    threshold: float
    log10_p: float
    rms_px: float
    max_px: float
    detectable_px: list[float]
    weakest: int | None  # the observation with the largest minimal detectable bias
    iterations: int
    converged: bool
    estimate: list[list[float]]
    reason: str
    views: tuple[int, ...] = ()
    kinds: tuple[str, ...] = ()
    model: NoiseModel = field(default_factory=NoiseModel)

    @property
    def p_value(self) -> float:
        return 10.0 ** self.log10_p

    def to_json(self) -> dict[str, Any]:
        return {
            "method": "noise-model",
            "precision": "float",
            **self.model.to_json(),
            "statistic": report_float(self.statistic),
            "dof": self.dof,
            "threshold": report_float(self.threshold),
            "log10_p": report_float(self.log10_p),
            "rms_px": report_float(self.rms_px),
            "max_px": report_float(self.max_px),
            "detectable_px": [report_float(b) for b in self.detectable_px],
            "observations": [{"view": v, "kind": k} for v, k in zip(self.views, self.kinds, strict=True)],
            "weakest_observation": self.weakest,
            "iterations": self.iterations,
            "converged": self.converged,
            "estimate": [[report_float(c) for c in row] for row in self.estimate],
            "reason": self.reason,
        }


def report_float(x: float) -> float | None:
    """Floats in reports: 12 significant digits (the last bits depend on the BLAS), None for infinity."""
    if not math.isfinite(x):
        return None
    return float(f"{x:.12g}")


# --- from a scene -------------------------------------------------------------------------------------------


def track_of_scene(scene: Any) -> Track:
    """The `Track` of a `mvrank.scene.Scene`: pixel cameras, measurements in pixels, the start from M's kernel.

    Everything is first moved to pixels (the scene's ``views[i].pixels``) and to a canonical world frame fixed by
    the first two pixel cameras (`canonical_cameras`), and M (eq. 50) is built there from the pixel features: so
    the start, and with it the whole fit, is the same (to rounding) whatever image coordinates and world frame
    the scene was written in. Raises `InputError` naming the field when the noise model cannot be stated: a line
    without measured endpoints (``views[i].segments``), a plane row (53), which the model does not cover, or a
    view whose image coordinates cannot be read in pixels (calibrated coordinates without ``cameras[i].K`` or
    ``views[i].pixels``: `mvrank.scene.Scene.pixel_scale_problem`).
    """
    from mvrank.geometry import Camera
    from mvrank.matrix import Feature
    from mvrank.numeric.floatrank import float_matrix

    if scene.plane is not None:
        raise InputError("plane", "the noise model does not cover the plane row (53); check this scene without a "
                                  "noise model")
    used = [0] + [k + 1 for k, group in enumerate(scene.rows) if group]
    for view in used:  # pixels only where the scene says what a pixel is (`Scene.pixel_scale_problem`): no guess
        problem = scene.pixel_scale_problem(view)
        if problem is not None:
            raise problem
    pix = [np.eye(3) if A is None else np.array([[float(e) for e in row] for row in A]) for A in
           (scene.pixels or [None] * scene.m)]
    cams = canonical_cameras([pix[i] @ np.array([[float(e) for e in row] for row in c.P])
                              for i, c in enumerate(scene.cameras)])
    features = [(0, scene.d1_name, scene.d1)] + [
        (k + 1, name, f) for k, (names, group) in enumerate(zip(scene.row_names, scene.rows, strict=True))
        for name, f in zip(names, group, strict=True)]
    only_lines = scene.d1.kind == "line" and all(f.kind == "line" for group in scene.rows for f in group)
    hypothesis: Hypothesis = "line" if only_lines else "point"
    cameras, kinds, data, views, in_pixels = [], [], [], [], []
    for view, name, f in features:
        cameras.append(cams[view])
        views.append(view)
        if f.kind == "point":
            kinds.append("corner")
            x = pix[view] @ np.array([float(c) for c in f.vector])
            data.append([x[:2] / x[2], [0.0, 0.0]])
            in_pixels.append(Feature("point", list(x / np.linalg.norm(x))))
            continue
        ends = scene.segments[view].get(name) if scene.segments else None
        if ends is None:
            raise InputError(f"views[{view}].segments.{name}", "missing: the noise model measures a line by its "
                                                               "endpoints (pixels); give them as [[x0, y0], [x1, y1]]")
        kinds.append("segment")
        e = [pix[view] @ np.array([float(c) for c in end]) for end in ends]
        e = [v / v[2] for v in e]
        data.append([e[0][:2], e[1][:2]])
        l = np.cross(e[0], e[1])
        in_pixels.append(Feature("line", list(l / np.linalg.norm(l))))
    d1 = in_pixels[0]
    rows, k = [], 1
    for group in scene.rows:
        rows.append(in_pixels[k:k + len(group)])
        k += len(group)
    motions = [Camera.from_P(c.tolist()) for c in cams[1:]]
    M, _ = float_matrix(d1, rows, motions)
    start = _start(np.array(M, dtype=float), np.array(d1.vector), d1.kind, hypothesis)
    return Track(hypothesis, np.array(cameras), tuple(kinds), np.array(data, dtype=float), tuple(views), start,
                 scene.name)


def canonical_cameras(cameras: Sequence[np.ndarray]) -> list[np.ndarray]:
    """The cameras in a world frame fixed by the first two: Π_1 = [I, 0] (eq. 15), and of the frames that keep
    it (Π ↦ Π[[I, 0], [v, s]]) the one where Π_2 = [R_2, T_2] has ‖T_2‖ = 1 and R_2 nearest 0 (v = −T_2ᵀR_2/‖T_2‖²);
    each camera scaled to unit norm. Any projective change of world frame, and any scaling of a camera, gives the
    same cameras (up to rounding and the sign of each camera)."""
    from mvrank.geometry import Camera, reference_frame

    Ps = [np.asarray(P, dtype=float) / np.linalg.norm(P) for P in cameras]
    frame = reference_frame(Camera.from_P(Ps[0].tolist()))
    H = np.array(frame.H, dtype=float)
    if len(Ps) > 1:
        P2 = Ps[1] @ H
        R2, T2 = P2[:, :3], P2[:, 3]
        t = float(T2 @ T2)
        if t > 1e-24 * float(np.sum(R2 * R2)):
            K = np.eye(4)
            K[3, :3] = -(T2 @ R2) / t
            K[3, 3] = 1.0 / math.sqrt(t)
            H = H @ K
    out = []
    for P in Ps:
        Q = P @ H
        out.append(Q / np.linalg.norm(Q))
    return out


def _start(M: np.ndarray, d1: np.ndarray, kind: str, hypothesis: Hypothesis) -> np.ndarray:
    """The point X (or two points of L) from the kernel of M = W·diag(D_1, 1) (Comment 1)."""
    if not np.all(np.isfinite(M)):
        raise InputError("scene", "M has entries beyond the float64 range")
    _, _, vh = np.linalg.svd(M)
    if kind == "point":  # kernel [λ_1, 1]: X = (λ_1 x_1, 1), written (v_0 x_1, v_1) so that v_1 = 0 is allowed
        v = vh[-1]
        return _unit(np.array([*(v[0] * d1), v[1]]))
    B = np.zeros((4, 4))
    B[:3, :3] = hat(list(d1))
    B[3, 3] = 1.0
    need = 1 if hypothesis == "point" else 2
    K = vh[-(need + 1):].T  # the kernel: [l_1, 0] (killed by B) and `need` more directions
    a = K.T @ np.array([*d1, 0.0])
    _, _, w = np.linalg.svd(a[None, :])
    rest = K @ w[1:].T  # the directions of the kernel orthogonal to [l_1, 0]
    pts = (B @ rest).T
    if hypothesis == "point":
        return _unit(pts[0])
    q, _ = np.linalg.qr(pts.T)
    return q.T


def _unit(v: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v)
    return v / n if n > 0 else v


# --- the fit, batched over tracks of one shape ---------------------------------------------------------------


class _Group:
    """N tracks of the same hypothesis and observation kinds: state, residuals, Jacobian, steps."""

    def __init__(self, tracks: Sequence[Track]) -> None:
        first = tracks[0]
        self.hypothesis = first.hypothesis
        self.kinds = first.kinds
        # each track in a frame where its start is (0, 0, 0, 1) at unit distance from the first camera's centre
        # (X = F Y): the same minimum in pixels, and steps of the same size in every direction
        self.F = np.stack([_conditioning(t.start, t.cameras[0]) for t in tracks])  # (N, 4, 4)
        P = np.stack([t.cameras for t in tracks]) @ self.F[:, None]  # (N, K, 3, 4)
        self.P = P / np.linalg.norm(P, axis=(2, 3), keepdims=True)
        self.data = np.stack([t.data for t in tracks])  # (N, K, 2, 2)
        self.seg = np.array([k == "segment" for k in self.kinds])
        self.n = len(tracks)
        starts = np.linalg.solve(self.F[:, None], np.stack([np.atleast_2d(t.start) for t in tracks])[..., None])[..., 0]
        if self.hypothesis == "point":
            X = starts[:, 0]
            self.X = X / np.linalg.norm(X, axis=1, keepdims=True)
            self.theta = self._start_angles()
            self.p = 3 + int(self.seg.sum())
        else:
            q, _ = np.linalg.qr(np.transpose(starts, (0, 2, 1)))
            self.AB = np.transpose(_span_basis(np.einsum("nik,njk->nij", q, q), 2), (0, 2, 1))  # (N, 2, 4)
            self.p = 4
        self._basis()

    def _start_angles(self) -> np.ndarray:
        d = self.data[:, self.seg, 1, :] - self.data[:, self.seg, 0, :]  # (N, S, 2) segment directions
        return np.arctan2(d[..., 0], -d[..., 1])  # the normal (−d_y, d_x) as (cos θ, sin θ)

    def _basis(self) -> None:
        """The tangent directions: the complement of X (N, 4, 3), or of span(A, B) (N, 4, 2), each a basis chosen
        from the subspace alone (`_span_basis`), so that the steps do not depend on how the start was written."""
        span = self.X[:, None, :] if self.hypothesis == "point" else self.AB
        eye = np.eye(4)
        self.C = _span_basis(eye - np.einsum("nki,nkj->nij", span, span), 4 - span.shape[1])

    def residuals(self, delta: np.ndarray) -> np.ndarray:
        """(N, 2K) residuals in pixels at the state moved by `delta` (N, p), real or complex."""
        P, data = self.P, self.data
        if self.hypothesis == "point":
            X = self.X + np.einsum("nij,nj->ni", self.C, delta[:, :3])
            y = np.einsum("nkij,nj->nki", P, X)
            proj = y[..., :2] / y[..., 2:3]
            r = proj - data[:, :, 0, :]
            if self.seg.any():
                th = self.theta + delta[:, 3:]
                normal = np.stack([np.cos(th), np.sin(th)], axis=-1)[:, :, None, :]  # (N, S, 1, 2)
                off = data[:, self.seg, :, :] - proj[:, self.seg, None, :]  # (N, S, 2 endpoints, 2)
                r = r.astype(np.result_type(r, normal))
                r[:, self.seg, :] = np.sum(normal * off, axis=-1)
            return r.reshape(self.n, -1)
        A = self.AB[:, 0] + np.einsum("nij,nj->ni", self.C, delta[:, :2])
        B = self.AB[:, 1] + np.einsum("nij,nj->ni", self.C, delta[:, 2:4])
        a = np.einsum("nkij,nj->nki", P, A)
        b = np.einsum("nkij,nj->nki", P, B)
        l = np.stack([a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1], a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
                      a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]], axis=-1)  # the image of L, (N, K, 3)
        size = np.sqrt(l[..., 0] ** 2 + l[..., 1] ** 2)[..., None]
        r = (l[..., None, 0] * data[..., 0] + l[..., None, 1] * data[..., 1] + l[..., None, 2]) / size
        return r.reshape(self.n, -1)

    def jacobian(self) -> np.ndarray:
        """(N, 2K, p) by complex steps: Im r(i h e_j)/h, exact to rounding (no subtraction)."""
        cols = []
        for j in range(self.p):
            d = np.zeros((self.n, self.p), dtype=complex)
            d[:, j] = STEP * 1j
            cols.append(self.residuals(d).imag / STEP)
        return np.stack(cols, axis=-1)

    def move(self, delta: np.ndarray, which: np.ndarray) -> None:
        """Take the step `delta` for the tracks `which` (a boolean mask)."""
        if self.hypothesis == "point":
            X = self.X + np.einsum("nij,nj->ni", self.C, delta[:, :3])
            X /= np.linalg.norm(X, axis=1, keepdims=True)
            self.X = np.where(which[:, None], X, self.X)
            if self.seg.any():
                self.theta = np.where(which[:, None], self.theta + delta[:, 3:], self.theta)
        else:
            A = self.AB[:, 0] + np.einsum("nij,nj->ni", self.C, delta[:, :2])
            B = self.AB[:, 1] + np.einsum("nij,nj->ni", self.C, delta[:, 2:4])
            q, _ = np.linalg.qr(np.stack([A, B], axis=-1))
            moved = np.transpose(_span_basis(np.einsum("nik,njk->nij", q, q), 2), (0, 2, 1))
            self.AB = np.where(which[:, None, None], moved, self.AB)
        self._basis()

    def estimate(self, i: int) -> list[list[float]]:
        """The fitted X (or two points of L) in the frame of the track's cameras, unit length."""
        rows = [self.X[i]] if self.hypothesis == "point" else list(self.AB[i])
        return [list(map(float, _unit(self.F[i] @ Y))) for Y in rows]


def _conditioning(start: np.ndarray, first: np.ndarray) -> np.ndarray:
    """F = [[d·I, c], [0, 1]] with c a finite point of the start (the point, or L's point nearest the first
    camera's centre) and d its distance from that centre; the identity when the start is at infinity."""
    _, _, vh = np.linalg.svd(first)
    o = vh[-1]
    pts = np.atleast_2d(start)
    if abs(o[3]) < 1e-12 * np.linalg.norm(o):
        return np.eye(4)
    o = o[:3] / o[3]
    if len(pts) == 1:
        if abs(pts[0, 3]) < 1e-12 * np.linalg.norm(pts[0]):
            return np.eye(4)
        c = pts[0, :3] / pts[0, 3]
    else:  # L = span(A, B): a finite point a and a direction u, then the point of a + t·u nearest o
        A, B = pts
        w = np.array([A[3], B[3]])
        if np.linalg.norm(w) < 1e-12:
            return np.eye(4)
        a4 = (w[0] * A + w[1] * B) / (w @ w)  # the combination with w = 1
        u4 = w[1] * A - w[0] * B  # the combination with w = 0: a direction
        a, u = a4[:3], u4[:3]
        c = a + u * ((o - a) @ u) / (u @ u) if u @ u > 0 else a
    d = float(np.linalg.norm(c - o))
    if not np.isfinite(d) or d == 0:
        return np.eye(4)
    F = np.eye(4) * d
    F[:3, 3] = c
    F[3, 3] = 1.0
    return F


def _span_basis(projector: np.ndarray, k: int) -> np.ndarray:
    """(N, 4, k): an orthonormal basis of the range of each orthogonal projector (N, 4, 4), picked from the
    subspace alone — Gram–Schmidt on the projector's columns, largest remaining column first — so the same
    subspace gives the same basis (a basis from an SVD may turn within it)."""
    n = projector.shape[0]
    rest = projector.copy()
    out = np.empty((n, 4, k))
    rows = np.arange(n)
    for j in range(k):
        pick = np.argmax(np.einsum("nij,nij->nj", rest, rest), axis=1)
        col = rest[rows, :, pick]
        col = col / np.linalg.norm(col, axis=1, keepdims=True)
        out[:, :, j] = col
        rest = rest - np.einsum("ni,nj->nij", col, np.einsum("ni,nij->nj", col, rest))
    return out


def _fit_group(g: _Group) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Levenberg–Marquardt on every track of the group at once: residuals, Jacobian, iterations, converged."""
    zero = np.zeros((g.n, g.p))
    r = g.residuals(zero)
    cost = np.sum(r * r, axis=1)
    lam = np.full(g.n, 1e-3)
    nu = np.full(g.n, 2.0)
    active = np.ones(g.n, dtype=bool)
    converged = np.zeros(g.n, dtype=bool)
    iterations = np.zeros(g.n, dtype=int)
    eye = np.eye(g.p)
    for _ in range(MAX_ITERATIONS):
        if not active.any():
            break
        J = g.jacobian()
        scale = np.linalg.norm(J, axis=1)
        scale[scale == 0] = 1.0
        Js = J / scale[:, None, :]
        A = np.einsum("nki,nkj->nij", Js, Js)
        grad = np.einsum("nki,nk->ni", Js, r)
        # MINPACK's gtol: the residual is orthogonal to every (unit) column of J, to 1e-7 — a minimum, even at
        # the bottom of a long flat valley (a point drifting towards infinity) where the cost hardly changes
        flat = active & (np.max(np.abs(grad), axis=1) <= GTOL * np.sqrt(np.sum(r * r, axis=1)))
        converged |= flat
        active &= ~flat
        scaled = -np.linalg.solve(A + lam[:, None, None] * eye, grad[..., None])[..., 0]
        scaled[~active] = 0.0
        step = scaled / scale
        predicted = -(2 * np.sum(grad * scaled, axis=1) + np.einsum("ni,nij,nj->n", scaled, A, scaled))
        saved = (g.X.copy(), g.theta.copy()) if g.hypothesis == "point" else g.AB.copy()
        g.move(step, active)
        r_new = g.residuals(zero)
        cost_new = np.sum(r_new * r_new, axis=1)
        better = active & np.isfinite(cost_new) & (cost_new <= cost)
        worse = active & ~better
        if worse.any():  # undo the step for those tracks and damp more
            if g.hypothesis == "point":
                g.X[worse], g.theta[worse] = saved[0][worse], saved[1][worse]
            else:
                g.AB[worse] = saved[worse]
            g._basis()
        gain = np.where(better, cost - cost_new, 0.0)
        done = better & (gain <= 1e-10 * np.maximum(cost, 1e-300))
        stuck = worse & (lam > 1e12)  # no descent at any damping: a minimum to rounding
        r = np.where(better[:, None], r_new, r)
        cost = np.where(better, cost_new, cost)
        # Nielsen's damping: shrink by the quality ρ of the quadratic model, grow geometrically on failure
        with np.errstate(divide="ignore", invalid="ignore"):
            rho = np.where(predicted > 0, gain / predicted, 0.0)
        shrink = np.maximum(1 / 3, 1 - (2 * rho - 1) ** 3)
        lam = np.where(better, np.maximum(lam * shrink, 1e-15),
                       np.where(worse, np.minimum(lam * nu, 1e20), lam))
        nu = np.where(better, 2.0, np.where(worse, np.minimum(nu * 2, 1e10), nu))
        iterations += active
        converged |= done | stuck
        active &= ~(done | stuck)
    return r, g.jacobian(), iterations, converged


def _no_constraint(track: Track) -> str:
    """Why a track with no degrees of freedom decides nothing, in the words of its geometry."""
    n = 2 * len(track.kinds)
    if len(track.kinds) == 2 and track.hypothesis == "line":
        return ("no constraint: two image lines are always the images of one line in space (their preimage planes "
                "meet), so two views of a line cannot show a mismatch (Corollary 3: three views are needed)")
    if len(track.kinds) == 2:
        return ("no constraint: a corner's ray and a line's preimage plane always meet, so a point seen in one view "
                "and a line through it in another cannot show a mismatch; a third view is needed")
    return (f"no constraint: {n} measured components and as many fitted parameters (0 degrees of freedom), so no "
            "mismatch can be seen")


def _detectable(J: np.ndarray, seg: np.ndarray, hypothesis: Hypothesis) -> np.ndarray:
    """(N, K) redundancy ρ of each observation's 2×2 block of I − J(JᵀJ)⁻¹Jᵀ, in the direction a mismatch of
    that observation can take: any direction for a corner or an image of L; for a line through the image of X,
    the direction that moves it off that point (the other one, a turn about it, keeps the hypothesis)."""
    n, rows, _ = J.shape
    Q, _ = np.linalg.qr(J)
    H = np.einsum("nik,njk->nij", Q, Q)
    K = rows // 2
    idx = np.arange(K)
    blocks = np.empty((n, K, 2, 2))
    for a in range(2):
        for b in range(2):
            blocks[:, :, a, b] = (1.0 if a == b else 0.0) - H[:, 2 * idx + a, 2 * idx + b]
    eig = np.linalg.eigvalsh(blocks)  # ascending
    rho = eig[..., 0].copy()
    if hypothesis == "point":
        rho[:, seg] = eig[:, seg, 1]
        if epipolar(seg):  # two corners: the displacement along the epipolar line is absorbed (a new X on the ray)
            rho = eig[..., 1].copy()
    return np.clip(rho, 0.0, 1.0)


def epipolar(seg: np.ndarray) -> bool:
    """Whether the observations are two corners: the one constraint of two views is the epipolar one (eq. 18,
    Lemma 1 for m = 2), and a corner can be seen to be wrong only across its epipolar line, never along it."""
    return len(seg) == 2 and not seg.any()


def fit(tracks: Sequence[Track], model: NoiseModel | None = None) -> list[Result]:
    """The verdict of every track (in order), the tracks of one shape fitted together."""
    model = model or NoiseModel()
    results: list[Result | None] = [None] * len(tracks)
    groups: dict[tuple[str, tuple[str, ...]], list[int]] = {}
    for i, t in enumerate(tracks):
        groups.setdefault((t.hypothesis, t.kinds), []).append(i)
    for (hypothesis, kinds), members in groups.items():
        g = _Group([tracks[i] for i in members])
        r, J, iterations, converged = _fit_group(g)
        n_meas = 2 * len(kinds)
        dof = n_meas - g.p
        rho = _detectable(J, g.seg, hypothesis) if dof > 0 else np.zeros((g.n, len(kinds)))
        cost = np.sum(r * r, axis=1)
        stats = cost / model.noise_px**2
        dist = np.abs(r)
        for row, i in enumerate(members):
            results[i] = _result(model, dof, float(stats[row]), rho[row], float(np.sqrt(cost[row] / n_meas)),
                                 float(dist[row].max()), int(iterations[row]), bool(converged[row]),
                                 g.estimate(row), tracks[i])
    return results  # type: ignore[return-value]


def _result(model: NoiseModel, dof: int, stat: float, rho: np.ndarray, rms: float, worst: float,
            iterations: int, converged: bool, estimate: list[list[float]], track: Track) -> Result:
    common = {"rms_px": rms, "max_px": worst, "iterations": iterations, "converged": converged,
              "estimate": estimate, "views": track.views, "kinds": track.kinds, "model": model}
    if dof <= 0:
        return Result("undecided", stat, dof, math.nan, 0.0, detectable_px=[math.inf] * len(rho), weakest=None,
                      reason=_no_constraint(track), **common)
    two_views = track.hypothesis == "point" and epipolar(np.array([k == "segment" for k in track.kinds]))
    q = chisquare.isf(model.alpha, dof)
    lam0 = chisquare.noncentrality(model.alpha, dof, model.power)
    with np.errstate(divide="ignore"):
        bias = np.where(rho > 1e-12, model.noise_px * np.sqrt(lam0 / np.maximum(rho, 1e-300)), np.inf)
    weakest = int(np.argmax(bias))
    log10_p = chisquare.log10_sf(stat, dof)
    if not converged:
        verdict, reason = "undecided", f"the fit did not converge in {iterations} iterations"
    elif stat > q:
        verdict = "violated"
        reason = (f"statistic {stat:.4g} > {q:.4g}, the χ²({dof}) quantile at α = {model.alpha:g}: the features do "
                  f"not correspond within {model.noise_px:g} px")
    elif bias[weakest] > model.detect:
        verdict = "undecided"
        where = "across its epipolar line " if two_views else ""
        other = track.views[1 - weakest] if two_views else None
        why = (f"the corner of view {other} lies near its epipole (the point is near a camera centre), so the "
               "epipolar constraint hardly depends on this corner" if two_views else "near-degenerate geometry")
        reason = (f"statistic {stat:.4g} ≤ {q:.4g}, but a mismatch in observation {weakest} (view "
                  f"{track.views[weakest]}, {track.kinds[weakest]}) {where}smaller than {bias[weakest]:.3g} px "
                  f"would go unseen with probability > {1 - model.power:g} (detect_px = {model.detect:g}): {why}")
    elif two_views:
        verdict = "holds"
        reason = (f"statistic {stat:.4g} ≤ {q:.4g}, the χ²(1) quantile at α = {model.alpha:g} (two views: the "
                  f"epipolar constraint, eq. 18); any single mismatch that moves a corner ≥ {model.detect:g} px "
                  "across its epipolar line would have been seen — one along the epipolar line cannot be seen in "
                  "two views (a third view decides it)")
    else:
        verdict = "holds"
        reason = (f"statistic {stat:.4g} ≤ {q:.4g}, the χ²({dof}) quantile at α = {model.alpha:g}; any single "
                  f"mismatch ≥ {model.detect:g} px would have been seen")
    return Result(verdict, stat, dof, q, log10_p, detectable_px=[float(b) for b in bias], weakest=weakest,
                  reason=reason, **common)


__all__ = ["DEFAULT_ALPHA", "DEFAULT_NOISE_PX", "NoiseModel", "Result", "Track", "canonical_cameras", "fit",
           "report_float", "track_of_scene"]
