"""The judge: one vector, one answer → passed / failed, with the exact residual and the evidence.

Residuals are sines (`mvrank.reference.exact`): computed exactly from the vector's exact inputs and the answer's
numbers read as the rationals they are; only the final square root is rounded. A residual ≤ the vector's
tolerance passes. What each `result` asks (Wycheproof):

- ``valid``: an answer within the tolerance of the expected one (a list passes when one member does; the four
  decompositions of E must all be there); declining fails;
- ``invalid``: declining passes (a yes/no task must say no; a trifocal tensor must *not* satisfy the mismatched
  incidence, residual > tolerance); an answer fails;
- ``acceptable``: declining passes; an answer must meet the vector's checks (every correspondence fitted, an
  invertible H, the essential-matrix constraints 2EEᵀE − tr(EEᵀ)E = 0 and det E = 0, a reprojecting X).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import flint

from mvrank.linalg import det3, matmul, matvec, transpose
from mvrank.reference.exact import (
    NonFinite,
    flat,
    incidence_sine,
    parse,
    qarray,
    root,
    sine,
    sine_sq,
    sq,
)

Q = flint.fmpq


@dataclass
class Judgement:
    """The outcome of one vector: ``passed``, ``failed`` or ``not-applicable``, why, and the evidence."""

    outcome: str
    reason: str
    residual: float | None = None
    returned: Any = None
    extra: dict[str, Any] = field(default_factory=dict)


class Malformed(ValueError):
    """The answer does not have the protocol's shape."""


def render(answer: Any, limit: int = 8) -> Any:
    """A short JSON rendering of an answer (floats; at most `limit` members of a list of answers)."""
    if answer is None or isinstance(answer, bool | str):
        return answer
    if hasattr(answer, "tolist"):
        answer = answer.tolist()
    if isinstance(answer, list | tuple):
        return [render(a, limit) for a in list(answer)[:limit * 8]]
    try:
        f = float(answer)
    except (TypeError, ValueError):
        return repr(answer)[:200]
    return f if math.isfinite(f) else repr(f)


def _shape(a: Any, shape: tuple[int, ...], what: str) -> Any:
    """The exact rationals of `a`, which must have `shape` (raises `Malformed` or `NonFinite`)."""
    if hasattr(a, "tolist"):
        a = a.tolist()
    got = _dims(a)
    if got != shape:
        raise Malformed(f"{what} has shape {got}, expected {shape}")
    return qarray(a)


def _dims(a: Any) -> tuple[int, ...]:
    if isinstance(a, list | tuple):
        inner = {_dims(x) for x in a}
        if len(inner) != 1:
            return (len(a), -1) if a else (0,)
        return (len(a), *inner.pop())
    return ()


def _members(answer: Any) -> list:
    """A list answer as a Python list (a single matrix is taken as a list of one)."""
    if hasattr(answer, "tolist") and getattr(answer, "ndim", 0) == 2:
        return [answer]
    if hasattr(answer, "tolist"):
        answer = list(answer)
    return list(answer)


def declined(answer: Any) -> bool:
    if answer is None:
        return True
    if isinstance(answer, list | tuple) and len(answer) == 0:
        return True
    return bool(hasattr(answer, "size") and answer.size == 0)


# --- residuals -----------------------------------------------------------------------------------------------

def _epipolar(F: list, x1: list, x2: list) -> float:
    """max over the pairs of |x₂ᵀFx₁| / (‖x₂‖‖F‖‖x₁‖) (eq. 18)."""
    return max(incidence_sine(_h(b), F, _h(a)) for a, b in zip(x1, x2, strict=True))


def _h(x: list) -> list:
    return [x[0], x[1], Q(1)]


def _essential_constraints(E: list) -> float:
    """‖2EEᵀE − tr(EEᵀ)E‖/‖E‖³ and |det E|/‖E‖³, the larger (both vanish exactly on essential matrices)."""
    n = sq(flat(E))
    if n == 0:
        return 1.0
    EEt = matmul(E, transpose(E))
    tr = EEt[0][0] + EEt[1][1] + EEt[2][2]
    C = matmul(EEt, E)
    D = [[2 * C[i][j] - tr * E[i][j] for j in range(3)] for i in range(3)]
    det = det3(E)
    return max(root(sq(flat(D)) / n ** 3), root(det * det / n ** 3))


def _det_ratio(H: list) -> float:
    """|det H| / ‖H‖³ (0 for a singular H)."""
    n = sq(flat(H))
    if n == 0:
        return 0.0
    det = det3(H)
    return root(det * det / n ** 3)


def _pose_error(R: list, t: list, Re: list, te: list, metric: bool) -> float:
    """max(‖R − R̂‖_F, translation error): ‖t − t̂‖/‖t̂‖ (metric) or the sine of the angle, 2 if t points back."""
    dR = root(sq([a - b for a, b in zip(flat(R), flat(Re), strict=True)]))
    if metric:
        dt = root(sq([a - b for a, b in zip(t, te, strict=True)]) / sq(te))
    else:
        dt = root(sine_sq(t, te)) + (0.0 if sum((a * b for a, b in zip(t, te, strict=True)), Q(0)) > 0 else 2.0)
    return max(dR, dt)


def _pose(member: Any) -> tuple[list, list]:
    if not isinstance(member, list | tuple) or len(member) != 2:
        raise Malformed("a pose must be a pair (R, t)")
    R = _shape(member[0], (3, 3), "R")
    t = member[1]
    if hasattr(t, "tolist"):
        t = t.tolist()
    t = [e[0] if isinstance(e, list | tuple) and len(e) == 1 else e for e in t]  # a 3×1 column is accepted
    return R, _shape(t, (3,), "t")


# --- the tasks ---------------------------------------------------------------------------------------------------

def judge(task: str, vector: dict[str, Any], answer: Any) -> Judgement:
    """Judge `answer` (already known not to be a decline, except for yes/no tasks) against `vector`."""
    exp, inp, tol = vector["expected"], vector["input"], vector["tolerance"]
    try:
        return _JUDGES[task](exp, {k: parse(v) for k, v in inp.items() if not isinstance(v, dict)}, tol,
                             vector["result"], answer)
    except NonFinite as exc:
        return Judgement("failed", f"the answer has a non-finite entry ({exc})", returned=render(answer))
    except Malformed as exc:
        return Judgement("failed", f"malformed answer: {exc}", returned=render(answer))


def _verdict(residual: float, tol: float, what: str, answer: Any, **extra: Any) -> Judgement:
    ok = residual <= tol
    return Judgement("passed" if ok else "failed",
                     f"{what} {residual:.3g} {'≤' if ok else '>'} tolerance {tol:g}", residual, render(answer),
                     extra)


def _matrices(exp: dict, inp: dict, tol: float, result: str, answer: Any, key: str, essential: bool) -> Judgement:
    members = [_shape(M, (3, 3), key) for M in _members(answer)]
    a, b = (inp["x1"], inp["x2"]) if essential else (inp["u1"], inp["u2"])
    if result == "valid":
        want = parse(exp[key])
        dists = [math.sqrt(max(0.0, float(sine_sq(M, want)))) for M in members]
        best = min(range(len(members)), key=lambda i: dists[i])
        return _verdict(dists[best], tol, f"sine to the expected {key} (best of {len(members)})", answer,
                        epipolar=_epipolar(members[best], a, b), distances=dists)
    worst = 0.0
    for M in members:
        worst = max(worst, _epipolar(M, a, b), _essential_constraints(M) if essential else _det_ratio(M))
    return _verdict(worst, tol, "worst epipolar residual / constraint of the returned matrices"
                    + (" (2EEᵀE − tr(EEᵀ)E, det E)" if essential else " (det F)"), answer)


def _essential(exp, inp, tol, result, answer):
    return _matrices(exp, inp, tol, result, answer, "E", True)


def _fundamental(exp, inp, tol, result, answer):
    return _matrices(exp, inp, tol, result, answer, "F", False)


def _from_pose(exp, inp, tol, result, answer):
    E = _shape(answer, (3, 3), "E")
    return _verdict(sine(E, parse(exp["E"])), tol, "sine to t̂R", answer)


def _from_cameras(exp, inp, tol, result, answer):
    F = _shape(answer, (3, 3), "F")
    return _verdict(sine(F, parse(exp["F"])), tol, "sine to K₂⁻ᵀt̂RK₁⁻¹", answer)


def _decompose(exp, inp, tol, result, answer):
    members = [_pose(p) for p in _members(answer)]
    worst = 0.0
    for want in exp["poses"]:
        Re, te = parse(want["R"]), parse(want["t"])
        worst = max(worst, min((_pose_error(R, t, Re, te, False) for R, t in members), default=math.inf))
    return _verdict(worst, tol, f"worst error of the closest returned member over the four ({len(members)} "
                    "returned)", answer)


def _relative(exp, inp, tol, result, answer):
    R, t = _pose(answer)
    return _verdict(_pose_error(R, t, parse(exp["R"]), parse(exp["t"]), False), tol,
                    "error in (R, direction of t)", answer)


def _homography(exp, inp, tol, result, answer):
    H = _shape(answer, (3, 3), "H")
    if result == "valid":
        return _verdict(sine(H, parse(exp["H"])), tol, "sine to R − Tπ¹/π²", answer)
    transfer = max(sine(matvec(H, _h(a)), _h(b)) for a, b in zip(inp["x1"], inp["x2"], strict=True))
    det = _det_ratio(H)
    if det <= tol:
        return Judgement("failed", f"singular H returned: |det H|/‖H‖³ = {det:.3g} (transfer residual "
                         f"{transfer:.3g})", transfer, render(answer))
    return _verdict(transfer, tol, "worst transfer sine(Hx₁, x₂)", answer, det=det)


def _triangulate(exp, inp, tol, result, answer):
    X = _shape(answer, (4,), "X")
    if result == "valid":
        return _verdict(sine(X, parse(exp["X"])), tol, "sine to the kernel point of M_p", answer)
    if not any(X):
        return Judgement("failed", "returned X = 0", 1.0, render(answer))
    reproj = max(sine(matvec(P, X), _h(x)) for P, x in zip(inp["cameras"], inp["x"], strict=True))
    return _verdict(reproj, tol, "worst reprojection sine(P_iX, x_i)", answer)


def _absolute(exp, inp, tol, result, answer):
    members = [_pose(p) for p in _members(answer)]
    Re, te = parse(exp["R"]), parse(exp["t"])
    errs = [_pose_error(R, t, Re, te, True) for R, t in members]
    return _verdict(min(errs), tol, f"error in (R, t) of the closest of {len(members)} pose(s)", answer,
                    errors=errs)


def _trifocal(exp, inp, tol, result, answer):
    T = _shape(answer, (3, 3, 3), "T")
    if exp["incidence"] == "point-line-line":
        x1, l2, l3 = _h(inp["x1"]), inp["l2"], inp["l3"]
        S = [[sum((x1[i] * T[i][j][k] for i in range(3)), Q(0)) for k in range(3)] for j in range(3)]
        n = sq(flat(T))
        val = sum((l2[j] * S[j][k] * l3[k] for j in range(3) for k in range(3)), Q(0))
        den = sq(x1) * sq(l2) * sq(l3) * n
        r = 1.0 if den == 0 else root(val * val / den)
        what = "|l₂ᵀ(Σx₁ᵢT_i)l₃| / (‖x₁‖‖l₂‖‖l₃‖‖T‖) (41)"
    else:
        l1, l2, l3 = inp["l1"], inp["l2"], inp["l3"]
        v = [sum((l2[j] * T[i][j][k] * l3[k] for j in range(3) for k in range(3)), Q(0)) for i in range(3)]
        r = sine(v, l1)
        what = "sine((l₂ᵀT_il₃)_i, l₁) (26)"
    if result == "valid":
        return _verdict(r, tol, what, answer)
    ok = r > tol
    return Judgement("passed" if ok else "failed", f"mismatched triple: {what} = {r:.3g} "
                     f"{'>' if ok else '≤'} tolerance {tol:g}" + ("" if ok else ": the tensor accepts it"), r,
                     render(answer))


def _track(exp, inp, tol, result, answer):
    if not isinstance(answer, bool | int) and not hasattr(answer, "__bool__"):
        raise Malformed(f"expected True or False, got {type(answer).__name__}")
    said = bool(answer)
    if result == "acceptable":
        return Judgement("passed", f"answered {said} (either answer is acceptable)", returned=said)
    want = result == "valid"
    return Judgement("passed" if said == want else "failed",
                     f"answered {said}, expected {want} (rank {exp['rank']['rank']} against the bound "
                     f"{exp['rank']['bound']})", returned=said)


_JUDGES = {"essential": _essential, "fundamental": _fundamental, "essential_from_pose": _from_pose,
           "fundamental_from_cameras": _from_cameras,
           "decompose_essential": _decompose, "relative_pose": _relative, "homography": _homography,
           "triangulate": _triangulate, "absolute_pose": _absolute, "trifocal": _trifocal,
           "point_track": _track, "line_track": _track, "point_on_line_track": _track}

# tasks whose answer is never a decline (a yes/no answer, a tensor judged on the incidence)
ALWAYS_JUDGED = frozenset({"point_track", "line_track", "point_on_line_track", "trifocal"})
