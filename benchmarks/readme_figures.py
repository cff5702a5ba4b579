"""The README's pictures of the six gaits: a thumbnail stick diagram of each reference result (tests/data).

usage: python benchmarks/readme_figures.py        (writes docs/gaits/gaitN.png; a few seconds)
"""

from pathlib import Path

from biped_gaits.viz.figures import stick_diagram

from biped_gaits.solve.result import GaitResult

ROOT = Path(__file__).resolve().parents[1]

for path in sorted((ROOT / "tests" / "data").glob("table3_gait*.json")):
    result = GaitResult.load(path)
    for written in stick_diagram(result, ROOT / "docs" / "gaits" / f"gait{result.gait}", frames_per_phase=5,
                                 size=(3.2, 1.6), words=False):
        if written.suffix == ".svg":  # the README shows the PNG
            written.unlink()
        else:
            print(written.relative_to(ROOT))
