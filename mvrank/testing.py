"""Helpers for downstream test suites: assert the rank conditions on your cameras and tracks, and run the
reference vectors against your own code with pytest.

``assert_rank_conditions(cameras, tracks)`` checks that every track satisfies Theorem 1's bound on M (eq. 50):
exactly for exact numbers (ints, `fractions.Fraction`), with the float64 tolerance model for floats, or with a
stated image noise (``noise_px``, the χ² verdict of `mvrank.numeric.measured`). It raises `AssertionError` naming
every track that fails, with its evidence, and returns the reports.

``reference_cases`` / ``check_case`` parametrise a test over the corpus of `mvrank.reference.corpus`::

    import pytest
    from mvrank.testing import check_case, reference_cases
    import my_geometry  # offers essential(x1, x2), triangulate(cameras, x), ... (mvrank.reference.protocol)

    @pytest.mark.parametrize("case", reference_cases(families=["two-view", "structure"]), ids=str)
    def test_reference_vectors(case):
        check_case(my_geometry, case)

A failed vector fails the test with the reason, the residual and what was returned; a task the target does not
offer (or a vector it cannot take) is skipped with the reason.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from mvrank.errors import InputError, PixelScaleError

__all__ = ["Case", "assert_rank_conditions", "check_case", "reference_cases"]


def _number(v: Any) -> Any:
    if isinstance(v, bool):
        raise TypeError("a coordinate cannot be a bool")
    if isinstance(v, int):
        return str(v)
    if isinstance(v, Fraction):
        return f"{v.numerator}/{v.denominator}" if v.denominator != 1 else str(v.numerator)
    if hasattr(v, "p") and hasattr(v, "q"):  # python-flint fmpq
        return f"{v.p}/{v.q}" if v.q != 1 else str(v.p)
    f = float(v)
    if not math.isfinite(f):
        raise ValueError(f"non-finite coordinate {f!r}")
    return f


def _numbers(a: Any) -> Any:
    if hasattr(a, "tolist"):
        a = a.tolist()
    if isinstance(a, list | tuple):
        return [_numbers(v) for v in a]
    return _number(a)


def _observations(track: Any, m: int, index: int) -> dict[int, Any]:
    """A track as {view: observation}: from a mapping, or a length-m sequence with None / NaN for unseen views."""
    if isinstance(track, Mapping):
        obs = dict(track)
    elif isinstance(track, str | bytes) or not hasattr(track, "__iter__"):
        raise TypeError(f"tracks[{index}]: a track is a mapping {{view: observation}} or a sequence over the "
                        f"{m} cameras (None where unseen), got {type(track).__name__}")
    else:
        obs = {}
        for i, o in enumerate(list(track)):
            if o is None:
                continue
            flat = [o] if not isinstance(o, list | tuple) and not hasattr(o, "__len__") else list(
                o.tolist() if hasattr(o, "tolist") else o)
            if any(isinstance(v, float) and math.isnan(v) for v in _flatten(flat)):
                continue
            obs[i] = o
    for v, o in obs.items():
        if not isinstance(v, int) or not 0 <= v < m:
            raise ValueError(f"tracks[{index}]: view {v!r} is not one of the {m} cameras")
        if isinstance(o, str | bytes) or not hasattr(o, "__len__"):
            raise TypeError(f"tracks[{index}][{v}]: an observation is a sequence of numbers (a point (x, y), a "
                            f"coimage (a, b, c) or a segment ((x0, y0), (x1, y1))), got {type(o).__name__}")
    if len(obs) < 2:
        raise ValueError(f"tracks[{index}]: seen in {len(obs)} view(s); a track needs at least 2")
    return dict(sorted(obs.items()))


def _flatten(a: Any) -> list:
    if isinstance(a, list | tuple):
        return [e for v in a for e in _flatten(v)]
    return [a]


def _scene(cameras: Sequence[Any], obs: dict[int, Any], kind: str, index: int,
           intrinsics: Sequence[Any] | None = None) -> dict[str, Any]:
    views, refs = [], []
    for v, o in obs.items():
        o = _numbers(o)
        if kind == "points":
            if len(o) not in (2, 3):
                raise ValueError(f"tracks[{index}][{v}]: an image point is (x, y) or (x, y, w), got {len(o)} numbers")
            views.append({"points": {"p": o if len(o) == 3 else [*o, "1"]}})
            refs.append("point:p")
        else:
            if len(o) == 2 and all(isinstance(e, list) and len(e) == 2 for e in o):  # a segment
                (x0, y0), (x1, y1) = o
                a, b = [x0, y0, 1.0], [x1, y1, 1.0]
                coimage = [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
                views.append({"lines": {"L": coimage}, "segments": {"L": o}})
            elif len(o) == 3:
                views.append({"lines": {"L": o}})
            else:
                raise ValueError(f"tracks[{index}][{v}]: an image line is a coimage (a, b, c) or a segment "
                                 "((x0, y0), (x1, y1))")
            refs.append("line:L")
    if intrinsics is None:
        cams = [{"P": _numbers(cameras[v])} for v in obs]
    else:  # [R|t] and K, as OpenCV holds a camera: the scene's {K, R, T}
        cams = []
        for v in obs:
            Rt = _numbers(cameras[v])
            cams.append({"K": _numbers(intrinsics[v]), "R": [row[:3] for row in Rt], "T": [row[3] for row in Rt]})
    return {"format": "mvrank-scene/1", "name": f"track {index}", "cameras": cams, "views": views,
            "pattern": {"D1": refs[0], "rows": [[r] for r in refs[1:]]}}


def assert_rank_conditions(cameras: Sequence[Any], tracks: Iterable[Any], *, kind: str = "points",
                           noise_px: float | None = None, alpha: float | None = None,
                           allow_undecided: bool = False,
                           intrinsics: Sequence[Any] | None = None) -> list[dict[str, Any]]:
    """Assert Theorem 1's bound on M for every track seen by `cameras` (3×4 world-to-image matrices).

    Units: with `noise_px` the observations must be in pixels. Give `cameras` as P = K[R|t] with pixel tracks, or
    as [R|t] with ``intrinsics=[K_0, K_1, …]`` (OpenCV's cameraMatrix per camera) and pixel tracks. Cameras [R|t]
    with calibrated tracks (K⁻¹u) have no pixel scale: that is a `ValueError` naming the camera, never a guess.

    A track is a mapping {view index: observation} or a sequence over the cameras with None (or NaN) where it is
    not seen. Points are (x, y) or homogeneous (x, y, w) in the cameras' image coordinates; with
    ``kind="lines"`` an observation is a coimage (a, b, c) or a segment ((x0, y0), (x1, y1)) (segments are needed
    with `noise_px`). Exact numbers are decided exactly; floats by the float64 tolerance model, or with
    `noise_px` by the χ² test of the best rank-deficient fit at level `alpha` (`mvrank.numeric.measured`).
    A verdict of ``violated`` fails; ``undecided`` fails unless `allow_undecided`. Returns the reports of
    ``mvrank check`` (one per track).
    """
    from mvrank.checking import check_scene
    from mvrank.scene import build_scene

    if kind not in ("points", "lines"):
        raise ValueError(f"kind must be 'points' or 'lines', got {kind!r}")
    cameras = list(cameras)
    if intrinsics is not None and len(intrinsics) != len(cameras):
        raise ValueError(f"intrinsics: {len(intrinsics)} matrices for {len(cameras)} cameras; give one K per camera")
    noise = None
    if noise_px is not None:
        from mvrank.numeric.measured import DEFAULT_ALPHA, NoiseModel

        noise = NoiseModel(noise_px, DEFAULT_ALPHA if alpha is None else alpha)  # ValueError names noise_px, alpha
    reports, failures = [], []
    for index, track in enumerate(tracks):
        obs = _observations(track, len(cameras), index)
        views = list(obs)
        try:
            scene = build_scene(_scene(cameras, obs, kind, index, intrinsics))
            report = check_scene(scene, noise=noise)
        except InputError as exc:
            raise ValueError(f"tracks[{index}]: {_python_words(exc, views)}") from None
        reports.append(report)
        verdict = report.get("verdict")
        if verdict == "violated" or (verdict == "undecided" and not allow_undecided):
            failures.append(f"track {index} (views {', '.join(str(v) for v in obs)}): {verdict}: "
                            f"{_evidence(report)}")
    if failures:
        raise AssertionError(f"{len(failures)} of {len(reports)} track(s) fail the rank conditions:\n  "
                             + "\n  ".join(failures))
    return reports


def _python_words(exc: InputError, views: list[int]) -> str:
    """An `InputError` of the scene built from a track, in the caller's words: ``views[k].segments.L`` becomes
    "the observation in view v", ``cameras[k]`` becomes ``cameras[v]`` (v the caller's camera index), and a unit
    problem names the two ways to give pixels here."""
    import re

    def view(match: re.Match[str]) -> str:
        return str(views[int(match.group(1))])

    if isinstance(exc, PixelScaleError):
        camera = re.match(r"cameras\[(\d+)\]", exc.field)
        where = f"cameras[{view(camera)}]" if camera else "cameras"
        return (f"{where}: {exc.why}: give the cameras as P = K[R|t] with the tracks in pixels, or as [R|t] with "
                "intrinsics=[K_0, K_1, …] and the tracks in pixels")
    segment = re.match(r"views\[(\d+)\]\.segments\.", exc.field)
    if segment:
        return (f"the observation in view {view(segment)} is a coimage (a, b, c), which has no endpoints: a noise "
                "model in pixels measures a line by its segment; give ((x0, y0), (x1, y1)) in pixels")
    text = re.sub(r"cameras\[(\d+)\]\.K", lambda m: f"intrinsics[{view(m)}]", f"{exc.field}: {exc.message}")
    text = re.sub(r"views\[(\d+)\](\.(points|lines)\.\w+)?", lambda m: f"the observation in view {view(m)}", text)
    return re.sub(r"cameras\[(\d+)\](\.P)?", lambda m: f"cameras[{view(m)}]", text)


def _evidence(report: dict[str, Any]) -> str:
    keys = ("rank", "bounds", "instance", "statistic", "threshold", "log10_p", "rms_px", "singular_values",
            "zero_threshold", "reason")
    ev = report.get("evidence", {}) if isinstance(report.get("evidence"), dict) else {}
    parts = [f"{k}={report[k]}" for k in keys if k in report] + [f"{k}={ev[k]}" for k in keys if k in ev]
    return ", ".join(parts)[:400]


@dataclass(frozen=True)
class Case:
    """One reference vector: its family, task and the vector itself (str gives a pytest id)."""

    family: str
    task: str
    vector: dict[str, Any]

    def __str__(self) -> str:
        return f"{self.family}/{self.task}/{self.vector['tcId']}-{'+'.join(self.vector['flags'])}"


def reference_cases(families: Iterable[str] | None = None, tasks: Iterable[str] | None = None,
                    seed: int = 0) -> list[Case]:
    """Every vector of the corpus (the chosen families and tasks), for ``pytest.mark.parametrize``."""
    from mvrank.reference import corpus
    from mvrank.reference.protocol import FAMILIES
    from mvrank.reference.runner import vectors_of

    chosen = tuple(families) if families else FAMILIES
    for f in chosen:
        if f not in FAMILIES:
            raise ValueError(f"unknown family {f!r}; known: {', '.join(FAMILIES)}")
    wanted = set(tasks) if tasks else None
    return [Case(f, t, v) for f, t, v in vectors_of(corpus.corpus(seed, chosen)) if wanted is None or t in wanted]


def check_case(target: Any, case: Case) -> None:
    """Run `target` (a module, object or dict of protocol tasks, or one task function) on `case`; fail with the
    evidence, or skip (pytest) when the target does not offer the task."""
    from mvrank.reference.runner import from_object, run_vector

    row = run_vector(from_object(getattr(target, "__name__", type(target).__name__), target), case.family,
                     case.task, case.vector)
    j = row.judgement
    if j.outcome in ("not-applicable", "declined-as-declared"):  # a task it does not offer, or a solver it lacks
        import pytest

        pytest.skip(j.reason)
    if j.outcome == "failed":
        raise AssertionError(f"{case}: {case.vector['comment']} ({case.vector['result']}): {j.reason}"
                             + (f"; returned {j.returned}" if j.returned is not None else ""))
