"""High-precision rank with ball arithmetic (python-flint `arb`): certified, or *undecided*, never a guess.

The numbers given (rationals, or floats and mpmath numbers, which are exact binary rationals) are the data.
At `dps` digits:

- **singular values** σ_i of M come from the eigenvalues of the Gram matrix MᵀM, enclosed by
  `arb_mat.eig(multiple=True)`. The Gram matrix is formed at 4·dps digits (plus guard bits), so the σ_i are
  resolved to about 10⁻²ᵈᵖˢ·σ₁ — dps digits of margin below the decision threshold 10⁻ᵈᵖˢ·σ₁ of the gap rule.
  This is the fast path (tens to hundreds of µs, against milliseconds for `mpmath.svd_r` at dps digits;
  `tests/test_numeric_engine.py` checks agreement).
- **the rank certificate**: the coefficients of the characteristic polynomial of MᵀM are (up to sign)
  e_k = Σ (k×k minors of M)² (Cauchy–Binet). rank ≥ k is certified when the ball of e_k lies in (0, ∞).
  A k×k minor is an integer over den^k (den the common denominator of the entries), so a nonzero e_k is at least
  1/den^{2k}: rank < k is certified when |e_k| < 1/den^{2k}. The rank
  is `certified` when both ends meet. The zero certificate needs more digits as the numbers grow (the evidence
  says about how many); short of it, **the gap rule at dps digits** decides: rank r when σ_{r+1}'s ball holds
  0 and lies below 10⁻ᵈᵖˢ·σ₁ while σ_r is certified above ten times that (reported with `certified: false`).
  Otherwise the rank is `None`: undecided, with the certified range.

What the gap rule cannot see: a perturbation below the resolution (about 10⁻²ᵈᵖˢ·σ₁) leaves its σ's ball holding
0, so such a scene is judged like the unperturbed one — no finite precision can tell them apart, and inputs that
carry information below 10⁻²ᵈᵖˢ need a larger dps. Above the resolution a nonzero σ's ball excludes 0 and the
answer is certified.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from math import comb
from typing import Any

import flint
import mpmath

from mvrank.linalg import Matrix


@dataclass(frozen=True)
class HighPrecision:
    rank: int | None
    certified: bool  # True: both ends certified; False: the upper end by the gap rule at dps digits
    certified_lower: int  # rank ≥ this is certified
    certified_upper: int  # rank ≤ this is certified
    singular_values: list[Any]  # arb balls, largest first
    invariants: list[Any]  # e_1 … e_n of the integer row-scaled matrix (arb balls)
    dps: int
    digits_needed: int  # about how many digits would decide the rank (0 when decided)


def to_fmpq(x: Any) -> flint.fmpq:
    """An exact rational from a rational, integer, float or mpmath number (floats and mpf are dyadic)."""
    if isinstance(x, flint.fmpq):
        return x
    if isinstance(x, int | flint.fmpz):
        return flint.fmpq(x)
    if isinstance(x, float):
        if not math.isfinite(x):
            raise ValueError(f"not a finite number: {x}")
        p, q = x.as_integer_ratio()
        return flint.fmpq(p, q)
    if isinstance(x, mpmath.mpf):
        man, exp = x.man_exp  # x = man · 2^exp exactly
        return flint.fmpq(int(man) * 2**exp) if exp >= 0 else flint.fmpq(int(man), 2**-exp)
    if isinstance(x, Fraction):
        return flint.fmpq(x.numerator, x.denominator)
    p, q = x.p, x.q  # sympy Rational
    return flint.fmpq(int(p), int(q))


def _bits(dps: int) -> int:
    return math.ceil(dps * math.log2(10)) + 16


def _sqrt_nonneg(lam: Any) -> Any:
    """√λ for a real ball; a ball straddling 0 gives [0, √upper]."""
    if lam.lower() > 0:
        return lam.sqrt()
    hi = lam.upper()
    if hi <= 0:
        return flint.arb(0)
    root = hi.sqrt()
    return flint.arb(root / 2, root / 2)


def _approximate_eigenvalues(G: Any) -> list[Any]:
    """Eigenvalue balls of G when arb cannot isolate them (clusters): mpmath's eigenvalues of the midpoint of G at
    the working precision, widened by n·max(radius of G's entries) (Weyl: the symmetric G moves its eigenvalues by
    at most ‖G − mid G‖₂) plus the midpoint computation's own error."""
    n = G.nrows()
    digits = int(flint.ctx.prec * math.log10(2)) + 10
    spread = flint.arb(0)
    for r in range(n):
        for c in range(n):
            spread = spread.union(flint.arb(G[r, c].rad()))
    with mpmath.workdps(digits):
        A = mpmath.matrix([[mpmath.mpf(G[r, c].mid().str(digits, radius=False)) for c in range(n)]
                           for r in range(n)])
        values = [flint.arb(mpmath.nstr(v, digits)) for v in mpmath.eigsy(A, eigvals_only=True)]
    return [flint.arb(v.mid(), n * spread.upper() + abs(v.mid()) * flint.arb(10) ** (20 - digits) + v.rad())
            for v in values]


def _eigenvalues(G: Any, e: list[Any]) -> list[Any]:
    """Eigenvalues of the Gram matrix G as balls.

    With r leading invariants certified nonzero, the characteristic polynomial is x^{n−r}·q(x) + (terms whose
    coefficients are balls around 0): the r nonzero eigenvalues are the roots of q = x^r − e_1x^{r−1} + … ± e_r
    (isolated and refined by `acb_poly.roots`, cheap), and each of the others is at most e_{r+1}·C(n, r)/e_r (since
    e_{r+1} ≥ λ_1⋯λ_{r+1} and e_r ≤ C(n, r)·λ_1⋯λ_r). `arb_mat.eig` is the fallback when q has clustered roots.
    """
    n = len(e)
    r = 0
    while r < n and e[r] > 0:
        r += 1
    try:
        if r:
            q = flint.acb_poly([e[r - j - 1] * (-1) ** (r - j) if j < r else flint.arb(1) for j in range(r + 1)])
            tol = (abs(e[0]).upper() + 1) * flint.arb(2) ** (64 - flint.ctx.prec)
            roots = [z.real for z in q.roots(tol=tol)]
        else:
            roots = []
    except ValueError:
        try:
            return [z.real for z in G.eig(multiple=True)]
        except ValueError:  # clustered eigenvalues arb cannot isolate: midpoint eigenvalues, no radius
            return _approximate_eigenvalues(G)
    if r < n:
        bound = abs(e[r]).upper() * comb(n, r) / (e[r - 1].lower() if r else flint.arb(1))
        rest = [flint.arb(0, bound)] * (n - r) if bound > 0 else [flint.arb(0)] * (n - r)
    else:
        rest = []
    return roots + rest


def _balls(M: Matrix, dps: int) -> tuple[list[Any], list[Any], list[Any]]:
    """Singular values of M (largest first), e_1 … e_n of M and the zero bounds 1/P_k², as balls.

    e_k = Σ (k×k minors of M)² (Cauchy–Binet: the coefficients of the characteristic polynomial of MᵀM). With
    den the common denominator of the entries, a k×k minor of M is an integer over den^k, so a nonzero one is
    at least 1/den^k in size: e_k < 1/den^{2k} proves e_k = 0.
    """
    try:
        Q = flint.fmpq_mat(M)  # rationals and integers go straight in
    except TypeError:
        Q = flint.fmpq_mat([[to_fmpq(e) for e in r] for r in M])
    den = Q.numer_denom()[1]  # every row's denominator divides the common one
    old = flint.ctx.prec
    try:
        flint.ctx.prec = 4 * _bits(dps) + 64
        A = flint.arb_mat(Q)
        G = A.transpose() * A
        n = G.nrows()
        coeffs = G.charpoly().coeffs()  # c_0 + … + x^n with c_{n−k} = (−1)^k e_k
        e = [coeffs[n - k] * (-1) ** k for k in range(1, n + 1)]
        bounds, P = [], flint.fmpz(1)
        for _ in range(n):
            P *= den
            bounds.append(flint.arb(1) / flint.arb(P * P))
        if n == 2:  # closed form: λ = (e_1 ± √(e_1² − 4e_2)) / 2
            disc = e[0] * e[0] - 4 * e[1]
            root = _sqrt_nonneg(disc)
            lams = [(e[0] + root) / 2, (e[0] - root) / 2]
        else:
            lams = _eigenvalues(G, e)
        sigmas = sorted((_sqrt_nonneg(lam) for lam in lams), key=lambda b: b.mid(), reverse=True)
        return sigmas, e, bounds
    finally:
        flint.ctx.prec = old


def hp_rank(M: Matrix, dps: int = 50) -> HighPrecision:
    """The rank of M certified at `dps` digits, or None with the certified range (see the module docstring)."""
    if not M:
        return HighPrecision(0, True, 0, 0, [], [], dps, 0)
    sigmas, e, zero_below = _balls(M, dps)
    n = len(e)
    lower = 0
    for k in range(1, n + 1):
        if e[k - 1] > 0:  # arb comparison: True only when the whole ball is > 0
            lower = k
        else:
            break
    upper = n
    for k in range(1, n + 1):
        if abs(e[k - 1]) < zero_below[k - 1]:  # smaller than any nonzero e_k can be: e_k = 0, so rank < k
            upper = k - 1
            break
    rank = lower if lower == upper else None
    certified = rank is not None
    if rank is None and lower < len(sigmas):
        # the gap rule at dps digits: σ_{lower+1} is indistinguishable from 0 (its ball holds 0) and below
        # 10⁻ᵈᵖˢ·σ₁, while σ_lower (certified > 0) is above 10·10⁻ᵈᵖˢ·σ₁
        delta = sigmas[0].mid() * flint.arb(10) ** (-dps)
        below = sigmas[lower].lower() <= 0 and sigmas[lower].upper() <= delta
        above = lower == 0 or sigmas[lower - 1].lower() > 10 * delta
        if below and above:
            rank = lower
    need = 0
    if not certified:
        # deciding e_{lower+1} = 0 needs its error below 1/P²: about log10(|e| · P²) / 2 digits at 2·dps
        k = lower
        mag = (abs(e[k].mid()) + 1) / zero_below[k]
        need = int(float(mag.log() / math.log(10))) // 2 + 10
    return HighPrecision(rank, certified, lower, upper, sigmas, e, dps, need)
