"""The χ² law of the noise verdict (`mvrank.numeric.measured`): tail, quantile and power, for integer degrees
of freedom, from closed forms (no SciPy).

- `sf(x, k)` = P(χ²_k > x): for even k, e^{−x/2} Σ_{j<k/2} (x/2)^j / j!; for odd k, erfc(√(x/2)) plus
  e^{−x/2} Σ_{j=1}^{(k−1)/2} (x/2)^{j−1/2} / Γ(j + 1/2) (terms summed in logarithms, so nothing overflows);
- `log10_sf(x, k)`: its decimal logarithm, from mpmath's regularised incomplete gamma function where the float
  underflows (a mismatched track's tail is far below 10⁻³⁰⁰);
- `isf(alpha, k)`: the threshold q with P(χ²_k > q) = α (bisection, cached);
- `noncentrality(alpha, k, power)`: the non-centrality λ₀ at which the level-α test has the given power,
  P(χ²_k(λ₀) > q) = power, the non-central tail being the Poisson mixture Σ_j e^{−λ/2}(λ/2)^j/j! · sf(q, k + 2j)
  (Baarda's λ₀, from which the minimal detectable bias follows).
"""

from __future__ import annotations

import math
from functools import lru_cache


def _check(k: int) -> None:
    if not isinstance(k, int) or k < 1:
        raise ValueError(f"degrees of freedom: expected a positive integer, got {k!r}")


def sf(x: float, k: int) -> float:
    """P(χ²_k > x) for x ≥ 0 (0.0 where it underflows float64; see `log10_sf`)."""
    _check(k)
    if x <= 0:
        return 1.0
    h = x / 2
    logh = math.log(h)
    if k % 2 == 0:
        return sum(math.exp(-h + j * logh - math.lgamma(j + 1)) for j in range(k // 2))
    total = math.erfc(math.sqrt(h))
    return total + sum(math.exp(-h + (j - 0.5) * logh - math.lgamma(j + 0.5)) for j in range(1, (k - 1) // 2 + 1))


def log10_sf(x: float, k: int) -> float:
    """log₁₀ P(χ²_k > x), finite however far in the tail x lies."""
    p = sf(x, k)
    if p > 1e-290:
        return math.log10(p)
    import mpmath

    with mpmath.workdps(30):
        return float(mpmath.log10(mpmath.gammainc(mpmath.mpf(k) / 2, mpmath.mpf(x) / 2, regularized=True)))


@lru_cache(maxsize=4096)
def isf(alpha: float, k: int) -> float:
    """The upper-α quantile of χ²_k: sf(q, k) = α (relative accuracy 1e-13)."""
    _check(k)
    if not 0 < alpha < 1:
        raise ValueError(f"alpha: expected a level in (0, 1), got {alpha!r}")
    lo, hi = 0.0, max(2.0 * k, 1.0)
    while sf(hi, k) > alpha:
        hi *= 2
    while hi - lo > 1e-13 * hi:
        mid = (lo + hi) / 2
        if sf(mid, k) > alpha:
            lo = mid
        else:
            hi = mid
    return (lo + hi) / 2


def noncentral_sf(x: float, k: int, lam: float) -> float:
    """P(χ²_k(λ) > x), the Poisson mixture of central tails (terms until they no longer count)."""
    _check(k)
    if lam <= 0:
        return sf(x, k)
    h = lam / 2
    total = 0.0
    centre = int(h)
    for j in range(max(0, centre - 60 - int(10 * math.sqrt(h))), centre + 60 + int(10 * math.sqrt(h)) + 1):
        weight = math.exp(-h + j * math.log(h) - math.lgamma(j + 1))
        total += weight * sf(x, k + 2 * j)
    return min(total, 1.0)


@lru_cache(maxsize=4096)
def noncentrality(alpha: float, k: int, power: float) -> float:
    """λ₀ with P(χ²_k(λ₀) > isf(α, k)) = power: a bias whose non-centrality is λ₀ is detected with that power."""
    if not 0 < power < 1:
        raise ValueError(f"power: expected a probability in (0, 1), got {power!r}")
    q = isf(alpha, k)
    lo, hi = 0.0, 1.0
    while noncentral_sf(q, k, hi) < power:
        hi *= 2
    while hi - lo > 1e-10 * hi:
        mid = (lo + hi) / 2
        if noncentral_sf(q, k, mid) < power:
            lo = mid
        else:
            hi = mid
    return (lo + hi) / 2


__all__ = ["isf", "log10_sf", "noncentral_sf", "noncentrality", "sf"]
