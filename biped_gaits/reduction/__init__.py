"""Any humanoid to a sagittal 7-link biped: ``reduce(source, directory)``, ``biped-gaits reduce SOURCE --out DIR``.

The steps, each in its own module: ``source`` (the URDF, a path or a robot of ``example-robot-data``), ``legs``
(the two legs, their pitch joints, the direction the robot faces), ``soles`` (each sole from the foot's geometry),
``lumping`` (every other joint locked at the posture, every link merged into one of the seven), ``symmetry`` (the
two legs made one), ``files`` (the URDF and sidecar written, the summary printed); ``pipeline`` runs them and
``result`` is what they found. It imports the ``robot`` wing and nothing above it.
"""

from .pipeline import reduce, reduced
from .result import KeptJoint, Reduction

__all__ = ["KeptJoint", "Reduction", "reduce", "reduced"]
