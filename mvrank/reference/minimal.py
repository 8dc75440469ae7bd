"""Exact minimal solvers for the reference target: every *rational* solution, by exact elimination.

The minimal problems (5-point essential matrix, 7-point fundamental matrix, P3P) have algebraic solutions; the
corpus's true answers are rational, so they are rational roots of the eliminant, found exactly by factoring it
over ℚ (python-flint `fmpq_poly.factor`). Irrational solutions are not returned: the reference answers exactly or
not at all.

- `seven_point`: F = F₁ + λF₂ on the 2-D kernel of the 7×9 design; det F = 0 is a cubic in λ.
- `five_point`: Nistér's elimination (2004) done exactly. E = xE₁ + yE₂ + zE₃ + E₄ on the 4-D kernel; the ten
  cubics det E = 0, 2EEᵀE − tr(EEᵀ)E = 0 in the 20 monomials, reduced (Gauss–Jordan) on the first ten; the rows
  ⟨e⟩ − z⟨f⟩, ⟨g⟩ − z⟨h⟩, ⟨i⟩ − z⟨j⟩ are B(z)[x, y, 1]ᵀ = 0 with det B(z) of degree 10.
- `p3p`: Grunert's system for the depths s_i along the rays x_i = [x, y, 1]: s_i²‖x_i‖² − 2s_is_j x_i·x_j +
  s_j²‖x_j‖² = ‖X_i − X_j‖²; with s₂ = us₁, s₃ = vs₁ the resultant in v of two quadratics is a quartic in u; the
  pose is then R = [C₂−C₁, C₃−C₁, ·×·][X₂−X₁, X₃−X₁, ·×·]⁻¹, t = C₁ − RX₁.
"""

from __future__ import annotations

import flint

from mvrank.linalg import Matrix, Vector, cross, det3, inverse, matmul, matvec, transpose
from mvrank.reference.exact import dotq, kernel, rational_sqrt, sq

Q = flint.fmpq
P = flint.fmpq_poly


def rational_roots(p: flint.fmpq_poly) -> list[flint.fmpq]:
    """The distinct rational roots of a nonzero polynomial, increasing."""
    if p == 0:
        return []
    _, factors = p.factor()
    roots = []
    for f, _mult in factors:
        if f.degree() == 1:
            c = f.coeffs()
            roots.append(-Q(c[0]) / Q(c[1]))
    return sorted(set(roots))


def _mat(v: list) -> Matrix:
    return [v[0:3], v[3:6], v[6:9]]


def seven_point(rows: list[list[flint.fmpq]]) -> list[Matrix]:
    """Every rational F with det F = 0 on the 2-D kernel of a 7×9 (or larger) epipolar design."""
    ker = kernel(rows)
    if len(ker) != 2:
        return []
    F1, F2 = _mat(ker[0]), _mat(ker[1])
    lam = P([0, 1])
    cubic = det3([[F1[i][j] + lam * F2[i][j] for j in range(3)] for i in range(3)])
    out = [[[F1[i][j] + r * F2[i][j] for j in range(3)] for i in range(3)] for r in rational_roots(cubic)]
    if det3(F2) == 0:  # the root at λ = ∞
        out.append(F2)
    return out


_MONOMIALS = [(3, 0, 0), (0, 3, 0), (2, 1, 0), (1, 2, 0), (2, 0, 1), (2, 0, 0), (0, 2, 1), (0, 2, 0), (1, 1, 1),
              (1, 1, 0), (1, 0, 2), (1, 0, 1), (1, 0, 0), (0, 1, 2), (0, 1, 1), (0, 1, 0), (0, 0, 3), (0, 0, 2),
              (0, 0, 1), (0, 0, 0)]


def five_point(rows: list[list[flint.fmpq]]) -> list[Matrix]:
    """Every rational essential matrix on the 4-D kernel of a 5×9 epipolar design (Nistér's elimination)."""
    ker = kernel(rows)
    if len(ker) != 4:
        return []
    ctx = flint.fmpq_mpoly_ctx.get(("x", "y", "z"), "lex")
    x, y, z = ctx.gens()
    basis = [_mat(k) for k in ker]
    E = [[x * basis[0][i][j] + y * basis[1][i][j] + z * basis[2][i][j] + basis[3][i][j] for j in range(3)]
         for i in range(3)]
    EEt = [[sum((E[i][k] * E[j][k] for k in range(3)), ctx.from_dict({})) for j in range(3)] for i in range(3)]
    tr = EEt[0][0] + EEt[1][1] + EEt[2][2]
    eqs = [det3(E)] + [2 * sum((EEt[i][k] * E[k][j] for k in range(3)), ctx.from_dict({})) - tr * E[i][j]
                        for i in range(3) for j in range(3)]
    coeffs = [e.to_dict() for e in eqs]
    A = [[Q(c.get(m, 0)) for m in _MONOMIALS] for c in coeffs]
    R, rank = flint.fmpq_mat(A).rref()
    if rank != 10 or any(R[i, i] != 1 for i in range(10)):
        return []

    def poly(row: int) -> tuple[flint.fmpq_poly, flint.fmpq_poly, flint.fmpq_poly]:
        c = [R[row, 10 + k] for k in range(10)]  # xz², xz, x, yz², yz, y, z³, z², z, 1
        return P([c[2], c[1], c[0]]), P([c[5], c[4], c[3]]), P([c[9], c[8], c[7], c[6]])

    zp = P([0, 1])
    B = []
    for top, bottom in ((4, 5), (6, 7), (8, 9)):
        a, b = poly(top), poly(bottom)
        B.append([a[k] - zp * b[k] for k in range(3)])
    out = []
    for r in rational_roots(det3(B)):
        Bz = [[Q(entry(r)) for entry in row] for row in B]
        null = kernel(Bz)
        if len(null) != 1 or null[0][2] == 0:
            continue
        xs, ys = null[0][0] / null[0][2], null[0][1] / null[0][2]
        out.append([[xs * basis[0][i][j] + ys * basis[1][i][j] + r * basis[2][i][j] + basis[3][i][j]
                     for j in range(3)] for i in range(3)])
    return out


def p3p(Xs: list[Vector], xs: list[Vector]) -> list[tuple[Matrix, Vector]]:
    """Every pose with rational depths from three world points and their normalised images x_i = [x, y, 1]."""
    a = [sq(v) for v in xs]
    b = {(i, j): dotq(xs[i], xs[j]) for i in range(3) for j in range(3)}
    d = {(i, j): sq([p - q for p, q in zip(Xs[i], Xs[j], strict=True)]) for i in range(3) for j in range(3)}
    u = P([0, 1])
    A12 = a[0] - 2 * b[0, 1] * u + a[1] * u * u  # s₁² · A12 = d12
    # g1 = d13·A12 − d12·(a1 − 2v b13 + v² a3), g2 = d23·A12 − d12·(u² a2 − 2uv b23 + v² a3): quadratics in v
    p2, p1, p0 = P([-d[0, 1] * a[2]]), P([2 * d[0, 1] * b[0, 2]]), d[0, 2] * A12 - d[0, 1] * a[0]
    q2, q1, q0 = P([-d[0, 1] * a[2]]), 2 * d[0, 1] * b[1, 2] * u, d[1, 2] * A12 - d[0, 1] * a[1] * u * u
    res = (p2 * q0 - p0 * q2) ** 2 - (p2 * q1 - p1 * q2) * (p1 * q0 - p0 * q1)
    out = []
    for ur in rational_roots(res):
        den = (q2 * p1 - p2 * q1)(ur)
        if den == 0:
            continue
        vr = Q((p2 * q0 - q2 * p0)(ur)) / Q(den)
        s1 = rational_sqrt(Q(d[0, 1]) / Q(A12(ur))) if A12(ur) != 0 else None
        if s1 is None or s1 <= 0 or ur <= 0 or vr <= 0:
            continue
        C = [[s * e for e in x] for s, x in zip((s1, ur * s1, vr * s1), xs, strict=True)]
        if any(sq([p - q for p, q in zip(C[i], C[j], strict=True)]) != d[i, j] for i, j in ((0, 1), (0, 2), (1, 2))):
            continue
        da, db = ([[p - q for p, q in zip(V[k], V[0], strict=True)] for k in (1, 2)] for V in (Xs, C))
        Am = transpose([da[0], da[1], cross(da[0], da[1])])
        Bm = transpose([db[0], db[1], cross(db[0], db[1])])
        try:
            R = matmul(Bm, inverse(Am))
        except ZeroDivisionError:
            continue
        if matmul(R, transpose(R)) != [[Q(int(i == j)) for j in range(3)] for i in range(3)]:
            continue
        t = [c - r for c, r in zip(C[0], matvec(R, Xs[0]), strict=True)]
        out.append((R, t))
    return out
