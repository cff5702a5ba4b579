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

from ..errors import InvalidInput, ResultFileError
from ..files import speed_label, write_atomically
from ..robot.biped import Biped
from ..solve.result import GaitResult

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
    _rows: dict[str, tuple[tuple[int, int], dict[str, Any]]] = field(default_factory=dict, repr=False)

    def path(self, gait: int, speed: float) -> Path:
        """Where the result of (gait, speed) lives."""
        return self.directory / result_name(gait, speed)

    def load(self, gait: int, speed: float) -> GaitResult | None:
        """The stored result, or None."""
        path = self.path(gait, speed)
        return GaitResult.load(path) if path.is_file() else None

    def save(self, result: GaitResult, runner_up: GaitResult | None = None) -> Path:
        """Store a result (atomically), its speed's runner-up basin first when given, and rewrite the index."""
        if runner_up is not None:
            runner_up.save(self.directory / RUNNER_UP / result_name(runner_up.gait, runner_up.speed))
        path = result.save(self.path(result.gait, result.speed))
        self.write_index()
        return path

    def basins(self, gait: int, speed: float) -> list[GaitResult]:
        """The stored result of (gait, speed) and its runner-up basin when one is stored; [] when none is."""
        result = self.load(gait, speed)
        runner_up = self.directory / RUNNER_UP / result_name(gait, speed)
        if result is None:
            return []
        return [result, GaitResult.load(runner_up)] if runner_up.is_file() else [result]

    def results(self, gait: int | None = None) -> list[GaitResult]:
        """Every stored result (of ``gait`` alone when given), by gait then speed."""
        found = [GaitResult.load(p) for p in sorted(self.directory.glob(f"gait{'*' if gait is None else gait}_*.json"))]
        return sorted(found, key=lambda r: (r.gait, r.speed))

    def readable(self) -> tuple[dict[Path, GaitResult], list[str]]:
        """Every stored result that loads, by path (by gait then speed), and one line for each file that does not."""
        found: dict[Path, GaitResult] = {}
        problems = []
        for path in sorted(self.directory.glob("gait*_*.json")):
            try:
                found[path] = GaitResult.load(path)
            except ResultFileError as error:
                problems.append(str(error))
        return dict(sorted(found.items(), key=lambda item: (item[1].gait, item[1].speed))), problems

    def recorded(self) -> dict[str, Any] | None:
        """The sweep record of ``index.json``, or None when there is none (no index, or one of an older version)."""
        try:
            index = json.loads((self.directory / INDEX).read_text())
        except (OSError, ValueError):
            return None
        return index.get("sweep") if isinstance(index, dict) else None

    def claim(self) -> None:
        """Make the directory this sweep's (create it, record ``sweep``) unless it holds another sweep or no sweep.

        Raises:
            SweepFolderError: ``index.json`` records another robot, other gaits, speeds or options (the message
                names each difference), or the directory holds files but no ``index.json``.
        """
        assert self.sweep is not None
        if self.directory.is_dir() and any(self.directory.iterdir()):
            if not (self.directory / INDEX).is_file():
                raise SweepFolderError(f"'{self.directory}' is not empty and holds no sweep (no {INDEX}): choose "
                                       "a new or empty folder")
            recorded = self.recorded()
            differences = _differences(recorded, self.sweep) if recorded is not None else []
            if differences:
                raise SweepFolderError(f"'{self.directory}' holds another sweep ({'; '.join(differences)}): resume "
                                       "it with the same robot and options, or choose another folder")
        self.directory.mkdir(parents=True, exist_ok=True)
        self.write_index()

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
                r = GaitResult.load(path)
                cached = stamp, {"gait": r.gait, "speed": r.speed, "status": r.status, "cost": r.cost,
                                 "file": result_name(r.gait, r.speed)}
                self._rows[path.name] = cached
            rows.append(cached[1])
        rows.sort(key=lambda row: (row["gait"], row["speed"]))
        document = {"sweep": self.sweep, "results": rows} if self.sweep else {"results": rows}
        write_atomically(self.directory / INDEX, json.dumps(document, indent=1))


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

    out += [f"{key} {shown(there, key)} there, {shown(here, key)} here" for key in sorted(set(there) | set(here))
            if there.get(key, _MISSING) != here.get(key, _MISSING)]
    return out


_MISSING = object()
"""A setting a record does not hold (written by an earlier release)."""


def _flat(options: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested options as one level of dotted keys (``options.samples``: the constraint grid)."""
    out: dict[str, Any] = {}
    for key, value in options.items():
        out |= _flat(value, f"{prefix}{key}.") if isinstance(value, dict) else {f"{prefix}{key}": value}
    return out
