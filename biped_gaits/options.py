"""The settings of a gait problem that a user may change (paper section 4.1 defaults)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import InvalidInput

CLEARANCE_PROFILES = ("position", "time")
"""What the swing foot's clearance sinusoid is a function of (``GaitOptions.clearance_profile``)."""
JointRange = tuple[str, float | None, float | None]
"""``(joint, lower, upper)``, rad: a URDF joint name or a role (``hip``, ``knee``, ``ankle``: both legs); a
``None`` end keeps the URDF's."""
DEFAULT_STARTS = 2
"""How many of the starts of ``biped_gaits.solve.starts.ordered`` ``optimize`` tries by default (the first), beside
the continuations in speed (``NEIGHBOUR_SPEEDS``)."""
NEIGHBOUR_SPEEDS = {"slower": 0.8, "faster": 1.2}
"""The continuations in speed that ``optimize`` tries by default (``biped_gaits.solve.starts``): by start name, the
share of the speed at which each solves the gait first, to solve it again at the speed from the optima found there."""
WORKER_TIMEOUT = 60.0
"""s, how long a sweep on a Dask cluster waits while the cluster has no worker before it stops (``sweep``'s
``worker_timeout``, ``--worker-timeout``)."""
PORTFOLIO_EVERY = 1
"""A sweep (``biped_gaits.study.sweeps.sweep_gait``) runs ``optimize``'s default starts at its anchor speed and at
every ``PORTFOLIO_EVERY``-th speed from there (1, the default: at every speed; 0: at the anchor only), each start
alone, beside the continuation of the optima it carries; and wherever none of those ends optimal. With the default
starts at every speed, a sweep's result at a speed is at most ``optimize``'s default cost there (with every 2nd
speed, table3's gait 4 at 1.2 m/s had ended 16 % dearer); ``benchmarks/sweep_vs_optimize.py`` measures it."""
OUTPUT_SAMPLES = (3, 1000)
"""Fewest and most output samples per phase (``optimize(output_samples=)``, ``--samples``): below 3 the cost by
Simpson's rule does not re-check; the dense check uses 200, and memory grows with the samples."""
PRESETS: dict[str, tuple[JointRange, ...]] = {"straight-knees": (("knee", 0.0, None),)}
"""Named ``joint_ranges``: ``straight-knees`` lets the knees stretch fully (the release before the 6° knee range
of the paper robots)."""


def check_output_samples(samples: object, what: str = "output_samples") -> int:
    """``samples`` when it is a whole number within ``OUTPUT_SAMPLES``.

    Raises:
        InvalidInput: not a whole number, or outside ``OUTPUT_SAMPLES``; the message starts with ``what``.

    """
    low, high = OUTPUT_SAMPLES
    if isinstance(samples, bool) or not isinstance(samples, int) or not low <= samples <= high:
        raise InvalidInput(f"{what} {samples!r}: give {low} to {high} output samples per phase (the dense check "
                           "uses 200)")
    return samples


@dataclass(frozen=True)
class GaitOptions:
    """Constraint settings and discretization of a gait problem.

    Attributes:
        samples: grid points per phase where the constraints are imposed (paper section 3.4.1: 20).
        min_normal_force: smallest vertical ground reaction on a supporting foot, N (no take-off).
        clearance: height of the sinusoid the swing foot must stay above during single support, m.
        torso_pitch_range: allowed torso pitch at the start of the half step, rad (−6° to 20°; positive leans
            forward).
        min_double_support: shortest finite double support, s.
        min_toe_rotation: shortest toe rotation, s (0: none). The paper's existence conditions (24) are strict
            inequalities; a rotation that vanishes (heel-off at touchdown) takes them to their limit, where
            ``I(s) → 0`` and ``ṡ = σ / I`` grows without bound, and the derivatives with it: Gauss–Newton
            entries of 1e17 at rabbit's gait 4 at 0.5 m/s, whose QPs then fail, and table3's gait 6 at 0.3 m/s
            crawled to its iteration limit. With 3 ms, seven such cases (rabbit's gait 4 at 0.3, 0.5, 0.7 m/s,
            table3's gait 4 at 0.4, 0.5 and gait 6 at 0.2, 0.3) all end ``optimal``, at costs 0 to 2 % above the
            runs without a floor where those were optimal; with 5 ms and 10 ms too, at up to 5 % and 13 % above.
            ``benchmarks/low_speeds.py`` (table3, gaits 4 to 6 at 0.2 to 1.0 m/s): 27 of 27 optimal with 3 ms,
            26 of 27 without, the floor's costs 0.5 to 3.3 % above where it binds.
        max_phase_duration: longest phase, s (a bound that keeps the search away from standing still).
        refinement_rounds: how many times at most the constraints are added where the dense check finds them
            violated between the grid points, and the gait solved again (``refinement``); 0 (or less) checks only.
            10: table3's gait 4 at 0.9 m/s needs 7 (its dense violation 1.2e-2, 2.8e-4, 2.1e-3, 3.7e-4, 2.5e-5,
            2.2e-3, 4.3e-4, then 9e-11), and ended ``failed`` with the 6 of the release before.
        clearance_profile: what the clearance sinusoid is a function of (the paper says only "a sinusoidal
            function" of maximum ``clearance``): ``"position"``, each swing point's horizontal progress from
            lift-off to touchdown, ``z ≥ h sin(π (x − x_lo) / (x_td − x_lo))`` (a point that does not move
            forward only stays above the ground); or ``"time"``, ``z ≥ h sin(π t / T_single)``, which makes a
            swing foot that lifts off at rest (every impactless gait) jerk upward.
        joint_ranges: joint position ranges that replace the URDF's (``JointRange``), e.g.
            ``(("knee", 0.0, None),)`` for fully stretchable knees; ``Biped.with_joint_ranges`` applies them.
    """

    samples: int = 20
    min_normal_force: float = 100.0
    clearance: float = 0.03
    torso_pitch_range: tuple[float, float] = (math.radians(-6.0), math.radians(20.0))
    min_double_support: float = 0.05
    min_toe_rotation: float = 0.003
    max_phase_duration: float = 2.0
    refinement_rounds: int = 10
    clearance_profile: str = "position"
    joint_ranges: tuple[JointRange, ...] = ()

    def __post_init__(self) -> None:
        if not (math.isfinite(self.min_toe_rotation) and self.min_toe_rotation >= 0.0):
            raise InvalidInput(f"min_toe_rotation {self.min_toe_rotation!r} s: give a finite duration >= 0 "
                               f"(0: no floor)")
        if self.min_toe_rotation > self.max_phase_duration:
            raise InvalidInput(f"min_toe_rotation {self.min_toe_rotation:g} s (--min-toe-rotation): longer than any "
                               f"phase may last (max_phase_duration {self.max_phase_duration:g} s); give a shorter "
                               "floor, e.g. 0.01")
        if self.clearance_profile not in CLEARANCE_PROFILES:
            raise InvalidInput(f"clearance profile '{self.clearance_profile}': give one of "
                               f"{', '.join(CLEARANCE_PROFILES)}")
        ranges = tuple((str(joint), _angle(lower), _angle(upper)) for joint, lower, upper in self.joint_ranges)
        for joint, lower, upper in ranges:
            if lower is not None and upper is not None and not lower < upper:
                raise InvalidInput(f"joint range of '{joint}': the lower end {lower:g} rad must be below the "
                                   f"upper end {upper:g} rad")
        object.__setattr__(self, "joint_ranges", ranges)


def _angle(value: float | None) -> float | None:
    """A joint-range end as a float, rad (``None`` kept); NaN or infinite is an ``InvalidInput``."""
    if value is None:
        return None
    if not math.isfinite(float(value)):
        raise InvalidInput(f"joint range end {value!r}: give a finite angle in rad, or None to keep the URDF's")
    return float(value)


OPTION_NAMES = {
    "output_samples": "--samples", "solvers": "--solver", "resolution": "--resolution",
    "portfolio_every": "--portfolio-every", "options.samples": "--grid",
    "options.clearance_profile": "--clearance-profile", "options.min_toe_rotation": "--min-toe-rotation",
    "options.joint_ranges": "--joint-range",
}
"""The command line's name of each recorded sweep option (``sweep`` keyword or dotted ``GaitOptions`` field) that
has one; the others are named as recorded (``options.clearance``)."""


def option_name(key: str) -> str:
    """A recorded sweep option's name in messages: the command line's (``--grid``), else the recorded one."""
    return OPTION_NAMES.get(key, key)
