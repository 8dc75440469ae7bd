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
    shown = capsys.readouterr()
    assert "total" in shown.out and "wrote" not in shown.out  # the table on standard output, the file named on stderr
    assert f"mvrank sweep: wrote {tmp_path / 'w2.json'}: 0 counterexamples, 0 unexpected\n" in shown.err
    assert "chunk" not in shown.err and "%|" not in shown.err  # standard error is not a terminal: no progress bar


def test_without_out_the_default_file_is_named_by_its_absolute_path(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["sweep", "lemma-1", "--scenes", "20", "--seed", "2"]) == 0
    target = tmp_path / sweep.default_out("lemma-1", 2)
    assert target.name == "sweep-lemma-1-seed2.json" and json.loads(target.read_text())["format"] == sweep.FORMAT
    err = capsys.readouterr().err
    assert f"mvrank sweep: wrote {target}: 0 counterexamples, 0 unexpected\n" in err and str(target).startswith("/")


def test_out_dash_writes_the_json_to_standard_output(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["sweep", "lemma-1", "--scenes", "20", "--seed", "2", "--out", "-"]) == 0
    shown = capsys.readouterr()
    assert json.loads(shown.out) == sweep.run_sweep("lemma-1", 20, 2)
    assert "total" in shown.err and list(tmp_path.iterdir()) == []


def test_sweep_table_columns_never_run_together():
    counts = {"holds": 123456789, "violated": 31186144939, "degenerate": 0, "undecided": 7, "counterexamples": 1,
              "unexpected": 12345678901234}
    result = {"claim": "lemma-1", "statement": "s", "scenes": 1, "seed": 0, "precision": "exact",
              "kinds": ["a-very-long-kind-name-indeed", "k"],
              "counts": {"a-very-long-kind-name-indeed": counts, "k": counts}}
    lines = sweep.table(result).splitlines()
    head = lines[1].split()
    assert head == ["kind", "holds", "violated", "degenerate", "undecided", "counterexamples", "unexpected"]
    for line in lines[3:]:
        assert len(line.split()) == len(head), line
    assert lines[3].split()[1:3] == ["123456789", "31186144939"]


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
