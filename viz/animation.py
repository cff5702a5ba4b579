"""The frames of a walk: a result's half step repeated with the legs exchanged, sampled at a fixed rate.

A result holds one half step (DESIGN.md section 4). Walking is that half step again and again with the legs'
roles swapped and the base advanced by the step length each time: the ``k``-th half step is
``exchange^k(q(t)) + k d`` in ``x`` (``d`` the step length). The frames are sampled at ``fps`` frames per second
of the gait's own time, so a player running at ``fps`` shows the motion at its real speed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from biped_gaits import Biped
from biped_gaits.solve.result import GaitResult

SIDES = ("left", "right")
DEFAULT_HALF_STEPS = 6
DEFAULT_FPS = 50.0


@dataclass(frozen=True)
class Walk:
    """A walk sampled at a fixed frame rate.

    Attributes:
        fps: frames per second of gait time.
        t: (M,) frame times from the start of the walk, s.
        q: (M, 9) configurations (base x, z in m, pitch and joints in rad).
        contact_point: per side, (M, 2) world (x, z) where that foot's ground force acts, m.
        contact_force: per side, (M, 2) ground force (fx, fz) on that foot, N; zero when the foot is off the
            ground.
        zmp: (M,) x of the centre of pressure of all ground forces, m; NaN when no foot pushes on the ground.
        step_length: advance of the base per half step, m.
        duration: one half step, s.

    """

    fps: float
    t: np.ndarray
    q: np.ndarray
    contact_point: dict[str, np.ndarray]
    contact_force: dict[str, np.ndarray]
    zmp: np.ndarray
    step_length: float
    duration: float


def walk(result: GaitResult, robot: Biped, half_steps: int = DEFAULT_HALF_STEPS, fps: float = DEFAULT_FPS) -> Walk:
    """Sample ``half_steps`` half steps of the result's gait at ``fps`` frames per second.

    Args:
        result: an optimized gait (its first half step has ``result.stance_leg`` in stance).
        robot: the robot of the result.
        half_steps: how many half steps to walk.
        fps: frames per second of gait time.

    Returns:
        The walk, ``floor(half_steps * duration * fps) + 1`` frames from t = 0.

    """
    duration, step = float(result.duration), float(result.step_length)
    t = np.arange(int(np.floor(half_steps * duration * fps + 1e-9)) + 1) / fps
    index = np.minimum(np.floor(t / duration + 1e-12).astype(int), half_steps - 1)
    local = t - index * duration
    sides = {name: side for side in SIDES for name in _leg_frame_names(robot, side)}
    q = np.empty((len(t), robot.model.nq))
    point = {side: np.zeros((len(t), 2)) for side in SIDES}
    force = {side: np.zeros((len(t), 2)) for side in SIDES}
    zmp = np.full(len(t), np.nan)
    ends = np.array([phase["t"][-1] for phase in result.phases])
    for i, (k, tau) in enumerate(zip(index, local, strict=True)):
        phase = result.phases[min(int(np.searchsorted(ends, tau)), len(ends) - 1)]
        times = np.asarray(phase["t"], dtype=float)
        configuration = _interpolate(times, np.asarray(phase["q"], dtype=float), tau)
        for _ in range(k):
            configuration = robot.exchange(configuration, -step)
        q[i] = configuration
        moment = total = 0.0
        for contact in phase["contacts"]:
            side = sides[contact["body"]]
            if k % 2:
                side = SIDES[1 - SIDES.index(side)]
            f = _interpolate(times, np.asarray(contact["force"], dtype=float), tau)
            p = _interpolate(times, np.asarray(contact["point"], dtype=float), tau) + np.array([k * step, 0.0])
            force[side][i] += f
            point[side][i] = p
            moment, total = moment + f[1] * p[0], total + f[1]
        if total > 0.0:
            zmp[i] = moment / total
    return Walk(fps=fps, t=t, q=q, contact_point=point, contact_force=force, zmp=zmp, step_length=step,
                duration=duration)


def _interpolate(times: np.ndarray, values: np.ndarray, tau: float) -> np.ndarray:
    """Linear interpolation of the rows of ``values`` (sampled at ``times``) at ``tau``, clamped to the ends."""
    return np.array([np.interp(tau, times, column) for column in values.T])


def _leg_frame_names(robot: Biped, side: str) -> list[str]:
    """Names of the frames carried by one leg's joints (its links, toe and heel): the bodies a contact names."""
    model = robot.model
    joints = set(robot.legs[side].joints)
    return [str(frame.name) for frame in model.frames
            if frame.parentJoint > 0 and model.joints[frame.parentJoint].idx_v in joints
            and frame.type in (pin.FrameType.BODY, pin.FrameType.FIXED_JOINT)]
