"""The exact reference target: every protocol task in exact rational arithmetic, from the one M of eq. (50).

`mvrank validate --callable mvrank.reference.reference` runs it; it must pass every vector (a test). It receives
exact inputs (``MVRANK_EXACT``) and returns exact rationals, so its residuals are exactly 0. Where the answer is
not a rational function of the data it declines rather than round: a minimal nonlinear problem, a kernel of
dimension ≠ 1 (no unique answer).

- tracks: the rank of M_p (16), M_l (23), M_lp (33) against Theorem 1's bound, cameras first brought to
  Π₁ = [I, 0] (eq. 15);
- triangulate: the kernel [λ₁, 1] of M_p (Comment 1) in the frame of view 1, carried back to the world;
- essential / fundamental / homography: the 1-D kernel of the linear system of the 2×2 minors of M_p
  (x₂ᵀEx₁ = 0, eq. 18) or of M_p with the plane row (x̂₂Hx₁ = 0, eq. 46); on a larger kernel, the rational
  solutions of the minimal problems (`mvrank.reference.minimal`: five-point E, seven-point F), else it declines;
- fundamental_from_cameras: F = [a]ₓA for the second camera [A | a] in the frame of the first (eqs. 15, 18);
- decompose_essential: t spans the left kernel of E, its scale is ‖E‖²_F = 2‖t‖², and R = (cof E − t̂E)/tᵀt
  (cof(t̂R) = ttᵀR for a rotation); −t gives the twisted pair;
- relative_pose: the member with every determined depth positive;
- absolute_pose: P3P's rational solutions for three points (`minimal.p3p`); the 1-D kernel of x̂(PX) = 0
  (P = s[R | t], s² = ‖first row of the 3×3 part‖²); for points on the plane Z = 0 the homography s[r₁ r₂ t];
- trifocal: T_i = a_ib₄ᵀ − a₄b_iᵀ for cameras in the frame of view 1 (`mvrank.symbolic.classical.trifocal`).
"""

from __future__ import annotations

from typing import Any

import flint

from mvrank.geometry import Camera, hat, normalize_cameras
from mvrank.linalg import Matrix, Vector, cross, det3, matmul, matvec, transpose
from mvrank.matrix import m_l, m_lp, m_p
from mvrank.numeric.rank import exact_rank
from mvrank.reference.exact import dotq, kernel, qarray, rational_sqrt, sq
from mvrank.reference.minimal import five_point, p3p, seven_point
from mvrank.symbolic.classical import trifocal as classical_trifocal

Q = flint.fmpq
MVRANK_EXACT = True
NAME = "mvrank-exact"
NOT_APPLICABLE: dict[str, str] = {}


def version() -> str:
    from mvrank import __version__

    return __version__


def _h(x: Vector) -> Vector:
    return [x[0], x[1], Q(1)]


def _motions(cameras: Any) -> tuple[list[Camera], Any]:
    cams = [Camera.from_P(P) for P in qarray(cameras)]
    normal, frame = normalize_cameras(cams)
    return normal[1:], frame


def _cofactor(A: Matrix) -> Matrix:
    return [[A[(i + 1) % 3][(j + 1) % 3] * A[(i + 2) % 3][(j + 2) % 3]
             - A[(i + 1) % 3][(j + 2) % 3] * A[(i + 2) % 3][(j + 1) % 3] for j in range(3)] for i in range(3)]


def _matrix(v: list) -> Matrix:
    return [v[0:3], v[3:6], v[6:9]]


# --- tracks -----------------------------------------------------------------------------------------------------

def point_track(cameras: Any, x: Any) -> bool:
    motions, _ = _motions(cameras)
    return exact_rank(m_p([_h(v) for v in qarray(x)], motions)) <= 1


def line_track(cameras: Any, l: Any) -> bool:
    motions, _ = _motions(cameras)
    return exact_rank(m_l(qarray(l), motions)) <= 1


def point_on_line_track(cameras: Any, l1: Any, x: Any) -> bool:
    motions, _ = _motions(cameras)
    return exact_rank(m_lp(qarray(l1), [_h(v) for v in qarray(x)], motions)) <= 2


# --- structure ------------------------------------------------------------------------------------------------------

def triangulate(cameras: Any, x: Any) -> list | None:
    motions, frame = _motions(cameras)
    xh = [_h(v) for v in qarray(x)]
    ker = kernel(m_p(xh, motions))
    if len(ker) != 1:
        return None
    lam, w = ker[0]
    return matvec(frame.H, [lam * a for a in xh[0]] + [w])  # X = H X' (points carry by G = H⁻¹)


# --- two views --------------------------------------------------------------------------------------------------------

def _epipolar_rows(x1: Any, x2: Any) -> list[list[flint.fmpq]]:
    """The rows of x₂ᵀEx₁ = 0 in the entries of E, row-major (the 2×2 minors of M_p, eq. 18)."""
    return [[b[i] * a[j] for i in range(3) for j in range(3)]
            for a, b in ((_h(a), _h(b)) for a, b in zip(qarray(x1), qarray(x2), strict=True))]


def _fits(rows: list, F: Matrix) -> bool:
    return all(sum((r[k] * F[k // 3][k % 3] for k in range(9)), Q(0)) == 0 for r in rows)


def essential(x1: Any, x2: Any) -> list:
    rows = _epipolar_rows(x1, x2)
    ker = kernel(rows)
    if len(ker) == 1:
        return [_matrix(ker[0])]
    if len(rows) < 5:
        return []
    return [E for E in five_point(rows[:5]) if _fits(rows, E)]


def fundamental(u1: Any, u2: Any) -> list:
    rows = _epipolar_rows(u1, u2)
    ker = kernel(rows)
    if len(ker) == 1:
        return [_matrix(ker[0])]
    return seven_point(rows) if len(ker) == 2 else []


def essential_from_pose(R: Any, t: Any) -> Matrix:
    return matmul(hat(qarray(t)), qarray(R))


def fundamental_from_cameras(P1: Any, P2: Any) -> Matrix:
    (motion,), _ = _motions([P1, P2])
    return matmul(hat(motion.T), motion.R)


def decompose_essential(E: Any) -> list:
    E = qarray(E)
    left = kernel(transpose(E))
    if len(left) != 1:
        return []
    t0 = left[0]
    c = rational_sqrt(sq([e for row in E for e in row]) / (2 * sq(t0)))
    if c is None:
        return []
    out = []
    for sign in (1, -1):
        t = [sign * c * a for a in t0]
        th = hat(t)
        tE = matmul(th, E)
        cof = _cofactor(E)
        n = sq(t)
        R = [[(cof[i][j] - tE[i][j]) / n for j in range(3)] for i in range(3)]
        out += [(R, t), (R, [-a for a in t])]
    return out


def _depths(R: Matrix, t: Vector, a: Vector, b: Vector) -> tuple[Any, Any] | None:
    """λ₁, λ₂ with λ₂x₂ = λ₁Rx₁ + t (the kernel of the 2-view M_p), or None when undetermined."""
    ker = kernel(m_p([a, b], [Camera(R, t)]))
    if len(ker) != 1 or ker[0][1] == 0:
        return None
    lam1 = ker[0][0] / ker[0][1]
    X2 = [lam1 * u + v for u, v in zip(matvec(R, a), t, strict=True)]
    lam2 = next(X2[i] / b[i] for i in range(3) if b[i] != 0)
    return lam1, lam2


def relative_pose(E: Any, x1: Any, x2: Any) -> tuple | None:
    pairs = [(_h(a), _h(b)) for a, b in zip(qarray(x1), qarray(x2), strict=True)]
    for R, t in decompose_essential(E):
        depths = [_depths(R, t, a, b) for a, b in pairs]
        if all(d is None or (d[0] > 0 and d[1] > 0) for d in depths) and any(d is not None for d in depths):
            return R, t
    return None


# --- planes ---------------------------------------------------------------------------------------------------------

def homography(x1: Any, x2: Any) -> Matrix | None:
    rows = []
    for a, b in zip(qarray(x1), qarray(x2), strict=True):
        a, b = _h(a), _h(b)
        bh = hat(b)
        rows += [[bh[r][i] * a[j] for i in range(3) for j in range(3)] for r in range(3)]
    ker = kernel(rows)
    if len(ker) != 1:
        return None
    H = _matrix(ker[0])
    return H if det3(H) != 0 else None


# --- absolute pose --------------------------------------------------------------------------------------------

def absolute_pose(X: Any, x: Any) -> list:
    Xs, xs = qarray(X), [_h(v) for v in qarray(x)]
    if len(Xs) == 3:
        return p3p(Xs, xs)
    if all(P[2] == 0 for P in Xs):
        return _planar_pose(Xs, xs)
    rows = []
    for P, v in zip(Xs, xs, strict=True):
        Ph = P + [Q(1)]
        vh = hat(v)
        rows += [[vh[r][i] * Ph[j] for i in range(3) for j in range(4)] for r in range(3)]
    ker = kernel(rows)
    if len(ker) != 1:
        return []
    P = [ker[0][0:4], ker[0][4:8], ker[0][8:12]]
    s = rational_sqrt(sq(P[0][:3]))
    if s is None or s == 0:
        return []
    A = [[e / s for e in row] for row in P]
    if det3([row[:3] for row in A]) < 0:
        A = [[-e for e in row] for row in A]
    R, t = [row[:3] for row in A], [row[3] for row in A]
    if matmul(R, transpose(R)) != [[Q(int(i == j)) for j in range(3)] for i in range(3)]:
        return []
    return [(R, t)]


def _planar_pose(Xs: list, xs: list) -> list:
    H = homography([[P[0], P[1]] for P in Xs], [v[:2] for v in xs])
    if H is None:
        return []
    h1, h2, h3 = ([H[i][k] for i in range(3)] for k in range(3))
    s = rational_sqrt(sq(h1))
    if s is None or s == 0 or sq(h2) != sq(h1) or dotq(h1, h2) != 0:
        return []
    for sign in (1, -1):
        r1, r2, t = ([sign * e / s for e in h] for h in (h1, h2, h3))
        r3 = cross(r1, r2)
        R = [[r1[i], r2[i], r3[i]] for i in range(3)]
        if all((matvec(R, P)[2] + t[2]) > 0 for P in Xs):
            return [(R, t)]
    return []


# --- three views --------------------------------------------------------------------------------------------------

def trifocal_exact(P1: Any, P2: Any, P3: Any) -> list:
    """T[i][j][k] for the three cameras, via the frame of view 1 (incidences do not change with the frame)."""
    motions, _ = _motions([P1, P2, P3])
    (A, a4), (B, b4) = ((c.R, c.T) for c in motions)
    Ts = classical_trifocal(A, a4, B, b4)
    return [[[Ts[i][j][k] for k in range(3)] for j in range(3)] for i in range(3)]


def trifocal(P1: Any, P2: Any, P3: Any) -> list:
    return trifocal_exact(P1, P2, P3)
