"""The distribution ships every package: `pip install .` (the README's quick start) must import them all."""

import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_every_package_is_listed_in_pyproject():
    setuptools = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    listed = set(setuptools["packages"])
    found = {".".join(init.parent.relative_to(ROOT).parts) for init in (ROOT / "biped_gaits").rglob("__init__.py")}
    found |= {f"biped_gaits.{'.'.join(init.parent.relative_to(ROOT).parts)}"
              for top in ("optim", "viz") for init in (ROOT / top).rglob("__init__.py")}
    assert found <= listed, f"add {sorted(found - listed)} to [tool.setuptools] packages"
    for folder in ("urdf", "optim", "viz"):
        assert setuptools["package-dir"][f"biped_gaits.{folder}"] == folder
