"""Macaulay2 as a second opinion on the Singular ideal comparisons (`mvrank.symbolic.macaulay2`), and witness checks.

For each question of `mvrank.symbolic.questions.QUESTIONS` (m = 3 and m = 4, generic cameras; m = 4 collinear and
coplanar cameras for the questions of DEGENERATE), every comparison's raw relation and its
relation after each saturation are recomputed in Macaulay2 from the raw generators and must equal Singular's.

Witnesses, without a CAS: wherever a question finds its ideal strictly inside a vanishing ideal (J, J_l, J_lp, J_pl,
J_π), the witness (a generator of the vanishing ideal outside the left ideal) must vanish at exact points of the
variety built directly from random rational points (images Π_iX, coimages (Π_iX) × (Π_iY), lines through the Π_iX,
points of the plane) and must not be the zero polynomial; Macaulay2 must agree that it is not in the left ideal.
m = 4 collinear and coplanar cameras are also checked for points-minors, points-pairs-triples, points-bilinear,
lines-minors and lines-multiview.

Time: Singular's answers and Macaulay2's scripts run two at a time (threads driving subprocesses, one job per
question); every comparison of every question runs, about 2 minutes on a shared 2-core machine (the m = 4
``quadrilinear`` saturations take Macaulay2 about 29 s). ``MVRANK_FAST_IDEALS=1`` leaves out the four slowest m = 4
cases (``inclusion``, ``quadrilinear``, ``lemma-1``, ``lines-paper``) for quick local runs; CI runs them all.
"""

from __future__ import annotations

import os
import random
import time
from concurrent.futures import Future, ThreadPoolExecutor
from fractions import Fraction
from pathlib import Path
from typing import Any

import flint
import pytest
from varieties import rq, value, variety_point, world_point

from mvrank.symbolic import multiview as mv
from mvrank.symbolic.ideals import Comparison, Ideal, Relation, Saturation
from mvrank.symbolic.macaulay2 import m2_comparison_script, m2_path, parse_m2_output, run_m2_comparison
from mvrank.symbolic.questions import QUESTIONS, Answer, ask
from mvrank.symbolic.singular import find_singular

if m2_path() is None:
    pytest.skip("Macaulay2 (M2) not found (apt-get install -y macaulay2)", allow_module_level=True)
if find_singular()[0] is None:
    pytest.skip(find_singular()[1], allow_module_level=True)

SLOW = os.environ.get("MVRANK_FAST_IDEALS", "") in ("", "0")
SLOW_CASES = {(4, "generic", n) for n in ("inclusion", "quadrilinear", "lemma-1", "lines-paper")}
LEFT_OUT: set[tuple[int, str, str, str]] = set()  # comparisons not recomputed (none)
DEGENERATE = ("points-minors", "points-pairs-triples", "points-bilinear", "lines-minors", "lines-multiview")
# comparisons against a vanishing ideal (the right side), by the suffix of their role
VANISHING = (" vs J", " vs J_l", " vs J_lp", " vs J_pl", " vs J_π")
M2_TIMEOUT = 120

Case = tuple[int, str, str]
# the roles of each question's comparisons (as `ask` names them), for selecting the witness cases
_ROLES = {"points-minors": ("I₂(M_p) vs J",), "points-paper": ("(18)+(19) as written vs J",),
          "points-pairs-triples": ("(18)+(19) of all pairs and triples vs J",),
          "points-bilinear": ("2-focals (bilinear) vs J",), "points-focals": ("2,3,4-focals vs J",),
          "points-quadrilinear": ("2+3-focals vs J",), "lines-multiview": ("I₃(N_l) vs J_l",),
          "inclusion": ("I₃(M_lp) vs J_lp",), "point-line-line": ("I₂(M_pl) vs J_pl", "(41) as written vs J_pl"),
          "quadrilinear": ("three-view parts of J_lp vs J_lp",),
          "planar": ("I₂(M_p + plane row) vs J_π", "(45) as written vs J_π")}
CASES: list[Case] = (
    [(m, "generic", n) for m in (3, 4) for n, q in QUESTIONS.items() if q.min_views <= m]
    + [(4, kind, n) for kind in ("collinear", "coplanar") for n in DEGENERATE])


def _param(case: Case) -> Any:
    marks = [pytest.mark.skipif(not SLOW, reason="slow (≈ 5–40 s), left out by MVRANK_FAST_IDEALS=1")] \
        if case in SLOW_CASES else []
    return pytest.param(case, id="-".join(map(str, case)), marks=marks)


def _witness_case(name: str, role: str, cmp: Comparison) -> bool:
    return role.endswith(VANISHING) and cmp.raw.relation == "strictly-contained"


def _job(case: Case) -> dict[str, Any]:
    """Singular's answer to one question, then Macaulay2's relations for each of its comparisons."""
    m, kind, name = case
    start = time.perf_counter()
    ans = ask(name, m, kind)
    out: dict[str, Any] = {"answer": ans, "singular_seconds": time.perf_counter() - start, "m2": {}}
    for role, cmp in ans.comparisons:
        if (*case, role) in LEFT_OUT:
            continue
        members = [cmp.raw.b_not_in_a] if _witness_case(name, role, cmp) and cmp.raw.b_not_in_a else []
        t = time.perf_counter()
        res = run_m2_comparison(cmp, cmp.saturation_objects, timeout=M2_TIMEOUT, members=members)
        out["m2"][role] = {**res, "seconds": time.perf_counter() - t}
    return out


@pytest.fixture(scope="module")
def jobs(request: pytest.FixtureRequest):
    """Futures of `_job` for the selected cases, submitted in test order and run two at a time."""
    here = Path(__file__).resolve()
    wanted: list[Case] = []
    for item in request.session.items:
        spec = getattr(item, "callspec", None)
        if spec is None or Path(str(item.path)).resolve() != here or "case" not in spec.params:
            continue
        case = spec.params["case"]
        if case not in wanted and (SLOW or case not in SLOW_CASES):
            wanted.append(case)
    pool = ThreadPoolExecutor(max_workers=2)
    futures: dict[Case, Future] = {c: pool.submit(_job, c) for c in wanted}
    yield futures
    for f in futures.values():
        f.cancel()
    pool.shutdown(wait=True)


def _result(jobs: dict[Case, Future], case: Case) -> dict[str, Any]:
    if case not in jobs:
        pytest.skip("case not selected")
    return jobs[case].result()


# --- Macaulay2 against Singular ---------------------------------------------------------------------------------


@pytest.mark.parametrize("case", [_param(c) for c in CASES])
def test_macaulay2_agrees_with_singular(jobs, case: Case) -> None:
    res = _result(jobs, case)
    ans: Answer = res["answer"]
    compared = 0
    for role, cmp in ans.comparisons:
        if (*case, role) in LEFT_OUT:
            continue
        assert len(cmp.saturation_objects) == len(cmp.saturated)
        assert [s.label for s in cmp.saturation_objects] == [label for label, _ in cmp.saturated]
        m2 = res["m2"][role]
        singular = {"raw": cmp.raw.relation, "saturated": [rel.relation for _, rel in cmp.saturated]}
        assert {"raw": m2["raw"], "saturated": m2["saturated"]} == singular, \
            f"{case} {role!r}: Macaulay2 and Singular disagree (saturations: {[s for s, _ in cmp.saturated]})"
        compared += 1
    assert compared or not ans.comparisons


# --- witnesses, checked without a CAS --------------------------------------------------------------------------


# the variety whose vanishing ideal is the right side of a role (`varieties.KINDS`; J_π: points of the plane)
_KIND = {" vs J": "points", " vs J_π": "points", " vs J_l": "lines", " vs J_lp": "line-point", " vs J_pl": "point-line"}


def _kind(role: str) -> str:
    return next(k for suffix, k in _KIND.items() if role.endswith(suffix))


def _world_point(rng: random.Random, role: str, facts: dict) -> list:
    """A random rational point of P³ (finite or at infinity); on the plane of the answer for J_π."""
    if role.endswith(" vs J_π"):
        return world_point(rng, plane=[flint.fmpq(Fraction(c).numerator, Fraction(c).denominator)
                                       for c in facts["plane"]])
    return world_point(rng, at_infinity=rng.choice([True, False, False, False]))


WITNESS_CASES = [c for c in CASES if any(role.endswith(VANISHING) for role in _ROLES.get(c[2], ()))]


@pytest.mark.parametrize("case", [_param(c) for c in WITNESS_CASES])
def test_witness_vanishes_on_the_images(jobs, case: Case) -> None:
    res = _result(jobs, case)
    m, kind, name = case
    cams = mv.cameras(kind, m, 0)  # the cameras `ask` used (seed 0)
    rng = random.Random(f"test_ideals_m2:{case}")
    checked = 0
    for role, cmp in res["answer"].comparisons:
        if not _witness_case(name, role, cmp):
            continue
        w = cmp.raw.b_not_in_a
        assert w and any(c != 0 for c in w.values()), f"{case} {role!r}: no nonzero witness"
        ring = cmp.left.ring
        for _ in range(6):  # exact points of the variety (random rational points, finite and at infinity)
            X, Y = _world_point(rng, role, res["answer"].facts), _world_point(rng, role, res["answer"].facts)
            point = variety_point(_kind(role), cams, X, Y, rng)
            assert value(w, ring, point) == 0, f"{case} {role!r}: witness ≠ 0 on the variety, X = {X}"
        # not identically zero: nonzero somewhere in (Q³)^m (a random point, almost surely off the variety)
        assert any(value(w, ring, {n: rq(rng) for n in ring}) != 0 for _ in range(10))
        assert res["m2"][role]["members"] == [False], f"{case} {role!r}: Macaulay2 puts the witness in the left ideal"
        checked += 1
    if not checked:
        pytest.skip(f"{case}: no comparison strictly inside a vanishing ideal (nothing to witness)")


# --- the bridge itself, on a tiny example --------------------------------------------------------------------------


def _tiny() -> tuple[Comparison, list[Saturation]]:
    ring = ("x", "y", "z_1")
    x, y, z = ((1, 0, 0),), ((0, 1, 0),), ((0, 0, 1),)
    one = Fraction(1)
    left = Ideal(ring, ({x[0]: one},), "⟨x⟩")
    right = Ideal(ring, ({x[0]: one}, {y[0]: one}), "⟨x, y⟩")
    sats = [Saturation("⟨y⟩", (Ideal(ring, ({y[0]: one},), "⟨y⟩"),)),
            Saturation("⟨z⟩ then ⟨y⟩", (Ideal(ring, ({z[0]: one},), "⟨z⟩"), Ideal(ring, ({y[0]: one},), "⟨y⟩"))),
            Saturation("⟨x⟩", (Ideal(ring, ({x[0]: one},), "⟨x⟩"),))]
    return Comparison(left, right, Relation("strictly-contained")), sats


def test_tiny_comparison() -> None:
    cmp, sats = _tiny()
    script = m2_comparison_script(cmp, sats)
    assert "mvR = QQ[x, y, zu1];" in script
    # ⟨x⟩ ⊊ ⟨x, y⟩; saturating by ⟨y⟩ makes the right side the unit ideal; by ⟨x⟩ both become the unit ideal
    out = run_m2_comparison(cmp, sats, timeout=M2_TIMEOUT, members=[{(0, 1, 0): Fraction(1)}, {(2, 1, 0): Fraction(3)}])
    assert out == {"raw": "strictly-contained", "saturated": ["strictly-contained", "strictly-contained", "equal"],
                   "members": [False, True]}


def test_output_that_is_incomplete_or_wrong_raises() -> None:
    with pytest.raises(RuntimeError, match="lacks @@sat 1"):
        parse_m2_output("@@raw equal\n@@sat 0 equal\n@@done\n", 2)
    with pytest.raises(RuntimeError, match="unknown relations"):
        parse_m2_output("@@raw same\n@@done\n", 0)
    cmp, _ = _tiny()
    bad = Comparison(cmp.left, Ideal(("a",), ({(1,): Fraction(1)},), "⟨a⟩"), cmp.raw)
    with pytest.raises(ValueError, match="another ring"):
        m2_comparison_script(bad, [])


# --- the ideal steps of `mvrank verify --export-certificates` ---------------------------------------------------


def test_exported_ideal_certificates_recheck_and_catch_tampering(tmp_path) -> None:
    from mvrank.cli import main
    from mvrank.proofs.certificates import check_script

    out = tmp_path / "certs"
    assert main(["verify", "--quick", "--only", "corollary-1/generators", "corollary-3/only-constraints",
                 "--export-certificates", str(out)]) == 0
    scripts = sorted(out.glob("*.ideal-*.m2"))
    assert len(scripts) == 4  # two ideal steps per claim at m = 3
    for path in scripts:
        holds, tail = check_script(str(path), timeout=M2_TIMEOUT)
        assert holds, f"{path.name}: {tail}"
    text = scripts[0].read_text()
    wrong = text.replace('assert(mvRel(mvA, mvB) == "', 'assert(mvRel(mvA, mvB) == "not-', 1)
    assert wrong != text
    tampered = tmp_path / "tampered.m2"
    tampered.write_text(wrong)
    assert not check_script(str(tampered), timeout=M2_TIMEOUT)[0]
