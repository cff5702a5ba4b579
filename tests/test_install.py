"""After a non-editable ``pip install .`` into a fresh virtual environment, ``biped_gaits`` is the only top-level
name: ``import optim`` and ``import viz`` fail (those names belong to other PyPI distributions), and
``biped_gaits.optim`` and ``biped_gaits.viz`` work. The wheel is built once for the module (a compiled core: about
two minutes); the tests are marked ``install`` and run with ``--run-install`` (``.ci/run`` runs them)."""

import json
import subprocess
import sys
import venv
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PROBE = """
import importlib, json, sys
found = {}
for name in ("optim", "viz", "biped_gaits.optim", "biped_gaits.viz", "biped_gaits.urdf", "biped_gaits.motion._core",
             "biped_gaits.optim._linalg"):
    try:
        module = importlib.import_module(name)
        found[name] = module.__file__
    except ImportError:
        found[name] = None
print(json.dumps(found))
"""

pytestmark = pytest.mark.install


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Path:
    """A fresh virtual environment with the wheel of this tree installed (its dependencies from the index)."""
    folder = tmp_path_factory.mktemp("install")
    wheels = folder / "wheels"
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(wheels), str(ROOT)],
                   check=True, cwd=folder)
    environment = folder / "venv"
    venv.create(environment, with_pip=True)
    python = environment / "bin" / "python"
    subprocess.run([str(python), "-m", "pip", "install", "-q", *map(str, wheels.glob("*.whl"))], check=True,
                   cwd=folder)
    return python


def test_only_our_own_names_are_installed(installed):
    run = subprocess.run([str(installed), "-c", PROBE], capture_output=True, text=True, check=True,
                         cwd=installed.parents[2])  # outside the repository: its folders are not on the path
    found = json.loads(run.stdout)
    assert found["optim"] is None and found["viz"] is None, found
    for name in ("biped_gaits.optim", "biped_gaits.viz", "biped_gaits.urdf", "biped_gaits.motion._core",
                 "biped_gaits.optim._linalg"):
        assert found[name] and str(ROOT) not in found[name] and "site-packages" in found[name], found
    site = Path(found["biped_gaits.optim"]).parents[2]
    top = {p.name for p in site.iterdir() if p.name.startswith(("biped", "optim", "viz"))}
    assert {name for name in top if not name.endswith((".dist-info", ".pth"))} == {"biped_gaits"}, top
    package = site / "biped_gaits"
    shipped = sorted(p.name for p in (ROOT / "urdf").glob("*.u*"))
    assert sorted(p.name for p in (package / "urdf").glob("*.u*")) == shipped and "table3.urdf" in shipped


def test_the_wheel_holds_the_package_and_its_metadata_alone(installed):
    (wheel,) = (installed.parents[2] / "wheels").glob("*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    assert {name.split("/")[0] for name in names} == {"biped_gaits", wheel.name.split("-")[0] + "-0.1.0.dist-info"}
    assert not [name for name in names if "__pycache__" in name or name.endswith(".pyc")], names
    for module in ("motion/phases/toe_rotation.py", "optim/sqp.py", "viz/figures.py", "urdf/table3.toml"):
        assert f"biped_gaits/{module}" in names, module


def test_the_installed_command_runs(installed):
    version = subprocess.run([str(installed.parent / "biped-gaits"), "--version"], capture_output=True, text=True,
                             check=True, cwd=installed.parents[2])
    assert version.stdout.startswith("biped-gaits ")
    robots = subprocess.run([str(installed.parent / "biped-gaits"), "robots"], capture_output=True, text=True,
                            check=True, cwd=installed.parents[2])
    assert "table3" in robots.stdout


def test_the_explorer_page_has_its_script_style_and_plotly_installed(installed):
    probe = ("from importlib import resources; from biped_gaits.viz.explorer import ASSETS; "
             "print(min(len(resources.files('biped_gaits.viz').joinpath(name).read_bytes()) for name in ASSETS))")
    run = subprocess.run([str(installed), "-c", probe], capture_output=True, text=True, check=True,
                         cwd=installed.parents[2])
    assert int(run.stdout) > 1000  # explorer.css, the smallest of them, is 2 kB
