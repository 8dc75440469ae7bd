"""Theorem 1 (multiple-view rank conditions), eqs. (50)–(52).

    D_1 = l̂_1 and some D_i^⊥ = x̂_i:  1 ≤ rank(M) ≤ 2   (51);      otherwise:  0 ≤ rank(M) ≤ 1   (52).

Main results, each a claim of `STATEMENT`:
- ``theorem-1/case-51-upper``: rank M ≤ 2 when D_1 = l̂_1 (l_1 = X × V) for every stack of rows x̂_i and coimages
  of *any* lines through the point (several per view, occluded views allowed): M·[w_l, w_X] = 0 with
  w_l = (l_1, 0), w_X = (X × l_1, W‖l_1‖²), row type by row type;
- ``theorem-1/case-51-lower``: rank M ≥ 1 in case (51): the rows of a point view are the block (56), never zero
  (``lemma-3/lower-bound``);
- ``theorem-1/case-52-upper``: rank M ≤ 1 otherwise: M·[1, W]ᵀ = 0 when D_1 = x_1 (point rows and rows of any
  lines through the point), M·[w_l, w_V, w_X] = 0 when D_1 = l̂_1 and every row is a coimage of the line L;
- ``theorem-1/bounds-attained``: every bound is attained, in exact numbers (ranks 2 and 1 in case 51, 1 and 0 in
  case 52); which case applies is decided by the pattern alone;
- ``theorem-1/sweep``: no counterexample on exact scenes of every generator kind;
- ``theorem-1/no-quadrilinear``: verified (ideal-theoretic: Singular's answers at seeded exact cameras, m = 4).

The configuration (`config`): a point [X, W] of P³ (W = 0 at infinity, Remark 1) on the line L with direction
V = [V, 0]; images x_1 = X, x_i = R_iX + WT_i; coimages of L: l_1 = X × V, l_i = x_i × R_iV (eq. 9); coimages of
other lines through the point: x_i × S{i}k{k} with S free. Patterns are written ``D1/view2/…`` with ``x`` (x̂_i),
``l`` (a line through the point, free S), ``L`` (the coimage of L), ``+`` to stack and ``-`` for an occluded view.
"""

from __future__ import annotations

import itertools
import random
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from mvrank.geometry import Camera, hat
from mvrank.linalg import Matrix, Vector, cross, dot, matmul, matvec
from mvrank.matrix import Feature, Pattern, line, multiple_view_matrix, pattern_of, point
from mvrank.numeric.scenes import GeneratedScene, all_kinds, generate, min_views
from mvrank.proofs import configurations as cf
from mvrank.proofs import ideal_steps
from mvrank.proofs.claims import Claim, Size, Statement
from mvrank.proofs.kernel import (
    AllViews,
    Inverse,
    Kernel,
    Product,
    Ring,
    Search,
    Step,
    Sweep,
    Uses,
    Witness,
    exact_rank,
    vector_names,
)
from mvrank.proofs.searches import rank_search
from mvrank.symbolic.symbols import camera_values, feature_name, symbol_names, symbolic_inputs
from mvrank.theorem import theorem_case

QUOTE = ("Consider a point p lying on a line L and its images x_1, x_2, …, x_m ∈ ℝ³ and coimages l_1, l_2, …, "
         "l_m ∈ ℝ³ relative to m camera frames whose relative configuration is given by (R_i, T_i) for i = 2, 3, "
         "…, m. Then for any choice of D_i^⊥ and D_1 in the definition of the multiple-view matrix M, the rank of "
         "the resulting M belongs to and only to one of the following two cases: 1. If D_1 = l̂_1 and D_i^⊥ = x̂_i "
         "for some i ≥ 2, then: 1 ≤ rank(M) ≤ 2. (51) 2. Otherwise: 0 ≤ rank(M) ≤ 1. (52)")


# --- the configuration: a point on a line, lines through the point -----------------------------------------


@dataclass(frozen=True)
class Config:
    """A point [X, W] on the line L = {[X, W] + μ[V, 0]} seen by m generic cameras (Π_1 = [I, 0])."""

    ring: Ring
    m: int
    X: Vector
    W: Any
    V: Vector
    motions: list[Camera]

    def x(self, i: int) -> Vector:
        """x_1 = X, x_i = R_iX + WT_i."""
        return list(self.X) if i == 1 else cf.image(self.motions[i - 2], self.X, self.W)

    @property
    def l1(self) -> Vector:
        return cross(self.X, self.V)

    def coimage(self, i: int) -> Vector:
        """The coimage of L: l_1 = X × V, l_i = x_i × R_iV (eq. 9)."""
        return self.l1 if i == 1 else cross(self.x(i), matvec(self.motions[i - 2].R, self.V))

    def through(self, i: int, k: int) -> Vector:
        """The k-th free line through the point in view i: x_i × S{i}k{k}."""
        return cross(self.x(i), self.ring.vec(f"S{i}k{k}"))


def config(m: int, per_view: int = 1, at_infinity: bool = False) -> Config:
    """The symbolic configuration for m views with `per_view` free lines through the point in each view i ≥ 2;
    with `at_infinity` W = 0 (the point and the line in the plane at infinity, Remark 1)."""
    names = (vector_names("X") + ([] if at_infinity else ["W"]) + vector_names("V") + cf.cameras_names(m)
             + cf.through_names(m, per_view))
    ring = Ring(names)
    W = ring.zero() if at_infinity else ring("W")
    return Config(ring, m, ring.vec("X"), W, ring.vec("V"), cf.motions(ring, m))


def features(c: Config, text: str) -> tuple[Feature, list[list[Feature]]]:
    """D_1 and the stacks D_i^⊥ of a pattern ``D1/view2/…`` (tokens x, l, L, '+', '-'; see the module docstring)."""
    parts = text.split("/")
    if len(parts) != c.m:
        raise ValueError(f"pattern {text!r} has {len(parts)} views, the configuration {c.m}")
    d1 = point(c.x(1)) if parts[0] == "x" else line(c.l1)
    rows = []
    for i, part in enumerate(parts[1:], start=2):
        stack: list[Feature] = []
        k = 0
        for token in ([] if part == "-" else part.split("+")):
            if token == "x":
                stack.append(point(c.x(i)))
            elif token == "L":
                stack.append(line(c.coimage(i)))
            elif token == "l":
                k += 1
                stack.append(line(c.through(i, k)))
            else:
                raise ValueError(f"pattern {text!r}: unknown token {token!r}")
        rows.append(stack)
    return d1, rows


def matrix(c: Config, text: str) -> Matrix:
    """M (eq. 50) of the pattern, built by the one M."""
    d1, rows = features(c, text)
    return multiple_view_matrix(d1, rows, c.motions)


def pattern(c: Config, text: str) -> Pattern:
    d1, rows = features(c, text)
    return pattern_of(d1, rows)


def patterns(m: int, d1: str, tokens: Sequence[str], need: str | None = None) -> list[str]:
    """Every pattern ``d1/t_2/…/t_m`` with t_i ∈ `tokens` (not all occluded; with `need`, some t_i holds it)."""
    out = []
    for views in itertools.product(tokens, repeat=m - 1):
        if all(v == "-" for v in views) or (need is not None and not any(need in v.split("+") for v in views)):
            continue
        out.append("/".join((d1,) + views))
    return out


def generic_point(ring: Ring, rng: random.Random) -> dict[str, Any]:
    """`configurations.random_point` with every non-rotation value redrawn until nonzero: no vector of the
    configuration (X, V, T_i, S, features) vanishes, which keeps seeded points off the obvious degenerate sets."""
    pt = cf.random_point(ring, rng)
    for k, v in pt.items():
        while v == 0 and not k.startswith("R"):
            v = cf.rational(rng)
        pt[k] = v
    return pt


# --- kernels ---------------------------------------------------------------------------------------------


def kernel_basis(c: Config, d1: str, bound: int) -> tuple[Matrix, Matrix, list[Any], str]:
    """K with cols(M) − `bound` columns, a left inverse L with L·K triangular, its diagonal, and when it is nonzero.

    D_1 = x_1: K = [1, W]ᵀ (bound 1). D_1 = l̂_1: K = [w_l, w_X] (bound 2), K = [w_l, w_V, w_X] (bound 1) with
    w_l = (l_1, 0), w_V = (V × l_1, 0), w_X = (X × l_1, W‖l_1‖²). Any other bound: K = I.
    """
    r = c.ring
    one, zero = r.const(1), r.zero()
    X, W, V, l1 = c.X, c.W, c.V, c.l1
    n = dot(l1, l1)
    if (d1, bound) == ("x", 1):
        return [[one], [W]], [[one, zero]], [one], "always"
    if d1 == "l" and bound in (1, 2):
        Xl, Vl = cross(X, l1), cross(V, l1)
        w_l, w_V, w_X = l1 + [zero], Vl + [zero], Xl + [W * n]
        if bound == 2:
            cols = [w_l, w_X]
            L = [l1 + [zero], Xl + [W]]
            diag = [n, n * (dot(X, X) + W * W)]
        else:
            cols = [w_l, w_V, w_X]
            vv, xv = dot(V, V), dot(X, V)
            L = [l1 + [zero], Vl + [zero], [vv * a - xv * b for a, b in zip(Xl, Vl, strict=True)] + [vv * W]]
            diag = [n, vv * n, n * (n + vv * W * W)]
        K = [[col[row] for col in cols] for row in range(4)]
        return K, L, diag, "l_1 ≠ 0 (over ℝ: ‖l_1‖² > 0 and ‖X‖² + W² > 0 for the point [X, W] ≠ 0)"
    size = 2 if d1 == "x" else 4
    eye = [[one if i == j else zero for j in range(size)] for i in range(size)]
    return eye, [row[:] for row in eye], [one] * size, "always"


def kernel_step(c: Config, text: str, bound: int) -> Kernel:
    M = matrix(c, text)
    K, L, diag, when = kernel_basis(c, text.split("/")[0], bound)
    names = {1: "[1, W]ᵀ" if text[0] == "x" else "[w_l, w_V, w_X]", 2: "[w_l, w_X]"}.get(bound, "I")
    return Kernel(f"m = {c.m}, pattern {text}: M·{names} = 0: rank M ≤ {len(M[0]) - len(K[0])}", M, K,
                  Inverse("the kernel vectors are independent", K, L, diag, when, c.ring), c.ring)


def stacked(text_for: Callable[[int], str], per_view: int = 1,
            at_infinity: bool = False) -> Callable[[int], tuple[Matrix, list[Matrix]]]:
    """For `AllViews`: M of the pattern `text_for(m)` and its row groups built one view at a time."""

    def build(m: int) -> tuple[Matrix, list[Matrix]]:
        c = config(m, per_view, at_infinity)
        d1, rows = features(c, text_for(m))
        return (multiple_view_matrix(d1, rows, c.motions),
                [multiple_view_matrix(d1, [rows[i]], [c.motions[i]]) for i in range(m - 1)])

    return build


ROW_BY_ROW = ("K is built from X, W and V only, the same for every view; the rows of M are the row groups "
              "D_i^⊥[R_iD_1, T_i], one per view, each annihilating K by the one-view identity checked above for a "
              "generic view (free R_i, T_i, S_i), so every stack of them, in any number of views, does")


# --- theorem-1/case-51-upper ------------------------------------------------------------------------------------


def case_51_steps(size: Size, bound: int = 2) -> list[Step]:
    one_view = config(2, per_view=2)
    steps: list[Step] = [kernel_step(one_view, t, bound) for t in ("l/x", "l/l", "l/l+l", "l/x+l")]
    for m in range(2, size.views("mixed") + 1):
        c = config(m)
        steps += [kernel_step(c, t, bound) for t in patterns(m, "l", ("x", "l", "x+l", "-"), need="x")]
    steps.append(AllViews("every m: the kernel certificate is row group by row group",
                          stacked(lambda m: "/".join(["l"] + ["x+l"] * (m - 1))), 2, size.views("mixed"),
                          ROW_BY_ROW))
    return steps


def _bound_search(text: str, views: Sequence[int], pattern_texts: Callable[[int], list[str]],
                  predicate: Callable[[int, int], bool], size: Size, at_infinity_rate: float = 0.25) -> Search:
    """A rank search over exact random configurations: predicate(rank, m) on every pattern of `pattern_texts(m)`."""

    def build(m: int):
        c = config(m, per_view=2)
        return c.ring, {t: matrix(c, t) for t in pattern_texts(m)}

    def sampler(ring: Ring, rng: random.Random) -> dict[str, Any]:
        pt = generic_point(ring, rng)
        if "W" in pt and rng.random() < at_infinity_rate:
            pt["W"] = 0
        return pt

    return rank_search(text, build, list(views), lambda ranks, m: all(predicate(r, m) for r in ranks.values()),
                       size.trials, size.seed, sampler)


def _mixed_51(m: int) -> list[str]:
    return ["/".join(["l"] + ["x"] * (m - 1)), "/".join(["l"] + (["x+l", "L", "x+L"] * m)[: m - 1])]


def case_51_upper(bound: int = 2) -> Claim:
    return Claim(
        "theorem-1/case-51-upper", f"rank(M) ≤ {bound} in case (51)", QUOTE,
        f"For every m ≥ 2, every point [X, W] of P³ on a line L with direction V (l_1 = X × V ≠ 0), D_1 = l̂_1 and "
        "any stacks D_i^⊥ of rows x̂_i (x_i = R_iX + WT_i) and coimages lᵀ of ANY lines through the point (several "
        f"per view, occluded views allowed): rank M ≤ {bound}.",
        ("field ℝ (‖l_1‖² > 0 certifies the independence of the kernel vectors)", "l_1 ≠ 0 (L misses o_1)",
         "any cameras (R_i need not be invertible)", "the point may be at infinity (W = 0)"),
        proof=lambda size: case_51_steps(size, bound),
        refute=lambda size: [_bound_search(f"random exact points on lines, case (51) patterns: rank M ≤ {bound}",
                                           range(2, size.views("mixed") + 1), _mixed_51,
                                           lambda r, m: r <= bound, size)],
        note="The lines in views i ≥ 2 need only pass through the point: the certificate uses D_i^⊥ x_i = 0 and "
             "nothing else, so the coimages need not be those of L (more general than the theorem's hypothesis). "
             "One Inverse covers W = 0 too: L = [[l_1ᵀ, 0], [(X × l_1)ᵀ, W]] gives L·K = diag(‖l_1‖², "
             "‖l_1‖²(‖X‖² + W²)) (the Lemma 3 inverse [[l_1ᵀ, 0], [0, 0, 0, 1]] needs W ≠ 0).")


# --- theorem-1/case-51-lower ------------------------------------------------------------------------------------


def block_56_steps(size: Size) -> list[Step]:
    """The rows of M of a point view i are the block (56) [x̂_iR_il̂_1, x̂_iT_i], as the paper writes it."""
    steps: list[Step] = []
    for m in range(2, size.views("mixed") + 1):
        c = config(m)
        text = "/".join(["l"] + (["x+l", "l", "x"] * m)[: m - 1])
        M, pat = matrix(c, text), pattern(c, text)
        labels = pat.row_labels()
        for i in range(2, m + 1):
            rows = [k for k, lab in enumerate(labels) if lab.view == i and lab.kind == "point"]
            if not rows:
                continue
            cam, xh = c.motions[i - 2], hat(c.x(i))
            left, right = matmul(xh, matmul(cam.R, hat(c.l1))), matvec(xh, cam.T)
            block = [left[r] + [right[r]] for r in range(3)]
            steps.append(Product(f"m = {m}, pattern {text}: the x̂_{i} rows of M are the block (56) "
                                 f"[x̂_{i}R_{i}l̂_1, x̂_{i}T_{i}]", [M[k] for k in rows], None, block, c.ring))
    return steps


def _scene_search(text: str, kinds: Sequence[str], predicate: Callable[[GeneratedScene, int], bool], size: Size,
                  high: int = 6) -> Search:
    """`predicate(scene, exact rank)` on seeded generated scenes of `kinds` (m from each kind's minimum to `high`)."""

    def instance(rng: random.Random) -> tuple[bool, dict[str, Any]]:
        kind = kinds[rng.randrange(len(kinds))]
        m = rng.randint(min_views(kind), max(min_views(kind), high))
        s = generate(kind, rng.randrange(10**6), m)
        rank = exact_rank(s.matrix())
        return predicate(s, rank), {"kind": kind, "seed": s.seed, "m": m, "rank": rank, "pattern": s.pattern.text()}

    return Search(text, instance, size.trials, size.seed)


CASE_51_KINDS = ("point-on-line", "mixed-59", "mixed-random", "m-lp-rank-one", "m-lp-paper-reading",
                 "eq59-degenerate", "near-m-lp-rank-one")


def case_51_lower(lower: int = 1) -> Claim:
    return Claim(
        "theorem-1/case-51-lower", f"rank(M) ≥ {lower} in case (51)", QUOTE,
        f"For every m ≥ 2 and every pattern with D_1 = l̂_1 and some D_i^⊥ ∋ x̂_i: rank M ≥ {lower} whenever "
        "l_1 ≠ 0, that x_i ≠ 0 and R_i is invertible (the rows of view i are the block (56), which is nonzero).",
        ("l_1 ≠ 0", "x_i ≠ 0 for the point view i", "R_i invertible"),
        proof=lambda size: block_56_steps(size) + [
            Uses("the block (56) [x̂_iR_il̂_1, x̂_iT_i] is nonzero when l_1 ≠ 0, x_i ≠ 0, R_i invertible",
                 "lemma-3/lower-bound")],
        refute=lambda size: [_scene_search(f"exact case-(51) scenes, degenerate ones included: rank M ≥ {lower}",
                                           [k for k in CASE_51_KINDS],
                                           lambda s, r: r >= lower or theorem_case(s.pattern).lower != 1, size)],
        note="The lower bound needs R_i invertible for the point view (Lemma 3): with R_i = x_i aᵀ and T_i ∥ x_i the "
             "block (56) vanishes. It does not depend on the point being on the line: the block is nonzero for any "
             "l_1 ≠ 0 and x_i ≠ 0.")


# --- theorem-1/case-52-upper ------------------------------------------------------------------------------------


def case_52_steps(size: Size, bound: int = 1) -> list[Step]:
    one_view = config(2, per_view=2)
    steps: list[Step] = [kernel_step(one_view, t, bound) for t in ("x/x", "x/l", "x/l+l", "x/x+l", "x/L", "l/L")]
    for m in range(2, size.views("mixed") + 1):
        c = config(m)
        steps += [kernel_step(c, t, bound) for t in patterns(m, "x", ("x", "l", "x+l", "-"))]
    for m in range(2, size.views("lines") + 1):
        c = config(m)
        steps += [kernel_step(c, t, bound) for t in patterns(m, "l", ("L", "-"))]
    steps += [
        AllViews("every m, D_1 = x_1: the kernel [1, W]ᵀ is row group by row group",
                 stacked(lambda m: "/".join(["x"] + ["x+l"] * (m - 1))), 2, size.views("mixed"), ROW_BY_ROW),
        AllViews("every m, D_1 = l̂_1 with coimages of L: the kernel [w_l, w_V, w_X] is row group by row group",
                 stacked(lambda m: "/".join(["l"] + ["L"] * (m - 1))), 2, size.views("lines"), ROW_BY_ROW)]
    return steps


def _mixed_52(m: int) -> list[str]:
    return ["/".join(["x"] + (["x", "l", "x+l"] * m)[: m - 1]), "/".join(["l"] + ["L"] * (m - 1)),
            "/".join(["x"] + (["L", "x+L", "l+l"] * m)[: m - 1])]


def case_52_upper(bound: int = 1) -> Claim:
    return Claim(
        "theorem-1/case-52-upper", f"rank(M) ≤ {bound} in case (52)", QUOTE,
        f"For every m ≥ 2 and every point [X, W] of P³ on the line L: rank M ≤ {bound} (a) when D_1 = x_1 and the "
        "stacks D_i^⊥ hold rows x̂_i and coimages of ANY lines through the point (occluded views allowed), and "
        "(b) when D_1 = l̂_1 and every row is lᵀ_i of a coimage l_i = x_i × R_iV of L itself.",
        ("field ℝ (for (b): ‖l_1‖² > 0)", "l_1 ≠ 0 for (b)", "any cameras", "the point may be at infinity (W = 0)"),
        proof=lambda size: case_52_steps(size, bound),
        refute=lambda size: [_bound_search(f"random exact points on lines, case (52) patterns: rank M ≤ {bound}",
                                           range(2, size.views("mixed") + 1), _mixed_52,
                                           lambda r, m: r <= bound, size)],
        note="With D_1 = l̂_1 and line rows only, the rows must be coimages of L (the theorem's hypothesis): "
             "coimages of two different lines through the point give M_l of rank 2 (remark-2/lines-for-point "
             "shows a witness). With D_1 = x_1 any lines through the point will do. Inverse of [w_l, w_V, w_X]: "
             "L·K is upper triangular with diagonal ‖l_1‖², ‖V‖²‖l_1‖², ‖l_1‖²(‖l_1‖² + ‖V‖²W²) for every W.")


# --- theorem-1/bounds-attained ------------------------------------------------------------------------------


def scene_witness(text: str, scene: GeneratedScene, rank: int, refutes: bool = False) -> Witness:
    """A witness in the exact numbers of a generated scene: M built by the one M over free symbols (the pattern's
    features, cameras and plane), evaluated at the scene's values."""
    pat = scene.pattern
    ring = Ring(symbol_names(pat))
    M = multiple_view_matrix(*symbolic_inputs(pat, ring))
    pt: dict[str, Any] = {f"{feature_name(scene.d1.kind, 1)}_{c + 1}": scene.d1.vector[c] for c in range(3)}
    for i, stack in enumerate(scene.rows, start=2):
        counts: dict[str, int] = {}
        for f in stack:
            counts[f.kind] = counts.get(f.kind, 0) + 1
            pt.update({f"{feature_name(f.kind, i, counts[f.kind])}_{c + 1}": f.vector[c] for c in range(3)})
    pt.update(camera_values(scene.cameras))
    if scene.plane is not None:
        pt.update({"pi1_1": scene.plane[0], "pi1_2": scene.plane[1], "pi1_3": scene.plane[2], "pi2": scene.plane[3]})
    pt = {k: v for k, v in pt.items() if k in ring.names}
    return Witness(f"{text} ({scene.kind}, seed {scene.seed}, m = {scene.m}, pattern {pat.text()})", ring, pt,
                   ranks=[("M", M, rank)], refutes=refutes)


def generic_witness(text: str, m: int, pattern_text: str, rank: int, seed: int, at_infinity: bool = False,
                    refutes: bool = False) -> Witness:
    """A witness at a seeded rational point of the symbolic configuration (a nonzero minor there is a nonzero
    polynomial, so the rank holds on a dense open set)."""
    per_view = max(1, max(v.split("+").count("l") for v in pattern_text.split("/")[1:]))
    c = config(m, per_view, at_infinity=at_infinity)
    pt = generic_point(c.ring, random.Random(f"theorem-1:{seed}:{m}:{pattern_text}:{at_infinity}"))
    return Witness(f"m = {m}, pattern {pattern_text}: {text}", c.ring, pt,
                   ranks=[(pattern_text, matrix(c, pattern_text), rank)], refutes=refutes)


def attained_steps(size: Size) -> list[Step]:
    steps: list[Step] = []
    s = size.seed
    for m in range(2, size.views("mixed") + 1):
        rest = m - 1
        steps += [
            generic_witness("case (51), generic point on a line: rank 2", m, "/".join(["l"] + ["x"] * rest), 2, s),
            generic_witness("case (51), mixed rows: rank 2", m, "/".join(["l"] + (["x+l", "L"] * m)[:rest]), 2, s),
            scene_witness("case (51), Section 5.2 (b): rank 1", generate("m-lp-rank-one", s, m), 1),
            generic_witness("case (52), points: rank 1", m, "/".join(["x"] * m), 1, s),
            generic_witness("case (52), lines: rank 1", m, "/".join(["l"] + ["L"] * rest), 1, s),
            generic_witness("case (52), lines through the point: rank 1", m, "/".join(["x"] + ["l"] * rest), 1, s),
            scene_witness("case (52), point on the baseline: rank 0", generate("point-on-baseline", s, m), 0),
            scene_witness("case (52), line coplanar with the centres: rank 0",
                          generate("line-coplanar-centres", s, m), 0),
        ]
    return steps


def bounds_attained() -> Claim:
    return Claim(
        "theorem-1/bounds-attained", "every bound of (51) and (52) is attained", QUOTE,
        "For m = 2 … the symbolic bound, in exact rational numbers: case (51) has configurations of rank 2 (generic "
        "point on a line) and rank 1 (Section 5.2 (b)); case (52) has rank 1 (generic points, lines, lines "
        "through a point) and rank 0 (a point on the baseline, a line coplanar with the centres).",
        ("exact rational scenes", "cameras with rotations (Cayley) and generic translations"),
        proof=attained_steps,
        note="'belongs to and only to one of the following two cases' is about the pattern, not the rank: the case "
             "is decided by D_1 and the stacks alone (mvrank.theorem.theorem_case), and rank 1 occurs in both. "
             "With the certificates of the bounds, the ranks attained are exactly {1, 2} in case (51) and {0, 1} in "
             "case (52). The generic-rank witnesses hold on a dense open set (a nonzero minor is a nonzero "
             "polynomial).")


# --- theorem-1/sweep -------------------------------------------------------------------------------------------


def sweep() -> Claim:
    return Claim(
        "theorem-1/sweep", "no counterexample on exact scenes of every generator kind", QUOTE,
        "On size.scenes exact scenes cycling over every generator kind (generic, degenerate, mismatch, near), the "
        "exact rank lies in Theorem 1's bounds for corresponding features and exceeds the upper bound for "
        "mismatched ones, and equals the rank each construction guarantees.",
        ("exact rational scenes of mvrank.numeric.scenes",),
        evidence=lambda size: [Sweep("every generator kind", all_kinds(), size.scenes, size.seed)])


# --- theorem-1/no-quadrilinear ---------------------------------------------------------------------------------


def no_quadrilinear() -> Claim:
    return Claim(
        "theorem-1/no-quadrilinear", "no multilinear relation among four views",
        "The completeness of Theorem 1 also implies that there would be no multilinear relationship among "
        "quadruple-wise views, even in the mixed feature scenario. Therefore, quadrilinear constraints and "
        "quadrilinear tensors are clearly redundant for multiple-view analysis.",
        "Reading: for every pattern, the ideal of the polynomials that m ≥ 4 corresponding images satisfy is "
        "generated by polynomials involving at most three views (no quadrilinear generator is needed).",
        ("corresponding features", "ideal-theoretic reading", "fixed generic cameras (checked at seeded exact "
         "cameras, m = 4)", "patterns checked: all points; l_1 with points in views 2 … 4 (M_lp)"),
        evidence=lambda size: ideal_steps.asked(
            size, "points-quadrilinear", "2+3-focals vs J", ("equal",),
            "points: the 2- and 3-focals generate J, the 4-focals add nothing (Singular)", low=4)
        + ([] if size.quick else ideal_steps.asked(
            size, "quadrilinear", "three-view parts of J_lp vs J_lp", ("equal",),
            "M_lp: J_lp is generated by its elements involving at most three views (Singular)", low=4)
           + ideal_steps.asked(
            size, "quadrilinear", "≤ 2-view minors of M_lp vs all 3×3 minors", ("equal-after-saturation",),
            "M_lp: the four-view minors lie in the ideal of the others only after saturation (Singular)", low=4)),
        note="The paper contradicts itself: Section 3.3.1 exhibits four-view constraints of M_lp (3×3 minors with "
             "one row from each of views 2, 3, 4) that it calls 'exactly equivalent to the conventional "
             "quadrilinear constraints' (lemma-3/four-view), and the same paragraph of Section 4 says 'nontrivial "
             "constraints may still exist up to four views'; footnote 8 adds that quadrilinear constraints 'are "
             "actually useful (only) in the case in which a family of lines intersects at a point'. 'Completeness' "
             "is never defined (which ideal, saturated by what). Read as generation of the vanishing ideal, it holds "
             "at the "
             "cameras checked: for points the 2- and 3-focals generate J (the quadrifocals are redundant, as "
             "Heyden–Åström 1997 and Agarwal–Pryhuber–Thomas 2019 state), and for M_lp the vanishing ideal is "
             "generated by its three-view parts. The four-view minors of M_lp themselves are not in the ideal of "
             "the other minors, only in its saturation, and for coplanar or collinear centres not even there "
             "(mvrank ideals quadrilinear --views 4 --cameras generic coplanar).")


STATEMENT = Statement("theorem-1", "Multiple-view rank conditions", QUOTE,
                      (case_51_upper(), case_51_lower(), case_52_upper(), bounds_attained(), sweep(),
                       no_quadrilinear()),
                      where="Section 4, eqs. (50)–(52)")
