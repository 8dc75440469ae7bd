"""The constraint families of the paper, each a selection of minors of one instance of M (eq. 50).

| family            | matrix            | minors                                  | paper        | smallest m |
|-------------------|-------------------|-----------------------------------------|--------------|------------|
| bilinear          | M_p (16)          | 2×2, both rows from one view i          | (18)         | 2 |
| trilinear         | M_p (16)          | 2×2, rows from views i, j (i = j too)   | (19)         | 3 |
| line-rotation     | M_l (23)          | 2×2, two of the first three columns     | (25)         | 3 |
| line-trilinear    | M_l (23)          | 2×2, one column from l̂_1, the T column  | (26)         | 3 |
| point-line-line   | M_pl (39)         | 2×2                                     | (41)         | 3 |
| homography-points | M_p + plane (44)  | 2×2 with the plane row                  | (45)/(46)    | 2 |
| homography-lines  | M_l + plane (44)  | 2×2 with the plane row                  | (47)         | 2 |
| inclusion         | M_lp (33)         | 3×3                                     | Lemma 3      | 3 |
| coplanar          | M̃_pl (49), (48)   | 2×2                                     | (49)         | 2 |
| planar            | any + plane (53)  | (bound+1)² with the plane row           | Cor. 5, 7    | 2 |
| four-view         | D_1 = l̂_1, (51)   | 3×3, rows from three distinct views     | §3.3.1       | 4 |
| minors            | any pattern       | all (bound+1)×(bound+1)                 | Thm 1        | 2 |

`derive(family, views=m, pattern=..., plane=..., fixed=...)` returns a `ConstraintSet`; `fixed` gives
numeric values to some symbols (for example rational cameras with symbolic images).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from itertools import product
from typing import Any

from mvrank.linalg import cross
from mvrank.matrix import Feature, Pattern, RowLabel, multiple_view_matrix
from mvrank.symbolic.minors import ConstraintSet, minors
from mvrank.symbolic.symbols import polynomial_ring, symbol_names, symbolic_camera, symbolic_inputs
from mvrank.theorem import theorem_case

P, L = "point", "line"
Keep = Callable[[tuple[RowLabel, ...], tuple[int, ...]], bool]


@dataclass(frozen=True)
class Family:
    name: str
    equation: str
    description: str
    min_views: int
    pattern: Callable[[int], Pattern]
    keep: Keep | None = None


def _points(m: int, plane: bool = False) -> Pattern:
    return Pattern(P, tuple((P,) for _ in range(m - 1)), plane)


def _lines(m: int, plane: bool = False) -> Pattern:
    return Pattern(L, tuple((L,) for _ in range(m - 1)), plane)


def _views(labs: tuple[RowLabel, ...]) -> list[int]:
    return [lab.view for lab in labs]


def _one_view(labs, cols) -> bool:
    return len(set(_views(labs))) == 1


def _with_plane(labs, cols) -> bool:
    return 0 in _views(labs)


def _distinct_views(labs, cols) -> bool:
    views = _views(labs)
    return 0 not in views and len(set(views)) == len(views)


FAMILIES: dict[str, Family] = {f.name: f for f in (
    Family("bilinear", "eq-18", "epipolar constraints x_iᵀ T̂_i R_i x_1 = 0 from one row group of M_p",
           2, _points, _one_view),
    Family("trilinear", "eq-19", "all 2×2 minors of M_p: (19) for views i, j, including i = j", 3, _points),
    Family("line-rotation", "eq-25", "l_iᵀ R_i l̂_1 R_jᵀ l_j = 0: minors of M_l in the first three columns",
           3, _lines, lambda labs, cols: 3 not in cols),
    Family("line-trilinear", "eq-26", "the line trilinear constraints: minors of M_l with the T column",
           3, _lines, lambda labs, cols: 3 in cols),
    Family("point-line-line", "eq-41", "2×2 minors of M_pl", 3,
           lambda m: Pattern(P, tuple((L,) for _ in range(m - 1)))),
    Family("homography-points", "eq-45", "2×2 minors of M_p with the plane row (44): x̂_i(T_iπ¹ − R_iπ²)x_1",
           2, lambda m: _points(m, True), _with_plane),
    Family("homography-lines", "eq-47", "2×2 minors of M_l with the plane row (44)", 2,
           lambda m: _lines(m, True), _with_plane),
    Family("inclusion", "lemma-3", "3×3 minors of M_lp (33): the degree-5 constraints of Lemma 3", 3,
           lambda m: Pattern(L, tuple((P,) for _ in range(m - 1)))),
    Family("coplanar", "eq-49", "2×2 minors of M̃_pl (49) built from four coplanar points by (48)", 2,
           lambda m: Pattern(P, tuple((L, L) for _ in range(m - 1)))),
    Family("planar", "corollary-7", "minors of an instance with the plane row (53) that use the plane row", 2,
           lambda m: _points(m, True), _with_plane),
    Family("four-view", "section-3.3.1", "3×3 minors of M_lp with one row from each of three views (Fig. 4)", 4,
           lambda m: Pattern(L, tuple((P,) for _ in range(m - 1))), _distinct_views),
    Family("minors", "theorem-1", "all (bound+1)×(bound+1) minors of M for a given pattern", 2, _points),
)}


def four_view_patterns() -> list[Pattern]:
    """Every four-view pattern of case (51): D_1 = l̂_1 and views 2–4 each a point or a line, one point at least."""
    return [Pattern(L, tuple((k,) for k in kinds)) for kinds in product((P, L), repeat=3) if P in kinds]


def coplanar_inputs(m: int, make: Callable[[str], Any]):
    """The inputs of (49) with symbolic images x_i^j of four points (names ``x{i}_c``, ``x{i}k{j}_c``).

    The virtual features of (48): l_i^1 = x̂_i^1 x_i^2, l_i^2 = x̂_i^3 x_i^4 and x_1^5 = l̂_1^1 l_1^2.
    """
    def x(i: int, j: int) -> list:
        base = f"x{i}" if j == 1 else f"x{i}k{j}"
        return [make(f"{base}_{c}") for c in (1, 2, 3)]

    motions = [symbolic_camera(i, make) for i in range(2, m + 1)]
    l1 = [cross(x(i, 1), x(i, 2)) for i in range(1, m + 1)]
    l2 = [cross(x(i, 3), x(i, 4)) for i in range(1, m + 1)]
    x5 = cross(l1[0], l2[0])
    rows = [[Feature(L, a), Feature(L, b)] for a, b in zip(l1[1:], l2[1:], strict=True)]
    return Feature(P, x5), rows, motions, None


def coplanar_names(m: int) -> list[str]:
    names = []
    for i in range(1, m + 1):
        for j in range(1, 5):
            base = f"x{i}" if j == 1 else f"x{i}k{j}"
            names += [f"{base}_{c}" for c in (1, 2, 3)]
        if i > 1:
            names += [f"R{i}_{r}{c}" for r in (1, 2, 3) for c in (1, 2, 3)] + [f"T{i}_{r}" for r in (1, 2, 3)]
    return names


def derive(family: str, views: int | None = None, pattern: Pattern | None = None,
           fixed: dict[str, Any] | None = None) -> ConstraintSet:
    """The minors of `family` for `views` views (default: its smallest m), as a `ConstraintSet`.

    `pattern` overrides the family's matrix for ``minors`` and ``planar`` (``planar`` adds the plane row).
    """
    fam = FAMILIES[family]
    m = views if views is not None else (pattern.views if pattern is not None else fam.min_views)
    if m < fam.min_views:
        raise ValueError(f"{family} needs at least {fam.min_views} views, got {m}")
    if pattern is not None and family not in ("minors", "planar", "four-view"):
        raise ValueError(f"{family} has a fixed matrix; --pattern applies to minors, planar and four-view")
    if pattern is not None and family == "planar":
        pattern = Pattern(pattern.d1, pattern.rows, True)
    pat = pattern if pattern is not None else fam.pattern(m)
    if family == "coplanar":
        ctx, make = polynomial_ring(coplanar_names(m), fixed)
        M = multiple_view_matrix(*coplanar_inputs(m, make))
    else:
        ctx, make = polynomial_ring(symbol_names(pat), fixed)
        M = multiple_view_matrix(*symbolic_inputs(pat, make))
    size = theorem_case(pat).upper + 1
    found, zeros, dups = minors(M, size, pat.row_labels(), fam.keep)
    return ConstraintSet(family, fam.equation, pat, ctx, size, found, zeros, dups)


# --- one function per family (the same as derive(name, …)) ---------------------------------------------


def bilinear(views: int = 2, fixed: dict[str, Any] | None = None) -> ConstraintSet:
    """Eq. (18): x_iᵀ T̂_i R_i x_1 = 0, the 2×2 minors of one row group of M_p (16)."""
    return derive("bilinear", views, fixed=fixed)


def trilinear(views: int = 3, fixed: dict[str, Any] | None = None) -> ConstraintSet:
    """Eq. (19): x̂_i (T_i x_1ᵀ R_jᵀ − R_i x_1 T_jᵀ) x̂_j = 0 for i, j ≥ 2 (i = j included): all 2×2 minors of M_p."""
    return derive("trilinear", views, fixed=fixed)


def line_rotation(views: int = 3, fixed: dict[str, Any] | None = None) -> ConstraintSet:
    """Eq. (25): l_iᵀ R_i l̂_1 R_jᵀ l_j = 0, the minors of M_l (23) in its first three columns."""
    return derive("line-rotation", views, fixed=fixed)


def line_trilinear(views: int = 3, fixed: dict[str, Any] | None = None) -> ConstraintSet:
    """Eq. (26): l_jᵀT_j l_iᵀR_i l̂_1 − l_iᵀT_i l_jᵀR_j l̂_1 = 0, the minors of M_l with its T column."""
    return derive("line-trilinear", views, fixed=fixed)


def point_line_line(views: int = 3, fixed: dict[str, Any] | None = None) -> ConstraintSet:
    """Eq. (41): [l_iᵀR_i x_1][l_jᵀT_j] − [l_iᵀT_i][l_jᵀR_j x_1] = 0, the 2×2 minors of M_pl (39)."""
    return derive("point-line-line", views, fixed=fixed)


def homography_points(views: int = 2, fixed: dict[str, Any] | None = None) -> ConstraintSet:
    """Eqs. (45)/(46): x̂_i T_i π¹x_1 − x̂_i R_i x_1 π² = 0, minors of M_p with the plane row (44)."""
    return derive("homography-points", views, fixed=fixed)


def homography_lines(views: int = 2, fixed: dict[str, Any] | None = None) -> ConstraintSet:
    """Eq. (47): l_iᵀ(R_i − T_iπ¹/π²) l̂_1 = 0 (times π²), minors of M_l with the plane row (44)."""
    return derive("homography-lines", views, fixed=fixed)


def inclusion(views: int = 3, fixed: dict[str, Any] | None = None) -> ConstraintSet:
    """Lemma 3: the 3×3 minors of M_lp (33), rank(M_lp) ≤ 2."""
    return derive("inclusion", views, fixed=fixed)


def coplanar(views: int = 2, fixed: dict[str, Any] | None = None) -> ConstraintSet:
    """Eq. (49): the 2×2 minors of M̃_pl built from four coplanar points by the virtual features (48)."""
    return derive("coplanar", views, fixed=fixed)


def planar(pattern: Pattern | None = None, views: int = 2, fixed: dict[str, Any] | None = None) -> ConstraintSet:
    """Corollaries 5 and 7: the minors that use the plane row (53) of any instance (default M_p)."""
    return derive("planar", views if pattern is None else None, pattern, fixed)


def four_view(pattern: Pattern | None = None, fixed: dict[str, Any] | None = None) -> ConstraintSet:
    """Section 3.3.1: 3×3 minors of a case-(51) matrix with one row from each of three views (default M_lp)."""
    return derive("four-view", 4 if pattern is None else None, pattern, fixed)


def all_minors(pattern: Pattern, fixed: dict[str, Any] | None = None) -> ConstraintSet:
    """Theorem 1: every (bound+1)×(bound+1) minor of M for `pattern` (eqs. 51/52)."""
    return derive("minors", None, pattern, fixed)
