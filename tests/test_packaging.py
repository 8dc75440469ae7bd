"""The built wheel holds one import package, `mvrank`, with its rooms as sub-packages (DESIGN.md, "Rooms")."""

import os
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q",
                    "-w", str(out), str(ROOT)], check=True, cwd=out)
    wheels = list(out.glob("mvrank-*.whl"))
    assert len(wheels) == 1
    return wheels[0]


def test_wheel_has_only_the_mvrank_package(wheel):
    names = zipfile.ZipFile(wheel).namelist()
    tops = {n.split("/", 1)[0] for n in names}
    dist_info = {t for t in tops if t.endswith(".dist-info")}
    assert tops - dist_info == {"mvrank"}, tops
    for room in ("symbolic", "numeric", "proofs"):
        assert f"mvrank/{room}/__init__.py" in names
        assert not any(n.startswith(f"{room}/") for n in names)
    assert "mvrank/scene.schema.json" in names
    entry = next(n for n in names if n.endswith("entry_points.txt"))
    assert "mvrank = mvrank.cli:main" in zipfile.ZipFile(wheel).read(entry).decode()


def test_wheel_installs_into_a_fresh_venv_and_imports(wheel, tmp_path):
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    py = venv / "bin" / "python"
    subprocess.run([sys.executable, "-m", "pip", "--python", str(py), "install", "--no-deps", "-q", str(wheel)],
                   check=True)
    purelib = subprocess.run([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                             check=True, capture_output=True, text=True).stdout.strip()
    # the runtime dependencies come from this environment's site-packages (a plain path entry: no .pth runs)
    (Path(purelib) / "deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    site = Path(purelib)
    assert not any((site / room).exists() for room in ("symbolic", "numeric", "proofs"))
    code = ("import mvrank, mvrank.symbolic, mvrank.numeric, mvrank.proofs, mvrank.cli; "
            "print(mvrank.__file__); print(mvrank.numeric.__file__)")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    out = subprocess.run([str(py), "-c", code], check=True, capture_output=True, text=True, cwd=tmp_path,
                         env=env).stdout.split()
    assert all(p.startswith(purelib) for p in out), out
    example = ROOT / "examples" / "points-4view.json"
    run = subprocess.run([str(venv / "bin" / "mvrank"), "check", "--json", str(example)], capture_output=True,
                         text=True, cwd=tmp_path, env=env)
    assert run.returncode == 0, run.stderr
    assert '"verdict": "holds"' in run.stdout
