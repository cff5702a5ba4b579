"""Start-up: ``import biped_gaits`` and ``biped-gaits --help`` import none of the heavy modules, and an
``optimize`` imports Pinocchio alone of them.

The time itself is measured by ``python benchmarks/startup.py`` (targets: 0.5 s, 0.4 s, and 0.2 s above
``import pinocchio, numpy`` for a command-line solve); what is tested here is its cause, which does not depend on
the machine's load.
"""

import subprocess
import sys

import pytest

HEAVY = ("pinocchio", "scipy", "yourdfpy", "trimesh", "matplotlib", "meshcat", "dask", "tqdm")
"""Modules that take from 20 ms to half a second each to import."""
PROBE = "import sys; {code}; print(' '.join(m for m in {heavy!r} if m in sys.modules))"


@pytest.mark.parametrize("code", [
    "import biped_gaits",
    "from biped_gaits import BipedGaitsError, InvalidInput",
    "from biped_gaits.cli import parser; parser().format_help()",
    "from biped_gaits.cli import main\ntry:\n    main(['optimize', '--gait', 'x'])\nexcept SystemExit:\n    pass",
])
def test_start_imports_no_heavy_module(code):
    run = subprocess.run([sys.executable, "-c", PROBE.format(code=code, heavy=HEAVY)], capture_output=True,
                         text=True, check=True)
    assert run.stdout.split() == [], f"{code!r} imports {run.stdout.split()}"


def test_a_command_line_solve_imports_pinocchio_alone_of_the_heavy_modules(tmp_path):
    """The whole ``optimize`` command, phase 1, the QPs and the result file included, on its default path."""
    code = ("from biped_gaits.cli import main\n"
            f"main(['optimize', '--gait', '2', '--speed', '0.4', '--out', {str(tmp_path / 'gait2.json')!r}])")
    run = subprocess.run([sys.executable, "-c", PROBE.format(code=code, heavy=HEAVY)], capture_output=True,
                         text=True, check=True, cwd=tmp_path)
    assert run.stdout.splitlines()[-1].split() == ["pinocchio"] and (tmp_path / "gait2.json").is_file(), run.stdout


def test_the_root_api_imports_on_first_use_and_keeps_its_functions():
    code = ("import biped_gaits, types\n"
            "from biped_gaits.study.sweeps import sweep_gait\n"  # the module behind biped_gaits.sweep, imported first
            "import biped_gaits.solve.optimize\n"
            "assert callable(biped_gaits.sweep) and not isinstance(biped_gaits.sweep, types.ModuleType)\n"
            "assert callable(biped_gaits.optimize) and not isinstance(biped_gaits.optimize, types.ModuleType)\n"
            "from biped_gaits import GaitResult, check_result, load_robot, optimize, sweep\n"
            "assert sweep.__module__ == 'biped_gaits.study.sweeps'\n"
            "assert optimize.__module__ == 'biped_gaits.solve.optimize'\n"
            "assert load_robot('table3').name == 'table3'\n"
            "assert dir(biped_gaits) == sorted(biped_gaits.__all__)\n"
            "print('ok')")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert run.stdout.strip() == "ok", run.stderr
