"""A sweep's store on disk: one result file per (gait, speed), the runner-up basins, and the index.

The store is a directory with one result file per (gait, speed), ``gait{G}_{SPEED}.json`` (``files.speed_label``:
1.0, 1.2, 0.775), each written atomically, the runner-up basins in ``runner_up/``, and ``index.json`` listing the
results with what the sweep was asked (robot, gaits, speeds, options: docs/result-file.md); a run killed at any
point and resumed skips the files that exist, and a folder that holds another sweep, or no sweep, is refused.
"""

from __future__ import annotations

import dataclasses
import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import InvalidInput, ResultFileError, SweepStopped
from ..files import speed_label, write_atomically
from ..options import GaitOptions, option_name
from ..robot.biped import Biped
from ..solve.result import GaitResult
from .lock import LOCK, still_running

INDEX = "index.json"
RUNNER_UP = "runner_up"
"""The store's subfolder of the runner-up basins (``Store.save``), so that a resumed sweep carries them too."""


class SweepFolderError(InvalidInput):
    """A sweep folder that holds another sweep, or something that is no sweep."""


def result_name(gait: int, speed: float) -> str:
    """File name of one (gait, speed) in a store."""
    return f"gait{gait}_{speed_label(speed)}.json"


@dataclass
class Store:
    """A sweep directory: result files and their index.

    ``index.json`` is rewritten from the files after every save (so that a sweep killed at any point leaves an
    index of what is on disk); each file is parsed once per change (by its modification time and size): a sweep
    of 90 results spent 18 s re-reading them otherwise.
    """

    directory: Path
    sweep: dict[str, Any] | None = None
    """What the sweep was asked (``sweep_record``), kept in ``index.json``; None: the one recorded there."""
    run: str | None = None
    """The id of the sweep that writes here (``lock.SweepLock``): each save first checks that it still runs
    (``lock.still_running``); None: no check (a store read, or written outside a sweep)."""
    _rows: dict[str, tuple[tuple[int, int], dict[str, Any]]] = field(default_factory=dict, repr=False)

    def path(self, gait: int, speed: float) -> Path:
        """Where the result of (gait, speed) lives."""
        return self.directory / result_name(gait, speed)

    def load(self, gait: int, speed: float) -> GaitResult | None:
        """The stored result, or None."""
        path = self.path(gait, speed)
        return stored_result(path) if path.is_file() else None

    def save(self, result: GaitResult, runner_up: GaitResult | None = None) -> Path:
        """Store a result (atomically), its speed's runner-up basin first when given, and rewrite the index.

        A runner-up is never left without its result: when the result cannot be written (a full disk), the
        runner-up just written is removed.

        Raises:
            SweepStopped: the sweep this store writes for (``run``) has ended; nothing is written.
            DiskFull: no room for a file; nothing partial is left.
        """
        if self.run is not None and not still_running(self.directory, self.run):
            raise SweepStopped(f"the sweep that writes '{self.directory}' has ended: this worker writes nothing "
                               "more there")
        second = self.directory / RUNNER_UP / result_name(result.gait, result.speed)
        if runner_up is not None:
            runner_up.save(second)
        try:
            path = result.save(self.path(result.gait, result.speed))
        except BaseException:
            if runner_up is not None:
                second.unlink(missing_ok=True)
            raise
        self.write_index()
        return path

    def basins(self, gait: int, speed: float) -> list[GaitResult]:
        """The stored result of (gait, speed) and its runner-up basin when one is stored; [] when none is."""
        result = self.load(gait, speed)
        runner_up = self.directory / RUNNER_UP / result_name(gait, speed)
        if result is None:
            return []
        return [result, stored_result(runner_up)] if runner_up.is_file() else [result]

    def results(self, gait: int | None = None) -> list[GaitResult]:
        """Every stored result (of ``gait`` alone when given), by gait then speed.

        Raises:
            ResultFileError: a file cannot be read or is not what its name says (``stored_result``), or
                ``index.json`` names a file the folder does not hold (files are never removed: it was edited).
        """
        paths = sorted(self.directory.glob(f"gait{'*' if gait is None else gait}_*.json"))
        names = {path.name for path in paths}
        for row in self._index_rows():
            if (gait is None or row.get("gait") == gait) and row.get("file") not in names:
                raise ResultFileError(f"'{self.directory / INDEX}' names {row.get('file')}, which the folder does not "
                                      "hold: a result file was removed or renamed, or the index edited; resume the "
                                      "sweep to solve it again and rewrite the index")
        found = [stored_result(p) for p in paths]
        return sorted(found, key=lambda r: (r.gait, r.speed))

    def _index(self) -> dict[str, Any]:
        """``index.json`` as it is on disk; empty when there is none or it cannot be read (damaged)."""
        try:
            index = json.loads((self.directory / INDEX).read_text())
        except (OSError, ValueError):
            return {}
        return index if isinstance(index, dict) else {}

    def _index_rows(self) -> list[dict[str, Any]]:
        """The rows of ``index.json``; none when there is no readable index."""
        rows = self._index().get("results", [])
        return [row for row in rows if isinstance(row, dict)] if isinstance(rows, list) else []

    def readable(self) -> tuple[dict[Path, GaitResult], list[str]]:
        """Every stored result that loads, by path (by gait then speed), and one line for each file that does not."""
        found: dict[Path, GaitResult] = {}
        problems = []
        for path in sorted(self.directory.glob("gait*_*.json")):
            try:
                found[path] = stored_result(path)
            except ResultFileError as error:
                problems.append(str(error))
        return dict(sorted(found.items(), key=lambda item: (item[1].gait, item[1].speed))), problems

    def recorded(self) -> dict[str, Any] | None:
        """The sweep record of ``index.json``, or None when there is none (no index, or one of an older version)."""
        return self._index().get("sweep")

    def claim(self) -> None:
        """Make the directory this sweep's (create it, record ``sweep``) unless it holds another sweep or no sweep.

        Raises:
            SweepFolderError: ``index.json`` records another robot, other gaits, speeds or options (the message
                names each difference), or the directory holds files but no ``index.json``.
        """
        assert self.sweep is not None
        if self.directory.is_dir() and any(p.name != LOCK for p in self.directory.iterdir()):
            if not (self.directory / INDEX).is_file():
                raise SweepFolderError(f"'{self.directory}' is not empty and holds no sweep (no {INDEX}): choose "
                                       "a new or empty folder")
            recorded = self.recorded()
            if recorded is None:  # a damaged index: what the result files were made with instead
                differences = self._differences_from_files()
                if differences:
                    raise SweepFolderError(
                        f"'{self.directory}' holds results of another sweep ({INDEX} is damaged, and its result files "
                        f"say: {'; '.join(differences)}): resume it with the options its files were made with, or "
                        "choose another folder")
            differences = _differences(recorded, self.sweep) if recorded is not None else []
            if differences:
                raise SweepFolderError(f"'{self.directory}' holds another sweep ({'; '.join(differences)}): resume "
                                       "it with the same robot and options, or choose another folder")
        self.directory.mkdir(parents=True, exist_ok=True)
        self.write_index()

    def _differences_from_files(self) -> list[str]:
        """What differs between ``sweep`` and what each stored result file records it was made with, in words.

        The robot (name and URDF), the gait, the output samples, the solver and the gait options: what a result
        file holds of its sweep's record (the bisection's resolution and the portfolio are not in the files).
        """
        assert self.sweep is not None
        asked, options = self.sweep, self.sweep.get("options", {})
        default = json.loads(json.dumps(dataclasses.asdict(GaitOptions())))
        here = _flat({"options": options.get("options", default)}) | {
            key: options[key] for key in ("output_samples", "solvers") if key in options}
        out: list[str] = []
        for path in sorted(self.directory.glob("gait*_*.json")) + sorted(self.directory.glob(f"{RUNNER_UP}/*.json")):
            result = stored_result(path)
            made = _flat({"options": json.loads(json.dumps(dataclasses.asdict(result.gait_options())))})
            made |= {"output_samples": len(result.phases[0]["t"]), "solvers": [result.solver.get("name")]}
            differences = [f"{option_name(key)} {made[key]}, here {here[key]}" for key in sorted(here)
                           if key in made and made[key] != here[key] and not (
                               key == "solvers" and made[key][0] in here[key])]
            if result.robot.get("name") != asked["robot"]["name"]:
                differences.insert(0, f"robot {result.robot.get('name')}, here {asked['robot']['name']}")
            elif result.robot.get("urdf_sha256") not in (None, asked["robot"]["urdf_sha256"]):
                differences.insert(0, "another URDF of the robot (its sha256)")
            if result.gait not in asked["gaits"]:
                differences.insert(0, f"gait {result.gait}, not one of --gaits {asked['gaits']}")
            if differences:
                out.append(f"{path.relative_to(self.directory)} was made with {', '.join(differences)}")
        return out

    def write_index(self) -> None:
        """``index.json``: the sweep record and the gait, speed, status, cost and file of every stored result.

        Written atomically.
        """
        self.sweep = self.sweep or self.recorded()
        rows = []
        for path in sorted(self.directory.glob("gait*_*.json")):
            stat = path.stat()
            stamp = (stat.st_mtime_ns, stat.st_size)
            cached = self._rows.get(path.name)
            if cached is None or cached[0] != stamp:
                r = stored_result(path)
                cached = stamp, {"gait": r.gait, "speed": r.speed, "status": r.status, "cost": r.cost,
                                 "file": path.name}
                self._rows[path.name] = cached
            rows.append(cached[1])
        rows.sort(key=lambda row: (row["gait"], row["speed"]))
        document = {"sweep": self.sweep, "results": rows} if self.sweep else {"results": rows}
        write_atomically(self.directory / INDEX, json.dumps(document, indent=1))


def stored_result(path: Path) -> GaitResult:
    """The result file ``path`` of a store, whose gait and speed must be the ones its name says.

    Raises:
        ResultFileError: the file cannot be read, or it holds another gait or speed than its name (edited?).
    """
    result = GaitResult.load(path)
    if result_name(result.gait, result.speed) != path.name:
        raise ResultFileError(f"'{path}' holds gait {result.gait} at {result.speed:g} m/s, not what its name says "
                              f"(that would be {result_name(result.gait, result.speed)}): the file was edited or "
                              "renamed; remove it, and resume the sweep to solve it again")
    return result


def sweep_record(robot: Biped, gaits: list[int], speeds: list[float], options: dict[str, Any]) -> dict[str, Any]:
    """What a sweep is asked, as JSON: the robot (name, URDF, its SHA-256), gaits, speeds and options."""
    def plain(value: Any) -> Any:
        if dataclasses.is_dataclass(value) and not isinstance(value, type):
            return dataclasses.asdict(value)
        raise TypeError(f"{type(value).__name__} in the sweep options")

    urdf = os.path.abspath(robot.urdf) if robot.urdf else None
    return json.loads(json.dumps({
        "robot": {"name": robot.name, "urdf": urdf, "urdf_sha256": robot.urdf_sha256},
        "gaits": sorted(gaits), "speeds": sorted(speeds), "options": options,
    }, default=plain))


def _differences(recorded: dict[str, Any], asked: dict[str, Any]) -> list[str]:
    """What differs between two sweep records, in words (the URDF's path may differ: the folder may move)."""
    out = []
    robot = recorded.get("robot", {})
    if robot.get("name") != asked["robot"]["name"]:
        out.append(f"robot {robot.get('name')} there, {asked['robot']['name']} here")
    elif robot.get("urdf_sha256") != asked["robot"]["urdf_sha256"]:
        out.append(f"the robot's URDF has changed: sha256 {robot.get('urdf_sha256')} there, "
                   f"{asked['robot']['urdf_sha256']} here")
    for key in ("gaits", "speeds"):
        if recorded.get(key) != asked[key]:
            out.append(f"{key} {recorded.get(key)} there, {asked[key]} here")
    there, here = _flat(recorded.get("options", {})), _flat(asked["options"])

    def shown(options: dict[str, Any], key: str) -> str:
        return str(options[key]) if key in options else "not recorded (an earlier release)"

    out += [f"{option_name(key)} {shown(there, key)} there, {shown(here, key)} here"
            for key in sorted(set(there) | set(here)) if there.get(key, _MISSING) != here.get(key, _MISSING)]
    return out


_MISSING = object()
"""A setting a record does not hold (written by an earlier release)."""


def _flat(options: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested options as one level of dotted keys (``options.samples``: the constraint grid)."""
    out: dict[str, Any] = {}
    for key, value in options.items():
        out |= _flat(value, f"{prefix}{key}.") if isinstance(value, dict) else {f"{prefix}{key}": value}
    return out
