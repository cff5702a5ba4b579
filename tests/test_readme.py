"""The README's Python example runs as written (in a scratch directory) and does what its comments say."""

import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_the_python_example_of_the_readme_runs(tmp_path, monkeypatch, capsys):
    text = README.read_text()
    example = re.search(r"## From Python\n\n```python\n(.*?)```", text, re.S)
    assert example, "README.md has no Python example under '## From Python'"
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    exec(compile(example.group(1), "README.md", "exec"), namespace)
    result, results = namespace["result"], namespace["results"]
    assert result.status == "optimal" and (tmp_path / "gait4.json").is_file()
    assert "consistent: the physics holds to roundoff" in capsys.readouterr().out  # check_result prints readably
    assert {(r.gait, r.speed) for r in results} >= {(1, 0.4), (4, 1.2)}
    assert (tmp_path / "sweep" / "table3" / "index.json").is_file()
