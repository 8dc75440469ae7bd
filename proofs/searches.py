"""Searches shared by the statement modules: a claim's concrete predicate on seeded exact instances.

`rank_search` evaluates a symbolic matrix (built by the one M) at exact random points of its configuration
and checks a rank predicate; `vanish_search` does the same for polynomials that a claim says vanish. Both
are `mvrank.proofs.kernel.Search` steps: they refute (with the instance as the counterexample) or report
that none was found, and never count as a proof.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Sequence
from typing import Any

from mvrank.linalg import Matrix
from mvrank.proofs.configurations import random_point, values
from mvrank.proofs.kernel import Ring, Search, evaluate, exact_rank

Sampler = Callable[[Ring, random.Random], dict[str, Any]]
Built = tuple[Ring, dict[str, Matrix]]


def generic(ring: Ring, rng: random.Random) -> dict[str, Any]:
    return random_point(ring, rng)


def rank_search(text: str, build: Callable[[int], Built], views: Sequence[int],
                predicate: Callable[[dict[str, int], int], bool], trials: int, seed: int,
                sampler: Sampler = generic) -> Search:
    """`build(m)` → (ring, {name: matrix}); each trial picks m from `views`, a point from `sampler`, and checks
    `predicate({name: exact rank}, m)`."""
    cache: dict[int, Built] = {}

    def instance(rng: random.Random) -> tuple[bool, dict[str, Any]]:
        m = views[rng.randrange(len(views))]
        if m not in cache:
            cache[m] = build(m)
        ring, mats = cache[m]
        point = sampler(ring, rng)
        evaluated = {name: evaluate(M, ring, point) for name, M in mats.items()}
        ranks = {name: exact_rank(E) for name, E in evaluated.items()}
        record = {"m": m, "ranks": ranks, "point": {k: str(v) for k, v in sorted(point.items())},
                  "matrices": {name: values(E) for name, E in evaluated.items()}}
        return predicate(ranks, m), record

    return Search(text, instance, trials, seed)


def vanish_search(text: str, build: Callable[[int], tuple[Ring, dict[str, Any]]], views: Sequence[int], trials: int,
                  seed: int, sampler: Sampler = generic) -> Search:
    """`build(m)` → (ring, {name: polynomial}) of polynomials claimed to vanish on the configuration."""
    cache: dict[int, tuple[Ring, dict[str, Any]]] = {}

    def instance(rng: random.Random) -> tuple[bool, dict[str, Any]]:
        m = views[rng.randrange(len(views))]
        if m not in cache:
            cache[m] = build(m)
        ring, polys = cache[m]
        point = sampler(ring, rng)
        vals = {name: evaluate([[p]], ring, point)[0][0] for name, p in polys.items()}
        bad = {name: str(v) for name, v in vals.items() if v != 0}
        return not bad, {"m": m, "nonzero": bad, "point": {k: str(v) for k, v in sorted(point.items())}}

    return Search(text, instance, trials, seed)
