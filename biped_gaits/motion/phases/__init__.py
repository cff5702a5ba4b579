"""The three kinds of phase of a half step: flat foot, toe rotation, double support."""

from .double_support import double_support
from .flat_foot import flat_foot
from .motion import ContactForce, PhaseMotion
from .toe_rotation import toe_rotation

__all__ = ["ContactForce", "PhaseMotion", "double_support", "flat_foot", "toe_rotation"]
