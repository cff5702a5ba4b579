"""General-purpose SQP solver: QP subproblems by Lawson–Hanson least distance (NNLS) or ProxQP (proxsuite).

Example:
    >>> from biped_gaits.optim import Problem, solve
    >>> r = solve(Problem(objective=lambda x: float((x ** 2).sum()), lb=[1.0, -5.0]), [3.0, 2.0])
    >>> r.status
    'optimal'

"""

from .errors import BoundsError, InvalidInputError, NonFiniteError, OptimError, OptionError, ShapeError
from .problem import Problem
from .result import IterationRecord, Multipliers, Result
from .sqp import solve

__all__ = [
    "BoundsError",
    "InvalidInputError",
    "IterationRecord",
    "Multipliers",
    "NonFiniteError",
    "OptimError",
    "OptionError",
    "Problem",
    "Result",
    "ShapeError",
    "solve",
]
