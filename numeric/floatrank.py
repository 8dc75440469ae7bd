"""Float64 rank of M with a stated tolerance model (for other implementations' float outputs).

Model. The inputs (images, coimages, cameras, plane) are floats, each with relative rounding error ≤ u = 2⁻⁵³;
an entry of M is a sum of at most nine products of three inputs (eq. 50), so its error is at most about
γ·u times the size of the products it sums, with γ = 10 covering the input rounding and the few flops. For the
rows of view i the products are bounded by s_i = ‖D_i^⊥ row‖·(‖R_i‖_F·‖D_1‖_F + ‖T_i‖) (the plane row by
‖π¹‖·‖D_1‖_F + |π²|), so ‖ΔM‖_F ≤ δ = γ·u·√(Σ_rows s_row²), and by Weyl's inequality every singular value
moves by at most δ. Hence: σ ≤ δ counts as zero, σ > 10·δ as nonzero, and anything between leaves the rank
**undecided**. The scale is the data's, not ‖M‖'s: near a degeneracy M itself is small while the rounding of
the data is not. Without the inputs (a bare matrix) the scale falls back to ‖M‖_F·√(rows·cols), and the
evidence says so.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from mvrank.errors import MvrankError
from mvrank.geometry import Camera
from mvrank.linalg import Matrix
from mvrank.matrix import Feature
from mvrank.numbers import to_float

UNIT = 2.0**-53
GAMMA = 10.0
MARGIN = 10.0


class InexactOverflow(MvrankError):
    """Float64 cannot hold the entries of M."""


def _square(c: Any) -> Any:
    """c² as float64. Arrays (one value per track, `mvrank.numeric.batch`) use `np.float_power`, which calls the
    C library's ``pow`` as Python's ``float ** 2`` does, so the two paths agree bitwise (``x * x`` differs from
    ``pow(x, 2)`` in the last bit for about one input in a thousand); numbers go through `to_float` and raise
    `OverflowError` when the square leaves the float64 range, arrays give inf there (the caller checks)."""
    if isinstance(c, np.ndarray):
        return np.float_power(c, 2)
    return to_float(c) ** 2


def _sqrt(x: Any) -> Any:
    return np.sqrt(x) if isinstance(x, np.ndarray) else math.sqrt(x)


def _abs(c: Any) -> Any:
    return np.abs(c) if isinstance(c, np.ndarray) else abs(to_float(c))


def _norm(v: Sequence[Any]) -> Any:
    return _sqrt(sum(_square(c) for c in v))


def data_scale(d1: Feature, rows: Sequence[Sequence[Feature]], motions: Sequence[Camera],
               plane: Sequence[Any] | None = None) -> Any:
    """√(Σ_rows s_row²) of the tolerance model (see the module docstring).

    Generic over the scalars of the features and plane: Python numbers give a float; float64 arrays (one value
    per track, as `mvrank.numeric.batch` passes them; the cameras stay numbers) give the array of every track's
    scale, bitwise equal to the float computed one track at a time (same operations in the same order).
    """
    try:
        return _data_scale(d1, rows, motions, plane)
    except OverflowError:
        raise InexactOverflow("the scale of the scene's numbers is beyond the float64 range; write the numbers "
                              "exactly or rescale them") from None


def _data_scale(d1: Feature, rows: Sequence[Sequence[Feature]], motions: Sequence[Camera],
                plane: Sequence[Any] | None) -> Any:
    d1_norm = _norm(d1.vector) * (1.0 if d1.kind == "point" else math.sqrt(2.0))  # ‖l̂‖_F = √2 ‖l‖
    total = 0.0
    for features, cam in zip(rows, motions, strict=True):
        r_norm = _sqrt(sum(_square(e) for row in cam.R for e in row))
        t_norm = _norm(cam.T)
        for f in features:
            s = _norm(f.vector) * (r_norm * d1_norm + t_norm)
            total += (3 if f.kind == "point" else 1) * s * s
    if plane is not None:
        s = _norm(plane[:3]) * d1_norm + _abs(plane[3])
        total += s * s
    return _sqrt(total)


def float_inputs(d1: Feature, rows: Sequence[Sequence[Feature]], motions: Sequence[Camera],
                 plane: Sequence[Any] | None = None):
    """The inputs of eq. (50) rounded to float64 — what another implementation would hold."""
    def feat(f: Feature) -> Feature:
        return Feature(f.kind, [to_float(c) for c in f.vector])

    return (feat(d1), [[feat(f) for f in group] for group in rows],
            [Camera([[to_float(e) for e in r] for r in c.R], [to_float(t) for t in c.T]) for c in motions],
            None if plane is None else [to_float(c) for c in plane])


def float_matrix(d1: Feature, rows: Sequence[Sequence[Feature]], motions: Sequence[Camera],
                 plane: Sequence[Any] | None = None) -> tuple[Matrix, float]:
    """M (eq. 50) built from the inputs rounded to float64, and the data scale of the tolerance model."""
    from mvrank.matrix import multiple_view_matrix

    return multiple_view_matrix(*float_inputs(d1, rows, motions, plane)), data_scale(d1, rows, motions, plane)


def float_singular_values(M: Matrix | np.ndarray) -> np.ndarray:
    A = np.asarray(M, dtype=float)
    if not np.all(np.isfinite(A)):
        raise InexactOverflow("M has entries beyond the float64 range (products of the scene's numbers overflow); "
                              "write the numbers exactly or rescale them")
    return np.linalg.svd(A, compute_uv=False)


def float_decision(sigmas: Sequence[float], delta: float) -> int | None:
    """The rank under the model, or None when some σ lies in (δ, 10δ]."""
    rank = 0
    for s in sigmas:
        if s > MARGIN * delta:
            rank += 1
        elif s > delta:
            return None
    return rank


def matrix_scale(M: Matrix | np.ndarray) -> float:
    """The fallback scale for a bare matrix: ‖M‖_F·√(rows·cols)."""
    A = np.asarray(M, dtype=float)
    return float(np.linalg.norm(A)) * math.sqrt(A.shape[0] * A.shape[1])
