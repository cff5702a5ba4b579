"""What each inequality row and each parameter bound of a gait problem stands for: its physical limit.

Every row of ``HalfStep.inequalities`` (``constraints`` gives each its scaled unit) and every bound of the
parameter layout (``gaits.layout``) is mapped to the physical limit behind it: its kind (``KINDS``), the URDF
joints where there are some, the limit's value and unit, and where in the half step the row is imposed (phase,
sample, instant). A ``Limit`` that a user can change (``Limit.adjustable``) comes with ``with_limit``: the robot
and the options with that limit set to another value, the way a designer would change it (both legs' joints
of a role, both feet's soles: the gait exchanges the legs and assumes them identical).

A row's value ``c`` (feasible where ``c <= 0``) times its ``Row.scale`` is the excess over the limit in the
limit's own unit; ``Row.statement`` says it in words, e.g. ``left_hip speed 2.31 rad/s > 2.09 in phase 0
(flat_foot) at t = 0.123 s``.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import pinocchio as pin

from ..errors import InvalidInput
from ..options import GaitOptions
from ..robot.biped import JOINT_ROLES, SIDES, Biped, Leg
from .gaits import STANCE, HalfStep, layout

KINDS = ("torque", "velocity", "friction", "normal_force", "zmp", "clearance", "torso", "joint_range",
         "double_support", "toe_rotation", "step", "bound")
"""The kinds of limits. ``bound`` is a bound of the parametrization that is no physical limit (a foot's pitch
rate at touchdown, a phase's longest duration, ...): where one binds, the search box is too small."""


@dataclass(frozen=True)
class Limit:
    """A physical limit of a gait problem.

    Attributes:
        key: identifier, e.g. ``torque:knee``, ``friction``, ``bound:duration[0]``.
        kind: one of ``KINDS``.
        name: in words, e.g. ``knee torque limit``.
        joints: the URDF joints it applies to (both legs' joints of a role), or ``()``.
        value: its value in ``unit``, or None for a condition with no value to change (a foot that leaves
            the ground upward, the toe rotation's time law, ...).
        unit: of ``value`` (``""`` for the friction coefficient).
        relax: +1 where raising the value enlarges the feasible set, −1 where lowering it does, 0 where
            ``with_limit`` cannot change it.
    """

    key: str
    kind: str
    name: str
    joints: tuple[str, ...]
    value: float | None
    unit: str
    relax: int

    @property
    def adjustable(self) -> bool:
        """Whether ``with_limit`` can set this limit to another value."""
        return self.relax != 0 and self.value is not None


@dataclass(frozen=True)
class Row:
    """One inequality row: its limit, the constraint group, where it is imposed, and its physical scale.

    Attributes:
        index: position in ``HalfStep.inequalities``.
        limit: ``Limit.key``.
        group: the constraint group, e.g. ``phase0.flat_foot.actuators`` (``HalfStep.inequality_names``).
        what: what is limited, e.g. ``left_hip speed``, ``ZMP of the left foot``.
        phase: phase index, None for a boundary row.
        phase_kind: ``flat_foot``, ``toe_rotation``, ``double_support``, or ``boundary``.
        sample: the sample of the phase (None for a boundary row).
        t: the instant from the start of the half step, s (the half step's end for a boundary row).
        scale: a row value times this is the excess over the limit in the limit's unit.
        unit: of ``scale``.
        magnitude: None, or how to state the limited quantity from the value ``c``: ``"ratio"``, the quantity is
            ``(1 + c)`` times the limit (torques, speeds); ``"offset"``, it is the limit plus ``c · scale``.
    """

    index: int
    limit: str
    group: str
    what: str
    phase: int | None
    phase_kind: str
    sample: int | None
    t: float
    scale: float
    unit: str
    magnitude: str | None = None

    def where(self) -> str:
        """``phase 0 (flat_foot) at t = 0.123 s``, or ``at the end of the half step (impact)``."""
        if self.phase is None:
            return f"at the boundary ({self.group.split('.', 1)[1]}, t = {self.t:.3f} s)"
        return f"in phase {self.phase} ({self.phase_kind}) at t = {self.t:.3f} s"

    def statement(self, value: float, limit: Limit) -> str:
        """The row at value ``c`` in physical units, e.g. ``left_hip speed 2.31 rad/s > 2.09 in phase 0 ...``."""
        sign = ">" if value > 0 else "<=" if value == 0 else "<"
        if self.magnitude == "ratio" and limit.value is not None:
            return (f"{self.what} {(1.0 + value) * limit.value:.4g} {self.unit} {sign} {limit.value:.4g} "
                    f"{self.where()}")
        if self.magnitude == "offset" and limit.value is not None:
            side = ("under" if limit.relax < 0 else "over") if value > 0 else "within"  # a floor, or a ceiling
            return (f"{self.what} {abs(value) * self.scale:.3g} {self.unit} {side} its limit "
                    f"{limit.value:.4g} {limit.unit} {self.where()}")
        excess = "violated by" if value > 0 else "held with a margin of"
        return f"{self.what} {excess} {abs(value) * self.scale:.3g} {self.unit} {self.where()}"


@dataclass(frozen=True)
class BoundLimit:
    """The limit behind one bound of a parameter: its ``Limit.key`` and the parameter's label."""

    parameter: int
    label: str
    side: str
    limit: str


def joint_roles(robot: Biped) -> list[tuple[str, str]]:
    """``(side, role)`` of each of the six joints, in ``joint_names`` order."""
    out: list[tuple[str, str]] = [("", "")] * 6
    for side in SIDES:
        for role in JOINT_ROLES:
            out[getattr(robot.legs[side], role) - 3] = (side, role)
    return out


def role_joints(robot: Biped, role: str) -> tuple[str, ...]:
    """The URDF names of the two legs' joints of ``role`` (left first)."""
    return tuple(robot.joint_names[getattr(robot.legs[side], role) - 3] for side in SIDES)


def limits(robot: Biped, options: GaitOptions) -> dict[str, Limit]:
    """Every limit of a gait problem on ``robot`` (its joint ranges as ``options`` sets them), by key."""
    robot = robot.with_joint_ranges(options.joint_ranges)
    stance = robot.legs[STANCE]
    out: dict[str, Limit] = {}

    def add(*args: object) -> None:
        limit = Limit(*args)  # type: ignore[arg-type]
        out[limit.key] = limit

    for role in JOINT_ROLES:
        index = getattr(stance, role) - 3
        joints = role_joints(robot, role)
        add(f"torque:{role}", "torque", f"{role} torque limit", joints, float(robot.torque_limit[index]), "N m", 1)
        add(f"velocity:{role}", "velocity", f"{role} speed limit", joints, float(robot.velocity_limit[index]),
            "rad/s", 1)
        add(f"range_lower:{role}", "joint_range", f"{role} range, lower end", joints, float(robot.lower[index]),
            "rad", -1)
        add(f"range_upper:{role}", "joint_range", f"{role} range, upper end", joints, float(robot.upper[index]),
            "rad", 1)
    add("friction", "friction", "friction coefficient μ", (), robot.friction, "", 1)
    add("min_normal_force", "normal_force", "smallest normal force", (), options.min_normal_force, "N", -1)
    add("impulse_normal", "normal_force", "impact impulse upward", (), None, "N s", 0)
    add("toe", "zmp", "sole toe (ankle to toe)", (), stance.toe_length, "m", 1)
    add("heel", "zmp", "sole heel (heel to ankle)", (), stance.heel_length, "m", 1)
    add("clearance", "clearance", "swing foot clearance", (), options.clearance, "m", -1)
    add("take_off", "clearance", "old stance foot leaves the ground upward at impact", (), None, "m/s", 0)
    add("landing", "clearance", "landing foot comes down at impact", (), None, "m/s", 0)
    lower, upper = options.torso_pitch_range
    add("torso_lower", "torso", "torso pitch at the half step's start, lower end", (), lower, "rad", -1)
    add("torso_upper", "torso", "torso pitch at the half step's start, upper end", (), upper, "rad", 1)
    add("min_double_support", "double_support", "shortest double support", (), options.min_double_support, "s", -1)
    add("feet_above_ground", "double_support", "back heel and front toe above the ground", (), None, "rad", 0)
    add("min_toe_rotation", "toe_rotation", "shortest toe rotation", (), options.min_toe_rotation, "s", -1)
    add("heel_above_ground", "toe_rotation", "stance heel above the ground in toe rotation", (), None, "rad", 0)
    add("time_law", "toe_rotation", "the toe rotation's time law exists (eq. (24))", (), None, "", 0)
    add("reach", "step", "the legs' reach", (), None, "m²", 0)
    add("step", "step", "step length bounds", (), None, "m", 0)
    add("max_phase_duration", "bound", "longest phase", (), options.max_phase_duration, "s", 1)
    return out


def with_limit(robot: Biped, options: GaitOptions, key: str, value: float) -> tuple[Biped, GaitOptions]:
    """``robot`` and ``options`` with the adjustable limit ``key`` set to ``value`` (in its unit).

    Joint limits change on both legs' joints of the role; the sole's toe or heel on both feet (the frames move
    along the sole, at ``q = 0``); joint ranges through ``options.joint_ranges`` (so that they apply over the
    URDF's and over earlier ranges), the rest in ``options`` or in the robot's friction.

    Raises:
        InvalidInput: ``key`` is no adjustable limit.
    """
    kind, _, role = key.partition(":")
    if kind in ("torque", "velocity") and role in JOINT_ROLES:
        attribute = "torque_limit" if kind == "torque" else "velocity_limit"
        array = getattr(robot, attribute).copy()
        array[[getattr(robot.legs[side], role) - 3 for side in SIDES]] = value
        return replace(robot, **{attribute: array}), options
    if kind in ("range_lower", "range_upper") and role in JOINT_ROLES:
        end = (role, value, None) if kind == "range_lower" else (role, None, value)
        return robot, replace(options, joint_ranges=(*options.joint_ranges, end))
    if key == "friction":
        return replace(robot, friction=float(value)), options
    if key in ("toe", "heel"):
        return with_sole(robot, key, float(value)), options
    if key in ("torso_lower", "torso_upper"):
        lower, upper = options.torso_pitch_range
        pair = (float(value), upper) if key == "torso_lower" else (lower, float(value))
        return robot, replace(options, torso_pitch_range=pair)
    fields = {"min_normal_force", "clearance", "min_double_support", "min_toe_rotation", "max_phase_duration"}
    if key in fields:
        changes: dict[str, Any] = {key: float(value)}
        return robot, replace(options, **changes)
    raise InvalidInput(f"'{key}' is no limit that can be changed: give one of torque:ROLE, velocity:ROLE, "
                       f"range_lower:ROLE, range_upper:ROLE (ROLE {', '.join(JOINT_ROLES)}), friction, toe, heel, "
                       f"torso_lower, torso_upper, {', '.join(sorted(fields))}")


def with_sole(robot: Biped, end: str, length: float) -> Biped:
    """``robot`` with both soles' ``end`` (``toe``: ankle to toe, ``heel``: heel to ankle) ``length`` m long.

    The toe or heel frame moves along the world x axis at ``q = 0`` (the sole is level there); the links' masses
    and the URDF text stay as they are.
    """
    model = robot.model.copy()
    data = model.createData()
    pin.framesForwardKinematics(model, data, np.zeros(model.nq))
    legs: dict[str, Leg] = {}
    for side, leg in robot.legs.items():
        frame = leg.toe_frame if end == "toe" else leg.heel_frame
        now = leg.toe_length if end == "toe" else leg.heel_length
        shift = (length - now) * (1.0 if end == "toe" else -1.0)
        parent = data.oMi[model.frames[frame].parentJoint]
        placement = model.frames[frame].placement.copy()
        placement.translation = placement.translation + parent.rotation.T @ np.array([shift, 0.0, 0.0])
        model.frames[frame].placement = placement
        moved = np.array([shift, 0.0])
        legs[side] = (replace(leg, toe_from_ankle=leg.toe_from_ankle + moved) if end == "toe"
                      else replace(leg, heel_from_ankle=leg.heel_from_ankle + moved))
    return replace(robot, model=model, legs=legs)


def inequality_rows(robot: Biped, options: GaitOptions, step: HalfStep,
                    only: Iterable[int] | None = None) -> list[Row]:
    """One ``Row`` per value of ``step.inequalities()``, in its order (``robot`` the problem's robot).

    With ``only``, the rows of those indices alone (in increasing order).
    """
    robot = robot.with_joint_ranges(options.joint_ranges)
    wanted = None if only is None else np.unique(np.asarray(list(only), dtype=int))
    rows: list[Row] = []
    start = 0
    for phase_index, phase in enumerate(step.phases):
        for name, values in phase.constraints.items():
            group = f"phase{phase_index}.{phase.kind}.{name}"
            array = np.asarray(values)
            width = 1 if array.ndim == 1 else array.shape[1]
            samples = phase.constraint_samples(name)
            for flat in _positions(wanted, start, array.size):
                sample = int(samples[flat // width])
                key, what, scale, unit, magnitude = _phase_row(robot, options, phase.stance, name, flat % width)
                rows.append(Row(start + flat, key, group, what, phase_index, phase.kind, sample,
                                float(phase.t[sample]), scale, unit, magnitude))
            start += array.size
    end = float(step.duration)
    for name, values in step.boundary.items():
        for k in _positions(wanted, start, np.size(values)):
            key, what, scale, unit, magnitude = _boundary_row(robot, options, step, name, k)
            rows.append(Row(start + k, key, f"boundary.{name}", what, None, "boundary", None, end, scale, unit,
                            magnitude))
        start += np.size(values)
    return rows


def _positions(wanted: np.ndarray | None, start: int, size: int) -> Iterable[int]:
    """The positions in a block of ``size`` rows from ``start`` that ``wanted`` (indices, sorted) holds; all if None."""
    if wanted is None:
        return range(size)
    inside = wanted[(wanted >= start) & (wanted < start + size)]
    return (int(i) - start for i in inside)


RowSpec = tuple[str, str, float, str, str | None]
"""A row's limit key, what it limits, its scale and unit, and ``Row.magnitude``."""


def _phase_row(robot: Biped, options: GaitOptions, stance: str, name: str, column: int) -> RowSpec:
    """The limit, description and scale of column ``column`` of a phase's constraint ``name``."""
    joint = robot.joint_names[column % 6]
    role = joint_roles(robot)[column % 6][1]
    weight = robot.mass * robot.gravity
    swing = "right" if stance == "left" else "left"
    if name == "actuators":
        if column < 12:
            return f"torque:{role}", f"{joint} torque", float(robot.torque_limit[column % 6]), "N m", "ratio"
        return f"velocity:{role}", f"{joint} speed", float(robot.velocity_limit[column % 6]), "rad/s", "ratio"
    if name == "joint_range":
        span = float(robot.upper[column % 6] - robot.lower[column % 6])
        end = "upper" if column < 6 else "lower"
        return f"range_{end}:{role}", f"{joint} position", span, "rad", "offset"
    if name in ("support", "back_support", "front_support"):
        foot = {"support": f"{stance} foot", "back_support": f"{stance} toe", "front_support": f"{swing} heel"}[name]
        if column == 0:
            return "min_normal_force", f"normal force on the {foot}", weight, "N", "offset"
        return "friction", f"friction on the {foot} (|fx| − μ fz)", weight, "N", None
    if name == "zmp":
        end = "toe" if column == 0 else "heel"
        leg = robot.legs[stance]
        return end, f"{stance} foot's ZMP ({end} side)", leg.toe_length + leg.heel_length, "m", "offset"
    if name == "clearance":
        point = "toe" if column == 0 else "heel"
        return "clearance", f"{swing} {point}'s clearance", options.clearance, "m", None
    if name == "heel_above_ground":
        return "heel_above_ground", f"{stance} heel's height in toe rotation", 1.0, "rad", None
    if name in ("path_inertia", "path_momentum"):
        return "time_law", f"toe rotation's {name.replace('_', ' ')} (eq. (24))", 1.0, "(scaled)", None
    if name == "feet_above_ground":
        return "feet_above_ground", f"{'back heel' if column == 0 else 'front toe'} above the ground", 1.0, "rad", None
    if name == "reach":
        return "reach", "the legs' reach in double support", robot.leg_length**2, "m²", None
    return name, name, 1.0, "(scaled)", None


def _boundary_row(robot: Biped, options: GaitOptions, step: HalfStep, name: str, k: int) -> RowSpec:
    """The limit, description and scale of row ``k`` of a boundary constraint ``name``."""
    if name == "toe_rotation":
        return "min_toe_rotation", "toe rotation's duration", options.min_toe_rotation, "s", None
    if name == "reach":
        return "reach", ("the legs' reach at touchdown" if k == 0 else "the legs' reach at the double support's "
                         "end"), robot.leg_length**2, "m²", None
    if name == "impact":
        leaving = 1 if step.phases[-1].kind == "toe_rotation" else 2
        labels = [("impulse_normal", "impact impulse upward"), ("friction", "impact impulse in the friction cone"),
                  ("friction", "impact impulse in the friction cone"), ("toe", "impact centre of pressure (toe side)"),
                  ("heel", "impact centre of pressure (heel side)")]
        labels += [("take_off", f"old stance {point} leaving upward") for point in ("toe", "heel")[:leaving]]
        labels += [("landing", f"landing {point} coming down") for point in ("toe", "heel")]
        key, what = labels[k]
        return key, what, 1.0, "(scaled)", None
    return name, name, 1.0, "(scaled)", None


def bound_limits(robot: Biped, gait: int, options: GaitOptions) -> list[BoundLimit]:
    """The limit behind each bound of ``gait``'s parameters: two per parameter (lower, upper), in order.

    A bound that moves when an adjustable limit changes (found by changing each by 1 %) belongs to it; the
    step length's bounds to ``step``; the rest are bounds of the search box (``bound:LABEL``), but for the phase
    durations' upper bound (``max_phase_duration``).
    """
    plan = layout(robot, gait, options)
    labels = plan.names()
    owner: dict[tuple[int, str], str] = {}
    for limit in limits(robot, options).values():
        if not limit.adjustable or limit.kind in ("torque",) or limit.key in ("toe", "heel", "clearance"):
            continue
        assert limit.value is not None
        changed = with_limit(robot, options, limit.key, limit.value * 1.01 + (0.01 if limit.value == 0 else 0.0))
        moved = layout(*changed[:1], gait, changed[1])
        for side, before, after in (("lower", plan.lower, moved.lower), ("upper", plan.upper, moved.upper)):
            for j in np.flatnonzero(before != after).tolist():
                owner.setdefault((j, side), limit.key)
    out = []
    for j, label in enumerate(labels):
        for side in ("lower", "upper"):
            default = "step" if label.startswith("step") else f"bound:{label}"
            out.append(BoundLimit(j, label, side, owner.get((j, side), default)))
    return out


def bound_limit(key: str, label: str) -> Limit:
    """The ``Limit`` of a search-box bound ``bound:LABEL`` (no physical limit, nothing to change)."""
    return Limit(key, "bound", f"search bound of {label}", (), None, "", 0)


RANKED_ROWS = 2000
"""The most violated rows among which ``worst_rows`` looks for its limits."""


def worst_rows(robot: Biped, options: GaitOptions, step: HalfStep, count: int = 3) -> Iterator[tuple[Row, float]]:
    """The ``count`` most violated rows of ``step``, each of another limit, with their values (largest first)."""
    values = step.inequalities()
    order = np.argsort(-np.where(np.isfinite(values), values, np.inf), kind="stable")
    rows = {row.index: row for row in inequality_rows(robot, options, step, only=order[:RANKED_ROWS])}
    seen: set[str] = set()
    for index in order[:RANKED_ROWS]:
        row = rows[int(index)]
        if row.limit in seen:
            continue
        seen.add(row.limit)
        yield row, float(values[index])
        if len(seen) >= count:
            return


def binding_statement(robot: Biped, options: GaitOptions, step: HalfStep, count: int = 3) -> str:
    """The most violated limits of ``step`` in words, ``; ``-separated (``Row.statement``)."""
    table = limits(robot, options)
    return "; ".join(row.statement(value, table.get(row.limit) or bound_limit(row.limit, row.limit))
                     for row, value in worst_rows(robot, options, step, count))
