"""Pictures for the notebooks: the configuration in 3-D and the singular value that decides its rank.

`scene_picture` draws cameras as frusta (centre o_i = −R_iᵀT_i, the image plane at depth 1 of Π_i = [R_i, T_i],
eq. 3), points with their rays (the preimage of x_i, eq. 8), lines with their preimage planes (the plane through
o_i and L whose normal is R_iᵀl_i, eq. 9) and the degenerate loci of the paper's figures: the line through the
centres (Fig. 2: rank(M_p) = 0), the plane through the centres (Fig. 3: rank(M_l) = 0) and planes given as
π = [π¹, π²] (eq. 42). `sigma_picture` draws the singular values of exact matrices at 50 digits on a log scale,
with the exact rank marked, so the one that vanishes is the one that decides.

Every picture is a `Picture`: a PNG (without a timestamp, so the bytes depend only on the data) with alt text,
shown by Jupyter and written into the site as ``<img alt=…>``. Needs matplotlib (the ``plots`` extra).
"""

from __future__ import annotations

import base64
import html
import io
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from mvrank.features import Line3
from mvrank.geometry import Camera
from mvrank.linalg import Matrix, Vector, cross, dot, matvec, transpose

COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:pink", "tab:olive")


class Picture:
    """A rendered matplotlib figure with its alt text (shown as PNG in Jupyter, as ``<img alt>`` in the site)."""

    def __init__(self, figure: Any, alt: str) -> None:
        if not alt.strip():
            raise ValueError("a picture needs alt text that says what it shows")
        buf = io.BytesIO()
        figure.savefig(buf, format="png", dpi=100, metadata={"Software": None})
        self.png = buf.getvalue()
        self.alt = alt
        self.figure = figure

    def html(self) -> str:
        data = base64.b64encode(self.png).decode("ascii")
        return f'<img src="data:image/png;base64,{data}" alt="{html.escape(self.alt, quote=True)}"/>'

    def _repr_mimebundle_(self, include: Any = None, exclude: Any = None) -> dict[str, Any]:
        return {"image/png": self.png, "text/html": self.html(), "text/plain": f"[figure: {self.alt}]"}


def _figure(width: float = 7.0, height: float = 5.0) -> Any:
    from matplotlib.figure import Figure  # not pyplot: the figure is shown once, as a Picture

    return Figure(figsize=(width, height))


def _f(v: Iterable[Any]) -> list[float]:
    return [float(x) for x in v]


def _to_world(camera: Camera, x: Sequence[float]) -> list[float]:
    """The world point whose camera coordinates are x: Rᵀ(x − T), so that the centre is Rᵀ(0 − T) = −RᵀT."""
    R, T = [_f(r) for r in camera.R], _f(camera.T)
    return matvec(transpose(R), [x[k] - T[k] for k in range(3)])


def affine(X: Sequence[Any]) -> list[float] | None:
    """[X, Y, Z] of a homogeneous point [X, Y, Z, W] (None at infinity); a 3-vector is returned as it is."""
    v = _f(X)
    if len(v) == 3:
        return v
    if v[3] == 0:
        return None
    return [v[i] / v[3] for i in range(3)]


def _segment(line: Line3, stretch: float = 0.6) -> tuple[list[float], list[float]]:
    """Two finite points of a 3-D line, a little beyond its two spanning points."""
    a, b = affine(line.A), affine(line.B)
    if a is None and b is None:
        raise ValueError("a line at infinity has no finite points to draw")
    if a is None or b is None:
        base = a if a is not None else b
        d = _f(line.A if a is None else line.B)[:3]
        return [base[i] - d[i] for i in range(3)], [base[i] + d[i] for i in range(3)]
    d = [b[i] - a[i] for i in range(3)]
    return [a[i] - stretch * d[i] for i in range(3)], [b[i] + stretch * d[i] for i in range(3)]


def _frustum(ax: Any, camera: Camera, colour: str, label: str, size: float) -> None:
    o = _to_world(camera, [0.0, 0.0, 0.0])
    w = 0.5 * size
    corners = [_to_world(camera, [sx * w, sy * w, size]) for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    for c in corners:
        ax.plot(*zip(o, c, strict=True), color=colour, lw=0.8)
    loop = [*corners, corners[0]]
    ax.plot(*zip(*loop, strict=True), color=colour, lw=1.0)
    ax.scatter(*[[v] for v in o], color=colour, s=18)
    ax.text(*o, f" {label}", color=colour, fontsize=9)


def _plane_patch(ax: Any, plane: Sequence[Any], around: Sequence[float], size: float, colour: str, label: str
                 ) -> None:
    """A square of the plane π = [a, b, c, d] (πX = 0), centred at the foot of `around` on it."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    a, b, c, d = _f(plane)
    n2 = a * a + b * b + c * c
    if n2 == 0:
        raise ValueError("the plane at infinity cannot be drawn")
    n = [a, b, c]
    t = (sum(n[i] * around[i] for i in range(3)) + d) / n2
    foot = [around[i] - t * n[i] for i in range(3)]
    helper = [1.0, 0.0, 0.0] if abs(a) < 0.9 * n2 ** 0.5 else [0.0, 1.0, 0.0]
    u = cross(n, helper)
    u = _scale(u, size / _norm(u))
    v = cross(n, u)
    v = _scale(v, size / _norm(v))
    quad = [[foot[i] + su * u[i] + sv * v[i] for i in range(3)] for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    ax.add_collection3d(Poly3DCollection([quad], alpha=0.15, facecolor=colour, edgecolor=colour))
    ax.text(*quad[2], label, color=colour, fontsize=9)


def _norm(u: Sequence[float]) -> float:
    return dot(u, u) ** 0.5


def _scale(u: Sequence[float], s: float) -> list[float]:
    return [s * x for x in u]


def scene_picture(cameras: Sequence[Camera], alt: str, points: Mapping[str, Vector] | None = None,
                  lines: Mapping[str, Line3] | None = None, planes: Mapping[str, Vector] | None = None,
                  rays: bool = True, preimages: bool = True, baseline: bool = False, centre_plane: bool = False,
                  title: str = "", frustum: float | None = None, elev: float = 22, azim: float = -58) -> Picture:
    """The configuration in 3-D: frusta, points with their rays, lines with their preimage planes, and loci.

    `points` are homogeneous [X, Y, Z, W] (or [X, Y, Z]); points at infinity are listed in the legend, not drawn.
    `baseline` draws the line through the first two centres (Fig. 2: the other centres lie on it when the
    configuration is that degenerate one), `centre_plane` the plane through the first three (Fig. 3); `planes`
    are π = [π¹, π²] of eq. (42).
    """
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    points, lines, planes = points or {}, lines or {}, planes or {}
    fig = _figure()
    ax = fig.add_subplot(projection="3d")
    centres = [_to_world(c, [0.0, 0.0, 0.0]) for c in cameras]
    finite = {name: affine(X) for name, X in points.items()}
    segs = {name: _segment(L) for name, L in lines.items()}
    cloud = centres + [p for p in finite.values() if p is not None] + [q for s in segs.values() for q in s]
    span = max(max(p[i] for p in cloud) - min(p[i] for p in cloud) for i in range(3)) or 1.0
    size = frustum if frustum is not None else 0.12 * span
    for i, cam in enumerate(cameras):
        _frustum(ax, cam, COLOURS[i % len(COLOURS)], f"o{i + 1}", size)
    for name, p in finite.items():
        if p is None:
            ax.plot([], [], " ", label=f"{name}: at infinity (not drawn)")
            continue
        ax.scatter(*[[v] for v in p], color="black", s=30, depthshade=False)
        ax.text(*p, f" {name}", fontsize=10)
        if rays:
            for i, o in enumerate(centres):
                ax.plot(*zip(o, p, strict=True), color=COLOURS[i % len(COLOURS)], lw=0.7, ls="--")
    for name, (a, b) in segs.items():
        ax.plot(*zip(a, b, strict=True), color="black", lw=2.2)
        ax.text(*b, f" {name}", fontsize=10)
        if preimages:
            for i, o in enumerate(centres):
                ax.add_collection3d(Poly3DCollection([[o, a, b]], alpha=0.10, facecolor=COLOURS[i % len(COLOURS)],
                                                     edgecolor="none"))
    if baseline and len(centres) >= 2:
        a, b = centres[0], centres[1]
        d = [b[i] - a[i] for i in range(3)] if _norm([b[i] - a[i] for i in range(3)]) else [1.0, 0.0, 0.0]
        ends = [[a[i] - 0.8 * d[i] for i in range(3)], [a[i] + 1.8 * d[i] for i in range(3)]]
        ax.plot(*zip(*ends, strict=True), color="grey", lw=1.2, ls="-.", label="line through o1 and o2")
    if centre_plane and len(centres) >= 3:
        a, b, c = centres[:3]
        n = cross([b[i] - a[i] for i in range(3)], [c[i] - a[i] for i in range(3)])
        if _norm(n) > 0:
            _plane_patch(ax, [*n, -sum(n[i] * a[i] for i in range(3))], a, 0.7 * span, "grey",
                         "plane of o1, o2, o3")
    for name, plane in planes.items():
        _plane_patch(ax, plane, centres[0], 0.6 * span, "tab:cyan", name)
    ax.set_xlabel("X")
    ax.set_ylabel("Y")
    ax.set_zlabel("Z")
    ax.view_init(elev=elev, azim=azim)
    ax.set_box_aspect((1, 1, 1))
    lo = [min(p[i] for p in cloud) for i in range(3)]
    hi = [max(p[i] for p in cloud) for i in range(3)]
    mid = [(lo[i] + hi[i]) / 2 for i in range(3)]
    half = 0.6 * span
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_zlim(mid[2] - half, mid[2] + half)
    if title:
        ax.set_title(title, fontsize=11)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8, loc="upper left")
    return Picture(fig, alt)


def generated_picture(scene: Any, alt: str, points: Mapping[str, Vector] | None = None,
                      lines: Mapping[str, Line3] | None = None, **options: Any) -> Picture:
    """`scene_picture` of a `mvrank.numeric.scenes.GeneratedScene`: its cameras and the points and lines of its
    construction (``truth``), with any further `points` and `lines` given."""
    pts = {**scene.truth.get("points", {}), **(points or {})}
    lns = {**{k: v for k, v in scene.truth.get("lines", {}).items() if isinstance(v, Line3)}, **(lines or {})}
    return scene_picture(scene.cameras, alt, points=pts, lines=lns, **options)


def singular_values(M: Matrix, dps: int = 50) -> list[float]:
    """σ_1 ≥ σ_2 ≥ … of an exact matrix at `dps` digits (mpmath), as floats."""
    from mvrank.numeric.rank import mpmath_singular_values

    return [float(s) for s in mpmath_singular_values(M, dps)]


def sigma_picture(matrices: Mapping[str, Matrix], alt: str, title: str = "", bound: int | None = None) -> Picture:
    """The singular values of each exact matrix (50 digits, log scale; exact zeros drawn on the floor and
    marked ×), with its exact rank in the legend and, if given, Theorem 1's `bound` as a vertical line: the
    singular value σ_{bound+1} must vanish, σ_bound vanishes only on the degenerate configurations."""
    from mvrank.numeric.rank import exact_rank

    fig = _figure(7.0, 3.8)
    ax = fig.add_subplot()
    data = {name: (singular_values(M), exact_rank(M)) for name, M in matrices.items()}
    positive = [s for sig, _ in data.values() for s in sig if s > 0]
    floor = (min(positive) if positive else 1.0) * 1e-3
    n = max(len(sig) for sig, _ in data.values())
    width = 0.8 / max(len(data), 1)
    for k, (name, (sig, rank)) in enumerate(data.items()):
        xs = [i + 1 + (k - (len(data) - 1) / 2) * width for i in range(len(sig))]
        colour = COLOURS[k % len(COLOURS)]
        vals = [s if i < rank else floor for i, s in enumerate(sig)]
        ax.bar(xs, vals, width=width, color=colour, label=f"{name}: exact rank {rank}", log=True)
        zeros = [x for i, x in enumerate(xs) if i >= rank]
        ax.scatter(zeros, [floor] * len(zeros), marker="x", color="black", zorder=3)
    if bound is not None:
        ax.axvline(bound + 0.5, color="grey", ls="--", lw=1)
        ax.text(bound + 0.55, max(positive) if positive else 1, f" bound {bound}", fontsize=8, va="top")
    ax.set_xticks(range(1, n + 1), [f"σ{i}" for i in range(1, n + 1)])
    ax.set_ylabel("singular value (× on the floor: exactly 0)")
    if title:
        ax.set_title(title, fontsize=11)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return Picture(fig, alt)


def near_picture(kind: str, alt: str, seed: int = 0, ks: range = range(2, 41, 2)) -> Picture:
    """The deciding singular value of a near family (`mvrank.numeric.plots.near_curves`) against 10⁻ᵏ, in
    float64 and at 50 digits, with each precision's zero threshold."""
    from mvrank.numeric.plots import near_curves

    data = near_curves(kind, seed, ks)
    fig = _figure(7.0, 3.8)
    ax = fig.add_subplot()
    floor = min(v for v in data["hp_delta"] + data["hp_sigma"] if v > 0) / 1e6
    i = data["index"][0] + 1
    k = data["k"]
    ax.semilogy(k, [max(v, floor) for v in data["float_sigma"]], "o-", ms=3, label=f"σ{i}, float64")
    ax.semilogy(k, data["float_delta"], "--", label="float64 zero threshold")
    ax.semilogy(k, [max(v, floor) for v in data["hp_sigma"]], "s-", ms=3, label=f"σ{i}, 50 digits")
    ax.semilogy(k, data["hp_delta"], ":", label="50-digit threshold")
    ax.set_xlabel("k: the scene is 10⁻ᵏ away")
    ax.set_ylabel("σ / scale of the data")
    ax.set_title(f"{kind}: the singular value that decides", fontsize=11)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return Picture(fig, alt)
