"""`mvrank check` over many scenes: the inputs, the check of each scene, in order with any number of workers.

One scene's way: source → `parse_scene` → `Scene` → M (eq. 50) → `rank_verdict` (Theorem 1) → report →
one rendered piece of output. The inputs are

- scene files (``mvrank-scene/1``, any name not ending in ``.jsonl``);
- JSON Lines files (``*.jsonl``): one scene per line; blank lines are skipped, and a problem names the line,
  ``FILE:LINE: field: what``;
- directories: every ``*.json`` and ``*.jsonl`` file below them (hidden files and folders skipped), in sorted
  path order.

`sources` lists them lazily (a JSON Lines file is read a line at a time); `check_source` checks one and returns
an `Outcome` (the rendered report, or the one-line error); `run` yields the outcomes in input order, checked
in this process or by W worker processes, so the output is the same for every W.

``mvrank check --json`` prints JSON Lines whatever the number of inputs: one object per scene, in input order,
each tagged ``"format": "mvrank-check/1"`` (`FORMAT`) and described by the JSON Schema ``check.schema.json``
shipped beside this module (``mvrank.schemas.validator("mvrank", "check.schema.json")``).
"""

from __future__ import annotations

import json
import os
import sys
import threading
from collections import deque
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from itertools import islice
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

from mvrank.errors import InputError, MvrankError
from mvrank.numeric.verdict import rank_verdict
from mvrank.scene import MAX_FILE_BYTES, Scene, load_scene, parse_scene

if TYPE_CHECKING:
    from mvrank.numeric.measured import NoiseModel

Form = Literal["jsonl", "table"]
FORMAT = "mvrank-check/1"  # the tag of every report of `mvrank check --json` (schema: mvrank.schemas.OUTPUTS)
JSON_LINES = ".jsonl"
CHUNK = 32  # sources per task handed to a worker: large enough to amortise the hand-over, small enough to stream
AHEAD = 4  # tasks in flight per worker


def check_scene(scene: Scene, dps: int | None = None, force_float: bool = False,
                noise: NoiseModel | None = None) -> dict[str, Any]:
    """The report of ``mvrank check`` for one scene (a JSON-ready dict).

    Exact scenes are decided exactly, or with certified ball arithmetic at `dps` digits, or (`force_float`)
    in float64; scenes holding floats get the float64 verdict of the tolerance model, or with `noise` (a
    `mvrank.numeric.measured.NoiseModel`) the verdict of the stated image noise (``--noise-px``).
    """
    notes = []
    scale = None
    if noise is not None and not scene.exact:
        return _noise_report(scene, noise)
    if noise is not None:
        notes.append("--noise-px ignored: the scene's numbers are exact, so its rank is decided exactly")
    if scene.exact and not force_float:
        precision: str | int = "exact" if dps is None else dps
        M = scene.matrix()
    else:  # floats in the scene, or exact data decided in float64 on purpose: M from float64 inputs
        from mvrank.numeric.floatrank import float_matrix  # numpy only for float verdicts

        precision = "float"
        M, scale = float_matrix(scene.d1, scene.rows, scene.cameras[1:], scene.plane)
        if not scene.exact and dps is not None:
            notes.append("--dps ignored: the scene's numbers are floats, so the float64 tolerance model applies")
    verdict = rank_verdict(M, scene.pattern, precision, scale)
    report = {"scene": scene.name, **verdict.to_json()}
    if notes:
        report["notes"] = notes
    if scene.exact and (scene.ground_truth_points or scene.ground_truth_lines):
        report["ground_truth_mismatches"] = scene.ground_truth_mismatches()
    return _with_expect(report, scene)


def _with_expect(report: dict[str, Any], scene: Scene) -> dict[str, Any]:
    """The report with the scene's ``expect`` block and whether its rank and verdict met it."""
    if scene.expect:
        report["expected"] = scene.expect
        report["as_expected"] = all(report[k] == v for k, v in scene.expect.items())
    return report


def _noise_report(scene: Scene, noise: NoiseModel) -> dict[str, Any]:
    """The report of a float scene under a stated image noise (`mvrank.numeric.measured`): rank is the upper
    bound when the verdict holds, the bound + 1 when it is violated (the data exclude rank ≤ bound at level α),
    null when undecided."""
    from mvrank.numeric import measured
    from mvrank.theorem import instance_equation, instance_name, theorem_case

    result = measured.fit([measured.track_of_scene(scene)], noise)[0]
    pattern = scene.pattern
    case = theorem_case(pattern)
    rank = {"holds": case.upper, "violated": case.upper + 1}.get(result.verdict)
    report = {"scene": scene.name, "instance": instance_name(pattern), "equation": instance_equation(pattern),
              "case": case.equation, "shape": list(pattern.shape()), "rank": rank,
              "bounds": [case.lower, case.upper], "verdict": result.verdict, "exact": False,
              "evidence": result.to_json(), "reading": result.reason}
    return _with_expect(report, scene)


# --- inputs -------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Source:
    """One scene to check: a file, or line `line` (1-based) of a JSON Lines file with its bytes `text`;
    `error` is a problem found while listing the inputs (``FIELD: what``)."""

    path: str
    line: int | None = None
    text: bytes | None = None
    error: str | None = None

    @property
    def label(self) -> str:
        return self.path if self.line is None else f"{self.path}:{self.line}"


def scene_files(inputs: Sequence[str]) -> list[Source]:
    """The files named by `inputs`, directories expanded (sorted; ``*.json`` and ``*.jsonl``, no hidden ones).

    A directory without scene files becomes an error `Source`; a missing file stays a file (reading it reports).
    """
    out: list[Source] = []
    for arg in inputs:
        if not os.path.isdir(arg):
            out.append(Source(arg))
            continue
        found = []
        for folder, dirs, files in os.walk(arg):
            dirs[:] = sorted(d for d in dirs if not d.startswith("."))
            found += [os.path.join(folder, f) for f in files
                      if not f.startswith(".") and f.endswith((".json", JSON_LINES))]
        if not found:
            out.append(Source(arg, error="file: a directory without .json or .jsonl scene files"))
        out += [Source(f) for f in sorted(found, key=lambda f: Path(f).parts)]
    return out


def sources(files: Iterable[Source]) -> Iterator[Source]:
    """Every scene of `files` (from `scene_files`): a JSON Lines file gives one `Source` per non-blank line."""
    for src in files:
        if src.error is None and src.path.endswith(JSON_LINES):
            yield from _lines(src.path)
        else:
            yield src


def _lines(path: str) -> Iterator[Source]:
    try:
        fh = open(path, "rb")  # closed by the `with` below; opened apart so that its error becomes a Source
    except OSError as exc:
        yield Source(path, error=f"file: cannot read {path!r}: {exc.strerror or exc}")
        return
    with fh:
        number = scenes = 0
        while True:
            text = fh.readline(MAX_FILE_BYTES + 2)
            if not text:
                break
            number += 1
            body = text.removesuffix(b"\n").removesuffix(b"\r")  # columns in messages count within the line
            if len(body) > MAX_FILE_BYTES:
                while text and not text.endswith(b"\n"):  # skip the rest of the overlong line
                    text = fh.readline(1 << 20)
                yield Source(path, number, error=f"line: more than {MAX_FILE_BYTES} bytes, the limit for one scene")
                scenes += 1
                continue
            if body.strip():
                scenes += 1
                yield Source(path, number, text=body)
    if scenes == 0:
        yield Source(path, error="file: no scenes; a JSON Lines file holds one scene (a JSON object) per line")


# --- one scene ----------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Options:
    """How to decide (`dps`, `force_float`) and how to render (`form`; `width` of the table's file column)."""

    dps: int | None = None
    force_float: bool = False
    form: Form = "table"
    width: int = 4
    noise: NoiseModel | None = None


@dataclass(frozen=True)
class Outcome:
    """A checked source: its rendered report, or its one error line (``LABEL: FIELD: what``)."""

    text: str | None
    error: str | None
    as_expected: bool | None
    floats: bool = False  # a scene holding floats, judged by the float64 tolerance model (no noise model)


def check_source(src: Source, opts: Options) -> Outcome:
    """Read, check and render one source; bad input becomes the error line, never an exception."""
    label = src.label
    if src.error is not None:
        return Outcome(None, f"{label}: {src.error}", None)
    try:
        scene = load_scene(src.path) if src.text is None else parse_scene(src.text, field="line")
        report = check_scene(scene, opts.dps, opts.force_float, opts.noise)
    except InputError as exc:
        return Outcome(None, f"{label}: {exc}", None)
    except MvrankError as exc:  # e.g. float64 overflow in M: bad data, reported like bad input
        return Outcome(None, f"{label}: scene: {exc}", None)
    head: dict[str, Any] = {"format": FORMAT, "file": src.path}
    if src.line is not None:
        head["line"] = src.line
    report = {**head, **report}
    return Outcome(render(report, label, opts), None, report.get("as_expected"),
                   floats=not scene.exact and opts.noise is None)


def render(report: dict[str, Any], label: str, opts: Options) -> str:
    """The report as printed: one JSON line (``--json``), or one row of the table."""
    if opts.form == "jsonl":
        return json.dumps(report, ensure_ascii=False)
    return _row([
        label, report["instance"], report["case"], "×".join(map(str, report["shape"])),
        "?" if report["rank"] is None else str(report["rank"]), "{}..{}".format(*report["bounds"]),
        report["verdict"], "yes" if report["exact"] else "no",
        "-" if "as_expected" not in report else ("ok" if report["as_expected"] else "MISMATCH"),
    ], opts.width)


# The table streams, so its columns have fixed widths: the file column fits every label (known before the first
# row: see `label_width`), the others fit every value they can take (a longer shape only shifts its row).
_HEAD = ["file", "instance", "case", "shape", "rank", "bounds", "verdict", "exact", "expected"]
_WIDTHS = [0, 9, 5, 8, 4, 6, 10, 5, 8]


def _row(cells: list[str], width: int) -> str:
    widths = [width, *_WIDTHS[1:]]
    return "  ".join(c.ljust(w) for c, w in zip(cells, widths, strict=True)).rstrip()


def table_head(width: int) -> str:
    """The table's two header lines."""
    return _row(_HEAD, width) + "\n" + _row(["-" * w for w in [width, *_WIDTHS[1:]]], width)


def label_width(files: Sequence[Source]) -> int:
    """The file column's width: every path, and ``PATH:LINE`` for JSON Lines files up to 999,999 lines."""
    return max([len(_HEAD[0]), *(len(s.path) + (7 if s.path.endswith(JSON_LINES) else 0) for s in files)])


# --- many scenes ----------------------------------------------------------------------------------------


def _check_chunk(chunk: list[Source], opts: Options) -> list[Outcome]:
    return [check_source(src, opts) for src in chunk]


def run(todo: Iterable[Source], opts: Options, workers: int = 1) -> Iterator[Outcome]:
    """The outcome of every source, in input order; with `workers` > 1 the checks run in that many processes.

    Sources are handed out in chunks of `CHUNK`, at most `AHEAD` chunks per worker in flight, and collected in
    the order given, so the output does not depend on `workers` and memory stays bounded on long inputs.
    """
    if workers <= 1:
        for src in todo:
            yield check_source(src, opts)
        return
    from concurrent.futures import ProcessPoolExecutor

    it = iter(todo)
    pending: deque = deque()
    with ProcessPoolExecutor(max_workers=workers, mp_context=_context()) as pool:
        while True:
            while len(pending) < AHEAD * workers:
                chunk = list(islice(it, CHUNK))
                if not chunk:
                    break
                pending.append(pool.submit(_check_chunk, chunk, opts))
            if not pending:
                return
            yield from pending.popleft().result()


def _context() -> Any:
    """Fork where it is safe (Linux, and this process runs one thread): the workers start at once, with the
    modules already imported. Otherwise spawn: slower to start, the same output."""
    import multiprocessing

    if sys.platform.startswith("linux") and threading.active_count() == 1:
        return multiprocessing.get_context("fork")
    return multiprocessing.get_context("spawn")


__all__ = ["FORMAT", "Options", "Outcome", "Source", "check_scene", "check_source", "label_width", "render",
           "run", "scene_files", "sources", "table_head"]
