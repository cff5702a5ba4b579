"""The explorer page of sweeps: its size, and its time to the first chart in headless Chromium (Playwright).

Writes the page of the SWEEP_DIRs (``viz.explorer.write_explorer``), prints its size, the bytes per optimal result
and the part that is plotly.js, then opens it --loads times from ``file://`` (network cut) and prints the median
time from navigation to the first chart drawn (the page's ``first-chart`` performance mark), to the first gait
opened from a fragment, and, in the same runs, of a page of plotly.js alone drawing two points: on a shared
machine the load moves all three, and the difference is what the page adds to plotly.js.

--copies K measures a study K times as large: every result file is copied K - 1 more times at speeds shifted by
1e-3 m/s (same samples, so the same bytes a gait), into a scratch folder. It stands for a study that was not
run, e.g. ``--copies 3`` on three 6-gait sweeps of 4 speeds is close to the full 3-robot study's 300 optimal
results; say so where you quote it.

usage: python benchmarks/explorer_page.py SWEEP_DIR [SWEEP_DIR ...] [--out page.html] [--copies K] [--loads 5]
"""

import argparse
import shutil
import statistics
import tempfile
from dataclasses import replace
from importlib import resources
from pathlib import Path

from biped_gaits.viz.explorer import write_explorer

from biped_gaits.study.store import Store, result_name

LAUNCH = ["--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--disable-background-networking",
          "--no-first-run"]
SHIFT = 1e-3
"""m/s: the speed step between the copies of a result (--copies)."""

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("sources", nargs="+", type=Path, metavar="SWEEP_DIR")
parser.add_argument("--out", type=Path, default=Path("explorer.html"))
parser.add_argument("--copies", type=int, default=1)
parser.add_argument("--loads", type=int, default=5)
parser.add_argument("--chromium", default=shutil.which("chromium") or "chromium")
arguments = parser.parse_args()

sources = arguments.sources
scratch = tempfile.TemporaryDirectory()
if arguments.copies > 1:
    sources = []
    for source in arguments.sources:
        target = Store(Path(scratch.name) / source.name)
        for result in Store(source).readable()[0].values():
            for copy in range(arguments.copies):
                speed = round(result.speed + copy * SHIFT, 3)
                replace(result, speed=speed).save(target.directory / result_name(result.gait, speed))
        target.write_index()
        sources.append(target.directory)

page, notes = write_explorer(sources, arguments.out)
for note in notes:
    print(f"left out: {note}")
results = [r for source in sources for r in Store(source).readable()[0].values()]
optimal = sum(r.optimal for r in results)
size = page.stat().st_size
script = resources.files("biped_gaits.viz").joinpath("vendor/plotly-basic.min.js").read_text(encoding="utf-8")
plotly = len(script.encode())
alone = Path(scratch.name) / "plotly_alone.html"
alone.write_text(f"<!DOCTYPE html><html><body><div id='chart'></div><script>{script}</script><script>"
                 "Plotly.newPlot('chart', [{x: [1, 2], y: [1, 2]}]).then(() => performance.mark('first-chart'))"
                 "</script></body></html>")
print(f"{page}: {size / 1e6:.2f} MB, {len(results)} results ({optimal} optimal) of {len(sources)} sweeps; "
      f"plotly.js {plotly / 1e6:.2f} MB, {(size - plotly) / max(optimal, 1) / 1e3:.1f} kB a result beside it")

from playwright.sync_api import sync_playwright  # noqa: E402 (the page is written and measured without it)

first = next(r for r in results if r.optimal)
fragment = f"#robot={first.robot['name']}&gait={first.gait}&speed={first.speed:g}"
charts, gaits, floors = [], [], []
with sync_playwright() as playwright:
    browser = playwright.chromium.launch(executable_path=arguments.chromium, args=LAUNCH)
    for _ in range(arguments.loads):
        for times, url in ((charts, page.resolve().as_uri()), (gaits, page.resolve().as_uri() + fragment),
                           (floors, alone.as_uri())):
            context = browser.new_context(offline=True)
            tab = context.new_page()
            tab.goto(url)
            tab.wait_for_function("performance.getEntriesByName('first-chart').length > 0", timeout=60_000)
            times.append(tab.evaluate("performance.getEntriesByName('first-chart')[0].startTime"))
            context.close()
    browser.close()
print(f"first chart {statistics.median(charts):.0f} ms (median of {arguments.loads}, from navigation; "
      f"min {min(charts):.0f}, max {max(charts):.0f}); with a gait opened from the fragment "
      f"{statistics.median(gaits):.0f} ms; plotly.js alone {statistics.median(floors):.0f} ms")
scratch.cleanup()
