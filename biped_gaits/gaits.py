"""The six gaits (Table 1) as compositions of phases, with the parameters of Table 2.

A gait maps its parameter vector to a half step: the sequence of sampled phases, the transitions between
them, and the boundary constraints. The state at the start of each phase is the end state of the previous
one; the start of the half step is the end of the last phase with the legs exchanged and the impact applied
(the periodicity relation (18)), so every half step the parameters describe is periodic by construction.

Parameters (all in SI units, rad, s, N):

========================  =====================================================  ==========================
block                     meaning                                                gaits: size
========================  =====================================================  ==========================
``step``                  step length d (ankle to ankle), m                      all: 1
``final``                 chart coordinates at the end of single support          1, 2: 3 (knees, torso);
                          (``charts.COORDINATES``)                               3: 4 (+ front foot pitch)
``final_rates``           velocity at the end of single support                  1: 6 joint rates;
                                                                                 2: 3 chart rates; 3: 4
``duration``              single-support duration, s                             all: 1
``middle``                joint angles at half the single support                 all: 6
``ds_final``              chart coordinates at the end of double support          3: 3 (knees, torso) + back
                                                                                 foot pitch = 4
``ds_final_rates``        their rates                                            3: 4
``ds_duration``           double-support duration, s                             3: 1
``front_force``           front heel horizontal force at τ = 0, 1/2, 1, N         3: 3
========================  =====================================================  ==========================

Totals 17, 14 and 28 for gaits 1, 2, 3 as in Table 2.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import charts, contact, dynamics
from .biped import Biped
from .errors import GaitError, UnknownGait
from .options import GaitOptions
from .phases import PhaseMotion, double_support, flat_foot
from .quadrature import simpson_weights

IMPLEMENTED_GAITS = (1, 2, 3)
IMPULSE_SPEED_SCALE = 1.0
"""Impulses are scaled by the robot's momentum at this speed, m/s."""
STANCE = "left"
"""The stance leg at the start of every half step."""


@dataclass(frozen=True)
class Block:
    """A named slice of the parameter vector with its bounds."""

    name: str
    lower: np.ndarray
    upper: np.ndarray

    @property
    def size(self) -> int:
        """Number of parameters in the block."""
        return len(self.lower)


@dataclass
class Layout:
    """The parameter vector of a gait: its blocks in order."""

    blocks: list[Block]

    @property
    def size(self) -> int:
        """Length of the parameter vector."""
        return sum(b.size for b in self.blocks)

    @property
    def lower(self) -> np.ndarray:
        """Lower bounds (n,)."""
        return np.concatenate([b.lower for b in self.blocks])

    @property
    def upper(self) -> np.ndarray:
        """Upper bounds (n,)."""
        return np.concatenate([b.upper for b in self.blocks])

    def unpack(self, x: np.ndarray) -> dict[str, np.ndarray]:
        """Split a parameter vector into its named blocks (views)."""
        out, start = {}, 0
        for block in self.blocks:
            out[block.name] = x[start : start + block.size]
            start += block.size
        return out

    def pack(self, values: dict[str, np.ndarray]) -> np.ndarray:
        """Join named blocks into a parameter vector."""
        return np.concatenate([np.asarray(values[b.name], dtype=float).reshape(b.size) for b in self.blocks])

    def names(self) -> list[str]:
        """One label per parameter, e.g. ``middle[3]``."""
        return [f"{b.name}[{i}]" for b in self.blocks for i in range(b.size)]


@dataclass
class Transition:
    """The end of a phase: impact or impactless, velocities before and after, impulses (body, point, value)."""

    after_phase: int
    kind: str
    v_minus: np.ndarray
    v_plus: np.ndarray
    impulses: list[tuple[str, np.ndarray, np.ndarray]] = field(default_factory=list)


@dataclass
class HalfStep:
    """A gait's half step: phases, transitions, boundary constraints, and the criterion."""

    gait: int
    step: float
    phases: list[PhaseMotion]
    transitions: list[Transition]
    boundary: dict[str, np.ndarray]

    @property
    def duration(self) -> float:
        """T, s."""
        return float(sum(p.duration for p in self.phases))

    @property
    def cost(self) -> float:
        """The criterion (32): ``(1/d) ∫₀ᵀ τᵀτ dt``, N² m s."""
        return sum(p.effort for p in self.phases) / self.step

    def inequalities(self) -> np.ndarray:
        """Every inequality value, phases then boundary, feasible where ``<= 0``."""
        parts = [np.ravel(c) for p in self.phases for c in p.constraints.values()]
        parts += [np.ravel(c) for c in self.boundary.values()]
        return np.concatenate(parts)

    def inequality_names(self) -> list[str]:
        """One label per inequality, in the order of ``inequalities``."""
        names = []
        for i, p in enumerate(self.phases):
            for key, value in p.constraints.items():
                names += [f"phase{i}.{p.kind}.{key}"] * np.size(value)
        for key, value in self.boundary.items():
            names += [f"boundary.{key}"] * np.size(value)
        return names


def check_gait(gait: object) -> int:
    """Return ``gait`` as an implemented gait number, or raise ``UnknownGait``."""
    if isinstance(gait, bool) or not isinstance(gait, int | np.integer) or not 1 <= int(gait) <= 6:
        raise UnknownGait(gait)
    if int(gait) not in IMPLEMENTED_GAITS:
        raise GaitError(f"gait {gait} (with the toe-rotation sub-phase) is not implemented yet; "
                        f"choose one of {', '.join(map(str, IMPLEMENTED_GAITS))}")
    return int(gait)


def _joint_bounds(robot: Biped) -> tuple[np.ndarray, np.ndarray]:
    return robot.lower.copy(), robot.upper.copy()


def layout(robot: Biped, gait: int, options: GaitOptions) -> Layout:
    """The parameter blocks of a gait with their bounds."""
    gait = check_gait(gait)
    knee = robot.legs[STANCE].knee - 3
    knee_range = (robot.lower[knee], robot.upper[knee])
    torso = options.torso_pitch_range
    rate_knee = robot.velocity_limit[knee]
    foot_rate, torso_rate = 10.0, 5.0
    heel_pitch = (-0.8, 0.0)
    toe_pitch = (0.0, 0.8)

    def block(name: str, pairs: list[tuple[float, float]]) -> Block:
        return Block(name, np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs]))

    knees_torso = [knee_range, knee_range, torso]
    knees_torso_rates = [(-rate_knee, rate_knee), (-rate_knee, rate_knee), (-torso_rate, torso_rate)]
    lower, upper = _joint_bounds(robot)
    blocks = [block("step", [(0.05, 1.5 * robot.leg_length)])]
    if gait == 1:
        blocks += [block("final", knees_torso),
                   block("final_rates", list(zip(-robot.velocity_limit, robot.velocity_limit, strict=True)))]
    elif gait == 2:
        blocks += [block("final", knees_torso), block("final_rates", knees_torso_rates)]
    else:
        blocks += [block("final", [heel_pitch, *knees_torso]),
                   block("final_rates", [(-foot_rate, foot_rate), *knees_torso_rates])]
    blocks += [block("duration", [(0.05, options.max_phase_duration)]),
               Block("middle", lower, upper)]
    if gait == 3:
        force = robot.friction * robot.mass * robot.gravity
        blocks += [block("ds_final", [toe_pitch, *knees_torso]),
                   block("ds_final_rates", [(-foot_rate, foot_rate), *knees_torso_rates]),
                   block("ds_duration", [(options.min_double_support, options.max_phase_duration / 2)]),
                   block("front_force", [(-force, force)] * 3)]
    return Layout(blocks)


def _flat_landing_state(robot: Biped, step: float, final: np.ndarray, rates: np.ndarray, gait: int):
    """Configuration with both feet flat and the velocity before touchdown (gaits 1, 2)."""
    chart = np.concatenate([[0.0, 0.0], final])
    q, margin = charts.double_contact_configuration(robot, STANCE, step, chart)
    contact.update_kinematics(robot, q)
    if gait == 1:  # swing foot free: the six joint rates
        held, selectors, values = [contact.flat_contact(robot, STANCE)], np.eye(9)[3:], rates
    else:  # impactless: both feet flat and still, the knees' and the torso's rates free
        held = [contact.flat_contact(robot, STANCE), contact.flat_contact(robot, charts.other(STANCE))]
        selectors, values = charts.coordinate_selectors(robot, STANCE)[2:], rates
    return q, charts.constrained_velocity(robot, held, selectors, values), margin


def _heel_contact_state(robot: Biped, step: float, chart: np.ndarray, rates: np.ndarray, back_flat: bool):
    """Configuration and velocity with the back foot flat (or on its toe) and the front heel still."""
    q, margin = charts.double_contact_configuration(robot, STANCE, step, chart)
    contact.update_kinematics(robot, q)
    selectors = charts.coordinate_selectors(robot, STANCE)
    heel = contact.point_contact(robot, charts.other(STANCE), "heel")
    if back_flat:
        held = [contact.flat_contact(robot, STANCE), heel]
        return q, charts.constrained_velocity(robot, held, selectors[1:], rates), margin
    held = [contact.point_contact(robot, STANCE, "toe"), heel]
    return q, charts.constrained_velocity(robot, held, selectors, rates), margin


def _flat_impact(robot: Biped, q: np.ndarray, v_minus: np.ndarray):
    """Flat-foot landing with take-off of the stance foot (section 2.3.8): v⁺, the record, its constraints."""
    swing, stance = robot.legs[charts.other(STANCE)], robot.legs[STANCE]
    landing = contact.flat_contact(robot, charts.other(STANCE))
    contact.update_kinematics(robot, q)
    result = dynamics.impact(robot, landing, q, v_minus)
    momentum = robot.mass * IMPULSE_SPEED_SCALE
    ix, iz = result.impulse
    mu = robot.friction
    length = swing.toe_length + swing.heel_length
    take_off = [contact.point_jacobian(robot, f)[1] @ result.v_plus for f in (stance.toe_frame, stance.heel_frame)]
    approach = [contact.point_jacobian(robot, f)[1] @ v_minus for f in (swing.toe_frame, swing.heel_frame)]
    constraints = np.array([
        -iz / momentum, (ix - mu * iz) / momentum, (-ix - mu * iz) / momentum,
        # The impulsive centre of pressure inside the sole, x_toe − M/Iz ∈ [x_heel, x_toe]: 0 ≤ M ≤ L Iz.
        -result.moment / (momentum * length), (result.moment - length * iz) / (momentum * length),
        -take_off[0], -take_off[1], approach[0], approach[1],
    ])
    record = Transition(0, "impact", v_minus, result.v_plus, [(landing.body, result.point, result.impulse)])
    return result.v_plus, record, constraints


def half_step(robot: Biped, gait: int, x: np.ndarray, options: GaitOptions, samples: int | None = None) -> HalfStep:
    """Build the half step of ``gait`` from its parameter vector ``x``.

    Args:
        robot: the biped.
        gait: 1, 2 or 3.
        x: parameters (see the module's table).
        options: constraint settings.
        samples: grid points per phase (default ``options.samples``); the output of a result uses more.
    """
    gait = check_gait(gait)
    p = layout(robot, gait, options).unpack(np.asarray(x, dtype=float))
    n = samples or options.samples
    tau, weights = np.linspace(0.0, 1.0, n), simpson_weights(n)
    step, duration = float(p["step"][0]), float(p["duration"][0])
    boundary: dict[str, np.ndarray] = {}
    if gait in (1, 2):
        q_end, v_end, margin = _flat_landing_state(robot, step, p["final"], p["final_rates"], gait)
        if gait == 1:
            v_plus, record, boundary["impact"] = _flat_impact(robot, q_end, v_end)
        else:
            v_plus, record = v_end, Transition(0, "impactless", v_end, v_end)
        start = robot.exchange(q_end, shift=step), robot.exchange(v_plus)
        boundary["reach"] = np.array([-margin / robot.leg_length**2])
        ss = flat_foot(robot, STANCE, start, p["middle"], (q_end[3:], v_end[3:]), duration, tau, weights, 0.0,
                       (0.0, duration), options)
        return HalfStep(gait, step, [ss], [record], boundary)
    # Gait 3: flat-foot single support, impactless heel touchdown, double support until the front foot is flat.
    q_touch, v_touch, margin = _heel_contact_state(robot, step, np.concatenate([[0.0], p["final"]]),
                                                   p["final_rates"], back_flat=True)
    ds_chart = np.concatenate([p["ds_final"][:1], [0.0], p["ds_final"][1:]])
    ds_rates = np.concatenate([p["ds_final_rates"][:1], [0.0], p["ds_final_rates"][1:]])
    q_end, v_end, margin_end = _heel_contact_state(robot, step, ds_chart, ds_rates, back_flat=False)
    start = robot.exchange(q_end, shift=step), robot.exchange(v_end)
    ss = flat_foot(robot, STANCE, start, p["middle"], (q_touch[3:], v_touch[3:]), duration, tau, weights, 0.0,
                   (0.0, duration), options)
    ds_duration = float(p["ds_duration"][0])
    # The front heel's force is given by its values at τ = 0, 1/2, 1: the quadratic through them (eq. (30)).
    f0, fm, f1 = p["front_force"]
    coefficients = np.array([f0, (-3 * f0 + 4 * fm - f1) / ds_duration, (2 * f0 - 4 * fm + 2 * f1) / ds_duration**2])
    ds = double_support(robot, STANCE, step, (q_touch, v_touch), (ds_chart, ds_rates), ds_duration, coefficients,
                        tau, weights, duration, options)
    boundary["reach"] = np.array([-margin, -margin_end]) / robot.leg_length**2
    transitions = [Transition(0, "impactless", v_touch, v_touch), Transition(1, "impactless", v_end, v_end)]
    return HalfStep(gait, step, [ss, ds], transitions, boundary)
