"""Pictures of Section 7.1's experiment, in the manner of the paper's Figs. 13–15 (needs matplotlib).

- `views_figure` / `plot_views`: the four views in normalised image coordinates, true corners (circles) and
  edges (dotted) beside the noisy observations (dots, solid lines) of one trial (Fig. 13);
- `motion_figure` / `plot_motion`: rotation and translation errors of motions 1–2 and 1–4 against the point
  noise, the median of each method with its quartile band (Fig. 14);
- `structure_figure` / `plot_structure`: the structure error ‖α − α̂‖/‖α‖ against the noise, the same way
  (Fig. 15).

The ``*_figure`` functions return a matplotlib `Figure` (for a notebook's `mvrank.drawing.Picture`); the ``plot_*``
ones write it atomically as PNG with no timestamp in its metadata, so the same results give the same bytes.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mvrank.numeric import section7 as s7

COLOURS = {"eight-point": "#7f7f7f", "points": "#1f77b4", "mixed": "#d62728", "bundle": "#2ca02c"}
LABELS = {"eight-point": "8-point (pairwise)", "points": "Algorithm 1, points only", "mixed": "Algorithm 1, mixed",
          "bundle": "bundle adjustment"}


def _figure(width: float, height: float) -> Any:
    try:
        from matplotlib.figure import Figure  # not pyplot: no global state, no display backend
    except ImportError as exc:  # pragma: no cover - the plots extra is part of the test extras
        raise RuntimeError("the figures need matplotlib: pip install 'mvrank[plots]' (or pass --no-plots)") from exc
    return Figure(figsize=(width, height))


def save_png(fig: Any, path: str | Path) -> None:
    """Write `fig` to `path` atomically (`mvrank.output.atomic_path`), without a timestamp."""
    from mvrank.output import atomic_path

    with atomic_path(path, suffix=".png") as tmp:
        fig.savefig(tmp, format="png", dpi=110, metadata={"Software": None})


def views_figure(seed: int = 0, point_px: float = 5.0, line_deg_at_5px: float = s7.LINE_DEG_AT_5PX) -> Any:
    """Fig. 13: the four views of the four cubes, true (circles, dotted) and noisy (dots, solid), one draw."""
    scene = s7.paper_scene()
    rng = np.random.default_rng([seed, 0, 0, 13])
    f = s7.observe(scene, point_px, s7.line_noise(point_px, line_deg_at_5px), rng)
    x = scene.images()
    fig = _figure(9, 9)
    axes = fig.subplots(2, 2)
    for i, ax in enumerate(axes.ravel()):
        for a, b in scene.edges:
            ax.plot(x[i, [a, b], 0], x[i, [a, b], 1], ":", color="0.5", lw=0.8)
        ax.plot(x[i, :, 0], x[i, :, 1], "o", mfc="none", mec="0.3", ms=6)
        for k, (a, b) in enumerate(scene.edges):
            l = f.lines[i, k]
            ends = []
            for p in (x[i, a], x[i, b]):  # the foot of each true end on the noisy line
                q = p - (l @ p) / (l[:2] @ l[:2]) * np.array([l[0], l[1], 0.0])
                ends.append(q)
            ax.plot([ends[0][0], ends[1][0]], [ends[0][1], ends[1][1]], "-", color="k", lw=0.8)
        noisy = f.points[i] / f.points[i, :, 2:3]
        ax.plot(noisy[:, 0], noisy[:, 1], ".", color="#d62728", ms=4)
        half = s7.HALF_WIDTH_PX / s7.FOCAL_PX
        ax.set_xlim(-half, half)
        ax.set_ylim(half, -half)
        ax.set_aspect("equal")
        ax.set_title(f"view {i + 1}" + ("" if i == 0 else f" ({s7.MOTIONS[i - 1][0]} "
                                                          f"{s7.MOTIONS[i - 1][2]:+.0f}°, {s7.MOTIONS[i - 1][4]:.0f})"))
    fig.suptitle(f"Four views of four cubes (normalised coordinates): circles and dotted lines true, dots and "
                 f"solid lines observed\nwith {point_px:g} px point noise and "
                 f"{s7.line_noise(point_px, line_deg_at_5px):g}° line noise", fontsize=10)
    fig.tight_layout()
    return fig


def _bands(ax: Any, summary: dict[str, Any], key: str, methods: Sequence[str], ylabel: str) -> None:
    for name in methods:
        cells = summary[name]
        px = np.array([c["point_px"] for c in cells if c.get(key)])
        med = np.array([c[key]["median"] for c in cells if c.get(key)])
        q1 = np.array([c[key]["q1"] for c in cells if c.get(key)])
        q3 = np.array([c[key]["q3"] for c in cells if c.get(key)])
        ax.plot(px, med, "-o", color=COLOURS.get(name), label=LABELS.get(name, name), ms=3)
        ax.fill_between(px, q1, q3, color=COLOURS.get(name), alpha=0.15, lw=0)
    ax.set_xlabel("point noise (px); line noise in proportion")
    ax.set_ylabel(ylabel)
    ax.set_yscale("symlog", linthresh=1.0)
    ax.grid(alpha=0.3)


def motion_figure(summary: dict[str, Any], methods: Sequence[str] = s7.METHODS) -> Any:
    """Fig. 14: rotation and translation errors of motions 1–2 and 1–4 (median, quartile band) against noise."""
    last = len(s7.MOTIONS) + 1
    fig = _figure(10, 8)
    axes = fig.subplots(2, 2)
    for ax, (measure, k) in zip(axes.ravel(), [("rotation", 2), ("rotation", last), ("translation", 2),
                                                ("translation", last)], strict=True):
        _bands(ax, summary, f"{measure}-1-{k}", methods, f"{measure} error (degrees)")
        ax.set_title(f"Motion 1-{k}: {measure}")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("Motion estimate error against noise: median and quartiles of each method", fontsize=10)
    fig.tight_layout()
    return fig


def structure_figure(summary: dict[str, Any], methods: Sequence[str] = s7.METHODS) -> Any:
    """Fig. 15: ‖α − α̂‖/‖α‖ in percent against noise (median, quartile band)."""
    fig = _figure(7, 5)
    ax = fig.subplots()
    _bands(ax, summary, "structure", methods, "‖α − α̂‖ / ‖α‖ (%)")
    ax.set_title("Structure estimate error against noise: median and quartiles")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def plot_views(path: str | Path, seed: int = 0, point_px: float = 5.0,
               line_deg_at_5px: float = s7.LINE_DEG_AT_5PX) -> None:
    save_png(views_figure(seed, point_px, line_deg_at_5px), path)


def plot_motion(summary: dict[str, Any], path: str | Path, methods: Sequence[str] = s7.METHODS) -> None:
    save_png(motion_figure(summary, methods), path)


def plot_structure(summary: dict[str, Any], path: str | Path, methods: Sequence[str] = s7.METHODS) -> None:
    save_png(structure_figure(summary, methods), path)
