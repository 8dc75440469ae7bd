"""The calling protocol of the reference checks: one function per task, one convention for all of them.

A *target* is anything that offers some of the task functions below by name (a module, an object, a dict, or a
single function whose ``__name__`` is a task). `mvrank validate` calls each task it finds on every vector of its
family and judges the answer; a task the target lacks is *not applicable*, with the reason the target gives in
``NOT_APPLICABLE`` (a dict task → reason), if any.

What a target may declare, as attributes of the module / object (keys of a dict, attributes of a function):

- ``NOT_APPLICABLE``: ``{task: reason}`` for the tasks it does not offer (keys must be task names);
- ``MVRANK_EXACT = True``: give me the exact inputs (see below);
- ``CAPABILITIES``: which kinds of solver it has, ``{"minimal": bool, "nonlinear": bool}`` (`CAPABILITIES`
  below); a key left out, or no ``CAPABILITIES`` at all, means True: the target claims that solver;
- ``version``: a string, or a function returning one (shown in the report).

Each vector's ``result`` (Wycheproof's) says what a target must do with it:

- ``valid``: the input has one answer (a finite set, for the minimal problems). The target must answer, and the
  answer must be within the tolerance of the expected one (a list passes when one member does; the four
  decompositions of E must all be there; a yes/no task must say yes). Declining fails, except as declared in
  ``CAPABILITIES``.
- ``invalid``: the input has no answer (too few points, a mismatched track or triple). The target must decline
  (return ``None`` or ``[]``, raise) or, for a yes/no task, say no; a trifocal tensor must *not* satisfy the
  mismatched incidence. Any other answer fails. (The yes/no tasks and ``trifocal`` always need an answer:
  declining them passes only on ``acceptable`` vectors.)
- ``acceptable``: the answer is not unique or not defined (pure rotation, coplanar or collinear points, a point on
  the baseline). Declining passes; an answer passes when it meets the vector's own checks (every correspondence
  fitted, an invertible H, 2EEᵀE − tr(EEᵀ)E = 0 and det E = 0, a reprojecting X).

Declining, `NotApplicable` and ``CAPABILITIES`` are three different statements, reported apart:

- *declining* — returning ``None`` or an empty list, or raising any exception (the judge records its text) —
  says "this input has no answer": right on ``invalid`` and ``acceptable`` vectors, a failure on ``valid`` ones;
- raising `NotApplicable` (``from mvrank.reference.protocol import NotApplicable``) says "this input is outside
  what my implementation takes" (e.g. a two-view triangulator given three views): the vector counts as *not
  applicable*, with the exception's text as the reason, never as passed or failed;
- ``CAPABILITIES = {"minimal": False}`` says "I have no minimal solvers": a decline of a ``valid`` vector flagged
  ``minimal-sample`` (5 points for E, 7 for F, 4 for H, 3 for a pose) is then counted *declined as declared*,
  which is not a failure; ``{"nonlinear": False}`` does the same for ``nonlinear-sample`` (6 or 7 points for E,
  which only E's cubic constraints fix). A linear 8-point / DLT implementation declares both. A target that
  declines such a vector without declaring it, or while declaring the solver (``True``), fails; so does any
  wrong answer, declared or not. Values must be ``True`` or ``False``; another key or value is an error of the
  target (exit status 2).

A complete target, as a file (``mvrank validate --callable ./mygeom.py``, or ``--callable mygeom`` in its folder)::

    CAPABILITIES = {"minimal": False, "nonlinear": False}  # a linear algorithm: no 5-point or 6-point solver

    def essential(x1, x2):  # N×2 normalised points → a list of 3×3 E with x₂ᵀEx₁ = 0
        if len(x1) < 8:
            return []  # declines: declared above, so the minimal and nonlinear samples do not fail
        ...

Conventions (the library adapters in `mvrank.reference.targets` map their library's conventions to these):

- Arrays are NumPy float64 (the *float* rendering of the exact inputs). A target whose attribute
  ``MVRANK_EXACT`` is true receives the exact inputs instead: nested lists of `fractions.Fraction`.
- Cameras are world-to-camera 3×4 matrices P = [R | t] (eq. 3, 15): a point X (homogeneous 4-vector) is seen at
  x ∝ P X. Poses (R, t) are world-to-camera too: X_cam = R X_world + t. Column vectors throughout.
- Image points are *normalised* (calibrated) coordinates, N×2 (x/z, y/z), except for `fundamental`, which takes
  pixels u = K x. Image lines are homogeneous 3-vectors l with lᵀx = 0 (eq. 9).
- In two views, view 2 is reached from view 1 by X₂ = R X₁ + t; the essential matrix is E = t̂R (eq. 18), and
  x₂ᵀ E x₁ = 0 with x = [x, y, 1]. Matrices are answers up to a nonzero scale (and sign) unless said otherwise;
  translations up to a positive scale.

Tasks (family → task(signature) → answer):

    two-view       essential(x1, x2)              -> list of 3×3 E          x1, x2: N×2 normalised
                   fundamental(u1, u2)            -> list of 3×3 F          u1, u2: N×2 pixels; u₂ᵀF u₁ = 0
                   essential_from_pose(R, t)      -> 3×3 E                  E = t̂R
                   fundamental_from_cameras(P1, P2) -> 3×3 F                P_i = K_i[R_i | t_i] (pixels)
                   decompose_essential(E)         -> list of (R, t)         the four (R, t) with t̂R ∝ E
                   relative_pose(E, x1, x2)       -> (R, t)                 the member with points in front
    planes         homography(x1, x2)             -> 3×3 H                  x₂ ∝ H x₁ (eqs. 45–47)
    structure      triangulate(cameras, x)        -> 4-vector X             cameras: m 3×4, x: m×2; x_i ∝ P_i X
    absolute-pose  absolute_pose(X, x)            -> list of (R, t)         X: N×3 world, x: N×2; x ∝ R X + t
    three-view     trifocal(P1, P2, P3)           -> 3×3×3 T                T[i][j][k]: i view 1, j view 2, k view 3;
                                                                            l₂ᵀ(Σ_i x₁ᵢ T[i]) l₃ = 0 (41)
    correspondences point_track(cameras, x)       -> bool                   x: m×2; True iff one 3-D point (16)
                   line_track(cameras, l)         -> bool                   l: m×3 coimages; one 3-D line (23)
                   point_on_line_track(cameras, l1, x) -> bool              l1: 3, x: (m−1)×2; the points lie on
                                                                            one 3-D line whose image in view 1
                                                                            is l1 (33)
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Task:
    """One function of the protocol: its family, its arguments and what it returns."""

    name: str
    family: str
    arguments: tuple[str, ...]
    returns: str
    doc: str


TASKS: dict[str, Task] = {t.name: t for t in (
    Task("essential", "two-view", ("x1", "x2"), "list of 3×3",
         "essential matrices E = t̂R with x₂ᵀEx₁ = 0 from N ≥ 5 normalised correspondences (eq. 18)"),
    Task("fundamental", "two-view", ("u1", "u2"), "list of 3×3",
         "fundamental matrices F = K₂⁻ᵀ t̂R K₁⁻¹ with u₂ᵀFu₁ = 0 from N ≥ 7 pixel correspondences"),
    Task("essential_from_pose", "two-view", ("R", "t"), "3×3", "E = t̂R (eq. 18) for X₂ = R X₁ + t"),
    Task("fundamental_from_cameras", "two-view", ("P1", "P2"), "3×3",
         "F with u₂ᵀFu₁ = 0 for the images u_i ∝ P_iX of every X: F = [a]ₓA for P₂H = [A | a], P₁H = [I | 0]"),
    Task("decompose_essential", "two-view", ("E",), "list of (R, t)",
         "the four (R, t) with t̂R ∝ E: (R, ±t) and (R_t(π)R, ±t)"),
    Task("relative_pose", "two-view", ("E", "x1", "x2"), "(R, t)",
         "the member of the four-fold ambiguity that puts the points in front of both cameras (cheirality)"),
    Task("homography", "planes", ("x1", "x2"), "3×3",
         "H ∝ R − Tπ¹/π² with x₂ ∝ Hx₁ for points on a plane (eqs. 45–47)"),
    Task("triangulate", "structure", ("cameras", "x"), "4-vector",
         "the homogeneous X with x_i ∝ P_iX in every view (the kernel of M_p, Comment 1)"),
    Task("absolute_pose", "absolute-pose", ("X", "x"), "list of (R, t)",
         "world-to-camera poses with x ∝ RX + t from N ≥ 3 2D–3D pairs"),
    Task("trifocal", "three-view", ("P1", "P2", "P3"), "3×3×3",
         "a trifocal tensor T[i][j][k] whose point–line–line (41) and line–line–line (26) incidences vanish"),
    Task("point_track", "correspondences", ("cameras", "x"), "bool",
         "True iff the images are of one 3-D point: rank M_p ≤ 1 (16), Lemma 1"),
    Task("line_track", "correspondences", ("cameras", "l"), "bool",
         "True iff the coimages are of one 3-D line: rank M_l ≤ 1 (23), Lemma 2"),
    Task("point_on_line_track", "correspondences", ("cameras", "l1", "x"), "bool",
         "True iff the points of views 2..m lie on one 3-D line imaged as l1 in view 1: rank M_lp ≤ 2 (33), "
         "Lemma 3"),
)}

# how a callable may write poses and rotations (mapped by `mvrank.reference.conventions`)
POSES: tuple[str, ...] = ("world-to-camera", "camera-to-world")
ROTATIONS: tuple[str, ...] = ("matrix", "matrix-rows", "wxyz", "xyzw", "rotvec")

FAMILIES: tuple[str, ...] = ("correspondences", "two-view", "three-view", "planes", "structure", "absolute-pose")


def tasks_of(family: str) -> list[Task]:
    """The tasks of one family, in protocol order."""
    return [t for t in TASKS.values() if t.family == family]


# what a target can declare it lacks: capability → (the vector flag it covers, what the solver is)
CAPABILITIES: dict[str, tuple[str, str]] = {
    "minimal": ("minimal-sample", "minimal solvers (5-point E, 7-point F, 4-point H, P3P)"),
    "nonlinear": ("nonlinear-sample", "nonlinear solvers (E from 6 or 7 points, fixed only by its cubic constraints)"),
}


class NotApplicable(Exception):
    """Raised by a target for an input its implementation cannot take (e.g. a two-view triangulator given 3
    views): the vector counts as not applicable, with the exception's text as the reason (never as failed)."""
