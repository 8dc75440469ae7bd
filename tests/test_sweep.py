"""`mvrank sweep`: deterministic, byte-identical across worker counts, correct tables, reproducible problems."""

import json

import pytest

from mvrank.cli import main
from mvrank.numeric import sweep
from mvrank.numeric.scenes import generate


def test_same_seed_same_bytes_with_one_and_two_workers(tmp_path, capsys):
    outs = []
    for w in (1, 2):
        out = tmp_path / f"w{w}.json"
        assert main(["sweep", "theorem-1", "--scenes", "600", "--seed", "7", "--workers", str(w),
                     "--out", str(out)]) == 0
        outs.append(out.read_bytes())
    assert outs[0] == outs[1]
    result = json.loads(outs[0])
    assert result["scenes"] == 600 and result["counterexamples"] == 0 and result["unexpected"] == 0
    total = sum(sum(v for k, v in c.items() if k in ("holds", "violated", "degenerate", "undecided"))
                for c in result["counts"].values())
    assert total == 600
    out = capsys.readouterr().out
    assert "total" in out and "wrote" in out


def test_counts_match_an_independent_recount():
    kinds = sweep.claim_kinds("lemma-1")
    result = sweep.run_sweep("lemma-1", 300, 3)
    recount = {k: 0 for k in kinds}
    for i in range(300):
        kind, s, m, params = sweep.scene_args(kinds, 3, i)
        scene = generate(kind, s, m, **params)
        assert scene.pattern.d1 == "point"
        recount[kind] += 1
    assert {k: sum(c[v] for v in ("holds", "violated", "degenerate", "undecided"))
            for k, c in result["counts"].items()} == recount


def test_float_sweep_reports_wrong_decisions_as_unexpected_not_as_counterexamples():
    result = sweep.run_sweep("lemma-1", 400, 1, use_float=True)
    assert result["counterexamples"] == 0
    assert result["unexpected"] > 0  # floats cannot see the 1e-k families
    problem = result["problems"][0]
    again = generate(problem["kind"], problem["seed"], problem["m"], **problem["params"])
    assert again.to_json() == problem["scene"]  # every problem is reproducible from its seed


def test_dps_sweep_is_never_wrong():
    result = sweep.run_sweep("theorem-1", 720, 2, dps=50)
    assert result["unexpected"] == 0 and result["counterexamples"] == 0


@pytest.mark.parametrize(("args", "message"), [
    (["sweep", "nonsense", "--scenes", "3"], "unknown claim"),
    (["sweep", "lemma-1", "--scenes", "0"], "--scenes"),
    (["sweep", "lemma-1", "--workers", "0"], "--workers"),
])
def test_sweep_refusals(capsys, tmp_path, args, message):
    assert main([*args, "--out", str(tmp_path / "x.json")]) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "x.json").exists()


def test_written_files_get_the_usual_permissions(tmp_path):
    import os

    from mvrank.output import write_atomically

    target = tmp_path / "out.json"
    write_atomically(target, "{}\n")
    mask = os.umask(0)
    os.umask(mask)
    assert target.stat().st_mode & 0o777 == 0o666 & ~mask
    assert [p.name for p in tmp_path.iterdir()] == ["out.json"]
