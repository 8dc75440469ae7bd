"""The bundled examples are reproducible from their ground truth and meet their `expect` blocks."""

import importlib.util
import json
from pathlib import Path

import pytest

from mvrank.checking import check_scene
from mvrank.scene import load_scene

EX = Path(__file__).resolve().parents[1] / "examples"


def _generator():
    spec = importlib.util.spec_from_file_location("generate_examples", EX / "generate.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_generate_reproduces_the_committed_files_byte_for_byte():
    gen = _generator()
    made = gen.examples()
    assert {f"{k}.json" for k in made} == {p.name for p in EX.glob("*.json")}
    for name, obj in made.items():
        assert (EX / f"{name}.json").read_text(encoding="utf-8") == gen.render(obj) + "\n", name


@pytest.mark.parametrize("path", sorted(EX.glob("*.json")), ids=lambda p: p.stem)
def test_example_meets_its_expectation(path):
    scene = load_scene(path)
    report = check_scene(scene)
    assert scene.expect, "every example states its expected result"
    assert report["as_expected"], report
    assert report.get("ground_truth_mismatches", []) == []
    assert json.loads(path.read_text())["format"] == "mvrank-scene/1"
