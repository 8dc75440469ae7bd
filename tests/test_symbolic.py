"""The symbolic engine: every family vanishes on exact scenes from ground truth and not on mismatches; the
minors are the determinants (checked against sympy); the classical identities hold; the summary table agrees
with an independent recomputation."""

import random
from itertools import combinations

import flint
import pytest
import sympy

from mvrank.features import Line3, project_line, project_point
from mvrank.linalg import cross
from mvrank.matrix import Pattern, multiple_view_matrix
from mvrank.numeric import scenes
from mvrank.symbolic.classical import MATCHED, match
from mvrank.symbolic.families import FAMILIES, derive, four_view_patterns
from mvrank.symbolic.minors import ConstraintSet, minors, to_sympy_poly
from mvrank.symbolic.report import estimate, summary_rows
from mvrank.symbolic.structure import group_of, is_image_group, structures
from mvrank.symbolic.symbols import camera_values, feature_name, sympy_matrix

SEEDS = range(8)


def _evaluate(cs: ConstraintSet, values: dict) -> list:
    qq = flint.fmpq_mpoly_ctx.get(cs.names, "degrevlex")
    point = [values[n] for n in cs.names]
    return [qq.from_dict(m.poly.to_dict())(*point) for m in cs.minors]


def _plane_through(rng, X):
    n = scenes.vector(rng, 3)
    while n[2] == 0:
        n = scenes.vector(rng, 3)
    return [*n, -(n[0] * X[0] + n[1] * X[1] + n[2] * X[2])]


DISTINCT_LINES = {"four-view", "point-line-line"}  # lines that need only meet in X (Fig. 4)


def scene_values(family: str, pattern: Pattern, rng: random.Random, mismatch: bool) -> dict:
    """Values of every symbol for an exact scene satisfying the family's incidences (or one feature broken).

    Point features are images of one point X; line features coimages of one line L through X, or, for the
    families of lines that need only meet in X, of a different line through X in each view (the reference
    view's l_1 always contains X); for the plane families X and L lie on the plane π; the coplanar family gets
    four points of one plane. With `mismatch`, the last view's first feature is perturbed.
    """
    m = pattern.views
    cams = scenes.cameras(rng, m)
    X = scenes.point(rng)
    plane = _plane_through(rng, X)
    on_plane = [X[0] + 1, X[1], X[2] - (plane[0] / plane[2]), flint.fmpq(1)]  # a second point of π
    L = Line3(X, on_plane if pattern.plane else scenes.point(rng))
    values = camera_values(cams)
    if pattern.plane:
        values.update({"pi1_1": plane[0], "pi1_2": plane[1], "pi1_3": plane[2], "pi2": plane[3]})
    if family == "coplanar":
        pts = [X, on_plane] + [[X[0] + a, X[1] + b, X[2] - (a * plane[0] + b * plane[1]) / plane[2], flint.fmpq(1)]
                               for a, b in ((flint.fmpq(2), flint.fmpq(-1)), (flint.fmpq(-1, 3), flint.fmpq(5)))]
        for i, cam in enumerate(cams, start=1):
            for j, P_ in enumerate(pts, start=1):
                x = project_point(cam, P_)
                if mismatch and i == m and j == 4:
                    x = scenes.mismatch(rng, x)
                base = f"x{i}" if j == 1 else f"x{i}k{j}"
                values.update({f"{base}_{c + 1}": x[c] for c in range(3)})
        return values
    stacks = [(pattern.d1,), *pattern.rows]
    for i, (cam, kinds) in enumerate(zip(cams, stacks, strict=True), start=1):
        counts: dict[str, int] = {}
        for kind in kinds:
            counts[kind] = counts.get(kind, 0) + 1
            line3d = Line3(X, scenes.point(rng)) if family in DISTINCT_LINES and i > 1 else L
            v = project_point(cam, X) if kind == "point" else project_line(cam, line3d)
            if mismatch and i == m and counts[kind] == 1 and sum(counts.values()) == 1:
                v = scenes.mismatch(rng, v)
            base = feature_name(kind, i, counts[kind])
            values.update({f"{base}_{c + 1}": v[c] for c in range(3)})
    return values


@pytest.mark.parametrize("family", sorted(FAMILIES))
def test_family_vanishes_on_exact_scenes_and_not_on_mismatches(family):
    cs = derive(family)
    assert cs.minors, family
    for seed in SEEDS:
        rng = random.Random(seed)
        good = _evaluate(cs, scene_values(family, cs.pattern, rng, mismatch=False))
        assert all(v == 0 for v in good), (family, seed)
        bad = _evaluate(cs, scene_values(family, cs.pattern, rng, mismatch=True))
        assert any(v != 0 for v in bad), (family, seed)


@pytest.mark.parametrize("pattern", four_view_patterns(), ids=lambda p: p.text())
def test_every_four_view_family_vanishes_and_detects_mismatch(pattern):
    cs = derive("four-view", pattern=pattern)
    for seed in SEEDS[:4]:
        rng = random.Random(seed)
        assert all(v == 0 for v in _evaluate(cs, scene_values("four-view", pattern, rng, False)))
        assert any(v != 0 for v in _evaluate(cs, scene_values("four-view", pattern, rng, True)))


def test_four_view_lines_need_only_meet_in_a_point():
    """Fig. 4: lines through one point p in every view (different 3-D lines) satisfy the four-view minors."""
    pattern = Pattern.parse("l/l/l/l")
    cs = derive("minors", pattern=Pattern.parse("l/x/l/l"))
    rng = random.Random(3)
    cams = scenes.cameras(rng, 4)
    X = scenes.point(rng)
    values = scene_values("four-view", cs.pattern, rng, False)
    values.update(camera_values(cams))
    for i, cam in enumerate(cams, start=1):
        x = project_point(cam, X)
        line = project_line(cam, Line3(X, scenes.point(rng)))  # a different line through X in every view
        for c in range(3):
            values[f"x{i}_{c + 1}"] = x[c]
            values[f"l{i}_{c + 1}"] = line[c]
    assert all(v == 0 for v in _evaluate(cs, values))
    assert pattern.views == 4


@pytest.mark.parametrize("family", ["bilinear", "trilinear", "line-trilinear", "homography-points", "inclusion"])
def test_minors_are_the_determinants_and_zeros_and_duplicates_are_counted(family):
    """Independent check with sympy: every k×k minor kept equals scale·poly, the others are 0 or proportional."""
    cs = derive(family)
    S = sympy_matrix(cs.pattern)
    gens = cs.symbols()
    kept = {(m.rows, m.cols): to_sympy_poly(m.det, gens) for m in cs.minors}
    fam = FAMILIES[family]
    labels = cs.pattern.row_labels()
    zeros = dups = 0
    seen: set[sympy.Poly] = set()  # monic forms: two minors are proportional iff their monic forms agree
    for rows in combinations(range(S.rows), cs.size):
        for cols in combinations(range(S.cols), cs.size):
            if fam.keep and not fam.keep(tuple(labels[r] for r in rows), cols):
                continue
            d = sympy.Poly(S.extract(list(rows), list(cols)).det(method="berkowitz"), *gens)
            if d.is_zero:
                zeros += 1
                continue
            monic = d.monic()
            if (rows, cols) in kept:
                assert kept[(rows, cols)] == d
                assert monic not in seen, "two kept minors are proportional"
            else:
                dups += 1
                assert monic in seen, "a dropped minor is not proportional to a kept one"
            seen.add(monic)
    assert (zeros, dups) == (cs.zeros, cs.duplicates)


@pytest.mark.parametrize("family", MATCHED)
@pytest.mark.parametrize("extra", [0, 1])
def test_classical_identities_hold(family, extra):
    cs = derive(family, FAMILIES[family].min_views + extra)
    identities = match(cs)
    assert len(identities) == len(cs.minors)
    assert all(i.holds for i in identities)


def test_identity_check_fails_on_a_wrong_form():
    """The matcher is not vacuous: a minor of one view does not divide by the essential form of another."""
    cs = derive("bilinear", 3)
    from mvrank.symbolic.classical import _multiple, _Vars, essential_form

    v = _Vars(cs)
    m = next(n for n, mi in enumerate(cs.minors) if mi.views == (2,))
    assert _multiple(cs, m, "x_2", essential_form(v, 2)).holds
    assert not _multiple(cs, m, "x_3", essential_form(v, 3)).holds


def test_expected_factors():
    """What the paper's equations say the factors are: a coordinate of x_i (18), of l_1 (25, four-view), π² (46)."""
    def factors(family):
        cs = derive(family)
        return {str(i.factor_expr(cs.symbols())).lstrip("-") for i in match(cs) if i.relation == "multiple"}

    assert factors("bilinear") == {"x2_1", "x2_2", "x2_3"}
    assert factors("line-rotation") == {"l1_1", "l1_2", "l1_3"}
    assert factors("four-view") == {"l1_1", "l1_2", "l1_3"}
    assert factors("homography-points") == {"pi2"}
    assert factors("point-line-line") == {"1"}


def test_fixed_rational_cameras_symbolic_images():
    rng = random.Random(11)
    cams = scenes.cameras(rng, 3)
    cs = derive("trilinear", 3, fixed=camera_values(cams))
    assert all(group_of(n)[0] == "x" for n in cs.names)
    X = scenes.point(rng)
    xs = [project_point(c, X) for c in cams]
    values = {f"x{i}_{c + 1}": x[c] for i, x in enumerate(xs, start=1) for c in range(3)}
    assert all(v == 0 for v in _evaluate(cs, values))
    xs[2] = scenes.mismatch(rng, xs[2])
    values = {f"x{i}_{c + 1}": x[c] for i, x in enumerate(xs, start=1) for c in range(3)}
    assert any(v != 0 for v in _evaluate(cs, values))


def _sympy_multidegree(poly: sympy.Poly, names) -> dict:
    out = {}
    for monom in poly.monoms():
        per = {}
        for k, n in enumerate(names):
            per[group_of(n)] = per.get(group_of(n), 0) + monom[k]
        for g, d in per.items():
            if d:
                out[g] = max(out.get(g, 0), d)
    return out


SYMPY_FACTOR_CHECK = ("bilinear", "trilinear", "line-rotation", "line-trilinear", "homography-points",
                      "homography-lines", "inclusion")


def test_summary_table_agrees_with_an_independent_recomputation():
    """Degrees, image multidegrees and term counts recomputed with sympy from the exported polynomials; the
    factorisation multiplied back with sympy; and, for one minor of most families, the multilinearity verdict
    recomputed from sympy's own factor_list (too slow on the larger minors of PLL, four-view and (49))."""
    rows = {r["family"]: r for r in summary_rows()}
    assert set(rows) == set(FAMILIES)
    for family, row in rows.items():
        cs = derive(family)
        polys = cs.to_sympy()
        gens = cs.symbols()
        assert row["minors"] == len(polys)
        assert row["terms"] == sorted({len(p.terms()) for p in polys})
        assert row["degree"] == sorted({p.total_degree() for p in polys})
        md = set()
        for p in polys:
            d = _sympy_multidegree(p, cs.names)
            md.add(" ".join(f"{g}:{v}" for g, v in sorted(d.items()) if is_image_group(g)))
        assert row["image_multidegree"] == sorted(md)
        if family != "coplanar":
            for p, st in list(zip(polys, structures(cs), strict=True))[:10]:
                product = sympy.Integer(int(st.content))
                for f in st.factors:
                    product *= to_sympy_poly(f.poly, gens).as_expr() ** f.exponent
                assert sympy.expand(product - p.as_expr()) == 0
        if family in SYMPY_FACTOR_CHECK:
            _, facs = sympy.factor_list(polys[0].as_expr(), *gens)
            worst = 0
            for f, _ in facs:
                fp = sympy.Poly(f, *gens)
                if len(fp.terms()) > 1:
                    worst = max([worst, *(v for g, v in _sympy_multidegree(fp, cs.names).items()
                                          if is_image_group(g))])
            assert structures(cs)[0].multilinear == (worst <= 1), family
            assert len(facs) == len(structures(cs)[0].factors), family


def test_findings_about_multilinearity():
    """Lemma 3's degree-5 minors are quadratic in l_1 and x_2 as the paper says, but each is a coordinate of
    l_1 times a coordinate of x_2 times a trilinear polynomial; the minors of (49) are degree 1 in every image."""
    cs = derive("inclusion")
    for st in structures(cs):
        img = st.image_multidegree
        assert sum(img.values()) == 5 and max(img.values()) == 2
        assert len([f for f in st.factors if f.monomial]) == 2 and st.kind() == "trilinear"
    cop = derive("coplanar", 3)
    assert all(set(s.image_multidegree.values()) == {1} for s in structures(cop))


def test_estimate_bounds_the_real_size():
    for family in ("trilinear", "inclusion", "four-view"):
        est = estimate(family)
        cs = derive(family)
        assert len(cs.minors) + cs.zeros + cs.duplicates <= est.minors
        assert max(len(m.poly) for m in cs.minors) <= est.max_terms_per_minor


def test_symbolic_matrix_matches_the_one_definition():
    """The symbolic M is the eq. (50) function itself (no copy): same entries as building it over sympy."""
    pat = Pattern.parse("l/x/l+x")
    S = sympy_matrix(pat)
    from mvrank.symbolic.symbols import symbolic_inputs

    assert S == sympy.Matrix(multiple_view_matrix(*symbolic_inputs(pat, sympy.Symbol)))
    assert S.shape == pat.shape()


def test_minors_helper_on_a_numeric_matrix():
    M = [[flint.fmpz(1), flint.fmpz(2)], [flint.fmpz(2), flint.fmpz(4)], [flint.fmpz(0), flint.fmpz(1)]]
    labels = Pattern.parse("x/x").row_labels()
    found, zeros, dups = minors(M, 2, labels)
    assert zeros == 1 and dups == 1 and len(found) == 1  # rows (0,2) and (1,2) give 1 and 2: proportional
    assert cross([1, 0, 0], [0, 1, 0]) == [0, 0, 1]


def test_one_function_per_family():
    from mvrank.symbolic import families as f

    for name, fn in [("bilinear", f.bilinear), ("trilinear", f.trilinear), ("line-rotation", f.line_rotation),
                     ("line-trilinear", f.line_trilinear), ("point-line-line", f.point_line_line),
                     ("homography-points", f.homography_points), ("homography-lines", f.homography_lines),
                     ("inclusion", f.inclusion), ("coplanar", f.coplanar), ("planar", f.planar),
                     ("four-view", f.four_view)]:
        a, b = fn(), derive(name)
        assert [m.poly for m in a.minors] == [m.poly for m in b.minors], name
    pat = Pattern.parse("l/x/l")
    assert len(f.all_minors(pat).minors) == len(derive("minors", pattern=pat).minors) > 0
