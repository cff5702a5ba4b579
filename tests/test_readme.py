"""The README's and the docs' code blocks run as written (in a scratch directory) and do what they say.

- every ``biped-gaits`` command of the README's shell blocks (the quick start's after its install), in order;
  the sweep's summary is the one the README quotes;
- the README's Python example, and at each (gait, speed) of its sweep a cost at most ``optimize``'s default there
  (issue 26: a sweep is never dearer than ``optimize``);
- the Python block of docs/solver.md, and the strider block of docs/your_own_biped.md where the example has
  written strider.urdf, as the page says (the page's humanoid reduction is tested by tests/test_own_biped.py).

About three minutes: two sweeps of gaits 1 and 4 at three speeds, and the optimizations around them.
"""

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from biped_gaits import optimize

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
SAME_OPTIMUM = 1e-5
"""Relative cost difference within which two optimal results are the same optimum (the solver's tol is 1e-8)."""


def _blocks(text: str, language: str) -> list[str]:
    return re.findall(rf"```{language}\n(.*?)```", text, re.S)


def _commands(block: str) -> list[list[str]]:
    """The ``biped-gaits`` commands of a shell block, in order (comments, installs and venvs left out)."""
    commands = []
    for line in block.splitlines():
        for part in line.split("#")[0].split("&&"):
            words = shlex.split(part)
            if words and words[0] == "biped-gaits":
                commands.append(words)
    return commands


@pytest.fixture
def scratch(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_the_readme_commands_run_and_the_sweep_prints_what_the_readme_quotes(scratch):
    text = README.read_text()
    environment = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    outputs = {}
    for block in _blocks(text, "bash"):
        for words in _commands(block):
            run = subprocess.run(words, capture_output=True, text=True, env=environment, cwd=scratch)
            assert run.returncode == 0, f"{shlex.join(words)}: exit {run.returncode}\n{run.stderr}"
            outputs[words[1]] = run.stdout
    assert {"optimize", "check", "play", "sweep", "report"} <= set(outputs)
    quoted = re.search(r"biped-gaits sweep [^\n]*\n```\n\n```\n(.*?)```", text, re.S)
    assert quoted, "README.md no longer quotes the sweep's summary right after its command"
    assert outputs["sweep"] == quoted.group(1)
    assert (scratch / "gait1.json").is_file() and (scratch / "gait4.html").is_file()
    assert (scratch / "sweep" / "table3" / "REPORT.md").is_file()


def test_the_python_example_of_the_readme_runs_and_its_sweep_is_never_dearer(scratch, capsys):
    text = README.read_text()
    example = re.search(r"## From Python\n\n```python\n(.*?)```", text, re.S)
    assert example, "README.md has no Python example under '## From Python'"
    namespace: dict = {}
    exec(compile(example.group(1), "README.md", "exec"), namespace)
    result, results = namespace["result"], namespace["results"]
    assert result.status == "optimal" and (scratch / "gait4.json").is_file()
    assert "consistent: the physics holds to roundoff" in capsys.readouterr().out  # check_result prints readably
    assert {(r.gait, r.speed) for r in results} >= {(g, v) for g in (1, 4) for v in (0.4, 0.8, 1.2)}
    assert (scratch / "sweep" / "table3" / "index.json").is_file()
    for swept in (r for r in results if r.speed in (0.4, 0.8, 1.2)):
        alone = optimize("table3", gait=swept.gait, speed=swept.speed)
        if alone.optimal:
            assert swept.optimal and swept.cost <= alone.cost * (1.0 + SAME_OPTIMUM), \
                f"gait {swept.gait} at {swept.speed} m/s: the sweep's {swept.cost:.6g} > optimize's {alone.cost:.6g}"


def test_the_solver_page_example_runs(capsys):
    (block,) = _blocks((ROOT / "docs" / "solver.md").read_text(), "python")
    exec(compile(block, "docs/solver.md", "exec"), {})
    quoted = re.search(r"print\(.*\)\s+# (.*)\n", block).group(1)
    assert capsys.readouterr().out.split() == quoted.split()  # the result the page states (numpy's spacing aside)


def test_the_own_biped_page_example_runs_beside_the_urdf_the_example_writes(scratch):
    subprocess.run([sys.executable, str(ROOT / "examples" / "your_own_biped.py"), str(scratch)], check=True,
                   capture_output=True)
    assert (scratch / "strider.urdf").is_file()
    (block,) = [b for b in _blocks((ROOT / "docs" / "your_own_biped.md").read_text(), "python")
                if 'load_robot("strider.urdf")' in b]
    namespace: dict = {}
    exec(compile(block, "docs/your_own_biped.md", "exec"), namespace)
    assert namespace["result"].status == "optimal" and (scratch / "strider_gait1_0.5.html").is_file()
