"""Section 7.1's simulation (numeric/section7.py) and `mvrank reproduce section-7`."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from mvrank.cli import main
from mvrank.numeric import section7 as s7


def test_the_scene_is_the_papers():
    sc = s7.paper_scene()
    assert sc.corners.shape == (32, 3) and len(sc.edges) == 48
    assert sc.corners[:, 2].min() == pytest.approx(75.0) and sc.corners[:, 2].max() == pytest.approx(350.0)
    assert np.abs(sc.images()[..., :2]).max() * s7.FOCAL_PX <= 250.0  # every corner in every 500 × 500 image
    edges = [np.linalg.norm(sc.corners[a] - sc.corners[b]) for a, b in sc.edges]
    assert sorted(set(np.round(edges, 9))) == [30.0, 40.0, 60.0, 80.0]
    assert all(len(ks) == 3 for ks in sc.incidence)  # three edges through every corner
    for (R, T), (_, axis, deg, t_axis, units) in zip(sc.motions, s7.MOTIONS, strict=True):
        assert s7.rotation_error(np.eye(3), R) == pytest.approx(abs(deg))
        assert T[t_axis] == units and np.count_nonzero(T) == 1
        assert np.allclose(R @ np.eye(3)["XYZ".index(axis)], np.eye(3)["XYZ".index(axis)])  # about that axis
    # the coimages contain both corner images
    x, l = sc.images(), sc.coimages()
    for k, (a, b) in enumerate(sc.edges):
        assert abs(l[2, k] @ x[2, a]) <= 1e-15 and abs(l[2, k] @ x[2, b]) <= 1e-15


def test_error_measures():
    R = s7.rotation("Z", 30.0)
    assert s7.rotation_error(np.eye(3), R) == pytest.approx(30.0)
    assert s7.rotation_error(R, R) == 0.0
    assert s7.translation_error(np.array([1.0, 0, 0]), np.array([1.0, 1.0, 0])) == pytest.approx(45.0)
    assert s7.translation_error(np.array([1.0, 0, 0]), np.array([-2.0, 0, 0])) == pytest.approx(180.0)
    assert s7.structure_error(np.array([3.0, 4.0]), np.array([3.0, 4.0])) == 0.0
    assert s7.structure_error(np.array([3.0, 4.0]), np.array([3.0, 5.0])) == pytest.approx(20.0)


def test_noise_model():
    sc = s7.paper_scene()
    rng = np.random.default_rng(0)
    f = s7.observe(sc, 2.0, 0.5, rng)
    d = (f.points[..., :2] - sc.images()[..., :2]) * s7.FOCAL_PX
    assert np.std(d) == pytest.approx(2.0, rel=0.1) and abs(np.mean(d)) < 0.2
    angles = np.degrees(np.arccos(np.clip(np.abs(np.sum(f.lines * sc.coimages(), axis=-1)), 0, 1)))
    assert np.sqrt(np.mean(angles**2)) == pytest.approx(0.5, rel=0.15)
    assert np.allclose(np.linalg.norm(f.lines, axis=-1), 1.0)
    clean = s7.observe(sc, 0.0, 0.0, rng)
    assert np.array_equal(clean.points, sc.images())


def test_noise_free_trials_recover_everything():
    """The issue's requirement: with no noise every method recovers R, T and α to 1e-9."""
    for index in range(3):
        rec = s7.trial(0, 0, index)
        for name in s7.METHODS:
            r = rec["methods"][name]
            assert "failed" not in r, (name, r)
            assert max(r["rotation"]) <= 1e-9 and max(r["translation"]) <= 1e-9 and r["structure"] <= 1e-9, name


def test_noise_free_estimates_themselves_are_exact():
    from mvrank.numeric.reconstruct import algorithm_1

    sc = s7.paper_scene()
    f = s7.observe(sc, 0.0, 0.0, np.random.default_rng(0))
    for lines in (False, True):
        r = algorithm_1(f, lines=lines)
        for (R, T), (Rh, Th) in zip(sc.motions, r.motions, strict=True):
            assert np.abs(R - Rh).max() <= 1e-9 and np.abs(T / sc.corners[0, 2] - Th).max() <= 1e-9
        assert np.abs(r.depths - sc.depths).max() <= 1e-9


def test_noise_increases_the_errors_and_methods_are_ordered_at_one_pixel():
    records = s7.trials(3, [(1, t) for t in range(12)] + [(5, t) for t in range(12)])
    med = {(lv, name): np.median(s7.series(records, name, "rotation", 0, level=lv))
           for lv in (1, 5) for name in s7.METHODS}
    for name in s7.METHODS:
        assert med[(5, name)] > med[(1, name)] > 0
    assert med[(1, "bundle")] < med[(1, "eight-point")]  # the nonlinear refinement beats its linear start


def test_trials_are_deterministic_and_independent_of_chunking():
    a = s7.run(2, seed=5, levels=(0.0, 2.0), chunk=1)
    b = s7.run(2, seed=5, levels=(0.0, 2.0), chunk=25)
    assert json.dumps(a) == json.dumps(b)
    c = s7.run(2, seed=6, levels=(0.0, 2.0))
    assert json.dumps(a) != json.dumps(c)
    assert [(r["level"], r["trial"]) for r in a] == [(0, 0), (0, 1), (1, 0), (1, 1)]


def test_summary_counts_failures_and_quartiles():
    records = [{"level": 0, "trial": t, "point_px": 1.0, "line_deg": 0.2,
                "methods": {"points": {"rotation": [float(t), 0, 0], "translation": [0, 0, 0], "structure": 1.0,
                                       "converged": t != 2} if t != 3 else {"failed": "x"}}} for t in range(5)]
    s = s7.summary(records, levels=(1.0,), methods=("points",))["points"][0]
    assert s["trials"] == 5 and s["failed"] == 1 and s["unconverged"] == 1
    assert s["rotation-1-2"] == {"q1": 0.75, "median": 1.5, "q3": 2.5}


def test_run_rejects_bad_arguments():
    with pytest.raises(ValueError, match="trials"):
        s7.run(0)
    with pytest.raises(ValueError, match="workers"):
        s7.run(1, workers=0)
    with pytest.raises(ValueError, match="unknown method"):
        s7.trial(0, 0, 0, methods=("ransac",))


# --- the command -------------------------------------------------------------------------------------------------


def test_reproduce_writes_json_and_figures(tmp_path, capsys):
    out = tmp_path / "s7"
    assert main(["reproduce", "section-7", "--trials", "2", "--seed", "4", "--out", str(out), "--quiet"]) == 0
    printed = capsys.readouterr().out
    assert "seed 4" in printed and "mixed" in printed and "bundle" in printed
    doc = json.loads((out / "section-7.json").read_text())
    assert doc["format"] == "mvrank-section-7/1" and doc["seed"] == 4 and doc["trials"] == 2
    assert len(doc["records"]) == 2 * len(s7.LEVELS_PX)
    assert doc["setup"]["depth_range"] == [75.0, 350.0]
    for name in s7.METHODS:
        assert len(doc["summary"][name]) == len(s7.LEVELS_PX)
    for png in ("views.png", "motion.png", "structure.png"):
        data = (out / png).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000


def test_reproduce_is_the_same_for_any_number_of_workers(tmp_path):
    texts = []
    for w in (1, 2):
        out = tmp_path / f"w{w}"
        assert main(["reproduce", "section-7", "--trials", "2", "--workers", str(w), "--out", str(out), "--quiet",
                     "--no-plots"]) == 0
        texts.append((out / "section-7.json").read_bytes())
    assert texts[0] == texts[1]


def test_reproduce_line_noise_option(tmp_path):
    out = tmp_path / "half"
    assert main(["reproduce", "section-7", "--trials", "1", "--line-noise", "0.5", "--out", str(out), "--quiet",
                 "--no-plots"]) == 0
    doc = json.loads((out / "section-7.json").read_text())
    assert doc["line_deg_at_5px"] == 0.5
    assert math.isclose(doc["records"][-1]["line_deg"], 0.5)


@pytest.mark.parametrize("args,message", [
    (["--trials", "0"], "--trials must be at least 1"),
    (["--workers", "0"], "--workers must be at least 1"),
    (["--line-noise", "-1"], "--line-noise"),
])
def test_reproduce_bad_usage(tmp_path, capsys, args, message):
    assert main(["reproduce", "section-7", "--out", str(tmp_path / "x"), *args]) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


def test_reproduce_refuses_a_file_as_out(tmp_path, capsys):
    target = tmp_path / "file"
    target.write_text("keep")
    assert main(["reproduce", "section-7", "--trials", "1", "--out", str(target)]) == 2
    assert "not a folder" in capsys.readouterr().err and target.read_text() == "keep"


def test_reproduce_unknown_experiment(capsys):
    with pytest.raises(SystemExit) as info:
        main(["reproduce", "section-8"])
    assert info.value.code == 2


# --- the verdict on the claims (proofs/section_7.py) -----------------------------------------------------------


def _records(better: str, worse: str, trials: int = 30, converged: bool = True) -> tuple[dict, ...]:
    """Synthetic records: `better` has half the error of `worse` in every estimate, with noise."""
    rng = np.random.default_rng(0)
    out = []
    for lv in range(len(s7.LEVELS_PX)):
        for t in range(trials):
            base = rng.uniform(1, 2, 7) * (lv + 1)
            rec = {}
            for name in s7.METHODS:
                f = 0.5 if name == better else 1.0 if name == worse else 1.5
                v = base * f
                rec[name] = {"rotation": list(v[:3]), "translation": list(v[3:6]), "structure": float(v[6]),
                             "converged": converged}
            out.append({"level": lv, "trial": t, "methods": rec})
    return tuple(out)


@pytest.mark.parametrize("better,worse,holds", [("mixed", "points", True), ("points", "mixed", False)])
def test_mixed_improves_says_what_the_numbers_say(monkeypatch, better, worse, holds):
    from mvrank.proofs import section_7
    from mvrank.proofs.claims import Size

    monkeypatch.setattr(section_7, "measured", lambda trials, seed: _records(better, worse))
    ok, detail, data = section_7.mixed_improves_measure(Size(quick=True))
    assert ok is holds
    assert ("in 35 of 35" in detail) is holds and len(data["mixed_vs_points"]) == 35
    if holds:
        assert all(r["p"] < 0.05 and r["ratio"] == pytest.approx(0.5) for r in data["mixed_vs_points"])


@pytest.mark.parametrize("converged,holds", [(True, True), (False, False)])
def test_converges_needs_the_stopping_rule_and_a_better_estimate(monkeypatch, converged, holds):
    from mvrank.proofs import section_7
    from mvrank.proofs.claims import Size

    # the iterative variants beat the eight-point start (factor 1.5 for the others, 0.5 for "mixed")
    monkeypatch.setattr(section_7, "measured", lambda trials, seed: _records("mixed", "points", converged=converged))
    ok, _detail, data = section_7.converges_measure(Size(quick=True))
    assert ok is holds
    assert data["converged"] == {"points": float(converged), "mixed": float(converged)}


def test_converges_fails_when_the_start_is_better(monkeypatch):
    from mvrank.proofs import section_7
    from mvrank.proofs.claims import Size

    monkeypatch.setattr(section_7, "measured", lambda trials, seed: _records("eight-point", "points"))
    ok, detail, _ = section_7.converges_measure(Size(quick=True))
    assert not ok and "0 of 14 (points only)" in detail


def test_experiment_steps_decide_reproduced_or_not():
    from mvrank.proofs import verify
    from mvrank.proofs.claims import Claim, Size, Statement
    from mvrank.proofs.kernel import Experiment

    for holds, status in ((True, "reproduced"), (False, "not-reproduced")):
        claim = Claim("section-7/x", "c", "q", "r", (),
                      evidence=lambda size, h=holds: [Experiment("e", lambda: (h, "the numbers", {"summary": "s"}))])
        records, _ = verify.check(claim, Size(quick=True))
        assert [r.refutes for r in records] == [False] and records[0].ok is holds
        result = verify.ClaimResult(Statement("section-7", "t", "q", (claim,)), claim, records, 0.0)
        got, reason = verify.decide(result, {})
        assert got == status and "the numbers" in reason
        result.status, result.reason = got, reason
        assert verify.summary(result) == "s"
