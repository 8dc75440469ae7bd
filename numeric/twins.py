"""Mismatched twins of feature tracks: the mismatch protocol of the issue.

"For each true track, a mismatched twin: one view's feature replaced by another track's feature in that view."
A twin is what a wrong correspondence looks like (Remark 2): every view still shows a real feature of the image,
but one of them is the image of another 3-D feature.
"""

from __future__ import annotations

import numpy as np


def mismatched_twins(tracks: np.ndarray, seed: int, min_views: int = 3) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For each true track, a mismatched twin: one view's feature replaced by another track's feature in that view.

    `tracks` is (T, V), a 0-based feature index per view and -1 where the track is not seen. For each track t, in
    row order, seen in at least `min_views` views: pick uniformly a view v where it is seen, then uniformly a track
    u ≠ t seen in v whose index there differs from t's (so the twin really shows another feature), and set
    twin[t, v] = tracks[u, v]. When no such u exists in the chosen view, t gets no twin (its row is left as it is).
    Tracks seen in fewer views are left untouched.

    Returns ``(twins, replaced_view, donor)``: the (T, V) int64 copy with the replacements, and per track the view
    replaced and the donor track u (both -1 where no twin was made). Deterministic: the draws come from
    ``np.random.default_rng(seed)`` in row order, two per twin (the view, then the donor), so the same seed gives
    the same output.
    """
    tracks = np.asarray(tracks)
    if tracks.ndim != 2:
        raise ValueError(f"tracks must be a (T, V) array, got shape {tracks.shape}")
    twins = np.array(tracks, dtype=np.int64, copy=True)
    T = len(tracks)
    replaced = np.full(T, -1, dtype=np.int64)
    donor = np.full(T, -1, dtype=np.int64)
    rng = np.random.default_rng(seed)
    seen = tracks >= 0
    for t in range(T):
        views = np.flatnonzero(seen[t])
        if len(views) < min_views:
            continue
        v = int(views[rng.integers(len(views))])
        column = tracks[:, v]
        candidates = np.flatnonzero((column >= 0) & (column != tracks[t, v]))
        candidates = candidates[candidates != t]
        if len(candidates) == 0:
            continue
        u = int(candidates[rng.integers(len(candidates))])
        twins[t, v] = tracks[u, v]
        replaced[t] = v
        donor[t] = u
    return twins, replaced, donor
