"""Matplotlib figures of a gait result: a stick diagram of the half step, and time histories."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pinocchio as pin
from matplotlib.figure import Figure

from biped_gaits.result import GaitResult

FORMATS = ("png", "svg")


def _robot_for(result: GaitResult):
    return result.load_biped()


def stick_diagram(result: GaitResult, path: Path, frames_per_phase: int = 8) -> list[Path]:
    """Draw the robot's links at evenly spaced instants of every phase (one colour per phase)."""
    robot = _robot_for(result)
    model, data = robot.model, robot.data

    figure, axes = plt.subplots(figsize=(9, 4.5))
    colors = plt.cm.viridis(np.linspace(0.1, 0.9, len(result.phases)))
    for phase, color in zip(result.phases, colors, strict=True):
        q_all = np.asarray(phase["q"])
        for q in q_all[np.linspace(0, len(q_all) - 1, frames_per_phase).astype(int)]:
            pin.framesForwardKinematics(model, data, q)
            torso = q[:2]
            top = torso + 0.6 * robot.leg_length * np.array([np.sin(q[2]), np.cos(q[2])])
            axes.plot([torso[0], top[0]], [torso[1], top[1]], color=color, lw=2)
            for side in ("left", "right"):
                leg = robot.legs[side]
                points = [torso]
                for joint in (leg.knee, leg.ankle):
                    joint_id = next(j for j in range(1, model.njoints) if model.joints[j].idx_v == joint)
                    points.append(data.oMi[joint_id].translation[[0, 2]])
                points += [data.oMf[leg.heel_frame].translation[[0, 2]], data.oMf[leg.toe_frame].translation[[0, 2]],
                           points[-1]]
                xs, zs = np.array(points).T
                axes.plot(xs, zs, color=color, lw=1.2, ls="-" if side == "left" else "--")
        axes.plot([], [], color=color, label=phase["kind"].replace("_", " "))
    axes.axhline(0.0, color="0.3", lw=0.8)
    axes.set_aspect("equal")
    axes.set_xlabel("x (m)")
    axes.set_ylabel("z (m)")
    axes.set_title(f"{result.robot['name']}, gait {result.gait}, {result.speed:g} m/s: half step "
                   f"(left leg solid, right dashed)")
    axes.legend(loc="upper right", fontsize=8)
    return save_figure(figure, path)


def time_histories(result: GaitResult, path: Path) -> list[Path]:
    """Torques, ground reaction forces and the centre of pressure against time."""
    figure, (torque_axes, force_axes, cop_axes) = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
    names = result.robot["joint_names"]
    for phase in result.phases:
        t, tau = np.asarray(phase["t"]), np.asarray(phase["tau"])
        for j, line in enumerate(torque_axes.plot(t, tau)):
            line.set_color(plt.cm.tab10(j))
        for contact in phase["contacts"]:
            force, point = np.asarray(contact["force"]), np.asarray(contact["point"])
            force_axes.plot(t, force[:, 0], color="tab:blue")
            force_axes.plot(t, force[:, 1], color="tab:red")
            cop_axes.plot(t, point[:, 0], color="tab:green")
        torque_axes.axvline(t[-1], color="0.7", lw=0.6)
    torque_axes.legend(names, fontsize=7, ncol=3)
    torque_axes.set_ylabel("torque (N m)")
    force_axes.legend(["horizontal", "vertical"], fontsize=7)
    force_axes.set_ylabel("ground force (N)")
    cop_axes.set_ylabel("centre of pressure x (m)")
    cop_axes.set_xlabel("time (s)")
    figure.suptitle(f"{result.robot['name']}, gait {result.gait}, {result.speed:g} m/s, cost {result.cost:.4g} N² m s")
    return save_figure(figure, path)


def save_figure(figure: Figure, path: Path) -> list[Path]:
    """Save a figure as PNG and SVG next to each other; close it; return the files."""
    path.parent.mkdir(parents=True, exist_ok=True)
    written = []
    for extension in FORMATS:
        target = path.parent / f"{path.name}.{extension}"
        figure.savefig(target, dpi=110, bbox_inches="tight")
        written.append(target)
    plt.close(figure)
    return written


def result_figures(result: GaitResult, directory: str | Path) -> list[Path]:
    """Every figure of one result into ``directory`` (PNG and SVG); return the files written."""
    directory = Path(directory)
    stem = f"{result.robot['name']}_gait{result.gait}_{result.speed:g}"
    return stick_diagram(result, directory / f"{stem}_stick") + time_histories(result, directory / f"{stem}_time")
