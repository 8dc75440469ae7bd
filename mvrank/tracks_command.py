"""``mvrank tracks DIR|SCENE ... [--noise-px S] [--alpha A] [--detect-px D] [--seed S] [--no-twins]
[--min-views N] [--json FILE] [--plot FILE.png]``: every track of measured data under the noise verdict.

A DIR is an Oxford VGG data set (`mvrank.vgg`), or a folder holding such sets (``vgg-*``); a SCENE is a scene
file or a JSON Lines file of scenes (``mvrank import vgg DIR --out FILE.jsonl`` writes one). Each point track and
each line track seen in at least ``--min-views`` views becomes a scene (M_p, M_l: `mvrank.vgg`), and each gets
the verdict of `mvrank.numeric.measured` (holds / violated / undecided under S pixels of noise). For a data set,
every true track also gets a **mismatched twin** (`mvrank.numeric.twins`: one view's feature replaced by another
track's feature in that view, seeded), so the table says how the verdict treats features that do not correspond:
how many twins are caught (violated or undecided), how many of the decided ones are violated, and the area under
the ROC curve of the statistic −log₁₀ p (true tracks against twins; also over decided tracks only); `LEGEND`
explains the table's columns.
``--json`` writes one JSON object per track (JSON Lines, atomically, always; each tagged ``"format":
"mvrank-tracks/1"`` and described by ``tracks.schema.json`` beside this module), ``--plot`` the ROC curves and the
histogram of the statistic. Exit status 0, or 2 for bad input.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mvrank.errors import InputError
from mvrank.output import progress_bar
from mvrank.output import table as text_table

FORMAT = "mvrank-tracks/1"  # the tag of every line of ``--json FILE`` (schema: mvrank.schemas.OUTPUTS)

#: what the summary table's columns hold (printed above the table and in ``mvrank tracks --help``)
COLUMNS = (
    ("tracks", "true tracks seen in at least --min-views views"),
    ("holds, violated, undecided", "their verdicts under the stated noise"),
    ("viol%", "violated / tracks: false alarms on true tracks"),
    ("twins", "mismatched twins: one view's feature replaced by another track's"),
    ("t-viol, t-undec, t-holds", "the twins' verdicts: violated, undecided, holds"),
    ("caught%", "(t-viol + t-undec) / twins: the twins not passed as holding"),
    ("dec-viol%", "t-viol / (t-viol + t-holds): of the decided twins, those found violated"),
    ("AUC", "area under the ROC curve of the statistic -log10 p, true tracks against twins "
            "(1: every twin scores above every true track; 0.5: chance)"),
    ("AUC-dec", "the same over decided tracks only (undecided ones left out)"),
    ("-", "no twins (scene files have no track indices to swap features between)"),
)
LEGEND = "Columns: " + "; ".join(f"{c} = {m}" for c, m in COLUMNS)


def add_parser(sub: Any) -> None:
    """Add the ``tracks`` subcommand to the subparsers `sub`."""
    p = sub.add_parser(
        "tracks", help="the noise verdict on every track of measured data (with mismatched twins)",
        description="Check every point and line track of an Oxford VGG data set (or of scene files) against the "
                    "rank condition under a stated image noise (mvrank.numeric.measured), together with a "
                    "mismatched twin of each track; print a summary table, optionally JSON per track and a plot.",
        epilog=LEGEND + ". --json FILE: JSON Lines, one object per track tagged \"format\": \"mvrank-tracks/1\" "
               "(JSON Schema: mvrank/tracks.schema.json).")
    p.add_argument("inputs", nargs="+", metavar="DIR|SCENE",
                   help="VGG data set folders, a folder of vgg-* sets, scene files or JSON Lines files of scenes")
    p.add_argument("--noise-px", type=float, default=None, metavar="S",
                   help="image noise: std of each pixel coordinate of a corner or segment endpoint (default 1)")
    p.add_argument("--alpha", type=float, default=None, metavar="A", help="false-alarm level (default 0.001)")
    p.add_argument("--detect-px", type=float, default=None, metavar="D",
                   help="'holds' needs any single mismatch of D pixels to be seen (default 30 x S)")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="seed of the mismatched twins (default 0)")
    p.add_argument("--no-twins", action="store_true", help="check the true tracks only")
    p.add_argument("--min-views", type=int, default=3, metavar="N",
                   help="tracks seen in at least N views (default 3, at least 2)")
    p.add_argument("--json", metavar="FILE",
                   help="write one JSON object per track here (JSON Lines, atomically; format mvrank-tracks/1)")
    p.add_argument("--plot", metavar="FILE.png", help="write the ROC curves and the histogram of the statistic")
    p.set_defaults(run=run)


@dataclass
class Row:
    """One checked track: where it comes from and its `mvrank.numeric.measured.Result`."""

    source: str
    kind: str
    track: int | None
    twin: bool
    scene: str
    result: Any
    replaced_view: int | None = None
    donor: int | None = None

    @property
    def score(self) -> float:
        """−log₁₀ p: large when the features are far from corresponding."""
        return -self.result.log10_p

    def to_json(self) -> dict[str, Any]:
        from mvrank.numeric.measured import report_float

        out = {"format": FORMAT, "source": self.source, "kind": self.kind, "track": self.track, "twin": self.twin,
               "scene": self.scene, "verdict": self.result.verdict, "score": report_float(self.score)}
        if self.twin:
            out.update(replaced_view=self.replaced_view, donor=self.donor)
        out["evidence"] = self.result.to_json()
        return out


# --- inputs -------------------------------------------------------------------------------------------------


def resolve(inputs: Sequence[str]) -> list[tuple[str, Path]]:
    """Each input as ("vgg", folder) or ("scenes", file); a folder of ``vgg-*`` sets gives each set."""
    from mvrank.vgg import find_sets

    out: list[tuple[str, Path]] = []
    for arg in inputs:
        path = Path(arg)
        if path.is_dir():
            if any(path.glob("*nview-corners")):
                out.append(("vgg", path))
                continue
            sets = find_sets(path)
            if not sets:
                raise InputError(arg, "a folder with neither VGG data (nview-corners) nor vgg-* data sets")
            out += [("vgg", s) for s in sets]
        elif path.is_file():
            out.append(("scenes", path))
        else:
            raise InputError(arg, "no such file or folder")
    return out


def _track(doc: dict[str, Any]) -> Any:
    from mvrank.numeric.measured import track_of_scene
    from mvrank.scene import parse_scene

    return track_of_scene(parse_scene(json.dumps(doc)))


def check_set(folder: Path, model: Any, seed: int, min_views: int, twins: bool, step: Any = None) -> list[Row]:
    """Every track of one VGG set seen in ≥ `min_views` views, and (`twins`) its mismatched twin, checked."""
    import numpy as np

    from mvrank.numeric.measured import fit
    from mvrank.numeric.twins import mismatched_twins
    from mvrank.vgg import line_scene, load_vgg, point_scene, seen_counts

    ds = load_vgg(folder)
    rows: list[Row] = []
    for kind, tracks, make in (("points", ds.point_tracks, point_scene), ("lines", ds.line_tracks, line_scene)):
        chosen = [int(t) for t in np.flatnonzero(seen_counts(tracks) >= min_views)]
        if not chosen:
            continue
        docs = [make(ds, t) for t in chosen]
        results = fit([_track(d) for d in docs], model)
        rows += [Row(ds.name, kind, t, False, d["name"], r) for t, d, r in zip(chosen, docs, results, strict=True)]
        if step:
            step()
        if not twins:
            continue
        twin_rows, view, donor = mismatched_twins(tracks, seed, min_views)
        made = [t for t in chosen if donor[t] >= 0]
        docs = [make(ds, t, twin_rows, donor=int(donor[t])) for t in made]
        results = fit([_track(d) for d in docs], model)
        rows += [Row(ds.name, kind, t, True, d["name"], r, int(view[t]), int(donor[t]))
                 for t, d, r in zip(made, docs, results, strict=True)]
        if step:
            step()
    return rows


def check_scenes(path: Path, model: Any) -> list[Row]:
    """Every scene of a scene file or JSON Lines file, checked (no twins: their features have no indices)."""
    from mvrank import checking
    from mvrank.numeric.measured import fit, track_of_scene
    from mvrank.scene import load_scene, parse_scene
    from mvrank.theorem import instance_name

    tracks, names, kinds = [], [], []
    for src in checking.sources(checking.scene_files([str(path)])):
        if src.error is not None:
            raise InputError(src.label, src.error)
        try:
            scene = load_scene(src.path) if src.text is None else parse_scene(src.text, field="line")
            track = None if scene.exact else track_of_scene(scene)
        except InputError as exc:
            raise InputError(f"{src.label}: {exc.field}", exc.message) from None
        if track is None:
            raise InputError(src.label, "an exact scene: its rank is decided exactly by mvrank check, and the noise "
                                        "model is for measured (float) data")
        tracks.append(track)
        names.append(scene.name or src.label)
        name = instance_name(scene.pattern)
        kinds.append({"M_p": "points", "M_l": "lines"}.get(name, name))
    results = fit(tracks, model)
    return [Row(str(path), k, None, False, n, r) for k, n, r in zip(kinds, names, results, strict=True)]


# --- the summary ------------------------------------------------------------------------------------------


def auc(true_scores: Sequence[float], twin_scores: Sequence[float]) -> float | None:
    """P(a twin scores above a true track) + ½ P(tie): the area under the ROC curve (None if a side is empty)."""
    import numpy as np

    a = np.sort(np.asarray(true_scores, dtype=float))
    b = np.asarray(twin_scores, dtype=float)
    if not len(a) or not len(b):
        return None
    left = np.searchsorted(a, b, side="left")
    right = np.searchsorted(a, b, side="right")
    return float(np.sum(left + 0.5 * (right - left)) / (len(a) * len(b)))


def summarise(rows: Iterable[Row]) -> list[dict[str, Any]]:
    """Per source and kind: counts of verdicts of true tracks and twins, rates and AUCs."""
    groups: dict[tuple[str, str], list[Row]] = {}
    for r in rows:
        groups.setdefault((r.source, r.kind), []).append(r)
    out = []
    for (source, kind), members in groups.items():
        true = [r for r in members if not r.twin]
        twin = [r for r in members if r.twin]

        def count(rs: list[Row], v: str) -> int:
            return sum(r.result.verdict == v for r in rs)

        s: dict[str, Any] = {"source": source, "kind": kind, "tracks": len(true),
                             **{v: count(true, v) for v in ("holds", "violated", "undecided")}}
        s["violated_rate"] = s["violated"] / len(true) if true else None
        if twin:
            tw = {v: count(twin, v) for v in ("holds", "violated", "undecided")}
            decided = tw["holds"] + tw["violated"]
            s["twins"] = {"count": len(twin), **tw,
                          "caught_rate": (tw["violated"] + tw["undecided"]) / len(twin),
                          "decided_violated_rate": tw["violated"] / decided if decided else None,
                          "auc": auc([r.score for r in true], [r.score for r in twin]),
                          "auc_decided": auc([r.score for r in true if r.result.verdict != "undecided"],
                                             [r.score for r in twin if r.result.verdict != "undecided"])}
        out.append(s)
    return out


def _pct(x: float | None) -> str:
    return "-" if x is None else f"{100 * x:.1f}"


def _num(x: float | None) -> str:
    return "-" if x is None else f"{x:.4f}"


def table(summary: Sequence[dict[str, Any]], legend: bool = True) -> str:
    """The summary as a table (columns never run together), under the `LEGEND` of its columns."""
    head = ["source", "kind", "tracks", "holds", "violated", "undecided", "viol%", "twins", "t-viol", "t-undec",
            "t-holds", "caught%", "dec-viol%", "AUC", "AUC-dec"]
    lines = []
    for s in summary:
        tw = s.get("twins")
        cells = [Path(s["source"]).name, s["kind"], str(s["tracks"]), str(s["holds"]), str(s["violated"]),
                 str(s["undecided"]), _pct(s["violated_rate"])]
        if tw:
            cells += [str(tw["count"]), str(tw["violated"]), str(tw["undecided"]), str(tw["holds"]),
                      _pct(tw["caught_rate"]), _pct(tw["decided_violated_rate"]), _num(tw["auc"]),
                      _num(tw["auc_decided"])]
        else:
            cells += ["-"] * 8
        lines.append(cells)
    text = text_table(head, lines, right=range(2, len(head)))
    if not legend:
        return text
    width = max(len(c) for c, _ in COLUMNS)
    return "\n".join(f"{c.ljust(width)}  {m}" for c, m in COLUMNS) + "\n\n" + text


def plot(rows: Sequence[Row], path: str, alpha: float) -> None:
    """ROC curves (true tracks vs twins, per source and kind) and the histogram of −log₁₀ p, to a PNG."""
    import math

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, (roc, hist) = plt.subplots(1, 2, figsize=(13, 5.5))
    groups: dict[tuple[str, str], list[Row]] = {}
    for r in rows:
        groups.setdefault((r.source, r.kind), []).append(r)
    for (source, kind), members in sorted(groups.items()):
        a = np.array([r.score for r in members if not r.twin])
        b = np.array([r.score for r in members if r.twin])
        if not len(a) or not len(b):
            continue
        cuts = np.unique(np.concatenate([a, b, [np.inf]]))[::-1]
        fpr = [np.mean(a >= c) for c in cuts]
        tpr = [np.mean(b >= c) for c in cuts]
        roc.plot(fpr, tpr, "-" if kind == "points" else "--", lw=1.2,
                 label=f"{Path(source).name} {kind} (AUC {auc(a, b):.3f})")
    roc.set_xscale("symlog", linthresh=1e-2)
    roc.set(xlabel="true tracks above the cut (false alarms)", ylabel="twins above the cut (caught)",
            title="ROC of −log10 p: true tracks vs mismatched twins")
    roc.legend(fontsize=6.5, loc="lower right")
    clip = 400.0
    true_s = np.clip([r.score for r in rows if not r.twin], 1e-4, clip)
    twin_s = np.clip([r.score for r in rows if r.twin], 1e-4, clip)
    bins = np.logspace(-4, math.log10(clip), 60)
    hist.hist(true_s, bins=bins, alpha=0.6, label=f"true tracks ({len(true_s)})")
    if len(twin_s):
        hist.hist(twin_s, bins=bins, alpha=0.6, label=f"mismatched twins ({len(twin_s)})")
    hist.axvline(-math.log10(alpha), color="k", lw=1, ls=":", label=f"−log10 α (α = {alpha:g})")
    hist.set_xscale("log")
    hist.set(xlabel=f"−log10 p (clipped to [1e-4, {clip:g}])", ylabel="tracks", title="the statistic")
    hist.legend(fontsize=8)
    fig.suptitle("mvrank tracks: the rank condition under a stated image noise (mvrank.numeric.measured)")
    fig.tight_layout()
    tmp = f"{path}.tmp-{os.getpid()}.png"
    try:
        fig.savefig(tmp, dpi=110, metadata={"Title": "ROC of the noise verdict's statistic and its histogram",
                                            "Description": "Left: ROC curves of -log10 p, true tracks against "
                                                           "mismatched twins, per data set and feature kind. "
                                                           "Right: histogram of -log10 p for both."})
        os.replace(tmp, path)
    finally:
        plt.close(fig)
        if os.path.exists(tmp):
            os.remove(tmp)


# --- the command ------------------------------------------------------------------------------------------


def run(args: argparse.Namespace) -> int:
    """Run ``mvrank tracks``; returns the exit status."""
    from mvrank.numeric.measured import NoiseModel
    from mvrank.output import atomic_writer

    if args.min_views < 2:
        print("mvrank tracks: --min-views must be at least 2", file=sys.stderr)
        return 2
    try:
        model = NoiseModel.from_options(args.noise_px, args.alpha, args.detect_px)
    except ValueError as exc:
        print(f"mvrank tracks: {exc}", file=sys.stderr)
        return 2
    if args.plot:
        try:
            import matplotlib  # noqa: F401
        except ImportError:
            print("mvrank tracks: --plot needs matplotlib: pip install 'mvrank[plots]'", file=sys.stderr)
            return 2
    start = time.perf_counter()
    try:
        todo = resolve(args.inputs)
        print(f"mvrank tracks: {len(todo)} input(s), noise {model.noise_px:g} px, alpha {model.alpha:g}, detect "
              f"{model.detect:g} px, twins seed {args.seed}" + (" (no twins)" if args.no_twins else ""),
              file=sys.stderr)
        bar = _bar(sum(2 * (1 if args.no_twins else 2) for kind, _ in todo if kind == "vgg")
                   + sum(1 for kind, _ in todo if kind == "scenes"))
        rows: list[Row] = []
        for kind, path in todo:
            if bar is not None:
                bar.set_postfix_str(path.name)
            if kind == "vgg":
                rows += check_set(path, model, args.seed, args.min_views, not args.no_twins,
                                  None if bar is None else lambda: bar.update(1))
            else:
                rows += check_scenes(path, model)
                if bar is not None:
                    bar.update(1)
        if bar is not None:
            bar.close()
    except InputError as exc:
        print(f"mvrank tracks: {exc}", file=sys.stderr)
        return 2
    summary = summarise(rows)
    print(table(summary))
    seconds = time.perf_counter() - start
    print(f"mvrank tracks: {len(rows)} tracks checked in {seconds:.1f} s", file=sys.stderr)
    if args.json:
        with atomic_writer(args.json) as fh:
            for r in rows:
                fh.write(json.dumps(r.to_json(), ensure_ascii=False) + "\n")
        print(f"wrote {args.json}: {len(rows)} tracks", file=sys.stderr)
    if args.plot:
        plot(rows, args.plot, model.alpha)
        print(f"wrote {args.plot}", file=sys.stderr)
    return 0


def _bar(total: int) -> Any:
    """A progress bar on a terminal (`mvrank.output.progress_bar`), None otherwise."""
    from mvrank.output import show_progress

    return progress_bar(total=total, desc="tracks", unit="batch") if show_progress() else None


__all__ = ["COLUMNS", "FORMAT", "LEGEND", "Row", "add_parser", "auc", "check_scenes", "check_set", "plot",
           "resolve", "run", "summarise", "table"]
