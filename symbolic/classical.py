"""The classical forms each family is matched against, and the identities that match them.

Every identity is a polynomial identity checked by python-flint: minor = factor · classical, with the
factor found by exact division (remainder zero) and printed; or, where a minor is only a consequence of the
classical ones, an explicit combination (an ideal-membership certificate).

Classical forms, for cameras Π_1 = [I, 0], Π_i = [R_i, T_i] (eq. 15):
- essential/fundamental form x_iᵀ T̂_i R_i x_1 (18);
- the trifocal tensor of views 1, i, j in Hartley–Zisserman's form T_k = a_k b₄ᵀ − a₄ b_kᵀ for cameras
  [I | 0], [A | a₄] = [R_i | T_i], [B | b₄] = [R_j | T_j] (a_k, b_k the k-th columns of A, B), and its
  incidences: point–point–point [x_i]ₓ(Σ_k x_1k T_k)[x_j]ₓ, point–line–line l_iᵀ(Σ_k x_1k T_k)l_j and
  line–line–line (l_iᵀ T_k l_j)_k × l_1;
- the quadrifocal tensor contracted with four coimages, det[l_1ᵀΠ_1; l_2ᵀΠ_2; l_3ᵀΠ_3; l_4ᵀΠ_4] (the lines need
  only meet in one point; for a point view the coimage is a row of x̂_i, a line through x_i, Fig. 4);
- the plane homography H_i = R_i − T_iπ¹/π² (46): x̂_i H_i x_1 (46) and l_iᵀ H_i l̂_1 (47). These are rational
  in π²; the division is done on π²·(form) = x̂_i(π²R_i − T_iπ¹)x_1, which is polynomial, and the factor
  reported is against the form itself (so it carries the π² of eq. 45 → 46).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from mvrank.geometry import hat
from mvrank.linalg import cross, dot, matmul, matvec, transpose
from mvrank.symbolic.families import derive
from mvrank.symbolic.minors import ConstraintSet, Minor, to_sympy_poly
from mvrank.symbolic.symbols import feature_name, polynomial_ring

if TYPE_CHECKING:
    import sympy  # imported where sympy objects are made: the rest runs on python-flint alone


@dataclass(frozen=True)
class Identity:
    """minor = factor · classical (or, with `combination`, multiplier · minor = Σ cᵢ · generatorᵢ)."""

    minor: int  # index into ConstraintSet.minors
    classical: str  # a name such as "x_2ᵀ T̂_2 R_2 x_1" or "[x̂_2 (Σ x_1k T_k) x̂_3]_(1,2)"
    factor: Any  # python-flint polynomial
    holds: bool
    relation: str = "multiple"  # "multiple" or "combination"

    def factor_expr(self, gens) -> sympy.Expr:
        return to_sympy_poly(self.factor, gens).as_expr()


class _Vars:
    """Symbolic vectors and cameras in the ring of a constraint set (names as in mvrank.symbolic.symbols)."""

    def __init__(self, cs: ConstraintSet, fixed: dict[str, Any] | None = None) -> None:
        names = list(cs.names) + list((fixed or {}).keys())
        self.ctx, self.make = polynomial_ring(names, fixed)

    def vec(self, base: str) -> list:
        return [self.make(f"{base}_{c}") for c in (1, 2, 3)]

    def x(self, view: int, k: int = 1) -> list:
        return self.vec(feature_name("point", view, k))

    def l(self, view: int, k: int = 1) -> list:  # noqa: E743
        return self.vec(feature_name("line", view, k))

    def R(self, view: int) -> list:
        return [[self.make(f"R{view}_{r}{c}") for c in (1, 2, 3)] for r in (1, 2, 3)]

    def T(self, view: int) -> list:
        return [self.make(f"T{view}_{r}") for r in (1, 2, 3)]

    def plane(self) -> tuple[list, Any]:
        return [self.make(f"pi1_{c}") for c in (1, 2, 3)], self.make("pi2")


def trifocal(A: list, a4: list, B: list, b4: list) -> list:
    """Hartley–Zisserman's T_k = a_k b₄ᵀ − a₄ b_kᵀ (k = 1, 2, 3) for cameras [I|0], [A|a₄], [B|b₄]."""
    cols_a, cols_b = transpose(A), transpose(B)
    return [[[cols_a[k][r] * b4[c] - a4[r] * cols_b[k][c] for c in range(3)] for r in range(3)] for k in range(3)]


def contract(Ts: list, x: list) -> list:
    """Σ_k x_k T_k."""
    return [[sum((x[k] * Ts[k][r][c] for k in range(1, 3)), x[0] * Ts[0][r][c]) for c in range(3)]
            for r in range(3)]


def essential_form(v: _Vars, i: int) -> Any:
    """x_iᵀ T̂_i R_i x_1 (18)."""
    return dot(v.x(i), matvec(matmul(hat(v.T(i)), v.R(i)), v.x(1)))


def quadrifocal(v: _Vars, l1: list, others: list[tuple[int, list]]) -> Any:
    """det[l_1ᵀΠ_1; l_aᵀΠ_a; l_bᵀΠ_b; l_cᵀΠ_c] with Π_1 = [I, 0] (the quadrifocal tensor contracted with four
    coimages); `others` are (view, coimage) pairs."""
    rows = [[*l1, l1[0] * 0]]
    for view, l in others:
        rows.append([*matvec(transpose(v.R(view)), l), dot(l, v.T(view))])
    return _det4(rows)


def _det4(a: list) -> Any:
    total = None
    for j in range(4):
        minor = [[a[r][c] for c in range(4) if c != j] for r in range(1, 4)]
        d = (minor[0][0] * (minor[1][1] * minor[2][2] - minor[1][2] * minor[2][1])
             - minor[0][1] * (minor[1][0] * minor[2][2] - minor[1][2] * minor[2][0])
             + minor[0][2] * (minor[1][0] * minor[2][1] - minor[1][1] * minor[2][0]))
        term = a[0][j] * d
        total = term if total is None else (total + term if j % 2 == 0 else total - term)
    return total


def _coimage_of_row(v: _Vars, view: int, kind: str, row: int) -> list:
    """The coimage a row of M stands for: row `row` of x̂_i (a line through x_i), or l_i."""
    return hat(v.x(view))[row] if kind == "point" else v.l(view)


def _multiple(cs: ConstraintSet, index: int, name: str, classical: Any) -> Identity:
    q, r = divmod(cs.minors[index].det, classical)
    return Identity(index, name, q, r == 0 and q != 0)


def _pair(m: Minor) -> tuple:
    (a, b) = m.labels
    return a, b


def match(cs: ConstraintSet, fixed: dict[str, Any] | None = None) -> list[Identity]:
    """The identities between the minors of `cs` and their classical forms (see the module docstring)."""
    v = _Vars(cs, fixed)
    handler = _HANDLERS.get(cs.family)
    return handler(cs, v) if handler else []


def _bilinear(cs: ConstraintSet, v: _Vars) -> list[Identity]:
    def form(m: Minor, i: int, j: int) -> tuple[str, Any]:
        if i == j:
            return f"x_{i}ᵀ T̂_{i} R_{i} x_1", essential_form(v, i)
        a, b = _pair(m)
        Ts = trifocal(v.R(i), v.T(i), v.R(j), v.T(j))
        ppp = matmul(matmul(hat(v.x(i)), contract(Ts, v.x(1))), hat(v.x(j)))
        return f"[x̂_{i} (Σ_k x_1k T_k) x̂_{j}]_({a.row + 1},{b.row + 1})", ppp[a.row][b.row]

    return _each_pair(cs, form)


def _each_pair(cs: ConstraintSet, form: Callable[[Minor, int, int], tuple[str, Any]]) -> list[Identity]:
    """Match every 2×2 minor with rows from views i, j against `form(minor, i, j)` = (name, classical form)."""
    out = []
    for n, m in enumerate(cs.minors):
        a, b = _pair(m)
        out.append(_multiple(cs, n, *form(m, a.view, b.view)))
    return out


def _line_rotation(cs: ConstraintSet, v: _Vars) -> list[Identity]:
    def form(m: Minor, i: int, j: int) -> tuple[str, Any]:
        eq25 = dot(matmul([v.l(i)], matmul(v.R(i), hat(v.l(1))))[0], matvec(transpose(v.R(j)), v.l(j)))
        return f"l_{i}ᵀ R_{i} l̂_1 R_{j}ᵀ l_{j} (25)", eq25

    return _each_pair(cs, form)


def _line_trilinear(cs: ConstraintSet, v: _Vars) -> list[Identity]:
    def form(m: Minor, i: int, j: int) -> tuple[str, Any]:
        c = m.cols[0]
        Ts = trifocal(v.R(i), v.T(i), v.R(j), v.T(j))
        w = [dot(v.l(i), matvec(Ts[k], v.l(j))) for k in range(3)]
        return f"((l_{i}ᵀ T_k l_{j})_k × l_1)_{c + 1}", cross(w, v.l(1))[c]

    return _each_pair(cs, form)


def _point_line_line(cs: ConstraintSet, v: _Vars) -> list[Identity]:
    def form(m: Minor, i: int, j: int) -> tuple[str, Any]:
        Ts = trifocal(v.R(i), v.T(i), v.R(j), v.T(j))
        return f"l_{i}ᵀ (Σ_k x_1k T_k) l_{j} (41)", dot(v.l(i), matvec(contract(Ts, v.x(1)), v.l(j)))

    return _each_pair(cs, form)


def _pi_H(v: _Vars, i: int) -> list:
    """π² H_i = π² R_i − T_i π¹."""
    pi1, pi2 = v.plane()
    R, T = v.R(i), v.T(i)
    return [[R[r][c] * pi2 - T[r] * pi1[c] for c in range(3)] for r in range(3)]


def _times_pi2(identity: Identity, pi2: Any) -> Identity:
    """minor = q · (π² C) with C the rational classical form: report the factor q·π² against C itself."""
    return Identity(identity.minor, identity.classical, identity.factor * pi2, identity.holds)


def _homography_points(cs: ConstraintSet, v: _Vars) -> list[Identity]:
    out = []
    pi2 = v.plane()[1]
    for n, m in enumerate(cs.minors):
        a = next(lab for lab in m.labels if lab.view != 0)
        eq46 = matvec(hat(v.x(a.view)), matvec(_pi_H(v, a.view), v.x(1)))[a.row]  # = π² [x̂ H x_1]
        out.append(_times_pi2(_multiple(cs, n, f"[x̂_{a.view} H_{a.view} x_1]_{a.row + 1} (46)", eq46), pi2))
    return out


def _homography_lines(cs: ConstraintSet, v: _Vars) -> list[Identity]:
    out = []
    with_T = {}
    for n, m in enumerate(cs.minors):
        a = next(lab for lab in m.labels if lab.view != 0)
        if 3 in m.cols:
            c = m.cols[0]
            eq47 = matmul([v.l(a.view)], matmul(_pi_H(v, a.view), hat(v.l(1))))[0][c]  # = π² [lᵀ H l̂_1]
            out.append(_times_pi2(_multiple(cs, n, f"[l_{a.view}ᵀ H_{a.view} l̂_1]_{c + 1} (47)", eq47),
                                  v.plane()[1]))
            with_T[(a.view, c)] = m.det
    pi1, pi2 = v.plane()
    plane_row = matmul([pi1], hat(v.l(1)))[0]
    for n, m in enumerate(cs.minors):
        if 3 in m.cols:
            continue
        a = next(lab for lab in m.labels if lab.view != 0)
        c, d = m.cols
        # π² · minor(c, d) = (π¹l̂_1)_d · minor(c, T) − (π¹l̂_1)_c · minor(d, T): a consequence of (47)
        rhs = plane_row[d] * with_T[(a.view, c)] - plane_row[c] * with_T[(a.view, d)]
        holds = pi2 * m.det == rhs
        out.append(Identity(n, f"(π¹l̂_1)_{d + 1}·minor(cols {c + 1},4) − (π¹l̂_1)_{c + 1}·minor(cols {d + 1},4) "
                               f"of view {a.view}, both (47)", pi2, holds, "combination"))
    return out


def _four_view(cs: ConstraintSet, v: _Vars) -> list[Identity]:
    out = []
    for n, m in enumerate(cs.minors):
        others = [(lab.view, _coimage_of_row(v, lab.view, lab.kind, lab.row)) for lab in m.labels]
        rows = "; ".join(f"{'x̂' if lab.kind == 'point' else 'l'}_{lab.view}" +
                         (f"[{lab.row + 1}]" if lab.kind == "point" else "") for lab in m.labels)
        out.append(_multiple(cs, n, f"Q(l_1; {rows}) = det[lᵀΠ] (quadrifocal)", quadrifocal(v, v.l(1), others)))
    return out


_HANDLERS: dict[str, Callable[[ConstraintSet, _Vars], list[Identity]]] = {
    "bilinear": _bilinear,
    "trilinear": _bilinear,
    "line-rotation": _line_rotation,
    "line-trilinear": _line_trilinear,
    "point-line-line": _point_line_line,
    "homography-points": _homography_points,
    "homography-lines": _homography_lines,
    "four-view": _four_view,
}

MATCHED = tuple(_HANDLERS)


def matched(family: str, views: int | None = None) -> tuple[ConstraintSet, list[Identity]]:
    """Derive `family` and match it (a convenience for the CLI, the tests and the notebooks)."""
    cs = derive(family, views)
    return cs, match(cs)
