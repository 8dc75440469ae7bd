"""Pictures: singular values of M against the distance 10⁻ᵏ to a degeneracy or to correspondence.

`plot_near(kind, out)` draws, for one near family (`near-*` or `moved-*` of `mvrank.numeric.scenes`), the
singular value that decides (σ_{r+1} for a moved scene, σ_r for a near-degenerate one), relative to the scale of
the data: in float64, from the inputs rounded to float64 as another implementation holds them, and at 50 digits
(ball midpoints, exact inputs), with each precision's zero threshold: the float64 tolerance γ·u of
`mvrank.numeric.floatrank` and the dps-50 gap threshold 10⁻⁵⁰·σ₁. Where the float curve meets its threshold,
float64 stops seeing the geometry; the 50-digit curve follows the truth far beyond.
Needs matplotlib (the ``plots`` extra).
"""

from __future__ import annotations

from pathlib import Path

from mvrank.numeric.floatrank import GAMMA, UNIT, float_matrix, float_singular_values
from mvrank.numeric.highprec import hp_rank
from mvrank.numeric.scenes import KINDS, generate
from mvrank.theorem import theorem_case


def near_curves(kind: str, seed: int = 0, ks: range = range(1, 61)) -> dict[str, list[float]]:
    """The data of `plot_near`: k, float σ, float δ, dps-50 σ, dps-50 threshold, and which σ index is drawn."""
    if kind not in KINDS or "k" not in KINDS[kind].params:
        raise ValueError(f"{kind!r} is not a near family; choose one of "
                         f"{', '.join(k for k, s in KINDS.items() if 'k' in s.params)}")
    out: dict[str, list[float]] = {"k": [], "float_sigma": [], "float_delta": [], "hp_sigma": [], "hp_delta": []}
    index = None
    for k in ks:
        scene = generate(kind, seed, None, k=k)
        upper = theorem_case(scene.pattern).upper
        index = upper if scene.expected_rank > upper else scene.expected_rank - 1  # the σ that decides
        M = scene.matrix()
        fl, scale = float_matrix(scene.d1, scene.rows, scene.motions, scene.plane)  # scale: everything relative
        sig = float_singular_values(fl)
        h = hp_rank(M, 50)
        out["k"].append(k)
        out["float_sigma"].append(float(sig[index]) / scale if index < len(sig) else 0.0)
        out["float_delta"].append(GAMMA * UNIT)
        out["hp_sigma"].append(float(h.singular_values[index].mid()) / scale)
        out["hp_delta"].append(float(h.singular_values[0].mid()) * 1e-50 / scale)
    out["index"] = [index]
    return out


def plot_near(kind: str, out: str | Path, seed: int = 0) -> Path:
    """Write a PNG of `near_curves(kind)` (log scale) and return its path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data = near_curves(kind, seed)
    ks = data["k"]
    floor = min(v for v in data["hp_delta"] + data["hp_sigma"] if v > 0) / 1e6  # where exact zeros are drawn
    i = data["index"][0] + 1
    fig, ax = plt.subplots(figsize=(7, 4.2), dpi=120)
    ax.semilogy(ks, [max(v, floor) for v in data["float_sigma"]], "o-", ms=3,
                label=f"σ_{i}, float64 (drawn at the bottom where it is exactly 0)")
    ax.semilogy(ks, data["float_delta"], "--", label="float64 zero threshold δ")
    ax.semilogy(ks, [max(v, floor) for v in data["hp_sigma"]], "s-", ms=3, label=f"σ_{i}, 50 digits (arb)")
    ax.semilogy(ks, data["hp_delta"], ":", label="50-digit gap threshold 10⁻⁵⁰·σ₁")
    ax.set_xlabel("k (the scene is 10⁻ᵏ from the degeneracy or from correspondence)")
    ax.set_ylabel("singular value / scale of the data")
    ax.set_ylim(floor / 10, None)
    ax.set_title(f"{kind}: the singular value that decides, by precision")
    ax.legend(fontsize=8)
    ax.grid(True, which="major", alpha=0.3)
    fig.tight_layout()
    path = Path(out)
    fig.savefig(path)
    plt.close(fig)
    return path
