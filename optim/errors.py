"""Exception types raised by :mod:`optim`.

Every exception raised on purpose by the package derives from :class:`OptimError`,
so callers can catch one type.  Bad input raises a subclass of
:class:`InvalidInputError` (which is also a :class:`ValueError`).
"""


class OptimError(Exception):
    """Root of all exceptions raised by :mod:`optim`."""


class InvalidInputError(OptimError, ValueError):
    """The problem, the starting point or an option is unusable as given."""


class ShapeError(InvalidInputError):
    """An array (x0, bounds, constraint values, gradient, Jacobian) has the wrong shape."""


class NonFiniteError(InvalidInputError):
    """x0, or a function value or derivative at x0, contains NaN or infinity."""


class BoundsError(InvalidInputError):
    """The bounds are inconsistent, e.g. ``lb[i] > ub[i]`` or ``lb[i] == +inf``."""


class OptionError(InvalidInputError):
    """An unknown option name or an option value out of its allowed range."""
