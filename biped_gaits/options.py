"""The settings of a gait problem that a user may change (paper section 4.1 defaults)."""

from __future__ import annotations

import math
from dataclasses import dataclass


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
        max_phase_duration: longest phase, s (a bound that keeps the search away from standing still).
        refinement_rounds: how many times at most the constraints are added where the dense check finds them
            violated between the grid points, and the gait solved again (``refinement``); 0 (or less) checks only.
    """

    samples: int = 20
    min_normal_force: float = 100.0
    clearance: float = 0.03
    torso_pitch_range: tuple[float, float] = (math.radians(-6.0), math.radians(20.0))
    min_double_support: float = 0.05
    max_phase_duration: float = 2.0
    refinement_rounds: int = 6
