"""The multiple-view matrix M, written once (eq. 50, with the optional plane row 53).

    M = [ D_2^⊥ R_2 D_1   D_2^⊥ T_2 ]
        [       ⋮              ⋮     ]
        [ D_m^⊥ R_m D_1   D_m^⊥ T_m ]
        [   π¹ D_1           π²     ]   ← only for planar features (Corollary 7, eq. 53)

with D_1 = x_1 (a point) or l̂_1 (a line), and for each view i ≥ 2 a stack D_i^⊥ of x̂_i (three rows)
and/or coimages l_iᵀ (one row each); an empty stack means the view is occluded (Remark 2) and adds no
rows. Cameras are in the reference frame Π_1 = [I, 0] (eq. 15): `motions[k]` is (R_{k+2}, T_{k+2}).

Every named matrix of the paper is a thin call of `multiple_view_matrix`:
M_p (16), M_l (23), M_lp (33), M_pl (39), their planar forms (44) / Corollary 5, the coplanarity
matrix M̃_pl (49) built from the virtual features (48), and the examples (55), (59), (60).
N_p (11) and N_l (13) (with the plane row of Section 3.3.3) are built by `n_p` and `n_l`.
Entries are products of the given scalars only, so the same code runs over python-flint rationals and
polynomials, sympy, mpmath and floats.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

from mvrank.features import line_through, meet
from mvrank.geometry import Camera, hat
from mvrank.linalg import Matrix, Scalar, Vector, matmul, matvec, zero_like

Kind = Literal["point", "line"]


@dataclass(frozen=True)
class Feature:
    """One image feature: a point image x (kind "point") or a line coimage l (kind "line")."""

    kind: Kind
    vector: Vector


def point(x: Sequence[Scalar]) -> Feature:
    return Feature("point", list(x))


def line(l: Sequence[Scalar]) -> Feature:
    return Feature("line", list(l))


@dataclass(frozen=True)
class RowLabel:
    """The origin of one row of M (see `Pattern.row_labels`)."""

    view: int  # 2 … m, or 0 for the plane row
    feature: int  # 1-based place in the stack D_view^⊥
    kind: str  # "point", "line" or "plane"
    row: int  # row of x̂ (0, 1, 2); 0 for a coimage or the plane


@dataclass(frozen=True)
class Pattern:
    """The shape of M: which D_1, and which features stack into each D_i^⊥ (i = 2 … m)."""

    d1: Kind
    rows: tuple[tuple[Kind, ...], ...]
    plane: bool = False

    @property
    def views(self) -> int:
        return len(self.rows) + 1

    @classmethod
    def parse(cls, text: str, plane: bool = False) -> Pattern:
        """Read ``D1/view2/view3/…``: ``x`` (point) or ``l`` (line) for D_1; for each view i ≥ 2 the stack of
        D_i^⊥ as ``x``, ``l`` or several joined by ``+`` (``x+l+l``), ``-`` for an occluded view.

        ``x/x/x`` is M_p for 3 views, ``l/x/x`` is M_lp, ``x/l+l/l+l`` two lines through the point in each view.
        Raises `ValueError` naming the bad part.
        """
        names = {"x": "point", "l": "line"}
        parts = text.strip().split("/")
        if len(parts) < 2:
            raise ValueError(f"pattern {text!r}: expected D1/view2[/view3…], e.g. x/x/x")
        if parts[0] not in names:
            raise ValueError(f"pattern {text!r}: D1 must be x or l, got {parts[0]!r}")
        rows = []
        for i, part in enumerate(parts[1:], start=2):
            if part == "-":
                rows.append(())
                continue
            items = part.split("+")
            if not all(item in names for item in items):
                raise ValueError(f"pattern {text!r}: view {i} must be x, l, '+'-joined x/l, or -, got {part!r}")
            rows.append(tuple(names[item] for item in items))
        if not any(rows):
            raise ValueError(f"pattern {text!r}: every view 2..m is omitted")
        return cls(names[parts[0]], tuple(rows), plane)

    def text(self) -> str:
        """The inverse of `parse`."""
        short = {"point": "x", "line": "l"}
        return "/".join([short[self.d1]] + ["+".join(short[k] for k in v) if v else "-" for v in self.rows])

    def row_labels(self) -> list[RowLabel]:
        """Where each row of M comes from: view i ≥ 2, the feature's place k in D_i^⊥, its kind and its row
        within x̂_i (0, 1, 2) or 0 for lᵀ; the plane row (53) is view 0."""
        labels = []
        for view, kinds in enumerate(self.rows, start=2):
            for k, kind in enumerate(kinds, start=1):
                labels += [RowLabel(view, k, kind, r) for r in range(3 if kind == "point" else 1)]
        if self.plane:
            labels.append(RowLabel(0, 0, "plane", 0))
        return labels

    def shape(self) -> tuple[int, int]:
        nrows = sum(3 if k == "point" else 1 for view in self.rows for k in view) + (1 if self.plane else 0)
        return nrows, (2 if self.d1 == "point" else 4)


def pattern_of(d1: Feature, rows: Sequence[Sequence[Feature]], plane: bool = False) -> Pattern:
    return Pattern(d1.kind, tuple(tuple(f.kind for f in view) for view in rows), plane)


def d1_block(f: Feature) -> Matrix:
    """D_1: the column x_1 (3×1) or the image of a line l̂_1 (3×3) (Section 4)."""
    return [[c] for c in f.vector] if f.kind == "point" else hat(f.vector)


def _d_perp_times(features: Sequence[Feature], cols: Sequence[Vector]) -> Matrix:
    """D^⊥ [c_1 … c_k] without forming x̂: x̂ c = x × c, l ᵀc = l · c (the same products, fewer operations)."""
    rows: Matrix = []
    for f in features:
        v = f.vector
        a, b, c = v
        if f.kind == "point":  # the three rows of x̂ [c_1 … c_k]
            rows.append([b * w[2] - c * w[1] for w in cols])
            rows.append([c * w[0] - a * w[2] for w in cols])
            rows.append([a * w[1] - b * w[0] for w in cols])
        else:
            rows.append([a * w[0] + b * w[1] + c * w[2] for w in cols])
    return rows


def multiple_view_matrix(d1: Feature, rows: Sequence[Sequence[Feature]], motions: Sequence[Camera],
                         plane: Sequence[Scalar] | None = None) -> Matrix:
    """M of eq. (50); with `plane` = π = [π¹, π²] the row [π¹ D_1, π²] of eq. (53) is appended.

    `rows[k]` are the features of view k+2 forming D_{k+2}^⊥ and `motions[k]` = (R_{k+2}, T_{k+2}).
    Each view's block is D_i^⊥ [R_i D_1, T_i], computed column by column.
    """
    if len(rows) != len(motions):
        raise ValueError(f"multiple_view_matrix: {len(rows)} row groups but {len(motions)} motions")
    d1_cols = [list(c) for c in zip(*d1_block(d1), strict=True)]
    M: Matrix = []
    for features, cam in zip(rows, motions, strict=True):
        if not features:
            continue  # occluded in this view: its rows are omitted (Remark 2)
        M.extend(_d_perp_times(features, [*(matvec(cam.R, c) for c in d1_cols), cam.T]))
    if plane is not None:
        pi1 = list(plane[:3])
        M.append([pi1[0] * c[0] + pi1[1] * c[1] + pi1[2] * c[2] for c in d1_cols] + [plane[3]])
    return M


# --- named instances: thin calls of the one definition -------------------------------------------------


def _views(features: Sequence[Sequence[Scalar] | None], make) -> list[list[Feature]]:
    return [[] if f is None else [make(f)] for f in features]


def m_p(x: Sequence[Sequence[Scalar] | None], motions: Sequence[Camera],
        plane: Sequence[Scalar] | None = None) -> Matrix:
    """M_p (eq. 16; with `plane`, eq. 44 / Corollary 5): x = [x_1, …, x_m], None for an occluded view."""
    return multiple_view_matrix(point(x[0]), _views(x[1:], point), motions, plane)


def m_l(l: Sequence[Sequence[Scalar] | None], motions: Sequence[Camera],
        plane: Sequence[Scalar] | None = None) -> Matrix:
    """M_l (eq. 23; with `plane`, eq. 44): l = [l_1, …, l_m] coimages of one line."""
    return multiple_view_matrix(line(l[0]), _views(l[1:], line), motions, plane)


def m_lp(l1: Sequence[Scalar], x: Sequence[Sequence[Scalar] | None], motions: Sequence[Camera],
         plane: Sequence[Scalar] | None = None) -> Matrix:
    """M_lp (eq. 33): the line l_1 in view 1 includes the point with images x = [x_2, …, x_m]."""
    return multiple_view_matrix(line(l1), _views(x, point), motions, plane)


def m_pl(x1: Sequence[Scalar], l: Sequence[Sequence[Sequence[Scalar]] | Sequence[Scalar] | None],
         motions: Sequence[Camera], plane: Sequence[Scalar] | None = None) -> Matrix:
    """M_pl (eq. 39): point x_1 in view 1, coimages of lines through it in views 2…m.

    Each entry of `l` is one coimage, a list of coimages (several lines through the point, as in
    (49) and (60)), or None (occluded).
    """
    rows = []
    for entry in l:
        if entry is None:
            rows.append([])
        elif _is_vector(entry):
            rows.append([line(entry)])
        else:
            rows.append([line(v) for v in entry])
    return multiple_view_matrix(point(x1), rows, motions, plane)


def m_coplanar(x: Sequence[Sequence[Sequence[Scalar]]], motions: Sequence[Camera]) -> Matrix:
    """M̃_pl (eq. 49): four coplanar points with images x[i] = [x_i^1, x_i^2, x_i^3, x_i^4].

    Built from the virtual features of eq. (48): l_i^1 = x̂_i^1 x_i^2, l_i^2 = x̂_i^3 x_i^4 and, in view 1,
    x_1^5 = l̂_1^1 l_1^2; then M̃_pl = M_pl(x_1^5; [l_i^1, l_i^2], i ≥ 2).
    """
    l1 = [line_through(v[0], v[1]) for v in x]
    l2 = [line_through(v[2], v[3]) for v in x]
    x5 = meet(l1[0], l2[0])
    return m_pl(x5, [[a, b] for a, b in zip(l1[1:], l2[1:], strict=True)], motions)


def m_eq55(x1: Sequence[Scalar], l2: Sequence[Scalar], l3: Sequence[Scalar], l4: Sequence[Scalar],
           x5: Sequence[Scalar], x6: Sequence[Scalar], motions: Sequence[Camera]) -> Matrix:
    """The 9×2 point-line-line-line-point-point matrix of eq. (55) (m = 6)."""
    rows = [[line(l2)], [line(l3)], [line(l4)], [point(x5)], [point(x6)]]
    return multiple_view_matrix(point(x1), rows, motions)


def m_eq59(l1: Sequence[Scalar], x2: Sequence[Scalar], x3: Sequence[Scalar], x4: Sequence[Scalar],
           l5: Sequence[Scalar], motions: Sequence[Camera]) -> Matrix:
    """The 10×4 line-point-point-point-line matrix of eq. (59) (m = 5)."""
    rows = [[point(x2)], [point(x3)], [point(x4)], [line(l5)]]
    return multiple_view_matrix(line(l1), rows, motions)


def m_eq60(x: Sequence[Sequence[Scalar]], edges: Sequence[Sequence[Sequence[Scalar]]],
           motions: Sequence[Camera]) -> Matrix:
    """M^j of eq. (60): a cube corner x_i and the coimages of its three edges, stacked per view i ≥ 2."""
    rows = [[point(xi)] + [line(e) for e in ls] for xi, ls in zip(x[1:], edges[1:], strict=True)]
    return multiple_view_matrix(point(x[0]), rows, motions)


def n_p(cameras: Sequence[Camera], x: Sequence[Sequence[Scalar]],
        plane: Sequence[Scalar] | None = None) -> Matrix:
    """N_p ∈ R^{3m×(m+4)} (eq. 11): [Π_i | x_i in column 4+i]; with `plane`, the row [π, 0…0] (§3.3.3)."""
    m = len(cameras)
    zero = zero_like(x[0][0])
    N: Matrix = []
    for i, (cam, xi) in enumerate(zip(cameras, x, strict=True)):
        for r in range(3):
            N.append(list(cam.P[r]) + [xi[r] if j == i else zero for j in range(m)])
    if plane is not None:
        N.append(list(plane) + [zero] * m)
    return N


def n_l(cameras: Sequence[Camera], l: Sequence[Sequence[Scalar]],
        plane: Sequence[Scalar] | None = None) -> Matrix:
    """N_l ∈ R^{m×4} (eq. 13): rows l_iᵀ Π_i; with `plane`, the row π (§3.3.3)."""
    N = [matmul([list(li)], cam.P)[0] for cam, li in zip(cameras, l, strict=True)]
    if plane is not None:
        N.append(list(plane))
    return N


def _is_vector(entry: object) -> bool:
    return isinstance(entry, Sequence) and len(entry) == 3 and not isinstance(entry[0], Sequence)
