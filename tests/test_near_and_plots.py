"""Near-degenerate families: exact verdicts always right; at dps 50 every k ≤ 40 decided correctly and larger k
right or undecided (0 wrong decisions); the picture of it; the dask executor as a drop-in."""

import json

import pytest

from mvrank.numeric.highprec import hp_rank
from mvrank.numeric.rank import exact_rank
from mvrank.numeric.scenes import KINDS, generate

NEAR = [k for k, spec in KINDS.items() if "k" in spec.params]


@pytest.mark.parametrize("kind", NEAR)
def test_near_family_at_dps_50(kind):
    wrong = 0
    for seed in range(3):
        for k in (*range(1, 41, 3), 40, *range(41, 61, 2), 60):
            scene = generate(kind, seed, None, k=k)
            M = scene.matrix()
            truth = exact_rank(M)
            assert truth == scene.expected_rank, (kind, seed, k)
            h = hp_rank(M, 50)
            if k <= 40:
                assert h.rank == truth, (kind, seed, k, h)
            wrong += h.rank is not None and h.rank != truth
    assert wrong == 0


def test_plot_is_written(tmp_path):
    pytest.importorskip("matplotlib")
    from mvrank.numeric.plots import near_curves, plot_near

    path = plot_near("moved-points", tmp_path / "moved.png")
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000
    curves = near_curves("moved-points", ks=range(1, 41, 13))
    # the 50-digit σ₂ of a scene moved by 10⁻ᵏ falls like 10⁻ᵏ and stays above the 50-digit threshold
    assert all(s > d for s, d in zip(curves["hp_sigma"], curves["hp_delta"], strict=True))
    assert curves["hp_sigma"][0] > 1e10 * curves["hp_sigma"][-1]
    with pytest.raises(ValueError, match="near family"):
        near_curves("points")


def test_dask_executor_is_a_drop_in(tmp_path):
    pytest.importorskip("dask.distributed")
    from mvrank.numeric import sweep

    local = sweep.render_json(sweep.run_sweep("lemma-2", 300, 4, workers=1))
    dask = sweep.render_json(sweep.run_sweep("lemma-2", 300, 4, workers=2, executor="dask"))
    assert local == dask
    assert json.loads(local)["counterexamples"] == 0
