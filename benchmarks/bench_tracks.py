"""``mvrank tracks`` over the seven Oxford VGG sets: time against the target (30 s), the issue's rates, and the
AUC of the noise verdict's statistic beside the bare σ₂/σ₁ of M (normalised image coordinates) it replaces.

    python benchmarks/bench_tracks.py [DATA_ROOT]

Prints, per set and kind: true tracks called violated (target ≤ 2%), twins caught (violated or undecided; target
≥ 98% points, ≥ 95% lines), violated among decided twins (≥ 97%), the AUC of −log₁₀ p (target ≥ 0.99; all tracks
and decided tracks) and the AUC of σ₂/σ₁ (σ_{bound+1}/σ₁ of M built in Hartley-normalised coordinates), then the
wall time of the command with the plot and JSON written, and its ratio to the target.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from mvrank.numeric.measured import NoiseModel
from mvrank.numeric.twins import mismatched_twins
from mvrank.scene import parse_scene
from mvrank.tracks_command import auc, check_set, summarise
from mvrank.vgg import default_data_root, find_sets, line_scene, load_vgg, point_scene, seen_counts

TARGET_S = 30.0


def sigma_ratio(doc: dict) -> float:
    """σ₂/σ₁ of M (eq. 50; M_p or M_l) in Hartley-normalised image coordinates (centred, mean distance √2)."""
    import json

    from mvrank.numeric.floatrank import float_matrix

    scene = parse_scene(json.dumps(doc))
    M, _ = float_matrix(scene.d1, scene.rows, scene.cameras[1:])
    s = np.linalg.svd(np.array(M, dtype=float), compute_uv=False)
    return float(s[1] / s[0])  # M_p and M_l: the bound is 1 (eq. 52)


def normalised(doc: dict) -> dict:
    """The scene with each view's coordinates moved by T = [[1/f, 0, −cx/f], …] (f = 500 px, c the image centre)."""
    import json

    out = json.loads(json.dumps(doc))
    T = np.array([[1 / 500, 0, -0.64], [0, 1 / 500, -0.48], [0, 0, 1.0]])
    Ti = np.linalg.inv(T)
    for cam, view in zip(out["cameras"], out["views"], strict=True):
        cam["P"] = (T @ np.array(cam["P"])).tolist()
        for name, x in view.get("points", {}).items():
            view["points"][name] = (T @ np.array(x)).tolist()
        for name, l in view.get("lines", {}).items():
            view["lines"][name] = (Ti.T @ np.array(l)).tolist()
        view.pop("segments", None)
    out.pop("ground_truth", None)
    return out


def bare_aucs(folder: Path) -> dict[str, float]:
    ds = load_vgg(folder)
    out = {}
    for kind, tracks, make in (("points", ds.point_tracks, point_scene), ("lines", ds.line_tracks, line_scene)):
        keep = [int(t) for t in np.flatnonzero(seen_counts(tracks) >= 3)]
        twins, _, donor = mismatched_twins(tracks, 0, 3)
        a = [sigma_ratio(normalised(make(ds, t))) for t in keep]
        b = [sigma_ratio(normalised(make(ds, t, twins, donor=int(donor[t])))) for t in keep if donor[t] >= 0]
        out[kind] = auc(a, b)
    return out


def main() -> None:
    root = Path(sys.argv[1]) if len(sys.argv) > 1 else default_data_root()
    sets = find_sets(root) if root else []
    if not sets:
        print("no VGG data: pass the folder holding vgg-* (or set $MVRANK_DATA)")
        return
    print(f"{'set':24s} {'kind':6s} {'viol%':>6s} {'caught%':>8s} {'dec-viol%':>9s} {'AUC':>7s} {'AUC-dec':>7s} "
          f"{'AUC σ2/σ1':>9s}")
    for folder in sets:
        bare = bare_aucs(folder)
        for s in summarise(check_set(folder, NoiseModel(), 0, 3, True)):
            tw = s["twins"]
            print(f"{folder.name:24s} {s['kind']:6s} {100 * s['violated_rate']:6.2f} {100 * tw['caught_rate']:8.2f} "
                  f"{100 * tw['decided_violated_rate']:9.2f} {tw['auc']:7.4f} {tw['auc_decided']:7.4f} "
                  f"{bare[s['kind']]:9.4f}")
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-m", "mvrank", "tracks", *map(str, sets), "--json", f"{tmp}/t.jsonl",
               "--plot", f"{tmp}/roc.png"]
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        seconds = time.perf_counter() - t0
    print(f"\nmvrank tracks over {len(sets)} sets (table, JSON and ROC figure written): {seconds:.1f} s; "
          f"target {TARGET_S:.0f} s; ratio {seconds / TARGET_S:.2f}")


if __name__ == "__main__":
    main()
