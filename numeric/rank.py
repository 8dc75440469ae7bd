"""Rank of M over each kind of scalar (DESIGN.md, "Numbers").

- `exact_rank`: python-flint `fmpq_mat.rank` over Q — exact.
- `sympy_rank`: `sympy.Matrix.rank` — exact over sympy's rationals (slow; a cross-check).
- `mpmath_rank`: singular values at `dps` digits, with a stated decision rule (below).
- `float_rank`: NumPy singular values in double precision, same rule with ε = 2⁻⁵³.

Decision rule for the two inexact kinds. Rounding the entries of M to `u` (10⁻ᵈᵖˢ or 2⁻⁵³) and
computing its SVD changes each singular value by at most about δ = c·u·‖M‖_F with
c = √(rows·cols) (entry rounding, Weyl's inequality) plus a small multiple for the SVD itself; we use
c = 4·√(rows·cols). A singular value σ ≤ δ is counted as zero (consistent with zero at this precision);
σ > `margin`·δ (default 10) as nonzero; anything in between makes the rank **undecided** (None).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import flint
import mpmath
import numpy as np
import sympy

from mvrank.errors import MvrankError
from mvrank.linalg import Matrix

DEFAULT_MARGIN = 10.0


class InexactOverflow(MvrankError):
    """Float64 cannot hold the entries of M."""

FLOAT_UNIT = 2.0**-53


@dataclass(frozen=True)
class RankEvidence:
    """A rank (None when undecided) and what it rests on."""

    rank: int | None
    method: str
    exact: bool
    singular_values: list[float] = field(default_factory=list)
    zero_threshold: float | None = None
    nonzero_threshold: float | None = None
    precision: str = ""

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"method": self.method, "precision": self.precision}
        if not self.exact:
            out["singular_values"] = [float(f"{s:.6e}") for s in self.singular_values]
            out["zero_threshold"] = float(f"{self.zero_threshold:.6e}")
            out["nonzero_threshold"] = float(f"{self.nonzero_threshold:.6e}")
        return out


def _flat(M: Matrix) -> list:
    return [e for row in M for e in row]


def exact_rank(M: Matrix) -> int:
    """Exact rank of a matrix of rationals (python-flint)."""
    if not M:
        return 0
    return flint.fmpq_mat(len(M), len(M[0]), _flat(M)).rank()


def exact_evidence(M: Matrix) -> RankEvidence:
    return RankEvidence(exact_rank(M), "python-flint fmpq_mat.rank", True, precision="exact rationals")


def sympy_rank(M: Matrix) -> int:
    """Exact rank with sympy (entries converted to sympy numbers)."""
    return sympy.Matrix(M).rank() if M else 0


def _decide(sigmas: list, delta, margin: float) -> int | None:
    rank = 0
    for s in sigmas:
        if s > margin * delta:
            rank += 1
        elif s > delta:
            return None
    return rank


def mpmath_rank(M: Matrix, dps: int = 50, margin: float = DEFAULT_MARGIN) -> RankEvidence:
    """Rank from singular values computed with mpmath at `dps` digits (None when undecided)."""
    rows, cols = len(M), len(M[0])
    with mpmath.workdps(dps):
        A = mpmath.matrix([[mpmath.mpf(e) if not isinstance(e, flint.fmpq) else
                            mpmath.mpf(int(e.p)) / int(e.q) for e in row] for row in M])
        sigmas = sorted(mpmath.svd_r(A, compute_uv=False), reverse=True)
        fro = mpmath.mnorm(A, "f")
        delta = 4 * mpmath.sqrt(rows * cols) * mpmath.mpf(10) ** (-dps) * fro
        rank = _decide(sigmas, delta, margin)
        return RankEvidence(rank, "mpmath.svd_r", False, [float(s) for s in sigmas], float(delta),
                            float(margin * delta), f"mpmath dps={dps}")


def float_rank(M: Matrix | np.ndarray, margin: float = DEFAULT_MARGIN) -> RankEvidence:
    """Rank from NumPy's double-precision singular values (None when undecided)."""
    A = np.asarray(M, dtype=float)
    if not np.all(np.isfinite(A)):
        raise InexactOverflow("M has entries beyond the float64 range (products of the scene's numbers overflow); "
                              "write the numbers exactly or rescale them")
    rows, cols = A.shape
    sigmas = list(np.linalg.svd(A, compute_uv=False))
    delta = 4 * math.sqrt(rows * cols) * FLOAT_UNIT * float(np.linalg.norm(A))
    rank = _decide(sigmas, delta, margin)
    return RankEvidence(rank, "numpy.linalg.svd", False, [float(s) for s in sigmas], delta,
                        margin * delta, "float64")
