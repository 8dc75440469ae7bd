"""Remark 1 (features at infinity; projective invariance).

    the rank conditions of Theorem 1 hold unchanged for points and lines at infinity, and in every projective
    frame in which Π_1 = [I, 0].

Main results, each a claim of `STATEMENT`:
- ``remark-1/same-bounds``: at W = 0 (the point and the line in the plane at infinity) the kernel certificates
  of Theorem 1 specialise: M_p, M_pl·[1, 0]ᵀ = 0, M_lp·[w_l, w_X] = 0, M_l·[w_l, w_V, w_X] = 0 with inverses
  that do not need W, and the generic ranks are attained at infinity;
- ``remark-1/projective``: under a projective change of world frame H = [[I, 0], [aᵀ, b]] (the ones keeping
  Π_1 = [I, 0]), M built from the same images with the new cameras Π_iH = [R_i + T_iaᵀ, bT_i] is
  M·[[I, 0], [aᵀD_1, b]], and the right factor is invertible for b ≠ 0: every rank is unchanged;
- ``remark-1/incidence-preserving``: open (no precise class of transformations is given).
"""

from __future__ import annotations

import random
from collections.abc import Callable, Sequence
from typing import Any

from mvrank.geometry import Camera, hat
from mvrank.linalg import Matrix, matmul
from mvrank.matrix import Feature, Pattern, multiple_view_matrix
from mvrank.proofs import theorem_1 as t1
from mvrank.proofs.claims import Claim, Size, Statement
from mvrank.proofs.kernel import AllViews, Inverse, Product, Ring, Step, Sweep
from mvrank.proofs.searches import rank_search
from mvrank.symbolic.symbols import symbol_names, symbolic_inputs

QUOTE = ("In Theorem 1, if the point p and the line L are in the plane at infinity P³ \\ ℝ³, the rank condition on "
         "the multiple-view matrix M is just the same. Hence the rank condition extends to multiple-view geometry "
         "of the entire projective space P³, and it does not discriminate between Euclidean, affine or projective "
         "space. In fact, the rank conditions are invariant under a much larger group of transformations: It "
         "allows any transformation that preserves all the incidence relations among a given set of features, "
         "these transformations do not even have to be linear.")

# The four named matrices at infinity: pattern (tokens of theorem_1), symbolic family for the view bound, and
# the kernel bound.
NAMED = (("M_p", "x", "x", "points", 1), ("M_l", "l", "L", "lines", 1), ("M_lp", "l", "x", "mixed", 2),
         ("M_pl", "x", "l", "mixed", 1))


# --- remark-1/same-bounds ----------------------------------------------------------------------------------


def infinity_steps(size: Size, drop: int = 0) -> list[Step]:
    steps: list[Step] = []
    for name, d1, token, family, bound in NAMED:
        for m in range(2, size.views(family) + 1):
            c = t1.config(m, at_infinity=True)
            text = "/".join([d1] + [token] * (m - 1))
            k = t1.kernel_step(c, text, bound - drop)
            k.text = f"W = 0, {name}: " + k.text
            steps.append(k)
            steps.append(t1.generic_witness(f"W = 0, {name} attains the generic rank {bound - drop}", m, text,
                                            bound - drop, size.seed, at_infinity=True))
        steps.append(AllViews(f"every m, {name} at W = 0: the kernel certificate is row group by row group",
                              t1.stacked(lambda m, d1=d1, token=token: "/".join([d1] + [token] * (m - 1)),
                                         at_infinity=True), 2, size.views(family), t1.ROW_BY_ROW))
    return steps


def same_bounds(drop: int = 0) -> Claim:
    def search(size: Size) -> list[Step]:
        def build(m: int):
            c = t1.config(m, at_infinity=True)
            return c.ring, {name: t1.matrix(c, "/".join([d1] + [tok] * (m - 1))) for name, d1, tok, _, _ in NAMED}

        bounds = {name: b - drop for name, _, _, _, b in NAMED}
        return [rank_search(f"random exact points and lines at infinity: the bounds of Theorem 1 (− {drop})", build,
                            list(range(2, size.views("mixed") + 1)),
                            lambda r, m: all(r[n] <= bounds[n] for n in r), size.trials, size.seed,
                            t1.generic_point)]

    return Claim(
        "remark-1/same-bounds", "features at infinity obey the same bounds", QUOTE,
        "For every m ≥ 2, the point [X, 0] and the line {[X + μV, 0]} of the plane at infinity (l_1 = X × V ≠ 0), "
        "images x_i = R_iX, coimages l_i = R_iX × R_iV, lines through the point x_i × S_i: rank M_p ≤ 1, "
        "rank M_pl ≤ 1, rank M_l ≤ 1, rank M_lp ≤ 2, each bound attained (generic rank at infinity).",
        ("field ℝ", "W = 0: the point (and the line) at infinity", "l_1 ≠ 0", "any cameras"),
        proof=lambda size: infinity_steps(size, drop),
        refute=search,
        evidence=lambda size: [Sweep("points and lines at infinity", ["points-at-infinity", "lines-at-infinity"],
                                     size.scenes, size.seed)],
        note="The kernel vectors at W = 0 are [1, 0]ᵀ, w_l = (l_1, 0), w_X = (X × l_1, 0), w_V = (V × l_1, 0); the "
             "inverse of Lemma 3, [[l_1ᵀ, 0], [0, 0, 0, 1]], divides by W and fails here, so the inverses used are "
             "L = [[l_1ᵀ, 0], [(X × l_1)ᵀ, 0]] (diagonal ‖l_1‖², ‖l_1‖²‖X‖²) and its three-vector analogue. These "
             "are the specialisations W = 0 of the homogeneous certificates of theorem-1/case-51-upper and "
             "case-52-upper, written out; the lower bound of case (51) (lemma-3/lower-bound) does not involve W.")


# --- remark-1/projective ---------------------------------------------------------------------------------------

FAMILIES = (("M_p", "x", ("point",), "points"), ("M_l", "l", ("line",), "lines"), ("M_lp", "l", ("point",), "mixed"),
            ("M_pl", "x", ("line",), "mixed"), ("universal, D_1 = x_1", "x", ("point", "line"), "mixed"),
            ("universal, D_1 = l̂_1", "l", ("point", "line"), "mixed"))


def free_pattern(d1: str, stack: Sequence[str], m: int) -> Pattern:
    return Pattern("point" if d1 == "x" else "line", tuple(tuple(stack) for _ in range(m - 1)))


def frame_ring(pat: Pattern) -> tuple[Ring, Feature, list[list[Feature]], list[Camera], list[Any], Any]:
    """Free features and cameras of `pat` (names of mvrank.symbolic.symbols), and a = A_1..A_3, b = B."""
    ring = Ring(symbol_names(pat) + ["A_1", "A_2", "A_3", "B"])
    d1, rows, motions, _ = symbolic_inputs(pat, ring)
    return ring, d1, rows, motions, ring.vec("A"), ring("B")


def changed(motions: Sequence[Camera], a: Sequence[Any], b: Any) -> list[Camera]:
    """Π_iH = [R_i + T_iaᵀ, bT_i] for H = [[I, 0], [aᵀ, b]]."""
    return [Camera([[cam.R[r][c] + cam.T[r] * a[c] for c in range(3)] for r in range(3)], [b * t for t in cam.T])
            for cam in motions]


def frame_factor(d1: Feature, a: Sequence[Any], b: Any, ring: Ring, sign: int = 1) -> tuple[Matrix, Matrix]:
    """F = [[I, 0], [aᵀD_1, b]] (D_1 = x_1: aᵀx_1; D_1 = l̂_1: aᵀl̂_1) and its left inverse [[I, 0], [−aᵀD_1, 1]]."""
    one, zero = ring.const(1), ring.zero()
    D1 = [[v] for v in d1.vector] if d1.kind == "point" else hat(d1.vector)
    aD = [sign * e for e in matmul([list(a)], D1)[0]]
    k = len(aD)
    eye = [[one if i == j else zero for j in range(k)] + [zero] for i in range(k)]
    return eye + [aD + [b]], eye + [[-e for e in aD] + [one]]


def projective_steps(size: Size, singular: bool = False, sign: int = 1) -> list[Step]:
    steps: list[Step] = []
    for name, d1t, stack, family in FAMILIES:
        for m in range(2, size.views(family) + 1):
            pat = free_pattern(d1t, stack, m)
            ring, d1, rows, motions, a, b = frame_ring(pat)
            if singular:
                b = ring.zero()
            M = multiple_view_matrix(d1, rows, motions)
            new = multiple_view_matrix(d1, rows, changed(motions, a, b))
            F, L = frame_factor(d1, a, b, ring, sign)
            k = len(F) - 1
            steps += [
                Product(f"{name}, m = {m} ({pat.text()}): M(Π_iH) = M·[[I, 0], [aᵀD_1, b]]", M, F, new, ring),
                Inverse(f"{name}, m = {m}: [[I, 0], [−aᵀD_1, 1]]·F = diag(I, b): F is invertible where b ≠ 0, so "
                        "rank M(Π_iH) = rank M", F, L, [ring.const(1)] * k + [b], "b ≠ 0 (H invertible)", ring)]
        steps.append(AllViews(f"every m, {name}: M(Π_iH) is the stack of its row groups", framed(d1t, stack), 2,
                              size.views(family),
                              "F = [[I, 0], [aᵀD_1, b]] depends on D_1, a and b only, not on the view: each row group "
                              "D_i^⊥[(R_i + T_iaᵀ)D_1, bT_i] = D_i^⊥[R_iD_1, T_i]·F, so the identity checked above "
                              "for generic views holds for every stack, in any number of views"))
    return steps


def framed(d1t: str, stack: Sequence[str]) -> Callable[[int], tuple[Matrix, list[Matrix]]]:
    """For `AllViews`: M with the cameras Π_iH and its row groups built one view at a time."""

    def build(m: int) -> tuple[Matrix, list[Matrix]]:
        _, d1, rows, motions, a, b = frame_ring(free_pattern(d1t, stack, m))
        new = changed(motions, a, b)
        return (multiple_view_matrix(d1, rows, new),
                [multiple_view_matrix(d1, [rows[i]], [new[i]]) for i in range(m - 1)])

    return build


def _frame_point(ring: Ring, rng: random.Random) -> dict[str, Any]:
    """A random exact point with b ≠ 0 (the hypothesis: H invertible) and no zero vector."""
    return t1.generic_point(ring, rng)


def projective(singular: bool = False, sign: int = 1) -> Claim:
    def search(size: Size) -> list[Step]:
        def build(m: int):
            ring, d1, rows, motions, a, b = frame_ring(free_pattern("l", ("point", "line"), m))
            if singular:
                b = ring.zero()
            return ring, {"M": multiple_view_matrix(d1, rows, motions),
                          "M(ΠH)": multiple_view_matrix(d1, rows, changed(motions, a, b))}

        where = " with b = 0" if singular else ""
        return [rank_search(f"random exact features (corresponding or not) and frames{where}: rank M(Π_iH) = rank M",
                            build, list(range(2, size.views("mixed") + 1)),
                            lambda r, m: r["M"] == r["M(ΠH)"], size.trials, size.seed, _frame_point)]

    return Claim(
        "remark-1/projective", "ranks are the same in every projective frame with Π_1 = [I, 0]", QUOTE,
        "For every m ≥ 2, every pattern (D_1 = x_1 or l̂_1, any stacks), any images and coimages (corresponding or "
        "not) and any cameras: with H = [[I, 0], [aᵀ, b]], b ≠ 0 (the projective changes of world frame that keep "
        "Π_1 = [I, 0]; a = 0 gives the affine ones), M built from the same features with the cameras Π_iH has "
        "the rank of M.",
        ("any field", "b ≠ 0 (H invertible)", "the same images: Π_iH·H⁻¹X = Π_iX", "R_i need not be orthogonal"),
        proof=lambda size: projective_steps(size, singular, sign),
        refute=search,
        note="Euclidean, affine and projective frames differ here only by H: every world frame can be brought to "
             "Π_1 = [I, 0] (footnote 5), and the frames that keep it are exactly H = [[sI, 0], [aᵀ, b]] (s ≠ 0 "
             "only rescales M). In them R_i + T_iaᵀ is no longer a rotation, which the certificates of Theorem 1 "
             "never needed.")


# --- remark-1/incidence-preserving -----------------------------------------------------------------------------


def incidence_preserving() -> Claim:
    return Claim(
        "remark-1/incidence-preserving", "invariance under any incidence-preserving transformation",
        "It allows any transformation that preserves all the incidence relations among a given set of features, "
        "these transformations do not even have to be linear. For instance, one can fold a piece of paper along "
        "its diagonal, which is not a rigid body transformation. Nevertheless, rank conditions associated to "
        "images of its vertices and edges remain the same.",
        "Not made precise by the paper: which transformations (of the scene? of the cameras too?) and which rank "
        "conditions (of one point and one line, or of all the features together) are meant is not said.",
        ("none stated",),
        open_reason="no precise class of transformations is given; the projective case is remark-1/projective",
        note="Read as 'the images of a new scene with the same incidences satisfy the same rank conditions', it is "
             "Theorem 1 applied to the new scene and says nothing about the transformation. The paper's own example "
             "does not preserve all the incidence relations it lists in Section 3.3 (inclusion, intersection, "
             "restriction): folding a square along its diagonal keeps each vertex on its edges but makes the four "
             "vertices non-coplanar, so the planar conditions (Corollary 5, eq. 49) of its vertices change.")


STATEMENT = Statement("remark-1", "Features at infinity", QUOTE,
                      (same_bounds(), projective(), incidence_preserving()), where="Section 4, Remark 1")
