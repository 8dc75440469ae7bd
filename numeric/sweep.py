"""Sweeps: a claim checked on many generated scenes, in parallel, with byte-identical output for a seed.

    mvrank sweep CLAIM --scenes N --seed S [--workers W] [--executor local|dask] [--dps D | --float] [--out F]

A claim is a statement id with the scene kinds it speaks about (`CLAIMS`). Scene i of a sweep is
`generate(kind_i, seed_i, m_i, **params_i)` with the kind cycling through the claim's kinds, m cycling through
the kind's allowed views and, for the near families, k cycling through 1…60; seed_i = S·10⁹ + i. Each scene's
rank is decided (exactly by default) and compared with Theorem 1's bounds and with the construction:

- a **counterexample** is a corresponding scene whose rank lies outside the bounds of Theorem 1 (eqs. 51/52),
  or a mismatched or moved scene (built with a rank above the bound) whose rank does not exceed the bound
  (Remark 2 says mismatches violate the rank condition);
- an **unexpected** scene is one whose decided rank differs from the rank its construction guarantees (a bug
  in a generator, or, for `--dps`/`--float`, a wrong decision).
Both are written to the JSON with everything needed to rebuild them (kind, seed, m, params, the scene file).

Work is cut into chunks of scene indices and handed to a `concurrent.futures` executor (a process pool, or a
`dask.distributed` client's executor); results are put back in index order, so any number of workers gives
the same JSON.

The JSON (`FORMAT`, ``mvrank-sweep/1``) is described by ``sweep.schema.json`` beside this module
(``mvrank.schemas.validator("mvrank.numeric", "sweep.schema.json")``).
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable
from concurrent.futures import Executor, Future
from dataclasses import dataclass
from typing import Any

from mvrank.numeric.scenes import KINDS, MAX_VIEWS, all_kinds, generate
from mvrank.numeric.verdict import rank_verdict
from mvrank.output import table as text_table
from mvrank.theorem import instance_name, theorem_case

FORMAT = "mvrank-sweep/1"  # schema: mvrank.schemas.OUTPUTS
VERDICTS = ("holds", "violated", "degenerate", "undecided")
CHUNK = 250
SEED_STRIDE = 10**9
NEAR_K = 60


@dataclass(frozen=True)
class Claim:
    id: str
    text: str
    kinds: Callable[[str, Any], bool]  # (kind, a sample scene) → does the claim speak about this kind?


def _instance(name: str) -> Callable[[str, Any], bool]:
    return lambda kind, scene: instance_name(scene.pattern) == name


def _named(*kinds: str) -> Callable[[str, Any], bool]:
    return lambda kind, scene: kind in kinds


CLAIMS: dict[str, Claim] = {c.id: c for c in (
    Claim("theorem-1", "rank(M) lies in [1, 2] (case 51) or [0, 1] (case 52); mismatches exceed it",
          lambda kind, scene: True),
    Claim("lemma-1", "0 ≤ rank(M_p) ≤ 1 (eq. 17)", _instance("M_p")),
    Claim("lemma-2", "0 ≤ rank(M_l) ≤ 1 (eq. 24)", _instance("M_l")),
    Claim("lemma-3", "1 ≤ rank(M_lp) ≤ 2 (eq. 35)", _instance("M_lp")),
    Claim("lemma-4", "0 ≤ rank(M_pl) ≤ 1 (eq. 40)", _instance("M_pl")),
    Claim("corollary-2", "rank(M_p) = 0 exactly for a point on the line of the centres (Fig. 2)",
          _named("point-on-baseline", "near-point-on-baseline", "coincident-centres", "near-coincident-centres")),
    Claim("corollary-4", "rank(M_l) = 0 exactly for a line coplanar with the centres (Fig. 3)",
          _named("line-coplanar-centres", "near-line-coplanar-centres")),
    Claim("corollary-7", "the plane row (53) leaves the bounds of Theorem 1 unchanged",
          lambda kind, scene: scene.plane is not None),
    Claim("remark-1", "features at infinity obey the same bounds",
          _named("points-at-infinity", "lines-at-infinity")),
    Claim("remark-2", "occluded views change nothing; mismatched features violate the bound",
          lambda kind, scene: kind.startswith(("occluded", "mismatched", "moved"))),
)}


def claim_kinds(claim: str) -> list[str]:
    """The kinds a claim is checked on (in the generators' order)."""
    c = CLAIMS[claim]
    out = []
    for kind in all_kinds():
        sample = generate(kind, 0)
        if c.kinds(kind, sample):
            out.append(kind)
    return out


def scene_args(kinds: list[str], seed: int, index: int) -> tuple[str, int, int, dict[str, Any]]:
    """(kind, seed, m, params) of scene `index` of a sweep."""
    kind = kinds[index % len(kinds)]
    spec = KINDS[kind]
    lap = index // len(kinds)
    m = spec.min_m + lap % (MAX_VIEWS - spec.min_m + 1)
    params = {"k": 1 + lap % NEAR_K} if "k" in spec.params else {}
    return kind, seed * SEED_STRIDE + index, m, params


def _precision(dps: int | None, use_float: bool) -> str | int:
    return "float" if use_float else ("exact" if dps is None else dps)


def check_chunk(kinds: list[str], seed: int, start: int, stop: int, dps: int | None, use_float: bool
                ) -> list[dict[str, Any]]:
    """Decide scenes start…stop−1 (the unit of work sent to an executor)."""
    from mvrank.numeric.floatrank import float_matrix

    out = []
    precision = _precision(dps, use_float)
    for index in range(start, stop):
        kind, s, m, params = scene_args(kinds, seed, index)
        scene = generate(kind, s, m, **params)
        if precision == "float":
            M, scale = float_matrix(scene.d1, scene.rows, scene.motions, scene.plane)
        else:
            M, scale = scene.matrix(), None
        v = rank_verdict(M, scene.pattern, precision, scale)
        case = theorem_case(scene.pattern)
        corresponding = scene.expected_rank <= case.upper  # mismatched and moved scenes are built above it
        certain = precision == "exact" or v.evidence.extra.get("certified", False)
        if v.rank is None or not certain:  # an uncertified decision that disagrees is "unexpected", not a
            counter = False  # counterexample to the paper
        elif not corresponding:
            counter = v.rank <= case.upper
        else:
            counter = not case.lower <= v.rank <= case.upper
        unexpected = v.rank is not None and v.rank != scene.expected_rank
        record = {"index": index, "kind": kind, "verdict": v.verdict}
        if counter or unexpected:
            record.update({"seed": s, "m": m, "params": params, "rank": v.rank, "expected_rank": scene.expected_rank,
                           "bounds": [case.lower, case.upper], "counterexample": counter, "unexpected": unexpected,
                           "scene": scene.to_json()})
        out.append(record)
    return out


def _chunks(n: int) -> list[tuple[int, int]]:
    return [(a, min(a + CHUNK, n)) for a in range(0, n, CHUNK)]


def run_sweep(claim: str, scenes: int, seed: int, workers: int = 1, executor: str = "local",
              dps: int | None = None, use_float: bool = False, progress: Callable[[Iterable], Iterable] | None = None
              ) -> dict[str, Any]:
    """Run the sweep and return its JSON-ready result (independent of `workers` and `executor`)."""
    if claim not in CLAIMS:
        raise ValueError(f"unknown claim {claim!r}; choose one of {', '.join(CLAIMS)}")
    kinds = claim_kinds(claim)
    chunks = _chunks(scenes)
    results: dict[int, list[dict[str, Any]]] = {}
    pool, close = _executor(executor, workers)
    try:
        if pool is None:
            done: Iterable = ((i, check_chunk(kinds, seed, a, b, dps, use_float)) for i, (a, b) in enumerate(chunks))
            for i, res in (progress(done) if progress else done):
                results[i] = res
        else:
            futures: dict[Future, int] = {pool.submit(check_chunk, kinds, seed, a, b, dps, use_float): i
                                          for i, (a, b) in enumerate(chunks)}
            from concurrent.futures import as_completed

            for fut in (progress(as_completed(futures)) if progress else as_completed(futures)):
                results[futures[fut]] = fut.result()
    finally:
        close()
    records = [r for i in range(len(chunks)) for r in results[i]]
    return summarise(claim, seed, scenes, kinds, records, _precision(dps, use_float))


def summarise(claim: str, seed: int, scenes: int, kinds: list[str], records: list[dict[str, Any]],
              precision: str | int) -> dict[str, Any]:
    counts = {k: {"holds": 0, "violated": 0, "degenerate": 0, "undecided": 0, "counterexamples": 0,
                  "unexpected": 0} for k in kinds}
    problems = []
    for r in records:
        c = counts[r["kind"]]
        c[r["verdict"]] += 1
        if "scene" in r:
            c["counterexamples"] += r["counterexample"]
            c["unexpected"] += r["unexpected"]
            problems.append(r)
    return {"format": FORMAT, "claim": claim, "statement": CLAIMS[claim].text, "seed": seed,
            "scenes": scenes, "precision": precision, "kinds": kinds, "counts": counts,
            "counterexamples": sum(c["counterexamples"] for c in counts.values()),
            "unexpected": sum(c["unexpected"] for c in counts.values()), "problems": problems}


def _executor(kind: str, workers: int) -> tuple[Executor | None, Callable[[], None]]:
    if kind == "local":
        if workers <= 1:
            return None, lambda: None
        from concurrent.futures import ProcessPoolExecutor

        pool = ProcessPoolExecutor(max_workers=workers)
        return pool, lambda: pool.shutdown(wait=True)
    if kind == "dask":
        try:
            from dask.distributed import Client
        except ImportError:
            raise ValueError("--executor dask needs dask.distributed: pip install 'mvrank[dask]'") from None
        client = Client(n_workers=max(1, workers), threads_per_worker=1, processes=True, dashboard_address=None)
        return client.get_executor(), client.close
    raise ValueError(f"unknown executor {kind!r}; choose local or dask")


def default_out(claim: str, seed: int) -> str:
    """The file `mvrank sweep` writes without ``--out`` (in the current folder)."""
    return f"sweep-{claim}-seed{seed}.json"


def render_json(result: dict[str, Any]) -> str:
    return json.dumps(result, indent=1, sort_keys=True, ensure_ascii=False) + "\n"


def table(result: dict[str, Any]) -> str:
    """A title line, then the verdicts, counterexamples and unexpected scenes per kind and in total."""
    head = ["kind", *VERDICTS, "counterexamples", "unexpected"]
    rows = [[k, *(str(result["counts"][k][h]) for h in head[1:])] for k in result["kinds"]]
    total = ["total", *(str(sum(result["counts"][k][h] for k in result["kinds"])) for h in head[1:])]
    rows.append(total)
    title = (f"{result['claim']}: {result['statement']} — {result['scenes']} scenes, seed {result['seed']}, "
             f"precision {result['precision']}")
    return title + "\n" + text_table(head, rows, right=range(1, len(head)))
