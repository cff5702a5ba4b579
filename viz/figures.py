"""Matplotlib figures of a gait result: a stick diagram of the half step, and time histories."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pinocchio as pin
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.transforms import blended_transform_factory

from biped_gaits import Biped
from biped_gaits.files import replaced_atomically, result_stem
from biped_gaits.solve.result import GaitResult

FORMATS = ("png", "svg")


def _robot_for(result: GaitResult) -> Biped:
    return result.load_biped()


STICK_POINTS = ("hip", "torso top", "left knee", "left ankle", "left heel", "left toe",
                "right knee", "right ankle", "right heel", "right toe")
"""The points of the stick figure, in the order of ``stick``'s rows."""
TORSO_LENGTH = 0.6
"""Length drawn for the torso, a fraction of the leg length."""
LEG_LINE = {"left": (0, 2, 3, 4, 5, 3), "right": (0, 6, 7, 8, 9, 7)}
"""Each leg's line through ``STICK_POINTS``: hip, knee, ankle, heel, toe, back to the ankle."""


def stick(robot: Biped, q: np.ndarray) -> np.ndarray:
    """(N, 10, 2) world (x, z) of ``STICK_POINTS`` at each configuration of ``q``, m."""
    model, data = robot.model, robot.data
    joint_of = {int(model.joints[j].idx_v): j for j in range(1, model.njoints)}
    points = np.empty((len(q), len(STICK_POINTS), 2))
    for i, configuration in enumerate(q):
        pin.framesForwardKinematics(model, data, configuration)
        hip = configuration[:2]
        row = [hip, hip + TORSO_LENGTH * robot.leg_length * np.array([np.sin(configuration[2]),
                                                                       np.cos(configuration[2])])]
        for side in ("left", "right"):
            leg = robot.legs[side]
            row += [data.oMi[joint_of[leg.knee]].translation[[0, 2]], data.oMi[joint_of[leg.ankle]].translation[[0, 2]],
                    data.oMf[leg.heel_frame].translation[[0, 2]], data.oMf[leg.toe_frame].translation[[0, 2]]]
        points[i] = row
    return points


def stick_diagram(result: GaitResult, path: Path, frames_per_phase: int = 8, size: tuple[float, float] = (9, 4.5),
                  words: bool = True) -> list[Path]:
    """Draw the robot's links at evenly spaced instants of every phase (one colour per phase).

    ``size`` is the figure's, inches; without ``words`` there is no title, legend or axis label (a thumbnail).
    """
    robot = _robot_for(result)

    figure, axes = plt.subplots(figsize=size)
    for phase, color in zip(result.phases, phase_colors(len(result.phases)), strict=True):
        q_all = np.asarray(phase["q"])
        for points in stick(robot, q_all[np.linspace(0, len(q_all) - 1, frames_per_phase).astype(int)]):
            axes.plot(*points[:2].T, color=color, lw=2)
            for side, line in LEG_LINE.items():
                axes.plot(*points[list(line)].T, color=color, lw=1.2, ls="-" if side == "left" else "--")
        axes.plot([], [], color=color, label=phase["kind"].replace("_", " "))
    axes.axhline(0.0, color="0.3", lw=0.8)
    axes.set_aspect("equal")
    if not words:
        axes.set_axis_off()
        figure.tight_layout(pad=0.1)
        return save_figure(figure, path)
    axes.set_xlabel("x (m)")
    axes.set_ylabel("z (m)")
    axes.set_title(f"{result.robot['name']}, gait {result.gait}, {result.speed:g} m/s: half step "
                   f"(left leg solid, right dashed)")
    outside_legend(axes)
    figure.tight_layout()
    return save_figure(figure, path)


def phase_colors(count: int) -> np.ndarray:
    """The RGBA colours of ``count`` phases of a half step, in time order (viridis, its ends left out)."""
    return plt.cm.viridis(np.linspace(0.1, 0.9, count))


def outside_legend(axes: Axes) -> None:
    """The legend to the right of the axes, where it covers no curve and no limit line."""
    axes.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)


def time_histories(result: GaitResult, path: Path) -> list[Path]:
    """Draw ``time_history_figure`` into ``path`` (PNG and SVG); return the files."""
    return save_figure(time_history_figure(result), path)


def time_history_figure(result: GaitResult) -> Figure:
    """Joint torques and speeds with their limits, ground forces and centres of pressure, against time.

    The phases are shaded and named above the first panel. Each foot has its colour (``FOOT_COLORS``) in the
    force and centre-of-pressure panels, so the two feet of a double support are told apart; a flat foot's sole,
    heel to toe, is the band its centre of pressure must stay in (paper (8)). Positions x are measured from the
    stance ankle at the start of the half step (the world origin of the result file).
    """
    robot = _robot_for(result)
    figure, (torque_axes, speed_axes, force_axes, cop_axes) = plt.subplots(4, 1, figsize=(12, 12), sharex=True)
    names = result.robot["joint_names"]
    joints = joint_roles(robot)
    legend = _FirstLabel()
    for phase in result.phases:
        t = np.asarray(phase["t"])
        tau, v = np.asarray(phase["tau"]), np.asarray(phase["v"])[:, 3:]
        for j, name in enumerate(names):
            style = {"color": plt.cm.tab10(j), "ls": "-" if joints[name][0] == "left" else "--", "label": legend(name)}
            torque_axes.plot(t, tau[:, j], **style)
            speed_axes.plot(t, v[:, j], **style)
        for contact in phase["contacts"]:
            side = side_of_body(robot, contact["body"])
            force, point = np.asarray(contact["force"]), np.asarray(contact["point"])
            color = FOOT_COLORS[side]
            force_axes.plot(t, force[:, 1], color=color, label=legend(f"{side} foot, vertical"))
            force_axes.plot(t, force[:, 0], color=color, ls="--", label=legend(f"{side} foot, horizontal"))
            cop_axes.plot(t, point[:, 0], color=color, label=legend(f"{side} foot"))
            heel, toe, flat = _sole(robot, side, np.asarray(phase["q"]))
            if flat.any():
                cop_axes.fill_between(t, heel, toe, where=flat, color=color, alpha=0.15, lw=0,
                                      label=legend(f"{side} sole, heel to toe, while flat"))
    roles = {name: role for name, (_, role) in joints.items()}
    _limit_lines(torque_axes, result.robot["torque_limits"], roles, "N m")
    _limit_lines(speed_axes, result.robot["velocity_limits"], roles, "rad/s")
    minimum = result.options.get("min_normal_force")
    if minimum is not None:
        force_axes.axhline(minimum, color="0.4", ls=":", lw=1.0, label=f"smallest vertical force {minimum:g} N")
    _phase_spans([torque_axes, speed_axes, force_axes, cop_axes], result.phases)
    torque_axes.set_ylabel("joint torque (N m)")
    speed_axes.set_ylabel("joint speed (rad/s)")
    force_axes.set_ylabel("ground force on the foot (N)")
    cop_axes.set_ylabel("centre of pressure x (m)\nfrom the stance ankle at t = 0")
    cop_axes.set_xlabel("time (s)")
    for axes in (torque_axes, speed_axes, force_axes, cop_axes):
        outside_legend(axes)
        axes.grid(True, alpha=0.25)
    figure.suptitle(f"{result.robot['name']}, gait {result.gait}, {result.speed:g} m/s, cost {result.cost:.4g} N² m s "
                    f"(left leg solid, right dashed; limits grey)", y=0.995)
    figure.tight_layout()
    return figure


FOOT_COLORS = {"left": "tab:blue", "right": "tab:red"}
"""Colour of each foot's force and centre of pressure."""
PHASE_NAMES = {"flat_foot": "flat foot", "toe_rotation": "toe rotation", "double_support": "double support"}
PHASE_SHADES = ("white", "0.92")
"""Background of the phases, alternating."""
FLAT_TOLERANCE = 1e-9
"""Largest height of the heel and toe, m, at which a foot counts as flat on the ground."""


class _FirstLabel:
    """Legend labels given once: the same key again gets matplotlib's hidden label."""

    def __init__(self) -> None:
        self.seen: set[str] = set()

    def __call__(self, key: str) -> str:
        if key in self.seen:
            return "_" + key
        self.seen.add(key)
        return key


def side_of_body(robot: Biped, body: str) -> str:
    """The leg whose foot link is ``body`` (a contact's body), ``left`` or ``right``."""
    return next(side for side, leg in robot.legs.items() if robot.model.frames[leg.foot_frame].name == body)


def joint_roles(robot: Biped) -> dict[str, tuple[str, str]]:
    """Joint name to its leg and role, e.g. ``("left", "knee")``."""
    return {robot.joint_names[index - 3]: (side, role) for side, leg in robot.legs.items()
            for role, index in zip(("hip", "knee", "ankle"), leg.joints, strict=True)}


def _sole(robot: Biped, side: str, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The heel's and the toe's x (m) of one foot at every sample of ``q``, and whether the foot is flat."""
    model, data, leg = robot.model, robot.data, robot.legs[side]
    points = []
    for configuration in q:
        pin.framesForwardKinematics(model, data, configuration)
        points.append([data.oMf[leg.heel_frame].translation[[0, 2]], data.oMf[leg.toe_frame].translation[[0, 2]]])
    heel, toe = np.asarray(points).transpose(1, 0, 2)
    flat = (np.abs(heel[:, 1]) < FLAT_TOLERANCE) & (np.abs(toe[:, 1]) < FLAT_TOLERANCE)
    return heel[:, 0], toe[:, 0], flat


def _limit_lines(axes: Axes, limits: dict[str, float], roles: dict[str, str], unit: str) -> None:
    """Grey dashed lines at ± each joint limit, labelled with the roles it bounds.

    Each label sits just above its line, inside the axes at their right end: the legend, right of the axes
    (``outside_legend``), hides none of them.
    """
    by_value: dict[float, list[str]] = {}
    for name, value in limits.items():
        role = roles.get(name, name)
        if role not in by_value.setdefault(value, []):
            by_value[value].append(role)
    edge = blended_transform_factory(axes.transAxes, axes.transData)
    for value, bounded in by_value.items():
        for sign in (1.0, -1.0):
            axes.axhline(sign * value, color="0.55", ls=(0, (4, 3)), lw=0.9)
        axes.text(0.995, value, f"{'/'.join(bounded)} ±{value:g} {unit}", transform=edge, fontsize=7, ha="right",
                  va="bottom", color="0.35")


def _phase_spans(panels: list[Axes], phases: list[dict]) -> None:
    """Shade the phases alternately in every panel, a line at each boundary, the names above the first panel."""
    top = panels[0]
    above = blended_transform_factory(top.transData, top.transAxes)
    for index, phase in enumerate(phases):
        start, end = float(phase["t"][0]), float(phase["t"][-1])
        for axes in panels:
            axes.axvspan(start, end, color=PHASE_SHADES[index % 2], zorder=0, lw=0)
            if index:
                axes.axvline(start, color="0.45", lw=0.8)
        top.text(0.5 * (start + end), 1.01, f"{index + 1}. {PHASE_NAMES.get(phase['kind'], phase['kind'])}",
                 transform=above, ha="center", va="bottom", fontsize=8)


def save_figure(figure: Figure, path: Path) -> list[Path]:
    """Save a figure as PNG and SVG next to each other, each atomically; close it; return the files.

    ``files.replaced_atomically``: never a partial file, on a full disk either.

    Raises:
        DiskFull: no room for a figure (the ones written before it stay, whole).
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    written = []
    try:
        for extension in FORMATS:
            target = path.parent / f"{path.name}.{extension}"
            with replaced_atomically(target) as temporary:
                figure.savefig(temporary, dpi=110, bbox_inches="tight", format=extension)
            written.append(target)
    finally:
        plt.close(figure)
    return written


def result_figures(result: GaitResult, directory: str | Path) -> list[Path]:
    """Every figure of one result into ``directory`` (PNG and SVG); return the files written."""
    directory = Path(directory)
    stem = result_stem(result.robot["name"], result.gait, result.speed)
    return stick_diagram(result, directory / f"{stem}_stick") + time_histories(result, directory / f"{stem}_time")
