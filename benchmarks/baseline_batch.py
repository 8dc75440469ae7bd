# FROZEN BASELINE — not part of the package and never imported by it.
#
# This is `numeric/batch.py` as it was before issue 7 (item 4): the pre-issue-7 hand-written M_p (eq. 16), a
# second writing of M vectorised by hand (modular int64 for exact ranks, a closed form for the float64 singular
# values). Since issue 7 the package builds every batched M with the one definition
# `mvrank.matrix.multiple_view_matrix` (eq. 50) over array scalars; this copy is kept only as the speed (and
# agreement) baseline of `benchmarks/bench_verdicts.py`. Do not edit it or import it from `mvrank`.

"""Batched verdicts for many point tracks seen by the same m cameras: M_p (eq. 16) for each track, vectorised.

Tracks are an array of shape (N, m, 3): the image x_i of each track in each view (homogeneous; any scale).

- `exact_point_ranks(cameras, tracks)`: exact ranks of all N matrices M_p for integer tracks (int64) and exact
  rational cameras. M_p is built modulo several primes p < 2³⁰ with NumPy int64 (the cameras are first scaled
  to integers, which scales each row group of M_p and keeps its rank). A nonzero 2×2 minor or entry mod p is
  nonzero over Z, so rank 2 (or ≥ 1) is certified by one prime; vanishing modulo primes whose product exceeds
  twice the Hadamard-type bound on the integers proves the minors (entries) are zero. Exact, no floats.
- `float_point_verdicts(cameras, tracks)`: float64 singular values of every M_p from a stable closed form
  (σ₁σ₂ = ‖a‖·‖b − (a·b/‖a‖²)a‖, σ₁² + σ₂² = ‖a‖² + ‖b‖² for the two columns a, b), with the tolerance
  model of `mvrank.numeric.floatrank`: σ ≤ δ is zero, σ > 10δ nonzero, between undecided.
"""

from __future__ import annotations

from collections.abc import Sequence
from math import lcm, prod

import flint
import numpy as np

from mvrank.geometry import Camera
from mvrank.numeric.floatrank import GAMMA, MARGIN, UNIT

# the largest primes below 2**30: products of two residues stay below 2**60, sums of three below 2**62
PRIMES = (1073741789, 1073741783, 1073741741, 1073741723, 1073741719, 1073741717, 1073741689, 1073741671,
          1073741663, 1073741651, 1073741621, 1073741567, 1073741561, 1073741527, 1073741503, 1073741477)


def integer_camera(cam: Camera) -> tuple[list[list[int]], list[int]]:
    """d·[R, T] as Python integers (d > 0 the lcm of the denominators): scales view i's rows of M_p by d."""
    entries = [flint.fmpq(e) for row in cam.R for e in row] + [flint.fmpq(t) for t in cam.T]
    d = lcm(*(int(e.q) for e in entries))
    ints = [int(e.p) * (d // int(e.q)) for e in entries]
    return [ints[0:3], ints[3:6], ints[6:9]], ints[9:12]


def _residues(cams: Sequence[tuple[list[list[int]], list[int]]], p: int) -> tuple[np.ndarray, np.ndarray]:
    R = np.array([[[e % p for e in row] for row in c[0]] for c in cams], dtype=np.int64)
    T = np.array([[t % p for t in c[1]] for c in cams], dtype=np.int64)
    return R, T


def _cross_mod(x: np.ndarray, v: np.ndarray, p: int) -> np.ndarray:
    return np.stack([(x[:, 1] * v[:, 2] - x[:, 2] * v[:, 1]) % p,
                     (x[:, 2] * v[:, 0] - x[:, 0] * v[:, 2]) % p,
                     (x[:, 0] * v[:, 1] - x[:, 1] * v[:, 0]) % p], axis=1)


def _columns_mod(R: np.ndarray, T: np.ndarray, tracks: np.ndarray, p: int) -> tuple[np.ndarray, np.ndarray]:
    """The two columns of M_p (N, 3(m−1)) mod p: x̂_i R_i x_1 and x̂_i T_i."""
    t = tracks % p
    x1 = t[:, 0, :]
    a, b = [], []
    for i in range(1, t.shape[1]):
        v = (x1 @ R[i - 1].T) % p
        a.append(_cross_mod(t[:, i, :], v, p))
        b.append(_cross_mod(t[:, i, :], np.broadcast_to(T[i - 1], x1.shape), p))
    return np.concatenate(a, axis=1), np.concatenate(b, axis=1)


def _rank_mod(a: np.ndarray, b: np.ndarray, p: int) -> tuple[np.ndarray, np.ndarray]:
    """(any entry nonzero, some 2×2 minor nonzero) mod p, per track."""
    nz_a, nz_b = a != 0, b != 0
    any_entry = nz_a.any(axis=1) | nz_b.any(axis=1)
    rows = np.arange(a.shape[0])
    ka = np.argmax(nz_a, axis=1)  # first nonzero of a (0 when a ≡ 0)
    pa, pb = a[rows, ka][:, None], b[rows, ka][:, None]
    minors = (b * pa - a * pb) % p  # the minors against the pivot row of a
    two = np.where(nz_a.any(axis=1), (minors != 0).any(axis=1), False)
    return any_entry, two


def exact_point_ranks(cameras: Sequence[Camera], tracks: np.ndarray) -> np.ndarray:
    """Exact rank (0, 1 or 2) of M_p for every track; `cameras[0]` must be [I, 0] (eq. 15)."""
    tracks = np.asarray(tracks)
    if tracks.dtype.kind not in "iu" or tracks.ndim != 3 or tracks.shape[2] != 3:
        raise ValueError("tracks: expected an integer array of shape (N, m, 3)")
    if tracks.shape[1] != len(cameras):
        raise ValueError(f"tracks: {tracks.shape[1]} views but {len(cameras)} cameras")
    if not cameras[0].is_reference():
        raise ValueError("cameras[0]: expected [I, 0]; normalise the cameras first (eq. 15)")
    cams = [integer_camera(c) for c in cameras[1:]]
    xmax = int(np.abs(tracks).max()) if tracks.size else 0
    rmax = max((abs(e) for c in cams for row in c[0] for e in row), default=0)
    tmax = max((abs(t) for c in cams for t in c[1]), default=0)
    amax = 2 * xmax * 3 * rmax * xmax  # |(x̂_i R_i x_1)_k| ≤ 2·|x|·3·|R|·|x|
    bmax = 2 * xmax * tmax
    minor_bound = 2 * amax * bmax  # |a_k b_l − a_l b_k|
    need = 2 * max(minor_bound, amax, bmax) + 1
    n = tracks.shape[0]
    any_entry = np.zeros(n, dtype=bool)
    two = np.zeros(n, dtype=bool)
    used = 0
    for p in PRIMES:
        R, T = _residues(cams, p)
        a, b = _columns_mod(R, T, tracks, p)
        e, t = _rank_mod(a, b, p)
        any_entry |= e
        two |= t
        used += 1
        if prod(PRIMES[:used]) > need:
            break
    else:
        raise ValueError("tracks: the integers are too large for the built-in primes; scale them down")
    return np.where(two, 2, np.where(any_entry, 1, 0))


def _columns_float(cameras: Sequence[Camera], tracks: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    x = np.asarray(tracks, dtype=float)
    x1 = x[:, 0, :]
    a, b, scale2 = [], [], np.zeros(x.shape[0])
    n1 = np.linalg.norm(x1, axis=1)
    for i, cam in enumerate(cameras[1:], start=1):
        R = np.array(cam.R, dtype=float)
        T = np.array(cam.T, dtype=float)
        a.append(np.cross(x[:, i, :], x1 @ R.T))
        b.append(np.cross(x[:, i, :], T))
        s = np.linalg.norm(x[:, i, :], axis=1) * (np.linalg.norm(R) * n1 + np.linalg.norm(T))
        scale2 += 3 * s * s
    return np.concatenate(a, axis=1), np.concatenate(b, axis=1), np.sqrt(scale2)


def float_point_singular_values(cameras: Sequence[Camera], tracks: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(σ of shape (N, 2), data scale of shape (N,)) for every track's M_p in float64."""
    a, b, scale = _columns_float(cameras, tracks)
    na2 = np.einsum("ij,ij->i", a, a)
    nb2 = np.einsum("ij,ij->i", b, b)
    with np.errstate(divide="ignore", invalid="ignore"):
        proj = np.where(na2 > 0, np.einsum("ij,ij->i", a, b) / na2, 0.0)
    perp = b - proj[:, None] * a
    P = np.sqrt(na2) * np.linalg.norm(perp, axis=1)  # σ₁σ₂ (with a = 0 this is 0 and σ₁ = ‖b‖)
    S = na2 + nb2
    s1 = np.sqrt((S + np.sqrt(np.maximum(S * S - 4 * P * P, 0.0))) / 2)
    with np.errstate(divide="ignore", invalid="ignore"):
        s2 = np.where(s1 > 0, P / s1, 0.0)
    return np.stack([s1, s2], axis=1), scale


def float_point_verdicts(cameras: Sequence[Camera], tracks: np.ndarray) -> dict[str, np.ndarray]:
    """Float64 rank of every track's M_p: `rank` (−1 where undecided), `sigma`, `delta` (the zero threshold)."""
    sigma, scale = float_point_singular_values(cameras, tracks)
    delta = GAMMA * UNIT * scale
    zero = sigma <= delta[:, None]
    nonzero = sigma > MARGIN * delta[:, None]
    decided = (zero | nonzero).all(axis=1)
    rank = np.where(decided, nonzero.sum(axis=1), -1)
    return {"rank": rank, "sigma": sigma, "delta": delta}
