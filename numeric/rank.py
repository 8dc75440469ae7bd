"""Rank of M over each kind of number, with its evidence (DESIGN.md, "Numbers").

- exact rationals: `exact_rank` (python-flint `fmpq_mat.rank`), `sympy_rank` (a slow cross-check);
- high precision on exact data: `hp_evidence` — certified by ball arithmetic or undecided
  (`mvrank.numeric.highprec`);
- inexact numbers (floats, or mpmath numbers carrying `dps` digits): singular values and the tolerance model of
  `mvrank.numeric.floatrank` — σ ≤ δ zero, σ > 10δ nonzero, otherwise undecided — with δ = γ·u·(data scale)
  and u = 2⁻⁵³ or 10⁻ᵈᵖˢ (`float_evidence`, `mpmath_evidence`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import flint

from mvrank.linalg import Matrix

if TYPE_CHECKING:
    import numpy as np

# numpy, mpmath and sympy are imported inside the functions that use them: the exact path (python-flint only)
# is what `mvrank check` runs on exact scenes, and its start-up should not pay for the others.


def _g(x: Any) -> float:
    return float(f"{float(x):.6e}")


@dataclass(frozen=True)
class RankEvidence:
    """A rank (None when undecided) and what it rests on."""

    rank: int | None
    method: str
    exact: bool
    precision: str
    singular_values: list[float] = field(default_factory=list)
    zero_threshold: float | None = None
    nonzero_threshold: float | None = None
    extra: dict[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"method": self.method, "precision": self.precision}
        if self.singular_values:
            out["singular_values"] = [_g(s) for s in self.singular_values]
        if self.zero_threshold is not None:
            out["zero_threshold"] = _g(self.zero_threshold)
            out["nonzero_threshold"] = _g(self.nonzero_threshold)
        out.update(self.extra)
        return out


def _flat(M: Matrix) -> list:
    return [e for row in M for e in row]


def exact_rank(M: Matrix) -> int:
    """Exact rank of a matrix of rationals (python-flint)."""
    if not M:
        return 0
    return flint.fmpq_mat(len(M), len(M[0]), _flat(M)).rank()


def exact_evidence(M: Matrix) -> RankEvidence:
    return RankEvidence(exact_rank(M), "python-flint fmpq_mat.rank", True, "exact rationals")


def sympy_rank(M: Matrix) -> int:
    """Exact rank with sympy (entries converted to sympy numbers)."""
    import sympy

    return sympy.Matrix(M).rank() if M else 0


def hp_evidence(M: Matrix, dps: int = 50) -> RankEvidence:
    """Certified rank of exact data at `dps` digits (arb balls), or undecided with the certified range."""
    from mvrank.numeric.highprec import hp_rank

    h = hp_rank(M, dps)
    extra: dict[str, Any] = {"certified": h.certified, "certified_range": [h.certified_lower, h.certified_upper],
                             "singular_value_radii": [_g(s.rad()) for s in h.singular_values]}
    if not h.certified:
        extra["digits_to_certify"] = h.digits_needed
    return RankEvidence(h.rank, "arb ball arithmetic: Gram eigenvalues and Cauchy–Binet certificate", False,
                        f"dps={dps} (σ resolved to 10^-{2 * dps} of σ₁)", [s.mid() for s in h.singular_values],
                        extra=extra)


def _tolerance(sigmas: list, unit: float, scale: float, scale_kind: str, method: str, precision: str
               ) -> RankEvidence:
    from mvrank.numeric.floatrank import GAMMA, MARGIN, float_decision

    delta = GAMMA * unit * scale
    rank = float_decision(sigmas, delta)
    return RankEvidence(rank, method, False, precision, [float(s) for s in sigmas], delta, MARGIN * delta,
                        extra={"tolerance_model": f"δ = {GAMMA:g}·u·scale, u = {unit:.3g}, scale from {scale_kind}"})


def float_evidence(M: Matrix | np.ndarray, scale: float | None = None) -> RankEvidence:
    """float64 singular values and the tolerance model; `scale` from `floatrank.data_scale` when known."""
    from mvrank.numeric.floatrank import UNIT, float_singular_values, matrix_scale

    sigmas = list(float_singular_values(M))
    kind = "the scene's data" if scale is not None else "‖M‖_F·√(rows·cols) (inputs unknown)"
    return _tolerance(sigmas, UNIT, scale if scale is not None else matrix_scale(M), kind, "numpy.linalg.svd",
                      "float64")


def mpmath_singular_values(M: Matrix, dps: int) -> list:
    """Reference singular values by `mpmath.svd_r` at `dps` digits (largest first)."""
    import mpmath

    from mvrank.numeric.highprec import to_fmpq

    with mpmath.workdps(dps):
        A = mpmath.matrix([[e if isinstance(e, mpmath.mpf) else mpmath.mpf(int(to_fmpq(e).p)) / int(to_fmpq(e).q)
                            for e in row] for row in M])
        return sorted(mpmath.svd_r(A, compute_uv=False), reverse=True)


def mpmath_evidence(M: Matrix, dps: int, scale: float | None = None) -> RankEvidence:
    """Rank of inexact numbers that carry `dps` digits (e.g. mpmath data): svd_r and the tolerance model."""
    import mpmath

    sigmas = mpmath_singular_values(M, dps)
    if scale is None:
        scale_kind = "‖M‖_F·√(rows·cols) (inputs unknown)"
        scale = float(mpmath.mnorm(mpmath.matrix(M), "f")) * (len(M) * len(M[0])) ** 0.5
    else:
        scale_kind = "the scene's data"
    return _tolerance([float(s) for s in sigmas], 10.0**-dps, scale, scale_kind, "mpmath.svd_r", f"mpmath dps={dps}")
