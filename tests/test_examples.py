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


# --- examples/measured/: float pixels with noise, judged by the noise model ----------------------------------

MEASURED = {"krt-points": "holds", "krt-points-mismatched": "violated", "two-view-points": "holds",
            "calibrated-with-pixels": "holds", "line-segments": "holds", "calibrated-no-pixels": "refused"}


def test_generate_reproduces_the_measured_examples_byte_for_byte():
    gen = _generator()
    made = gen.measured()
    assert set(made) == {p.stem for p in (EX / "measured").glob("*.json")} == set(MEASURED)
    for name, obj in made.items():
        assert (EX / "measured" / f"{name}.json").read_text(encoding="utf-8") == gen.render(obj) + "\n", name


@pytest.mark.parametrize("name", sorted(MEASURED))
def test_measured_example_meets_the_verdict_its_description_states(name):
    from mvrank.errors import InputError
    from mvrank.numeric.measured import NoiseModel

    path = EX / "measured" / f"{name}.json"
    scene = load_scene(path)
    description = json.loads(path.read_text())["description"]
    assert f"mvrank check --noise-px 1: {MEASURED[name]}" in description
    if MEASURED[name] == "refused":
        with pytest.raises(InputError, match="noise model in pixels cannot be applied"):
            check_scene(scene, noise=NoiseModel(1.0))
        return
    assert not scene.exact and not scene.expect
    assert check_scene(scene, noise=NoiseModel(1.0))["verdict"] == MEASURED[name]
    assert check_scene(scene)["verdict"] == "violated"  # the float64 tolerance model is not for measured data
