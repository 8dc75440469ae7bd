"""Batched verdicts on M (eq. 50) for N tracks seen by the same cameras: the one definition over array scalars.

A *pattern* (`mvrank.matrix.Pattern`, or its text such as ``"x/x/x"`` for M_p (16), ``"l/l/l"`` for M_l (23),
``"l/x/x"`` for M_lp (33), ``"x/l+l/l"`` for M_pl (39), ``-`` for an occluded view) fixes the shape of M; a
*track* fills it: D_1's vector and the features of every stack, as the rows of an array ``features`` of shape
(N, S, 3) — slot 0 is x_1 or l_1, then each view's stack in order (S = 1 + the number of stacked features). An
optional plane π (eq. 53) is shared by all tracks (a 4-vector) or given per track (N, 4).

M is never written here: `mvrank.matrix.multiple_view_matrix` (eq. 50) runs over *array scalars* — each entry
of each feature is the array of that entry over the N tracks, so every entry of the resulting M is the array of
that entry of all N matrices, computed by the same ``+``, ``-``, ``*`` as one matrix at a time. Two scalar kinds:

- `exact_ranks`: `mvrank.numeric.residues.Residues`, int64 arrays modulo primes p < 2³⁰ with lazy reduction. The
  features are integers and the cameras (R_i, T_i) exact rationals scaled to integers. Scaling a feature or a
  camera by a nonzero number does not change rank(M): x_1 (or l_1) scales the columns R_i D_1 of every view
  (and π¹ D_1), a feature of D_i^⊥ scales its own rows, d·(R_i, T_i) scales the rows of view i and d·π the plane
  row — nonzero row and column scalings keep the rank. So homogeneous integer features are as good as any
  representative. The rank modulo p never exceeds the rank over Q (a minor vanishing over Z vanishes mod p), and
  it equals the rank for at least one of the primes used once their product exceeds a bound H on the |k×k
  minors| of the integer M (a nonzero minor below the product cannot be divisible by all of them). H comes from
  `Residues`' companion `Bound`: the same `multiple_view_matrix` over bounds on the data's magnitudes bounds
  every entry, and Hadamard's inequality (by rows and by columns, the smaller) bounds the minors. The rank mod
  p is computed by vectorised fraction-free Gaussian elimination (column operations b ← b·a_k − a·b_k, which
  need no inverse). Tracks at the largest possible rank (2 for a point D_1; 3 for a line, since l̂_1 has rank 2)
  stop after the first prime; the others once the primes' product exceeds the bound for the minors larger than
  the rank found.
- `float_verdicts`: float64 arrays. The stacked M (N, rows, cols) is the matrix `floatrank.float_matrix` builds
  one track at a time from the inputs rounded to float64 (the same operations on the same numbers, so bitwise
  the same), its singular values come from the same LAPACK routine (`numpy.linalg.svd`, batched), the data
  scale from the same `floatrank.data_scale` over arrays, and the decision is `floatrank.float_decision`'s:
  σ ≤ δ zero, σ > 10δ nonzero, otherwise undecided (rank −1).

`exact_point_ranks(cameras, tracks)` and `float_point_verdicts(cameras, tracks)` are the point-track forms
(M_p, tracks (N, m, 3), cameras with the reference [I, 0] first).
"""

from __future__ import annotations

from collections.abc import Sequence
from math import lcm, prod
from typing import Any

import flint
import numpy as np

from mvrank.geometry import Camera
from mvrank.linalg import Matrix
from mvrank.matrix import Feature, Pattern, multiple_view_matrix
from mvrank.numbers import to_float
from mvrank.numeric.floatrank import GAMMA, MARGIN, UNIT, InexactOverflow, data_scale
from mvrank.numeric.residues import INT64_MAX, Bound, Residues, symmetric

# The 32 largest primes below 2**30 (their product is about 2**960): reduced residues multiply below 2**60.
PRIMES = (1073741789, 1073741783, 1073741741, 1073741723, 1073741719, 1073741717, 1073741689, 1073741671,
          1073741663, 1073741651, 1073741621, 1073741567, 1073741561, 1073741527, 1073741503, 1073741477,
          1073741467, 1073741441, 1073741419, 1073741399, 1073741387, 1073741381, 1073741371, 1073741329,
          1073741311, 1073741309, 1073741287, 1073741237, 1073741213, 1073741197, 1073741189, 1073741173)


# --- shared: the pattern, the cameras, the feature array ------------------------------------------------------


def _as_pattern(pattern: Pattern | str, plane: Any) -> Pattern:
    if isinstance(pattern, str):
        return Pattern.parse(pattern, plane=plane is not None)
    if not isinstance(pattern, Pattern):
        raise ValueError(f"pattern: expected a Pattern or its text (e.g. 'x/x/x'), got {type(pattern).__name__}")
    if pattern.plane != (plane is not None):
        raise ValueError(f"plane: the pattern {pattern.text()!r} {'has' if pattern.plane else 'has no'} plane row "
                         f"(eq. 53) but plane is {'None' if plane is None else 'given'}")
    return pattern


def _slots(pattern: Pattern) -> int:
    return 1 + sum(len(stack) for stack in pattern.rows)


def _check_motions(pattern: Pattern, motions: Sequence[Camera]) -> None:
    if len(motions) != len(pattern.rows):
        raise ValueError(f"motions: the pattern {pattern.text()!r} has {len(pattern.rows)} views after the first, "
                         f"got {len(motions)} motions")
    for k, cam in enumerate(motions):
        if not isinstance(cam, Camera):
            raise ValueError(f"motions[{k}]: expected a mvrank.geometry.Camera, got {type(cam).__name__}")


def _feature_array(pattern: Pattern, features: Any, name: str, integer: bool) -> np.ndarray:
    F = np.asarray(features)
    kinds = "iu" if integer else "iuf"
    if F.dtype.kind not in kinds or F.ndim != 3 or F.shape[2] != 3:
        what = "an integer" if integer else "a real"
        raise ValueError(f"{name}: expected {what} array of shape (N, S, 3), got dtype {F.dtype} and shape "
                         f"{F.shape}")
    S = _slots(pattern)
    if F.shape[1] != S:
        raise ValueError(f"{name}: the pattern {pattern.text()!r} has {S} feature slots (D_1 and {S - 1} stacked), "
                         f"got {F.shape[1]}")
    return F


def _features(pattern: Pattern, vectors: Sequence[Sequence[Any]]) -> tuple[Feature, list[list[Feature]]]:
    """D_1 and the stacks D_i^⊥ of `pattern` with slot s's vector `vectors[s]`."""
    d1 = Feature(pattern.d1, list(vectors[0]))
    rows, s = [], 1
    for kinds in pattern.rows:
        rows.append([Feature(kind, list(vectors[s + j])) for j, kind in enumerate(kinds)])
        s += len(kinds)
    return d1, rows


def _exact(e: Any, where: str) -> flint.fmpq:
    if isinstance(e, bool) or not isinstance(e, int | flint.fmpz | flint.fmpq):
        raise ValueError(f"{where}: expected an exact rational (int or flint.fmpq), got {type(e).__name__}")
    return flint.fmpq(e)


def _scaled(q: Sequence[flint.fmpq]) -> list[int]:
    """d·q as Python integers, d > 0 the lcm of the denominators."""
    d = lcm(*(int(e.q) for e in q))
    return [int(e.p) * (d // int(e.q)) for e in q]


def _integer_vector(v: Sequence[Any], where: str) -> list[int]:
    """d·v as Python integers (`_scaled`), each entry checked to be an exact rational."""
    return _scaled([_exact(e, f"{where}[{i}]") for i, e in enumerate(v)])


def integer_camera(cam: Camera, where: str = "camera") -> tuple[list[list[int]], list[int]]:
    """d·[R, T] as Python integers (d > 0 the lcm of the denominators): scales the rows of its view of M by d.

    Raises `ValueError` naming the entry (``{where}.R[i][j]``, ``{where}.T[i]``) that is not an exact rational.
    """
    entries = [_exact(e, f"{where}.R[{i}][{j}]") for i, row in enumerate(cam.R) for j, e in enumerate(row)]
    entries += [_exact(t, f"{where}.T[{i}]") for i, t in enumerate(cam.T)]
    ints = _scaled(entries)
    return [ints[0:3], ints[3:6], ints[6:9]], ints[9:12]


def _stack(M: Matrix, n: int, dtype: type) -> np.ndarray:
    """The entries of M (arrays over the tracks, or numbers shared by all) as one (cols, rows, n) array."""
    rows, cols = len(M), len(M[0]) if M else 0
    out = np.empty((cols, rows, n), dtype=dtype)
    for i, row in enumerate(M):
        for j, e in enumerate(row):
            out[j, i] = e.values if isinstance(e, Residues) else e
    return out


# --- exact ranks -------------------------------------------------------------------------------------------


def _minor_bounds_squared(bounds: list[list[int]], top: int) -> list[int]:
    """H_k² for k = 1 … top: |every k×k minor|² of an integer matrix with |A_ij| ≤ bounds[i][j].

    Hadamard's inequality over the rows (the product of the k largest row norms) and over the columns (for each
    column, the k largest entries), the smaller of the two.
    """
    sq = [[b * b for b in row] for row in bounds]
    row_norms = sorted((sum(row) for row in sq), reverse=True)
    by_column = [sorted((row[j] for row in sq), reverse=True) for j in range(len(bounds[0]))]
    out = []
    for k in range(1, top + 1):
        if k > len(sq):
            out.append(0)  # no k×k minors
            continue
        col_norms = sorted((sum(c[:k]) for c in by_column), reverse=True)
        out.append(min(prod(row_norms[:k]), prod(col_norms[:k])))
    return out


def _rank_mod(M: np.ndarray, p: int) -> np.ndarray:
    """rank mod p of every matrix of M (cols, rows, n) with entries in [0, p), by fraction-free elimination.

    For each column a in turn: k = the first row with a_k ≢ 0; every later column b becomes b·a_k − a·b_k (a
    nonzero multiple of b minus a multiple of a: the span is unchanged, and row k of b is now zero, so the rank is
    1 + the rank of the later columns); a zero column is skipped (a_k is replaced by 1, and a·b_k = 0).
    """
    cols = list(M)
    n = M.shape[2]
    idx = np.arange(n)
    rank = np.zeros(n, dtype=np.int64)
    for j, a in enumerate(cols):
        nz = a != 0
        if j + 1 == len(cols):
            rank += nz.any(axis=0)
            break
        k = nz.argmax(axis=0)
        has = nz[k, idx]
        rank += has
        pivot = np.where(has, a[k, idx], 1)
        for jj in range(j + 1, len(cols)):
            b = cols[jj]
            new = b * pivot
            new -= a * b[k, idx]
            new %= p
            cols[jj] = new
    return rank


def _integer_plane(plane: Any, n: int) -> tuple[list[int] | None, np.ndarray | None]:
    """(shared integer π, None) or (None, per-track (n, 4) int64 array)."""
    if plane is None:
        return None, None
    if isinstance(plane, np.ndarray) and plane.ndim == 2:
        if plane.dtype.kind not in "iu" or plane.shape != (n, 4):
            raise ValueError(f"plane: expected a 4-vector or an integer array of shape ({n}, 4), got dtype "
                             f"{plane.dtype} and shape {plane.shape}")
        return None, _int64(plane, "plane")
    if len(plane) != 4:
        raise ValueError(f"plane: expected a 4-vector or an integer array of shape ({n}, 4)")
    return _integer_vector(list(plane), "plane"), None


def _int64(A: np.ndarray, name: str) -> np.ndarray:
    if A.dtype.kind == "u" and A.size and int(A.max()) > INT64_MAX:
        raise ValueError(f"{name}: integers beyond the int64 range")
    return A.astype(np.int64, copy=False)


def _magnitude(A: np.ndarray) -> int:
    """max |A| as a Python int (exact also for −2⁶³)."""
    return max(-int(A.min()), int(A.max()), 0) if A.size else 0


def _residues(values: np.ndarray, p: int, bound: int) -> Residues:
    return Residues(values, p, bound) if bound <= INT64_MAX else Residues(values, p)


def exact_ranks(pattern: Pattern | str, motions: Sequence[Camera], features: np.ndarray,
                plane: Sequence[Any] | np.ndarray | None = None) -> np.ndarray:
    """Exact rank over Q of M (eq. 50; with `plane`, the row 53) for every track: an int64 array of shape (N,).

    `motions[k]` = (R_{k+2}, T_{k+2}) with exact rationals (int / flint.fmpz / flint.fmpq), the same for all
    tracks; `features` an integer array (N, S, 3) in the slot order of the module docstring; `plane` None, a
    4-vector of exact rationals shared by all tracks, or an integer array (N, 4). Features are homogeneous: a
    nonzero multiple of x_1 / l_1 scales columns of M, of a stacked feature or of d·(R_i, T_i) scales rows, so
    rank(M) does not change (module docstring); rational data scaled to integers keeps its rank. Raises
    `ValueError` naming the argument for a wrong dtype or shape, a pattern / slot mismatch, a wrong number of
    motions, inexact camera or plane entries, or integers too large for the built-in primes.
    """
    return _exact_ranks(pattern, motions, features, plane, "features")


def _exact_ranks(pattern: Pattern | str, motions: Sequence[Camera], features: Any, plane: Any,
                 name: str) -> np.ndarray:
    pat = _as_pattern(pattern, plane)
    _check_motions(pat, motions)
    F = _int64(_feature_array(pat, features, name, integer=True), name)
    n = F.shape[0]
    shared_plane, track_planes = _integer_plane(plane, n)
    cams = [integer_camera(c, f"motions[{k}]") for k, c in enumerate(motions)]
    rows = pat.shape()[0]
    if n == 0 or rows == 0:
        return np.zeros(n, dtype=np.int64)

    # Bounds on |entries of M| (the same eq. 50 over `Bound`), then on its minors (Hadamard).
    slots = np.ascontiguousarray(F.transpose(1, 2, 0))  # (S, 3, N): slot s, coordinate j is slots[s, j]
    mags = [[_magnitude(slots[s, j]) for j in range(3)] for s in range(slots.shape[0])]
    plane_mags = None if track_planes is None else [_magnitude(track_planes[:, j]) for j in range(4)]
    pi_b = shared_plane if track_planes is None else [Bound(b) for b in plane_mags]
    d1, stacks = _features(pat, [[Bound(b) for b in slot] for slot in mags])
    Mb = multiple_view_matrix(d1, stacks, [Camera(R, T) for R, T in cams], pi_b)
    # rank(M) ≤ top = min(rows, rank of D_1 + 1): with D_1 = l̂_1 (rank ≤ 2) the first three columns are
    # [D_i^⊥ R_i; π¹] l̂_1 (rank ≤ 2), so every 4×4 minor vanishes identically and needs no certificate.
    top = min(rows, 2 if pat.d1 == "point" else 3)
    H2 = _minor_bounds_squared([[e.value if isinstance(e, Bound) else abs(e) for e in row] for row in Mb], top)
    need = [max(H2[r:]) for r in range(top)]  # rank r found: the larger minors must be certified zero
    if prod(PRIMES) ** 2 <= need[0]:
        raise ValueError(f"{name}: the integers are too large for the built-in primes (minors of M up to "
                         f"~2^{need[0].bit_length() // 2}); scale them down")

    planes_t = None if track_planes is None else np.ascontiguousarray(track_planes.T)  # (4, N)
    rank = np.zeros(n, dtype=np.int64)
    active = np.arange(n)
    modulus = 1
    for p in PRIMES:
        sub = slots if active.size == n else slots[:, :, active]
        vectors = [[_residues(sub[s, j], p, mags[s][j]) for j in range(3)] for s in range(sub.shape[0])]
        if track_planes is not None:
            pt = planes_t if active.size == n else planes_t[:, active]
            pi: list[Any] | None = [_residues(pt[j], p, plane_mags[j]) for j in range(4)]
        else:
            pi = None if shared_plane is None else [symmetric(c, p) for c in shared_plane]
        motions_p = [Camera([[symmetric(e, p) for e in r] for r in R], [symmetric(t, p) for t in T])
                     for R, T in cams]
        d1, stacks = _features(pat, vectors)
        stacked = _stack(multiple_view_matrix(d1, stacks, motions_p, pi), active.size, np.int64)
        stacked %= p
        found = np.maximum(rank[active], _rank_mod(stacked, p))
        rank[active] = found
        modulus *= p
        certified = np.array([modulus**2 > need[r] for r in range(top)] + [True])  # indexed by the rank found
        active = active[~certified[found]]
        if not active.size:
            break
    return rank


# --- float verdicts ----------------------------------------------------------------------------------------


def _float_plane(plane: Any, n: int) -> list[Any] | None:
    if plane is None:
        return None
    if isinstance(plane, np.ndarray) and plane.ndim == 2:
        if plane.dtype.kind not in "iuf" or plane.shape != (n, 4):
            raise ValueError(f"plane: expected a 4-vector or a real array of shape ({n}, 4), got dtype "
                             f"{plane.dtype} and shape {plane.shape}")
        P = np.ascontiguousarray(plane.T, dtype=np.float64)
        return [P[j] for j in range(4)]
    if len(plane) != 4:
        raise ValueError(f"plane: expected a 4-vector or a real array of shape ({n}, 4)")
    return [to_float(c) for c in plane]


def float_verdicts(pattern: Pattern | str, motions: Sequence[Camera], features: np.ndarray,
                   plane: Sequence[Any] | np.ndarray | None = None) -> dict[str, np.ndarray]:
    """Float64 rank of M (eq. 50; with `plane`, the row 53) for every track, under the tolerance model of
    `mvrank.numeric.floatrank`: ``rank`` (N,) with −1 where undecided, ``sigma`` (N, min(rows, cols)) the
    singular values (largest first; (N, cols) whenever M has at least as many rows as columns) and ``delta``
    (N,) the zero threshold γ·u·(data scale).

    The inputs are rounded to float64 as `floatrank.float_inputs` does (motions and a shared plane by
    `to_float`, `features` (N, S, 3) and a per-track plane (N, 4) by NumPy), and each track's verdict equals
    `rank_verdict(M, pattern, "float", scale)` with ``M, scale = float_matrix(...)`` of that track. Raises
    `ValueError` as `exact_ranks` does, and `InexactOverflow` naming the first track whose M or scale is not
    finite in float64.
    """
    return _float_verdicts(pattern, motions, features, plane, "features")


def _float_verdicts(pattern: Pattern | str, motions: Sequence[Camera], features: Any, plane: Any,
                    name: str) -> dict[str, np.ndarray]:
    pat = _as_pattern(pattern, plane)
    _check_motions(pat, motions)
    F = _feature_array(pat, features, name, integer=False)
    n = F.shape[0]
    pi = _float_plane(plane, n)
    fmotions = [Camera([[to_float(e) for e in r] for r in c.R], [to_float(t) for t in c.T]) for c in motions]
    slots = np.ascontiguousarray(F.transpose(1, 2, 0), dtype=np.float64)
    d1, stacks = _features(pat, [[slots[s, j] for j in range(3)] for s in range(slots.shape[0])])
    rows, cols = pat.shape()
    with np.errstate(over="ignore", invalid="ignore"):
        M = multiple_view_matrix(d1, stacks, fmotions, pi)
        scale = np.broadcast_to(data_scale(d1, stacks, fmotions, pi), (n,))
        # (n, rows, cols) as a strided view: the batched SVD copies each matrix out anyway (a copy here is slower)
        A = _stack(M, n, np.float64).transpose(2, 1, 0) if rows else np.zeros((n, 0, cols))
    bad = ~(np.isfinite(A).all(axis=(1, 2)) & np.isfinite(scale))
    if bad.any():
        i = int(np.argmax(bad))
        raise InexactOverflow(f"{name}[{i}]: M or its scale has entries beyond the float64 range (products of the "
                              f"numbers overflow, or they are not finite); write the numbers exactly or rescale "
                              f"them ({int(bad.sum())} of {n} tracks)")
    sigma = np.linalg.svd(A, compute_uv=False) if rows else np.zeros((n, 0))
    delta = GAMMA * UNIT * scale
    nonzero = sigma > MARGIN * delta[:, None]
    between = (sigma > delta[:, None]) & ~nonzero  # float_decision: some σ in (δ, 10δ] leaves it undecided
    rank = np.where(between.any(axis=1), -1, nonzero.sum(axis=1))
    return {"rank": rank, "sigma": sigma, "delta": delta}


# --- point tracks (M_p, eq. 16) ----------------------------------------------------------------------------


def _point_pattern(m: int) -> Pattern:
    return Pattern("point", (("point",),) * (m - 1))


def exact_point_ranks(cameras: Sequence[Camera], tracks: np.ndarray) -> np.ndarray:
    """Exact rank (0, 1 or 2) of M_p (eq. 16) for every track (N, m, 3) of integers; `cameras[0]` must be [I, 0]
    (eq. 15). `exact_ranks` with the pattern ``x/x/…/x``."""
    tracks = np.asarray(tracks)
    if tracks.dtype.kind not in "iu" or tracks.ndim != 3 or tracks.shape[2] != 3:
        raise ValueError("tracks: expected an integer array of shape (N, m, 3)")
    if tracks.shape[1] != len(cameras):
        raise ValueError(f"tracks: {tracks.shape[1]} views but {len(cameras)} cameras")
    if not cameras[0].is_reference():
        raise ValueError("cameras[0]: expected [I, 0]; normalise the cameras first (eq. 15)")
    return _exact_ranks(_point_pattern(len(cameras)), cameras[1:], tracks, None, "tracks")


def float_point_verdicts(cameras: Sequence[Camera], tracks: np.ndarray) -> dict[str, np.ndarray]:
    """Float64 rank of every track's M_p (eq. 16): `rank` (−1 where undecided), `sigma`, `delta` (the zero
    threshold); tracks (N, m, 3), cameras with the reference first. `float_verdicts` with ``x/x/…/x``."""
    tracks = np.asarray(tracks, dtype=float)
    if tracks.ndim != 3 or tracks.shape[2] != 3:
        raise ValueError("tracks: expected an array of shape (N, m, 3)")
    if tracks.shape[1] != len(cameras):
        raise ValueError(f"tracks: {tracks.shape[1]} views but {len(cameras)} cameras")
    return _float_verdicts(_point_pattern(len(cameras)), cameras[1:], tracks, None, "tracks")
