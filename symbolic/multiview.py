"""Camera sets and the ideals compared in `mvrank.symbolic.questions`: vanishing ideals of the multi-view
varieties (computed by elimination), the ideals of minors of M (from `mvrank.symbolic.families`, i.e. from the
one M of eq. 50), and the paper's written forms (18), (19), (25), (26), (41), (45).

Cameras are exact rationals in the paper's frame, Π_1 = [I, 0], Π_i = [R_i, T_i] with Cayley rotations (eq. 15):

- ``generic``: random R_i and T_i;
- ``collinear``: the centres o_i = −R_iᵀT_i (`mvrank.numeric.scenes.centre_of`) on one line through o_1
  (Corollary 2's degenerate case);
- ``coplanar``: the centres on one plane through o_1 (and, for m ≥ 4, not on one line);
- ``coincident``: every T_i = 0 (one centre: the images are related by rotations only).

Vanishing ideals, each the ideal of all polynomials in the image variables that vanish on the variety, computed
as the kernel of a polynomial parametrisation (the elimination ideal of its graph, which needs no saturation):

- `multiview_ideal` (points): x_i = t_i Π_i X;
- `line_multiview_ideal`: l_i = t_i (Π_i X) × (Π_i Y) (eq. 9);
- `line_point_ideal` (Lemma 3: a line in view 1 through the image of a point seen in views 2 … m):
  l_1 = (Π_1 X) × u, x_i = t_i Π_i X;
- `point_line_ideal` (eq. 41: a point in view 1, lines through its images in views 2 … m):
  x_1 = t_1 Π_1 X, l_i = (Π_i X) × u_i;
- `planar_multiview_ideal` (points on a plane π: x_i = t_i Π_i B s, B a basis of the plane's points).
"""

from __future__ import annotations

import random
from collections.abc import Sequence
from dataclasses import dataclass
from itertools import combinations
from typing import Any

import flint

from mvrank.geometry import Camera, cayley_rotation, hat, normalize_cameras
from mvrank.linalg import cross, dot, matmul, matvec, transpose
from mvrank.matrix import Pattern, RowLabel, m_l, n_l, n_p
from mvrank.numeric.scenes import camera_at, rational
from mvrank.symbolic.families import derive
from mvrank.symbolic.ideals import Ideal, eliminate
from mvrank.symbolic.minors import minors
from mvrank.symbolic.symbols import camera_values, feature_name, symbolic_camera

P, L = "point", "line"
CAMERA_SETS = ("generic", "collinear", "coplanar", "coincident")


@dataclass(frozen=True)
class SymbolicCameras:
    """m symbolic cameras: Π_1 = [I, 0] and Π_i = [R_i, T_i] with every entry R{i}_{rc}, T{i}_{r} a parameter of the
    coefficient field (the names of `mvrank.symbolic.symbols`).

    A computation over QQ(R, T) holds for generic [R_i, T_i] with R_i ∈ GL(3) (outside a proper Zariski-closed
    set). The rotations are a subvariety of GL(3), so this does not by itself cover generic rotations; the exact
    camera sets (Cayley rotations) do. Rotations as parameters (R = Cayley(c), scaled by 1 + |c|² to be polynomial)
    were tried and are out of reach: comparing I₂(M_l) with I₃(N_l) over QQ(c, T) for m = 3 did not finish in
    600 s, against about 1 s with R free.
    """

    m: int

    def __len__(self) -> int:
        return self.m

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(n for i in range(2, self.m + 1)
                     for n in [f"R{i}_{r}{c}" for r in (1, 2, 3) for c in (1, 2, 3)] + [f"T{i}_{r}" for r in (1, 2, 3)])

    def camera(self, view: int, g: dict[str, Any]) -> Camera:
        """Π_view with entries in the ring of `g` (view 1: [I, 0])."""
        if view == 1:
            one = g[self.names[0]] ** 0
            zero = one * 0
            return Camera([[one if i == j else zero for j in range(3)] for i in range(3)], [zero] * 3)
        return symbolic_camera(view, lambda n: g[n])


# --- camera sets ----------------------------------------------------------------------------------------------


def _vec(rng: random.Random) -> list:
    """A nonzero vector of small rationals (`numeric.scenes.rational` with |p| ≤ 3q, q ≤ 3)."""
    while True:
        v = [rational(rng, 3, 3) for _ in range(3)]
        if any(c != 0 for c in v):
            return v


def cameras(kind: str, m: int, seed: int = 0) -> Any:
    """m exact cameras of the given kind (see the module docstring), deterministic for `seed`; for ``symbolic``,
    `SymbolicCameras` (the seed is not used)."""
    if kind == "symbolic" and m >= 2:
        return SymbolicCameras(m)
    if kind not in CAMERA_SETS:
        raise ValueError(f"cameras: kind must be one of {', '.join(CAMERA_SETS)}, got {kind!r}")
    if m < 2:
        raise ValueError(f"cameras: need m ≥ 2 views, got {m}")
    rng = random.Random(f"mvrank-ideals:{kind}:{m}:{seed}")
    one, zero = flint.fmpq(1), flint.fmpq(0)
    ref = Camera([[one if i == j else zero for j in range(3)] for i in range(3)], [zero] * 3)
    out = [ref]
    d1, d2 = _vec(rng), _vec(rng)
    while all(c == 0 for c in cross(d1, d2)):
        d2 = _vec(rng)
    used: set = set()
    for i in range(2, m + 1):
        R = cayley_rotation([rational(rng, 2, 2) for _ in range(3)])
        if kind == "generic":
            out.append(Camera(R, _vec(rng)))
            continue
        if kind == "coincident":
            out.append(Camera(R, [zero] * 3))
            continue
        while True:  # distinct centres, none at o_1
            a = rational(rng, 3, 3)
            b = zero if kind == "collinear" else (rational(rng, 3, 3) if i > 2 else zero)
            c = [a * u + b * v for u, v in zip(d1, d2, strict=True)]
            key = tuple(c)
            if any(x != 0 for x in c) and key not in used and (kind != "coplanar" or i != 3 or b != 0):
                used.add(key)
                break
        out.append(camera_at(R, c))
    return out


# --- rings ------------------------------------------------------------------------------------------------------


def image_names(kinds: Sequence[str]) -> tuple[str, ...]:
    """The image variables of one feature per view: ``x{i}_c`` for a point, ``l{i}_c`` for a line."""
    return tuple(f"{feature_name(k, i)}_{c}" for i, k in enumerate(kinds, start=1) for c in (1, 2, 3))


def _ring(names: Sequence[str]) -> tuple[Any, dict[str, Any]]:
    ctx = flint.fmpq_mpoly_ctx.get(tuple(names), "degrevlex")
    return ctx, dict(zip(names, ctx.gens(), strict=True))


def _vector(g: dict[str, Any], base: str) -> list:
    return [g[f"{base}_{c}"] for c in (1, 2, 3)]


def _const(ctx: Any, c: Any) -> Any:
    return ctx.from_dict({(0,) * ctx.nvars(): flint.fmpq(c)}) if c != 0 else ctx.from_dict({})


def _const_cam(ctx: Any, cam: Camera) -> Camera:
    """`cam` with every entry a constant of `ctx`."""
    return Camera([[_const(ctx, a) for a in row] for row in cam.R], [_const(ctx, a) for a in cam.T])


def _cams_in(ctx: Any, cams: Sequence[Camera]) -> list[list[list]]:
    """The 3×4 matrices Π_i with entries as constants of `ctx`."""
    return [_const_cam(ctx, cam).P for cam in cams]


def _images(ctx: Any, g: dict[str, Any], kinds: Sequence[str]) -> list[list]:
    return [_vector(g, feature_name(k, i)) for i, k in enumerate(kinds, start=1)]


# --- vanishing ideals by elimination -------------------------------------------------------------------------------


def _kernel(kinds: Sequence[str], cams: Sequence[Camera], params: Sequence[str], equations, label: str) -> Ideal:
    """The ideal of the image variables of `kinds` that vanish on the image of the parametrisation
    `equations(images, cams, params) -> list of polynomials (image − map)`."""
    names = image_names(kinds)
    ring = tuple(names) + tuple(params)
    ctx, g = _ring(ring)
    eqs = equations(_images(ctx, g, kinds), _cams_in(ctx, cams), g)
    graph = Ideal.from_flint(eqs, ring, f"graph of {label}")
    return eliminate(graph, list(params)).relabel(label)


def _pt(g: dict[str, Any], base: str = "X") -> list:
    return [g[f"{base}{k}"] for k in (1, 2, 3, 4)]


def multiview_ideal(cams: Sequence[Camera]) -> Ideal:
    """J: the vanishing ideal of the multiview variety {(Π_1X, …, Π_mX)} ⊂ (P²)^m."""
    m = len(cams)
    params = ["X1", "X2", "X3", "X4"] + [f"t{i}" for i in range(1, m + 1)]

    def eqs(x, Pi, g):
        X = _pt(g)
        return [x[i][r] - g[f"t{i + 1}"] * dot(Pi[i][r], X) for i in range(m) for r in range(3)]

    return _kernel([P] * m, cams, params, eqs, f"J (multiview ideal, {m} views)")


def line_multiview_ideal(cams: Sequence[Camera]) -> Ideal:
    """J_l: the vanishing ideal of the coimages {((Π_1X)×(Π_1Y), …)} of lines through X and Y (eq. 9)."""
    m = len(cams)
    params = ["X1", "X2", "X3", "X4", "Y1", "Y2", "Y3", "Y4"] + [f"t{i}" for i in range(1, m + 1)]

    def eqs(l, Pi, g):
        X, Y = _pt(g, "X"), _pt(g, "Y")
        out = []
        for i in range(m):
            a, b = matvec(Pi[i], X), matvec(Pi[i], Y)
            c = cross(a, b)
            out += [l[i][r] - g[f"t{i + 1}"] * c[r] for r in range(3)]
        return out

    return _kernel([L] * m, cams, params, eqs, f"J_l (line multiview ideal, {m} views)")


def line_point_ideal(cams: Sequence[Camera]) -> Ideal:
    """The vanishing ideal of (l_1, x_2, …, x_m) with l_1 a line through the first image of a point whose
    other images are x_2 … x_m (the incidence that M_lp encodes, Lemma 3)."""
    m = len(cams)
    params = ["X1", "X2", "X3", "X4", "u1", "u2", "u3"] + [f"t{i}" for i in range(2, m + 1)]

    def eqs(f, Pi, g):
        X = _pt(g)
        u = [g["u1"], g["u2"], g["u3"]]
        l1 = cross(matvec(Pi[0], X), u)
        out = [f[0][r] - l1[r] for r in range(3)]
        for i in range(1, m):
            y = matvec(Pi[i], X)
            out += [f[i][r] - g[f"t{i + 1}"] * y[r] for r in range(3)]
        return out

    return _kernel([L] + [P] * (m - 1), cams, params, eqs, f"J_lp (line through a point's image, {m} views)")


def point_line_ideal(cams: Sequence[Camera]) -> Ideal:
    """The vanishing ideal of (x_1, l_2, …, l_m) with x_1 the image of a point and l_i lines through its other
    images (the incidence that M_pl encodes, eq. 41)."""
    m = len(cams)
    params = ["X1", "X2", "X3", "X4", "t1"] + [f"u{i}_{c}" for i in range(2, m + 1) for c in (1, 2, 3)]

    def eqs(f, Pi, g):
        X = _pt(g)
        x1 = matvec(Pi[0], X)
        out = [f[0][r] - g["t1"] * x1[r] for r in range(3)]
        for i in range(1, m):
            li = cross(matvec(Pi[i], X), [g[f"u{i + 1}_{c}"] for c in (1, 2, 3)])
            out += [f[i][r] - li[r] for r in range(3)]
        return out

    return _kernel([P] + [L] * (m - 1), cams, params, eqs, f"J_pl (lines through a point's images, {m} views)")


def plane_basis(plane: Sequence[Any]) -> list[list]:
    """Three points spanning {X : πᵀX = 0} for π = (π¹, π²) (rational, π ≠ 0): the columns of a 4×3 matrix."""
    pi = [flint.fmpq(c) for c in plane]
    k = max(range(4), key=lambda j: abs(pi[j]))
    cols = []
    for j in range(4):
        if j == k:
            continue
        v = [flint.fmpq(0)] * 4
        v[j] = pi[k]
        v[k] = -pi[j]
        cols.append(v)
    return [[cols[c][r] for c in range(3)] for r in range(4)]


def planar_multiview_ideal(cams: Sequence[Camera], plane: Sequence[Any]) -> Ideal:
    """The vanishing ideal of the images of the points of the plane πᵀX = π¹X + π²W = 0 (Section 3.3.3)."""
    m = len(cams)
    B = plane_basis(plane)
    params = ["s1", "s2", "s3"] + [f"t{i}" for i in range(1, m + 1)]

    def eqs(x, Pi, g):
        ctx = g["s1"].context()
        Bc = [[_const(ctx, a) for a in row] for row in B]
        X = matvec(Bc, [g["s1"], g["s2"], g["s3"]])
        return [x[i][r] - g[f"t{i + 1}"] * matvec(Pi[i], X)[r] for i in range(m) for r in range(3)]

    return _kernel([P] * m, cams, params, eqs, f"J_π (images of the points of a plane, {m} views)")


# --- ideals of minors (the one M of eq. 50, through mvrank.symbolic.families) ----------------------------------------


def minors_ideal(family: str, cams: Sequence[Camera], pattern: Pattern | None = None,
                 plane: Sequence[Any] | None = None, ring: Sequence[str] | None = None, label: str = "") -> Ideal:
    """The ideal of the minors of `family` (`mvrank.symbolic.families.derive`) with the cameras (and plane) fixed."""
    m = len(cams)
    fixed = camera_values(list(cams))
    if plane is not None:
        fixed |= {"pi1_1": plane[0], "pi1_2": plane[1], "pi1_3": plane[2], "pi2": plane[3]}
    cs = derive(family, views=m, pattern=pattern, fixed=fixed)
    names = tuple(ring) if ring is not None else cs.names
    return Ideal.from_flint([mn.poly for mn in cs.minors], names, label or f"{family} minors ({m} views)")


def point_minors(cams: Sequence[Camera]) -> Ideal:
    """I_2(M_p): all 2×2 minors of M_p (16)."""
    return minors_ideal("trilinear", cams, ring=image_names([P] * len(cams)), label="I₂(M_p) (all 2×2 minors)")


def line_minors(cams: Sequence[Camera] | SymbolicCameras) -> Ideal:
    """I_2(M_l): all 2×2 minors of M_l (23)."""
    m = len(cams)
    label = "I₂(M_l) (all 2×2 minors)"
    if isinstance(cams, SymbolicCameras):
        ring, ctx, g, cam = _setup([L] * m, cams)
        l = _images(ctx, g, [L] * m)
        M = m_l(l, [cam[i] for i in range(1, m)])
        found, _, _ = minors(M, 2, Pattern(L, tuple((L,) for _ in range(m - 1))).row_labels())
        return Ideal.from_flint([mn.poly for mn in found], ring, label).with_params(cams.names)
    pat = Pattern(L, tuple((L,) for _ in range(m - 1)))
    return minors_ideal("minors", cams, pattern=pat, ring=image_names([L] * m), label=label)


def inclusion_minors(cams: Sequence[Camera], four_view: bool | None = None) -> Ideal:
    """I_3(M_lp): the 3×3 minors of M_lp (33) (Lemma 3); with `four_view` True only those with rows from three
    distinct views (Section 3.3.1), with False only the others (rows from at most two views)."""
    m = len(cams)
    ring = image_names([L] + [P] * (m - 1))
    if four_view is None:
        return minors_ideal("inclusion", cams, ring=ring, label="I₃(M_lp) (all 3×3 minors)")
    every = minors_ideal("inclusion", cams, ring=ring)
    four = minors_ideal("four-view", cams, ring=ring)
    if four_view:
        return Ideal(ring, four.gens, "four-view 3×3 minors of M_lp (rows from three distinct views)")
    keep = tuple(g for g in every.gens if g not in four.gens)
    return Ideal(ring, keep, "3×3 minors of M_lp with rows from at most two views")


def point_line_minors(cams: Sequence[Camera]) -> Ideal:
    """I_2(M_pl): the 2×2 minors of M_pl (39)."""
    m = len(cams)
    return minors_ideal("point-line-line", cams, ring=image_names([P] + [L] * (m - 1)), label="I₂(M_pl)")


def planar_minors(cams: Sequence[Camera], plane: Sequence[Any]) -> Ideal:
    """All 2×2 minors of M_p with the plane row (44) (Corollary 5 / 7)."""
    m = len(cams)
    pat = Pattern(P, tuple((P,) for _ in range(m - 1)), True)
    return minors_ideal("minors", cams, pattern=pat, plane=plane, ring=image_names([P] * m),
                        label="I₂(M_p with the plane row (44))")


# --- the N matrices (eqs. 11, 13) and the focal polynomials --------------------------------------------------------


def _all_minors(N: list[list], size: int) -> list[Any]:
    labels = [RowLabel(1 + r // 3, 1, P, r % 3) for r in range(len(N))]
    found, _, _ = minors(N, size, labels)
    return [mn.poly for mn in found]


def n_p_minors(cams: Sequence[Camera], views: Sequence[int] | None = None) -> list[Any]:
    """The maximal ((k+4)×(k+4)) minors of N_p (11) of the views `views` (1-based; all by default): for k views,
    the k-focals of Aholt–Sturmfels–Thomas (2013)."""
    m = len(cams)
    ctx, g = _ring(image_names([P] * m))
    views = list(views) if views is not None else list(range(1, m + 1))
    x = _images(ctx, g, [P] * m)
    N = n_p([_const_cam(ctx, cams[v - 1]) for v in views], [x[v - 1] for v in views])
    return _all_minors(N, len(views) + 4)


def focal_ideal(cams: Sequence[Camera], sizes: Sequence[int] = (2, 3, 4)) -> Ideal:
    """The ideal of the k-focals for every set of k views, k in `sizes` (maximal minors of each N_p)."""
    m = len(cams)
    ring = image_names([P] * m)
    polys = [p for k in sizes if k <= m for views in combinations(range(1, m + 1), k) for p in n_p_minors(cams, views)]
    name = "+".join(f"{k}-focals" for k in sizes if k <= m)
    return Ideal.from_flint(polys, ring, name)


def n_p_ideal(cams: Sequence[Camera]) -> Ideal:
    """I_{m+4}(N_p): the maximal minors of N_p (11) (rank N_p ≤ m + 3, Lemma 1)."""
    ring = image_names([P] * len(cams))
    return Ideal.from_flint(n_p_minors(cams), ring, "I_{m+4}(N_p) (maximal minors)")


def n_l_ideal(cams: Sequence[Camera] | SymbolicCameras) -> Ideal:
    """I_3(N_l): the 3×3 minors of N_l (13) (rank N_l ≤ 2, Lemma 2)."""
    m = len(cams)
    ring, ctx, g, cam = _setup([L] * m, cams)
    N = n_l(cam, _images(ctx, g, [L] * m))
    return _with(Ideal.from_flint(_all_minors(N, 3), ring, "I₃(N_l) (3×3 minors)"), cams)


# --- the paper's written forms ----------------------------------------------------------------------------------


def _rt(ctx: Any, cam: Camera) -> tuple[list, list]:
    c = _const_cam(ctx, cam)
    return c.R, c.T


def _outer(a: list, b: list) -> list[list]:
    return [[p * q for q in b] for p in a]


def _sub(A: list[list], B: list[list]) -> list[list]:
    return [[a - b for a, b in zip(r, s, strict=True)] for r, s in zip(A, B, strict=True)]


def _bilinear(x1: list, xi: list, R: list, T: list) -> Any:
    """x_iᵀ T̂_i R_i x_1 (18)."""
    return dot(xi, matvec(matmul(hat(T), R), x1))


def _trilinear(x1: list, xi: list, xj: list, Ri: list, Ti: list, Rj: list, Tj: list) -> list[Any]:
    """The nine entries of x̂_i (T_i x_1ᵀR_jᵀ − R_i x_1 T_jᵀ) x̂_j (19)."""
    inner = _sub(_outer(Ti, matvec(Rj, x1)), _outer(matvec(Ri, x1), Tj))
    return [e for row in matmul(matmul(hat(xi), inner), hat(xj)) for e in row]


def paper_point_forms(cams: Sequence[Camera]) -> Ideal:
    """(18) for i = 2 … m and (19) for 2 ≤ i < j ≤ m, exactly as written (view 1 the reference in every one)."""
    m = len(cams)
    ring = image_names([P] * m)
    ctx, g = _ring(ring)
    x = _images(ctx, g, [P] * m)
    polys = []
    for i in range(1, m):
        R, T = _rt(ctx, cams[i])
        polys.append(_bilinear(x[0], x[i], R, T))
    for i, j in combinations(range(1, m), 2):
        (Ri, Ti), (Rj, Tj) = _rt(ctx, cams[i]), _rt(ctx, cams[j])
        polys += _trilinear(x[0], x[i], x[j], Ri, Ti, Rj, Tj)
    return Ideal.from_flint(polys, ring, "(18) + (19) as written (view 1 the reference)")


def pairs_and_triples_forms(cams: Sequence[Camera]) -> Ideal:
    """(18) for every pair of views and (19) for every triple, each written with its first view as the
    reference (the cameras moved to that view's frame, eq. 15)."""
    m = len(cams)
    ring = image_names([P] * m)
    ctx, g = _ring(ring)
    x = _images(ctx, g, [P] * m)
    polys = []
    for a, b in combinations(range(m), 2):
        framed, _ = normalize_cameras([cams[a], cams[b]])
        R, T = _rt(ctx, framed[1])
        polys.append(_bilinear(x[a], x[b], R, T))
    for a, b, c in combinations(range(m), 3):
        framed, _ = normalize_cameras([cams[a], cams[b], cams[c]])
        (Ri, Ti), (Rj, Tj) = _rt(ctx, framed[1]), _rt(ctx, framed[2])
        polys += _trilinear(x[a], x[b], x[c], Ri, Ti, Rj, Tj)
    return Ideal.from_flint(polys, ring, "(18) + (19) of every pair and triple (each its own reference)")


def paper_line_forms(cams: Sequence[Camera] | SymbolicCameras) -> Ideal:
    """(25) and (26) for 2 ≤ i < j ≤ m, as written."""
    m = len(cams)
    ring, ctx, g, cam = _setup([L] * m, cams)
    l = _images(ctx, g, [L] * m)
    H1 = hat(l[0])
    polys = []
    for i, j in combinations(range(1, m), 2):
        (Ri, Ti), (Rj, Tj) = (cam[i].R, cam[i].T), (cam[j].R, cam[j].T)
        a = matmul([l[i]], matmul(Ri, H1))[0]  # l_iᵀ R_i l̂_1
        b = matmul([l[j]], matmul(Rj, H1))[0]  # l_jᵀ R_j l̂_1
        polys.append(dot(a, matvec(transpose(Rj), l[j])))  # (25)
        lt_i, lt_j = dot(l[i], Ti), dot(l[j], Tj)
        polys += [lt_j * a[k] - lt_i * b[k] for k in range(3)]  # (26)
    return _with(Ideal.from_flint(polys, ring, "(25) + (26) as written (2 ≤ i < j ≤ m)"), cams)


def paper_point_line_forms(cams: Sequence[Camera]) -> Ideal:
    """(41): [l_iᵀR_ix_1][l_jᵀT_j] − [l_iᵀT_i][l_jᵀR_jx_1] for 2 ≤ i < j ≤ m, as written."""
    m = len(cams)
    ring = image_names([P] + [L] * (m - 1))
    ctx, g = _ring(ring)
    f = _images(ctx, g, [P] + [L] * (m - 1))
    polys = []
    for i, j in combinations(range(1, m), 2):
        (Ri, Ti), (Rj, Tj) = _rt(ctx, cams[i]), _rt(ctx, cams[j])
        polys.append(dot(f[i], matvec(Ri, f[0])) * dot(f[j], Tj) - dot(f[i], Ti) * dot(f[j], matvec(Rj, f[0])))
    return Ideal.from_flint(polys, ring, "(41) as written (2 ≤ i < j ≤ m)")


def paper_homography_forms(cams: Sequence[Camera], plane: Sequence[Any]) -> Ideal:
    """(45): x̂_i T_i π¹ x_1 − x̂_i R_i x_1 π² for i = 2 … m, as written."""
    m = len(cams)
    ring = image_names([P] * m)
    ctx, g = _ring(ring)
    x = _images(ctx, g, [P] * m)
    pi1 = [_const(ctx, c) for c in plane[:3]]
    pi2 = _const(ctx, plane[3])
    polys = []
    for i in range(1, m):
        R, T = _rt(ctx, cams[i])
        s = dot(pi1, x[0])
        v = [T[r] * s - matvec(R, x[0])[r] * pi2 for r in range(3)]
        polys += matvec(hat(x[i]), v)
    return Ideal.from_flint(polys, ring, "(45) as written (i = 2 … m)")


# --- saturating ideals ------------------------------------------------------------------------------------------


def irrelevant(ring: Sequence[str], base: str, params: Sequence[str] = ()) -> Ideal:
    """⟨base_1, base_2, base_3⟩: the irrelevant ideal of one view's P² (base such as ``x2`` or ``l1``)."""
    _, g = _ring(ring)
    return Ideal.from_flint(_vector(g, base), ring, f"⟨{base}⟩").with_params(params)


def norm(ring: Sequence[str], base: str, params: Sequence[str] = ()) -> Ideal:
    """⟨baseᵀbase⟩ = ⟨b_1² + b_2² + b_3²⟩: positive over ℝ for a nonzero vector, not in a polynomial ring."""
    _, g = _ring(ring)
    v = _vector(g, base)
    return Ideal.from_flint([dot(v, v)], ring, f"⟨{base}ᵀ{base}⟩").with_params(params)


# --- rings of symbolic or exact cameras --------------------------------------------------------------------------


def ring_of(kinds: Sequence[str], cams: Any) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """(ring names, parameters): the image variables, and for symbolic cameras their parameters as well."""
    names = image_names(kinds)
    if isinstance(cams, SymbolicCameras):
        return names + cams.names, cams.names
    return names, ()


def _setup(kinds: Sequence[str], cams: Any) -> tuple[tuple[str, ...], Any, dict[str, Any], list[Camera]]:
    """(ring names, ctx, generators, cameras with entries in ctx) for exact or symbolic cameras."""
    ring, _ = ring_of(kinds, cams)
    ctx, g = _ring(ring)
    if isinstance(cams, SymbolicCameras):
        return ring, ctx, g, [cams.camera(i, g) for i in range(1, cams.m + 1)]
    return ring, ctx, g, [_const_cam(ctx, c) for c in cams]


def _with(I: Ideal, cams: Any) -> Ideal:
    return I.with_params(cams.names) if isinstance(cams, SymbolicCameras) else I
