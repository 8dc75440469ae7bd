"""The reference-check corpus: versioned JSON test vectors with known answers, one file per family (Wycheproof).

A file is one ``mvrank-vectors/1`` document: `family`, `version`, `seed`, `numberOfTests`, a `notes` table that
explains every flag once, the `tolerance` model, and `testGroups` (one per protocol task,
`mvrank.reference.protocol`) of `tests`. A test has a `tcId` (unique in its file), a `comment`, `flags`, a `result`
and

- `input`: the exact inputs as rational strings (``"p/q"``) and `float`: their float64 renderings (correctly
  rounded), which are what a float implementation is given;
- `expected`: the answer, exact, derived from the one M of eq. (50) by the project's own engines: the exact rank
  of the M of every feature (`rank`, with the instance and Theorem 1's bound), the kernel of M_p for a
  triangulation (Comment 1), E = T̂R as the bilinear form of the 2×2 minors of M_p (18), H = R − Tπ¹/π² from M_p
  with the plane row (44)–(46), the trifocal incidences as the minors of M_pl (41) and M_l (26). Every vector is
  checked against M as it is built: a generator that produced a configuration other than the one its flags
  name raises (`CorpusError`) instead of writing a wrong answer.

`result` is Wycheproof's: ``valid`` — a correct implementation returns the expected answer (within the
tolerance); ``invalid`` — it must decline (return nothing, raise) or, for a yes/no task, say no; ``acceptable`` —
the answer is not unique or not defined, so declining passes and an answer passes when it meets the vector's
checks (reprojection, an invertible H, the essential-matrix constraints).

Same seed → byte-identical files (`write_corpus`); every number is a python-flint rational, every random draw
comes from a `random.Random` seeded by the text of the family, the seed and the case.
"""

from __future__ import annotations

import json
import random
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import flint

from mvrank import __version__
from mvrank.geometry import Camera
from mvrank.linalg import Matrix, Vector, cross, inverse, matmul, matvec, transpose
from mvrank.matrix import m_l, m_p, m_pl
from mvrank.numeric.rank import exact_rank
from mvrank.reference import geometry as g
from mvrank.reference.exact import floats, kernel, sine_sq, texts
from mvrank.reference.flags import NOTES
from mvrank.reference.protocol import FAMILIES
from mvrank.theorem import theorem_case

Q = flint.fmpq
FORMAT = "mvrank-vectors/1"
VERSION = "1.0"  # the corpus's own version: bumped when a vector's content or a judgement changes
TOLERANCE = 1e-9
TOLERANCE_MODEL = (
    "Every residual is a sine (dimensionless, scale-free): of the angle between a returned and an expected "
    "homogeneous quantity (matrices and vectors flattened), or |aᵀMb|/(‖a‖‖M‖‖b‖) for an incidence, or the "
    "relative error ‖R − R̂‖_F and ‖t − t̂‖/‖t‖ of a metric pose. It is computed exactly from the exact inputs and "
    "the returned floats read as the rationals they are. A correct float64 implementation, backward stable on "
    "these well-scaled inputs (coordinates of order 1, depths 4–8, rotations under 81°, design matrices of "
    "condition below 1e4), meets tolerance = 1e-9 with room (about 1e-13 times the condition); float32 "
    "arithmetic anywhere (unit roundoff 6e-8) does not."
)


_EYE = [[Q(int(i == j)) for j in range(3)] for i in range(3)]


class CorpusError(RuntimeError):
    """A generated vector does not have the property its flags claim (a bug in the generator)."""


@dataclass
class Builder:
    """Collects the tests of one family, group by group, and numbers them."""

    family: str
    seed: int
    groups: dict[str, list[dict[str, Any]]] = field(default_factory=dict)

    def rng(self, case: str) -> random.Random:
        return random.Random(f"{FORMAT}:{self.family}:{self.seed}:{case}")

    def add(self, task: str, comment: str, flags: list[str], result: str, inputs: dict[str, Any],
            expected: dict[str, Any]) -> None:
        for flag in flags:
            if flag not in NOTES:
                raise CorpusError(f"flag {flag!r} has no note")
        self.groups.setdefault(task, []).append({
            "comment": comment, "flags": flags, "result": result,
            "input": {k: texts(v) if _numeric(v) else v for k, v in inputs.items()},
            "float": {k: floats(v) for k, v in inputs.items() if _numeric(v)},
            "expected": expected, "tolerance": TOLERANCE})

    def document(self) -> dict[str, Any]:
        tc, groups, used = 0, [], set()
        for task, tests in self.groups.items():
            numbered = []
            for t in tests:
                tc += 1
                numbered.append({"tcId": tc, **t})
                used.update(t["flags"])
            groups.append({"task": task, "tests": numbered})
        return {"format": FORMAT, "family": self.family, "version": VERSION, "generator": f"mvrank {__version__}",
                "seed": self.seed, "numberOfTests": tc, "schema": "vectors.schema.json",
                "tolerance": {"value": TOLERANCE, "model": TOLERANCE_MODEL},
                "notes": {f: NOTES[f] for f in sorted(used)}, "testGroups": groups}


def _numeric(v: Any) -> bool:
    while isinstance(v, list) and v:
        v = v[0]
    return isinstance(v, flint.fmpq | flint.fmpz | int) and not isinstance(v, bool)


def _rank(M: Matrix, instance: str, bound: int) -> dict[str, Any]:
    return {"instance": instance, "rank": exact_rank(M), "bound": bound}


def _check(cond: bool, what: str) -> None:
    if not cond:
        raise CorpusError(what)


def _point_ranks(x1s: list[Vector], x2s: list[Vector], R: Matrix, t: Vector) -> list[int]:
    """rank M_p (16) of each correspondence, views 1 and 2 (0 on the baseline, 1 otherwise; Lemma 1, Cor. 2)."""
    return [exact_rank(m_p([g.homogeneous(a), g.homogeneous(b)], [Camera(R, t)])) for a, b in zip(x1s, x2s,
                                                                                                    strict=True)]


def _pair_images(rng: random.Random, R: Matrix, t: Vector, n: int, **kw: Any) -> tuple[list, list, list]:
    Xs = [g.point_in_front(rng, [(R, t)], **kw) for _ in range(n)]
    return Xs, [g.image(X) for X in Xs], [g.image(g.apply(R, t, X)) for X in Xs]


def _design_kernel(x1s: list[Vector], x2s: list[Vector]) -> list[list[flint.fmpq]]:
    """The kernel of the N×9 design matrix of x₂ᵀEx₁ = 0 (the epipolar minors of M_p, row-major E)."""
    rows = [[b[i] * a[j] for i in range(3) for j in range(3)]
            for a, b in ((g.homogeneous(a), g.homogeneous(b)) for a, b in zip(x1s, x2s, strict=True))]
    return kernel(rows)


# --- two views ----------------------------------------------------------------------------------------------

def _pose(rng: random.Random, kind: str = "generic") -> tuple[Matrix, Vector]:
    R = g.rotation(rng)
    if kind == "pure-rotation":
        return R, [Q(0)] * 3
    if kind == "forward":
        return R, [g.small(rng, 1, 4) / 4, g.small(rng, 1, 4) / 4, g.between(rng, 1, 2)]
    return R, g.translation(rng)


def _on_baseline(rng: random.Random, R: Matrix, t: Vector) -> Vector | None:
    """A point X = μ·o₂ on the baseline o₁o₂ (o₂ = −Rᵀt) in front of both cameras, if one exists."""
    o2 = [-a for a in matvec(transpose(R), t)]
    for _ in range(40):
        mu = g.between(rng, -3, 3, 6)
        X = [mu * a for a in o2]
        if mu not in (0, 1) and X[2] > 0 and g.apply(R, t, X)[2] > 0:
            return X
    return None


def two_view(b: Builder) -> None:
    """Essential and fundamental matrices, E from a pose, the four-fold decomposition, the cheirality choice."""
    for n, rep in ((k, r) for k in (5, 6, 8, 12, 20) for r in range(4 if k == 5 else 2)):
        rng = b.rng(f"essential:{n}:{rep}")
        R, t = _pose(rng)
        _, x1, x2 = _pair_images(rng, R, t, n)
        _essential_vector(b, f"{n} correspondences, generic" + (" (minimal: the five-point problem)" if n == 5 else
                                                                 " (below the 8 of the linear algorithm)" if n < 8
                                                                 else ""),
                          ["generic", "minimal-sample"] if n == 5 else ["generic", "nonlinear-sample"] if n < 8
                          else ["generic"], "valid", R, t, x1, x2)
    rng = b.rng("essential:4")
    R, t = _pose(rng)
    _, x1, x2 = _pair_images(rng, R, t, 4)
    _essential_vector(b, "4 correspondences: fewer than the 5 that fix E to finitely many", ["too-few-points"],
                      "invalid", R, t, x1, x2)
    rng = b.rng("essential:baseline")
    while True:
        R, t = _pose(rng, "forward")
        X0 = _on_baseline(rng, R, t)
        if X0 is not None:
            break
    _, x1, x2 = _pair_images(rng, R, t, 11)
    x1, x2 = [g.image(X0), *x1], [g.image(g.apply(R, t, X0)), *x2]
    _essential_vector(b, "12 correspondences, the first on the baseline o1o2 (its images are the epipoles)",
                      ["point-on-baseline"], "valid", R, t, x1, x2)
    rng = b.rng("essential:far")
    R, t = _pose(rng)
    _, x1, x2 = _pair_images(rng, R, t, 12, near=100, far=300, spread=60)
    _essential_vector(b, "12 correspondences at depths 100–300 (baseline ≤ 1.7: beyond 58 baselines)",
                      ["far-points"], "valid", R, t, x1, x2)
    rng = b.rng("essential:rotation")
    R, t = _pose(rng, "pure-rotation")
    _, x1, x2 = _pair_images(rng, R, t, 12)
    _essential_vector(b, "12 correspondences, pure rotation (T = 0: E = 0, every t̂R fits)", ["pure-rotation"],
                      "acceptable", R, t, x1, x2)
    rng = b.rng("essential:planar")
    R, t = _pose(rng)
    x1, x2, _ = _plane_pairs(rng, R, t, 12)
    _essential_vector(b, "12 correspondences of coplanar points (the 8-point system has a 3-D kernel)",
                      ["coplanar-points"], "acceptable", R, t, x1, x2)

    for n, flags, result, kind in ((6, ["too-few-points"], "invalid", "generic"),
                                   (7, ["generic", "minimal-sample"], "valid", "generic"),
                                   (7, ["generic", "minimal-sample"], "valid", "generic-2"),
                                   (7, ["generic", "minimal-sample"], "valid", "generic-3"),
                                   (8, ["generic"], "valid", "generic"), (8, ["generic"], "valid", "generic-2"),
                                   (12, ["generic"], "valid", "generic"),
                                   (20, ["generic"], "valid", "generic"), (20, ["generic"], "valid", "generic-2"),
                                   (12, ["coplanar-points"], "acceptable", "planar"),
                                   (12, ["pure-rotation"], "acceptable", "pure-rotation")):
        rng = b.rng(f"fundamental:{n}:{kind}")
        R, t = _pose(rng, "pure-rotation" if kind == "pure-rotation" else "generic")
        kind = "generic" if kind.startswith("generic") else kind
        if kind == "planar":
            x1, x2, _ = _plane_pairs(rng, R, t, n)
        else:
            _, x1, x2 = _pair_images(rng, R, t, n)
        K1, K2 = _intrinsics(rng), _intrinsics(rng)
        u1 = [_pixels(K1, x) for x in x1]
        u2 = [_pixels(K2, x) for x in x2]
        E = g.essential(R, t)
        F = matmul(matmul(transpose(inverse(K2)), E), inverse(K1))
        ranks = _point_ranks(x1, x2, R, t)
        expected: dict[str, Any] = {"F": texts(F) if any(t) and result == "valid" else None,
                                    "K1": texts(K1), "K2": texts(K2),
                                    "rank": {"instance": "M_p (16)", "ranks": ranks, "bound": 1}}
        if result == "valid":
            _check(len(_design_kernel(u1, u2)) == (2 if n == 7 else 1), "fundamental: the design kernel is wrong")
        if result == "invalid":
            _check(len(_design_kernel(u1, u2)) == 3, "fundamental: 6 points do not leave a 3-D kernel")
        b.add("fundamental", f"{n} pixel correspondences ({kind}); u = K x"
              + ("; fewer than the 7 that fix F to finitely many" if n < 7 else ""), flags, result,
              {"u1": u1, "u2": u2}, expected)

    for case, kind in (("generic-1", "generic"), ("generic-2", "generic"), ("forward", "forward")):
        rng = b.rng(f"from-pose:{case}")
        R, t = _pose(rng, kind)
        E = g.essential(R, t)
        b.add("essential_from_pose", f"E = t̂R for a {kind} pose", [kind if kind != "generic" else "generic"],
              "valid", {"R": R, "t": t}, {"E": texts(E)})

    for case, kind in (("generic-1", "generic"), ("generic-2", "generic"), ("forward", "forward")):
        rng = b.rng(f"from-cameras:{case}")
        R, t = _pose(rng, kind)
        W = (g.rotation(rng), g.translation(rng, 3))
        K1, K2 = _intrinsics(rng), _intrinsics(rng)
        (P1, P2) = (matmul(K, P) for K, P in zip((K1, K2), _world_cameras([(R, t)], W), strict=True))
        F = matmul(matmul(transpose(inverse(K2)), g.essential(R, t)), inverse(K1))
        Xw = [g.point_in_front(rng, [(R, t)]) for _ in range(4)]
        for X in Xw:  # the images of a few points satisfy u₂ᵀFu₁ = 0 (eq. 18 through K)
            Xh = _world_point(W, X)
            u1, u2 = matvec(P1, Xh), matvec(P2, Xh)
            _check(sum((u2[i] * F[i][j] * u1[j] for i in range(3) for j in range(3)), Q(0)) == 0,
                   "fundamental_from_cameras: u₂ᵀFu₁ ≠ 0")
        b.add("fundamental_from_cameras", f"F of two pixel cameras K_i[R_i | t_i] in a random world frame, {kind} "
              "motion", [kind], "valid", {"P1": P1, "P2": P2}, {"F": texts(F), "K1": texts(K1), "K2": texts(K2)})

    for case, kind in (("generic-1", "generic"), ("generic-2", "generic"), ("forward", "forward")):
        rng = b.rng(f"decompose:{case}")
        R, t = _pose(rng, kind)
        E = g.essential(R, t)
        Rt = g.twisted(R, t)
        four = [(R, t), (R, [-a for a in t]), (Rt, t), (Rt, [-a for a in t])]
        for Ri, ti in four:
            _check(_parallel(g.essential(Ri, ti), E), "decompose: a member does not give E")
        b.add("decompose_essential", f"the four (R, t) of E = t̂R, {kind} pose", ["four-fold"], "valid",
              {"E": E}, {"poses": [{"R": texts(Ri), "t": texts(ti)} for Ri, ti in four]})

    cases = (("generic-1", "generic", {}, ["cheirality"]), ("generic-2", "generic", {}, ["cheirality"]),
             ("forward", "forward", {}, ["cheirality", "forward"]),
             *((f"far-{k}", "generic", {"near": 100, "far": 300, "spread": 60}, ["cheirality", "far-points"])
               for k in range(1, 5)))
    for case, kind, kw, flags in cases:
        rng = b.rng(f"relative-pose:{case}")
        R, t = _pose(rng, kind)
        _, x1, x2 = _pair_images(rng, R, t, 12, **kw)
        E = g.essential(R, t)
        b.add("relative_pose", f"the pose of E = t̂R that puts 12 points in front, {case}", flags, "valid",
              {"E": E, "x1": x1, "x2": x2},
              {"R": texts(R), "t": texts(t), "rank": {"instance": "M_p (16)", "ranks": _point_ranks(x1, x2, R, t),
                                                      "bound": 1}})


def _parallel(A: Any, B: Any) -> bool:
    return sine_sq(A, B) == 0


def _essential_vector(b: Builder, comment: str, flags: list[str], result: str, R: Matrix, t: Vector,
                      x1: list, x2: list) -> None:
    E = g.essential(R, t)  # t̂R, checked below against the kernel of the epipolar minors of M_p (18)
    ranks = _point_ranks(x1, x2, R, t)
    if "point-on-baseline" in flags:
        _check(ranks[0] == 0 and all(r == 1 for r in ranks[1:]), "essential: baseline point has rank M_p ≠ 0")
    elif any(t):
        _check(all(r == 1 for r in ranks), "essential: a correspondence has rank M_p ≠ 1")
    if result != "acceptable":
        ker = _design_kernel(x1, x2)
        _check(len(ker) == max(1, 9 - len(x1)), "essential: the design kernel has the wrong dimension")
        if len(ker) == 1:
            _check(_parallel(ker[0], [e for row in E for e in row]), "essential: the kernel is not the span of t̂R")
    b.add("essential", comment, flags, result, {"x1": x1, "x2": x2},
          {"E": texts(E) if any(t) and result == "valid" else None,
           "rank": {"instance": "M_p (16)", "ranks": ranks, "bound": 1}})


def _intrinsics(rng: random.Random) -> Matrix:
    f = g.between(rng, 400, 800, 3)
    return [[f, Q(0), g.between(rng, 250, 350, 2)], [Q(0), f, g.between(rng, 200, 280, 2)], [Q(0), Q(0), Q(1)]]


def _pixels(K: Matrix, x: Vector) -> Vector:
    u = matvec(K, g.homogeneous(x))
    return [u[0] / u[2], u[1] / u[2]]


# --- planes --------------------------------------------------------------------------------------------------

def _plane(rng: random.Random, through_o1: bool = False) -> Vector:
    """π = [π¹, π²] with π¹X + π² = 0 (eq. 45), facing view 1: a plane at depth ≈ 4–8."""
    n = [g.small(rng, 1, 4) / 3, g.small(rng, 1, 4) / 3, Q(1)]
    return n + [Q(0) if through_o1 else -g.between(rng, 4, 8)]


def _on(rng: random.Random, plane: Vector, R: Matrix, t: Vector) -> Vector:
    """A point of the plane seen at a random image point of view 1, in front of both cameras."""
    for _ in range(10000):
        x = [g.small(rng, 1, 6) / 2, g.small(rng, 1, 6) / 2, Q(1)]
        den = sum((plane[i] * x[i] for i in range(3)), Q(0))
        if den == 0:
            continue
        z = -plane[3] / den
        X = [z * a for a in x]
        if z > 0 and g.apply(R, t, X)[2] > 0:
            return X
    raise CorpusError("planes: no point of the plane is in front of both cameras")


def _plane_pairs(rng: random.Random, R: Matrix, t: Vector, n: int, plane: Vector | None = None):
    plane = plane or _plane(rng)
    Xs = [_on(rng, plane, R, t) for _ in range(n)]
    return [g.image(X) for X in Xs], [g.image(g.apply(R, t, X)) for X in Xs], plane


def homography_of(R: Matrix, t: Vector, plane: Vector) -> Matrix:
    """H = R − T π¹/π² (eq. 46)."""
    return [[R[i][j] - t[i] * plane[j] / plane[3] for j in range(3)] for i in range(3)]


def planes(b: Builder) -> None:
    """Homographies H = R − Tπ¹/π² (45)–(47) and the planar degeneracies."""
    for n, rep in ((4, 0), (4, 1), (4, 2), (8, 0), (8, 1), (20, 0), (20, 1)):
        rng = b.rng(f"homography:{n}" + (f":{rep}" if rep else ""))
        R, t = _pose(rng)
        x1, x2, plane = _plane_pairs(rng, R, t, n)
        _homography_vector(b, f"{n} correspondences of points on a plane" + (" (minimal)" if n == 4 else ""),
                           ["generic", "minimal-sample"] if n == 4 else ["generic"], "valid", R, t, plane, x1, x2)
    rng = b.rng("homography:3")
    R, t = _pose(rng)
    x1, x2, plane = _plane_pairs(rng, R, t, 3)
    _homography_vector(b, "3 correspondences: fewer than the 4 that fix H", ["too-few-points"], "invalid", R, t,
                       plane, x1, x2)
    rng = b.rng("homography:h33")
    R = g.rotation(rng)
    plane = _plane(rng)
    t = [g.small(rng, 1), g.small(rng, 1), plane[3] * R[2][2] / plane[2]]  # H₃₃ = R₃₃ − T₃π¹₃/π² = 0
    x1, x2, _ = _plane_pairs(rng, R, t, 12, plane)
    _homography_vector(b, "12 correspondences; the true H has H₃₃ = 0 (normalising by H₃₃ divides by zero)",
                       ["h33-zero"], "valid", R, t, plane, x1, x2)
    rng = b.rng("homography:rotation")
    R, t = _pose(rng, "pure-rotation")
    x1, x2, plane = _plane_pairs(rng, R, t, 8)
    _homography_vector(b, "8 correspondences, pure rotation: H = R for any plane", ["pure-rotation"], "valid",
                       R, t, plane, x1, x2)
    rng = b.rng("homography:collinear")
    R, t = _pose(rng)
    plane = _plane(rng)
    A, B = _on(rng, plane, R, t), _on(rng, plane, R, t)
    Xs = [[a + s * (c - a) for a, c in zip(A, B, strict=True)] for s in (Q(0), Q(1), Q(1, 3), Q(2, 3), Q(3, 2),
                                                                         Q(-1, 2), Q(1, 5), Q(4, 5))]
    Xs = [X for X in Xs if X[2] > 0 and g.apply(R, t, X)[2] > 0]
    x1, x2 = [g.image(X) for X in Xs], [g.image(g.apply(R, t, X)) for X in Xs]
    _homography_vector(b, f"{len(Xs)} collinear points on a plane: H is not determined", ["collinear-points"],
                       "acceptable", R, t, plane, x1, x2)
    rng = b.rng("homography:through-o1")
    while True:
        R, t = _pose(rng)
        plane = _plane(rng, through_o1=True)
        d = [[Q(1), Q(0), -plane[0]], [Q(0), Q(1), -plane[1]]]  # two directions in the plane π¹X = 0
        Xs = [[u * d[0][i] + v * d[1][i] + w * (d[0][i] + d[1][i]) for i in range(3)]
              for u, v, w in ((Q(1), Q(2), Q(0)), (Q(-1), Q(3), Q(1)), (Q(2), Q(1), Q(3)), (Q(1), Q(-2), Q(4)),
                              (Q(3), Q(1), Q(-1)), (Q(-2), Q(1), Q(5)))]
        Xs = [X for X in Xs if X[2] > 0 and g.apply(R, t, X)[2] > 0]
        if len(Xs) >= 4:
            break
    x1, x2 = [g.image(X) for X in Xs], [g.image(g.apply(R, t, X)) for X in Xs]
    _homography_vector(b, f"{len(Xs)} points on a plane through o1 (π² = 0: (46) undefined, view-1 images "
                       "collinear)", ["plane-through-o1"], "acceptable", R, t, plane, x1, x2)


def _homography_vector(b: Builder, comment: str, flags: list[str], result: str, R: Matrix, t: Vector,
                       plane: Vector, x1: list, x2: list) -> None:
    ranks = [exact_rank(m_p([g.homogeneous(a), g.homogeneous(c)], [Camera(R, t)], plane))
             for a, c in zip(x1, x2, strict=True)]
    _check(all(r <= 1 for r in ranks), "homography: a point is off the plane (rank of (44) > 1)")
    H = homography_of(R, t, plane) if plane[3] != 0 else None
    if H is not None:
        for a, c in zip(x1, x2, strict=True):
            _check(not any(cross(matvec(H, g.homogeneous(a)), g.homogeneous(c))), "homography: x̂₂Hx₁ ≠ 0 (46)")
        if "h33-zero" in flags:
            _check(H[2][2] == 0, "homography: H₃₃ ≠ 0")
    b.add("homography", comment, flags, result, {"x1": x1, "x2": x2},
          {"H": texts(H) if H is not None and result == "valid" else None, "plane": texts(plane),
           "rank": {"instance": "M_p with the plane row (44)", "ranks": ranks, "bound": 1}})


# --- structure -----------------------------------------------------------------------------------------------

def _rig(rng: random.Random, m: int, kind: str = "generic") -> tuple[list[tuple[Matrix, Vector]], tuple]:
    """m − 1 poses relative to view 1 and a random world frame W (world → view 1)."""
    poses = [_pose(rng, kind) for _ in range(m - 1)]
    W = (g.rotation(rng), g.translation(rng, 3))
    return poses, W


def _world_cameras(poses: list, W: tuple) -> list[Matrix]:
    Rw, tw = W
    out = [g.camera_matrix(Rw, tw)]
    for R, t in poses:
        Rc, tc = g.compose(R, t, Rw, tw)
        out.append(g.camera_matrix(Rc, tc))
    return out


def _world_point(W: tuple, X1: Vector) -> Vector:
    """The homogeneous world point [Rᵀ(X₁ − t); 1] of a point X₁ in the coordinates of view 1 (W: world → view 1)."""
    return [*g.apply(*g.inverse_pose(*W), X1), Q(1)]


def _kernel_point(M: Matrix, x1: Vector, W: tuple) -> tuple[list, int]:
    """X from the kernel of M_p (Comment 1): M_p[λ₁; w] = 0 gives [λ₁x₁; w] in view 1 (w = 0: at infinity),
    carried to the world by W⁻¹; with the kernel's dimension (no point unless it is 1)."""
    ker = kernel(M)
    if len(ker) != 1:
        return [], len(ker)
    lam, w = ker[0]
    Rwt, twi = g.inverse_pose(*W)
    return [*g.apply(Rwt, [w * c for c in twi], [lam * a for a in x1]), w], 1


def structure(b: Builder) -> None:
    """Triangulation from m views: the kernel of M_p gives the depth (Comment 1)."""
    for m, rep in ((k, r) for k in range(2, 9) for r in range(2 if k in (2, 3) else 1)):
        rng = b.rng(f"triangulate:{m}" + (f":{rep}" if rep else ""))
        poses, W = _rig(rng, m)
        X = g.point_in_front(rng, poses)
        _triangulate_vector(b, f"{m} views, generic", ["generic"], "valid", poses, W, X, 1)
    for m in (2, 3):
        rng = b.rng(f"triangulate:infinity:{m}")
        poses, W = _rig(rng, m)
        while True:
            d = [g.small(rng, 1, 4) / 4, g.small(rng, 1, 4) / 4, Q(1)]
            if all(matvec(R, d)[2] > 0 for R, _ in poses):
                break
        _triangulate_vector(b, f"{m} views, a point at infinity (Remark 1): X = [d, 0]", ["point-at-infinity"],
                            "valid", poses, W, d, 0)
    for a, c in ((0, 1), (0, 2), (1, 2)):
        rng = b.rng(f"triangulate:baseline:{a}{c}")
        while True:
            poses, W = _rig(rng, 3)
            rel = [(_EYE, [Q(0)] * 3), *poses]
            oa, oc = (_centre(*rel[a]), _centre(*rel[c]))
            mu = g.between(rng, -2, 3, 5)
            X = [p + mu * (r - p) for p, r in zip(oa, oc, strict=True)]
            if mu not in (0, 1) and all(g.apply(R, t, X)[2] > 0 for R, t in rel):
                break
        _triangulate_vector(b, f"3 views, the point on the baseline of views {a + 1} and {c + 1} (Corollary 1): "
                            "only the third view fixes it", ["baseline-two-views"], "valid", poses, W, X, 1)
    rng = b.rng("triangulate:baseline:2")
    while True:
        poses, W = _rig(rng, 2)
        X = _on_baseline(rng, *poses[0])
        if X is not None:
            break
    _triangulate_vector(b, "2 views, the point on the baseline (Corollary 2: rank M_p = 0, the depth is free)",
                        ["point-on-baseline"], "acceptable", poses, W, X, 1)


def _centre(R: Matrix, t: Vector) -> Vector:
    return [-a for a in matvec(transpose(R), t)]


def _triangulate_vector(b: Builder, comment: str, flags: list[str], result: str, poses: list, W: tuple, X: Vector,
                        w: int) -> None:
    rel = [(_EYE, [Q(0)] * 3), *poses]
    cams = [g.apply(R, [w * a for a in t], X) for R, t in rel]  # camera coordinates (w = 0: directions)
    _check(all(c[2] > 0 for c in cams), "triangulate: a point is behind a camera")
    xh = [g.homogeneous(g.image(c)) for c in cams]
    M = m_p(xh, [Camera(R, t) for R, t in poses])
    Xw, dim = _kernel_point(M, xh[0], W)
    if result == "valid":
        _check(dim == 1, f"triangulate: the kernel of M_p has dimension {dim}, not 1")
    else:
        _check(dim == 2, "triangulate: the kernel of M_p is not 2-D on the baseline")
    cameras = _world_cameras(poses, W)
    for P, x in zip(cameras, xh, strict=True):
        if Xw:
            _check(not any(cross(matvec(P, Xw), x)), "triangulate: the kernel point does not reproject")
    b.add("triangulate", comment, flags, result, {"cameras": cameras, "x": [x[:2] for x in xh]},
          {"X": texts(Xw) if Xw else None, "kernel_dimension": dim,
           "rank": _rank(M, "M_p (16)", theorem_case(_pattern_p(len(xh))).upper)})


def _pattern_p(m: int):
    from mvrank.matrix import pattern_of, point

    return pattern_of(point([Q(0), Q(0), Q(1)]), [[point([Q(0), Q(0), Q(1)])] for _ in range(m - 1)])


# --- absolute pose -------------------------------------------------------------------------------------------

def absolute_pose(b: Builder) -> None:
    """Poses from exact 2D–3D pairs (x ∝ RX + t), generic and coplanar."""
    for n in (3, 3, 3, 3, 6, 6, 10, 20):
        rng = b.rng(f"absolute:{n}:{len(b.groups.get('absolute_pose', []))}")
        R, t = g.rotation(rng), [g.small(rng, 1), g.small(rng, 1), g.between(rng, 5, 8)]
        Xs = []
        while len(Xs) < n:
            X = [g.small(rng, 2), g.small(rng, 2), g.small(rng, 2)]
            if g.apply(R, t, X)[2] > 0:
                Xs.append(X)
        _pose_vector(b, f"{n} points, generic" + (" (minimal: P3P, up to four poses)" if n == 3 else ""),
                     ["generic", "minimal-sample"] if n == 3 else ["generic"], R, t, Xs)
    for n in (4, 4, 8):
        rng = b.rng(f"absolute:planar:{n}:{len(b.groups.get('absolute_pose', []))}")
        R, t = g.rotation(rng), [g.small(rng, 1), g.small(rng, 1), g.between(rng, 5, 8)]
        Xs = []
        while len(Xs) < n:
            X = [g.small(rng, 2), g.small(rng, 2), Q(0)]
            if g.apply(R, t, X)[2] > 0:
                Xs.append(X)
        _pose_vector(b, f"{n} coplanar points (the world plane Z = 0)", ["coplanar-points"], R, t, Xs)
    rng = b.rng("absolute:2")
    R, t = g.rotation(rng), [g.small(rng, 1), g.small(rng, 1), g.between(rng, 5, 8)]
    Xs = [[g.small(rng, 2), g.small(rng, 2), g.small(rng, 2)] for _ in range(2)]
    _pose_vector(b, "2 points: fewer than the 3 that fix the pose to finitely many", ["too-few-points"], R, t, Xs,
                 "invalid")


def _pose_vector(b: Builder, comment: str, flags: list[str], R: Matrix, t: Vector, Xs: list,
                 result: str = "valid") -> None:
    xs = [g.image(g.apply(R, t, X)) for X in Xs]
    _check(all(not any(cross(g.homogeneous(x), g.apply(R, t, X))) for X, x in zip(Xs, xs, strict=True)),
           "absolute pose: a pair does not satisfy x ∝ RX + t (eq. 8)")
    b.add("absolute_pose", comment, flags, result, {"X": Xs, "x": xs},
          {"R": texts(R), "t": texts(t), "reprojection": "0"})


# --- three views ---------------------------------------------------------------------------------------------

def _line_through(rng: random.Random, x: Vector) -> Vector:
    """A coimage through the image point x (homogeneous): x × h for a random h."""
    while True:
        h = [g.small(rng, 2), g.small(rng, 2), Q(1)]
        l = cross(x, h)
        if any(l):
            return l


def three_view(b: Builder) -> None:
    """Trifocal incidences: point–line–line (41) and line–line–line (26), true, mismatched and degenerate."""
    from mvrank.reference.reference import trifocal_exact

    rng = b.rng("trifocal:rig")
    for r in range(5):
        poses, W = _rig(rng, 3)
        cameras = _world_cameras(poses, W)
        T = trifocal_exact(*cameras)
        motions = [Camera(R, t) for R, t in poses]
        rel = [(_EYE, [Q(0)] * 3), *poses]
        for case in ("true", "mismatched"):
            X = g.point_in_front(rng, poses)
            xs = [g.homogeneous(g.image(g.apply(R, t, X))) for R, t in rel]
            l2, l3 = _line_through(rng, xs[1]), _line_through(rng, xs[2])
            if case == "mismatched":
                Y = g.point_in_front(rng, poses)
                l3 = _line_through(rng, g.homogeneous(g.image(g.apply(*rel[2], Y))))
            rank = exact_rank(m_pl(xs[0], [l2, l3], motions))
            res = _ppl(T, xs[0], l2, l3)
            _check((rank <= 1) == (res == 0), "trifocal: (41) and rank M_pl disagree")
            _check((res == 0) == (case == "true"), "trifocal: the mismatched triple satisfies (41)")
            b.add("trifocal", f"rig {r + 1}: point–line–line, {case}",
                  ["point-line-line"] + (["mismatched"] if case == "mismatched" else ["generic"]),
                  "valid" if case == "true" else "invalid",
                  {"P1": cameras[0], "P2": cameras[1], "P3": cameras[2], "x1": xs[0][:2], "l2": l2, "l3": l3},
                  {"incidence": "point-line-line", "residual_zero": res == 0,
                   "rank": {"instance": "M_pl (39)", "rank": rank, "bound": 1}})
            A, B = g.point_in_front(rng, poses), g.point_in_front(rng, poses)
            ls = [cross(g.homogeneous(g.image(g.apply(R, t, A))), g.homogeneous(g.image(g.apply(R, t, B))))
                  for R, t in rel]
            if case == "mismatched":
                C = g.point_in_front(rng, poses)
                ls[0] = cross(g.homogeneous(g.image(C)), g.homogeneous(g.image(B)))
            rank = exact_rank(m_l(ls, motions))
            zero = _lll_zero(T, ls)
            _check((rank <= 1) == zero == (case == "true"), "trifocal: (26) and rank M_l disagree")
            b.add("trifocal", f"rig {r + 1}: line–line–line, {case}",
                  ["line-line-line"] + (["mismatched"] if case == "mismatched" else ["generic"]),
                  "valid" if case == "true" else "invalid",
                  {"P1": cameras[0], "P2": cameras[1], "P3": cameras[2], "l1": ls[0], "l2": ls[1], "l3": ls[2]},
                  {"incidence": "line-line-line", "residual_zero": zero,
                   "rank": {"instance": "M_l (23)", "rank": rank, "bound": 1}})
        # a point on the baseline o1o2: x1 and x2 are the epipoles; (41) still holds (rank M_pl ≤ 1)
        X = _on_baseline(rng, *poses[0])
        if X is not None and g.apply(*poses[1], X)[2] > 0:
            xs = [g.homogeneous(g.image(g.apply(R, t, X))) for R, t in rel]
            l2, l3 = _line_through(rng, xs[1]), _line_through(rng, xs[2])
            rank = exact_rank(m_pl(xs[0], [l2, l3], motions))
            _check(rank <= 1 and _ppl(T, xs[0], l2, l3) == 0, "trifocal: baseline point breaks (41)")
            b.add("trifocal", f"rig {r + 1}: point–line–line, the point on the baseline o1o2 (Corollary 2)",
                  ["point-line-line", "point-on-baseline"], "valid",
                  {"P1": cameras[0], "P2": cameras[1], "P3": cameras[2], "x1": xs[0][:2], "l2": l2, "l3": l3},
                  {"incidence": "point-line-line", "residual_zero": True,
                   "rank": {"instance": "M_pl (39)", "rank": rank, "bound": 1}})


def _ppl(T: list, x1: Vector, l2: Vector, l3: Vector) -> flint.fmpq:
    """l₂ᵀ(Σ_i x₁ᵢ T_i) l₃ (41)."""
    return sum((x1[i] * l2[j] * T[i][j][k] * l3[k] for i in range(3) for j in range(3) for k in range(3)), Q(0))


def _lll_zero(T: list, ls: list[Vector]) -> bool:
    """(l₂ᵀ T_i l₃)_i ∥ l₁ (26)."""
    v = [sum((ls[1][j] * T[i][j][k] * ls[2][k] for j in range(3) for k in range(3)), Q(0)) for i in range(3)]
    return any(v) and not any(cross(v, ls[0]))


# --- correspondences ------------------------------------------------------------------------------------------

TRACKS: dict[str, list[tuple[str, int, dict[str, Any], str]]] = {
    # task: (generator kind, m, params, result)
    "point_track": [("points", m, {}, "valid") for m in range(2, 9)] + [
        ("points-at-infinity", 3, {}, "valid"), ("point-on-baseline", 2, {}, "valid"),
        ("baseline-two-views", 3, {}, "valid"), ("pure-rotation", 3, {}, "valid"),
        ("coincident-centres", 3, {}, "valid"), ("near-point-on-baseline", 3, {"k": 6}, "valid"),
        ("mismatched-points", 2, {}, "invalid"), ("mismatched-points", 3, {}, "invalid"),
        ("mismatched-points", 8, {}, "invalid"), ("moved-points", 3, {"k": 3}, "invalid"),
        ("moved-points", 3, {"k": 14}, "acceptable")],
    "line_track": [("lines", m, {}, "valid") for m in range(2, 9)] + [
        ("lines-at-infinity", 3, {}, "valid"), ("line-coplanar-centres", 3, {}, "valid"),
        ("line-parallel-translation", 3, {}, "valid"), ("mismatched-lines", 3, {}, "invalid"),
        ("mismatched-lines", 6, {}, "invalid"), ("moved-lines", 3, {"k": 3}, "invalid"),
        ("moved-lines", 3, {"k": 14}, "acceptable")],
    "point_on_line_track": [("point-on-line", m, {}, "valid") for m in range(2, 7)] + [
        ("m-lp-rank-one", 3, {}, "valid"), ("mismatched-point-on-line", 3, {}, "invalid"),
        ("mismatched-point-on-line", 5, {}, "invalid"), ("moved-point-on-line", 3, {"k": 3}, "invalid"),
        ("moved-point-on-line", 3, {"k": 14}, "acceptable")],
}


def correspondences(b: Builder) -> None:
    """Point, line and point-on-line tracks, m = 2…8, from the scene generators (`mvrank.numeric.scenes`)."""
    from mvrank.numeric.scenes import generate

    for task, cases in TRACKS.items():
        for kind, m, params, result in cases:
            for attempt in range(50):
                s = generate(kind, b.seed * 1000 + attempt, m, **params)
                if task != "line_track" and any(f.vector[2] == 0 for stack in s.rows for f in stack
                                                if f.kind == "point"):
                    continue
                if task == "point_track" and s.d1.vector[2] == 0:
                    continue
                break
            else:  # pragma: no cover - the generators' images have a zero third coordinate very rarely
                raise CorpusError(f"no track of {kind} with finite image points")
            M = s.matrix()
            rank = exact_rank(M)
            upper = theorem_case(s.pattern).upper
            _check(rank == s.expected_rank, f"tracks: {kind} has rank {rank}, not {s.expected_rank}")
            want = {"valid": rank <= upper, "invalid": rank > upper, "acceptable": rank > upper}[result]
            _check(want, f"tracks: {kind} has rank {rank} against the bound {upper}")
            cams = [c.P for c in s.cameras]
            inputs: dict[str, Any] = {"cameras": cams}
            if task == "point_track":
                inputs["x"] = [_inhom(s.d1.vector)] + [_inhom(st[0].vector) for st in s.rows]
            elif task == "line_track":
                inputs["l"] = [s.d1.vector] + [st[0].vector for st in s.rows]
            else:
                inputs["l1"] = s.d1.vector
                inputs["x"] = [_inhom(st[0].vector) for st in s.rows]
            flags = [_FLAG_OF.get(kind, kind)]
            b.add(task, f"{s.note} (m = {m}{''.join(f', {k} = {v}' for k, v in params.items())})", flags, result,
                  inputs, {"answer": result == "valid",
                           "rank": {"instance": s.pattern.instance if hasattr(s.pattern, "instance") else
                                    _INSTANCE[task], "rank": rank, "bound": upper}})


_INSTANCE = {"point_track": "M_p (16)", "line_track": "M_l (23)", "point_on_line_track": "M_lp (33)"}
_FLAG_OF = {"points": "generic", "lines": "generic", "point-on-line": "generic",
            "mismatched-points": "mismatched", "mismatched-lines": "mismatched",
            "mismatched-point-on-line": "mismatched", "moved-points": "moved", "moved-lines": "moved",
            "moved-point-on-line": "moved", "near-point-on-baseline": "near-degenerate",
            "points-at-infinity": "point-at-infinity", "lines-at-infinity": "line-at-infinity"}


def _inhom(x: Vector) -> Vector:
    return [x[0] / x[2], x[1] / x[2]]


# --- the corpus ----------------------------------------------------------------------------------------------

BUILDERS: dict[str, Callable[[Builder], None]] = {
    "correspondences": correspondences, "two-view": two_view, "three-view": three_view, "planes": planes,
    "structure": structure, "absolute-pose": absolute_pose}
assert tuple(BUILDERS) == FAMILIES


def family(name: str, seed: int = 0) -> dict[str, Any]:
    """The vectors of one family as a ``mvrank-vectors/1`` document."""
    if name not in BUILDERS:
        raise ValueError(f"unknown family {name!r}; known: {', '.join(FAMILIES)}")
    b = Builder(name, seed)
    BUILDERS[name](b)
    return b.document()


def corpus(seed: int = 0, families: tuple[str, ...] = FAMILIES) -> Iterator[dict[str, Any]]:
    for name in families:
        yield family(name, seed)


def dumps(doc: dict[str, Any]) -> str:
    """The canonical text of a document (sorted keys would scramble the reading order: insertion order is fixed)."""
    return json.dumps(doc, indent=1, ensure_ascii=False) + "\n"


def write_corpus(out: str | Path, seed: int = 0, families: tuple[str, ...] = FAMILIES,
                 progress: Callable[[str], None] | None = None) -> list[Path]:
    """Write one ``FAMILY.json`` per family and the schema into `out` (each file atomically)."""
    from mvrank.output import write_atomically
    from mvrank.schemas import load_schema

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for name in families:
        doc = family(name, seed)
        path = out / f"{name}.json"
        write_atomically(path, dumps(doc))
        paths.append(path)
        if progress:
            progress(name)
    schema_path = out / "vectors.schema.json"
    write_atomically(schema_path, json.dumps(load_schema("mvrank.reference", "vectors.schema.json"), indent=1,
                                             ensure_ascii=False) + "\n")
    paths.append(schema_path)
    return paths
