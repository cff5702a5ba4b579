"""The distribution ships every package under one top-level name: `pip install .` (the quick start) imports them."""

import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_the_repository_folders_install_under_biped_gaits():
    mapping = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["scikit-build"]["wheel"]["packages"]
    assert mapping == {"biped_gaits": "biped_gaits", "biped_gaits/optim": "optim", "biped_gaits/viz": "viz",
                       "biped_gaits/urdf": "urdf"}
    for folder in mapping.values():
        assert (ROOT / folder / "__init__.py").is_file(), f"{folder}/ is no package"


def test_the_core_is_built_against_the_pin_it_runs_with():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())
    built = [r for r in project["build-system"]["requires"] if r.startswith("pin")]
    used = [r for r in project["project"]["dependencies"] if r.startswith("pin")]
    assert built == used and built[0].startswith("pin=="), (built, used)
