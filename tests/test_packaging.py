"""The distribution ships every package under one top-level name: `pip install .` (the quick start) imports them."""

import os
import subprocess
import sys
import tomllib
from importlib import resources
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_the_repository_folders_install_under_biped_gaits():
    wheel = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["scikit-build"]["wheel"]
    assert wheel["packages"] == []  # a listed package would put its parent folder on an editable install's sys.path
    assert wheel["force-include"] == {"biped_gaits": "biped_gaits", "optim": "biped_gaits/optim",
                                      "viz": "biped_gaits/viz", "urdf": "biped_gaits/urdf"}
    for folder in wheel["force-include"]:
        assert (ROOT / folder / "__init__.py").is_file(), f"{folder}/ is no package"


def test_the_installed_package_is_the_only_top_level_name(tmp_path):
    # In the venv the tests run in (the editable install of `pip install -e ".[test]"`, or a wheel's), away from
    # the checkout: the folders beside biped_gaits/ import under it alone, and nothing beside the checkout imports.
    code = ("import importlib, importlib.util\n"
            "for name in ('optim', 'viz', 'urdf', 'tests', 'benchmarks', 'core', ROOT_NAME):\n"
            "    assert importlib.util.find_spec(name) is None, name\n"
            "import biped_gaits.optim, biped_gaits.viz, biped_gaits.urdf, biped_gaits.motion.compiled as compiled\n"
            "assert compiled.core() is not None\n"
            "print('ok')")
    run = subprocess.run([sys.executable, "-c", code.replace("ROOT_NAME", repr(ROOT.name))], cwd=tmp_path,
                         capture_output=True, text=True, env={k: v for k, v in os.environ.items() if k != "PYTHONPATH"})
    assert run.stdout.strip() == "ok", run.stderr


def test_the_core_is_built_against_the_pin_it_runs_with():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())
    built = [r for r in project["build-system"]["requires"] if r.startswith("pin")]
    used = [r for r in project["project"]["dependencies"] if r.startswith("pin")]
    assert built == used and built[0].startswith("pin=="), (built, used)


def test_the_installed_robots_are_the_checkouts():
    # An editable install serves urdf/'s data files from copies made at install time (as a wheel holds them):
    # after regenerating them (python -m biped_gaits.robot.paper_robots) the tests would run on the old ones.
    installed = resources.files("biped_gaits.urdf")
    for path in sorted((ROOT / "urdf").glob("*.u*")) + sorted((ROOT / "urdf").glob("*.toml")):
        assert (installed / path.name).read_bytes() == path.read_bytes(), (
            f"the installed {path.name} is not urdf/{path.name}: run pip install -e . again")
