"""Hock–Schittkowski test problems with analytic derivatives and published optima.

Source: W. Hock, K. Schittkowski, *Test Examples for Nonlinear Programming Codes*,
Lecture Notes in Economics and Mathematical Systems 187, Springer 1981.
Inequalities are stored in the ``h(x) <= 0`` convention (the book uses ``>= 0``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from biped_gaits.optim import Problem
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
Fn = Callable[[FloatArray], FloatArray]

INF = np.inf


@dataclass(frozen=True)
class HSProblem:
    """One Hock–Schittkowski problem.

    Attributes:
        name: e.g. ``"HS071"``.
        x0: Standard starting point.
        f_opt: Published optimal objective value.
        objective: ``f(x)``.
        gradient: ``grad f(x)``.
        eq: Equality constraints or None.
        eq_jacobian: Their Jacobian or None.
        ineq: Inequalities (``<= 0``) or None.
        ineq_jacobian: Their Jacobian or None.
        lb: Lower bounds or None.
        ub: Upper bounds or None.
        x_opt: Published solution, when unique.
    """

    name: str
    x0: tuple[float, ...]
    f_opt: float
    objective: Callable[[FloatArray], float]
    gradient: Fn
    eq: Fn | None = None
    eq_jacobian: Fn | None = None
    ineq: Fn | None = None
    ineq_jacobian: Fn | None = None
    lb: tuple[float, ...] | None = None
    ub: tuple[float, ...] | None = None
    x_opt: tuple[float, ...] | None = None

    def problem(self, analytic: bool = True) -> Problem:
        """The :class:`optim.Problem`; without derivatives when ``analytic`` is False."""
        return Problem(
            objective=self.objective,
            gradient=self.gradient if analytic else None,
            eq=self.eq, eq_jacobian=self.eq_jacobian if analytic else None,
            ineq=self.ineq, ineq_jacobian=self.ineq_jacobian if analytic else None,
            lb=None if self.lb is None else np.array(self.lb),
            ub=None if self.ub is None else np.array(self.ub))


def _a(*rows: object) -> FloatArray:
    return np.array(rows, dtype=float)


HS006 = HSProblem(
    "HS006", (-1.2, 1.0), 0.0,
    lambda x: (1 - x[0]) ** 2,
    lambda x: _a(-2 * (1 - x[0]), 0.0),
    eq=lambda x: _a(10 * (x[1] - x[0] ** 2)),
    eq_jacobian=lambda x: _a([-20 * x[0], 10.0]),
    x_opt=(1.0, 1.0))

HS007 = HSProblem(
    "HS007", (2.0, 2.0), -np.sqrt(3.0),
    lambda x: np.log(1 + x[0] ** 2) - x[1],
    lambda x: _a(2 * x[0] / (1 + x[0] ** 2), -1.0),
    eq=lambda x: _a((1 + x[0] ** 2) ** 2 + x[1] ** 2 - 4),
    eq_jacobian=lambda x: _a([4 * x[0] * (1 + x[0] ** 2), 2 * x[1]]),
    x_opt=(0.0, np.sqrt(3.0)))

HS010 = HSProblem(
    "HS010", (-10.0, 10.0), -1.0,
    lambda x: x[0] - x[1],
    lambda x: _a(1.0, -1.0),
    ineq=lambda x: _a(3 * x[0] ** 2 - 2 * x[0] * x[1] + x[1] ** 2 - 1),
    ineq_jacobian=lambda x: _a([6 * x[0] - 2 * x[1], -2 * x[0] + 2 * x[1]]),
    x_opt=(0.0, 1.0))

HS011 = HSProblem(
    "HS011", (4.9, 0.1), -8.498464223,
    lambda x: (x[0] - 5) ** 2 + x[1] ** 2 - 25,
    lambda x: _a(2 * (x[0] - 5), 2 * x[1]),
    ineq=lambda x: _a(x[0] ** 2 - x[1]),
    ineq_jacobian=lambda x: _a([2 * x[0], -1.0]))

HS012 = HSProblem(
    "HS012", (0.0, 0.0), -30.0,
    lambda x: 0.5 * x[0] ** 2 + x[1] ** 2 - x[0] * x[1] - 7 * x[0] - 7 * x[1],
    lambda x: _a(x[0] - x[1] - 7, 2 * x[1] - x[0] - 7),
    ineq=lambda x: _a(4 * x[0] ** 2 + x[1] ** 2 - 25),
    ineq_jacobian=lambda x: _a([8 * x[0], 2 * x[1]]),
    x_opt=(2.0, 3.0))

HS014 = HSProblem(
    "HS014", (2.0, 2.0), 9 - 2.875 * np.sqrt(7.0),
    lambda x: (x[0] - 2) ** 2 + (x[1] - 1) ** 2,
    lambda x: _a(2 * (x[0] - 2), 2 * (x[1] - 1)),
    eq=lambda x: _a(x[0] - 2 * x[1] + 1),
    eq_jacobian=lambda x: _a([1.0, -2.0]),
    ineq=lambda x: _a(x[0] ** 2 / 4 + x[1] ** 2 - 1),
    ineq_jacobian=lambda x: _a([x[0] / 2, 2 * x[1]]))

HS015 = HSProblem(
    "HS015", (-2.0, 1.0), 306.5,
    lambda x: 100 * (x[1] - x[0] ** 2) ** 2 + (1 - x[0]) ** 2,
    lambda x: _a(-400 * x[0] * (x[1] - x[0] ** 2) - 2 * (1 - x[0]), 200 * (x[1] - x[0] ** 2)),
    ineq=lambda x: _a(1 - x[0] * x[1], -x[0] - x[1] ** 2),
    ineq_jacobian=lambda x: _a([-x[1], -x[0]], [-1.0, -2 * x[1]]),
    ub=(0.5, INF),
    x_opt=(0.5, 2.0))

HS021 = HSProblem(
    "HS021", (-1.0, -1.0), -99.96,
    lambda x: 0.01 * x[0] ** 2 + x[1] ** 2 - 100,
    lambda x: _a(0.02 * x[0], 2 * x[1]),
    ineq=lambda x: _a(-10 * x[0] + x[1] + 10),
    ineq_jacobian=lambda x: _a([-10.0, 1.0]),
    lb=(2.0, -50.0), ub=(50.0, 50.0),
    x_opt=(2.0, 0.0))

HS026 = HSProblem(
    "HS026", (-2.6, 2.0, 2.0), 0.0,
    lambda x: (x[0] - x[1]) ** 2 + (x[1] - x[2]) ** 4,
    lambda x: _a(2 * (x[0] - x[1]), -2 * (x[0] - x[1]) + 4 * (x[1] - x[2]) ** 3, -4 * (x[1] - x[2]) ** 3),
    eq=lambda x: _a((1 + x[1] ** 2) * x[0] + x[2] ** 4 - 3),
    eq_jacobian=lambda x: _a([1 + x[1] ** 2, 2 * x[0] * x[1], 4 * x[2] ** 3]))

HS035 = HSProblem(
    "HS035", (0.5, 0.5, 0.5), 1.0 / 9.0,
    lambda x: (9 - 8 * x[0] - 6 * x[1] - 4 * x[2] + 2 * x[0] ** 2 + 2 * x[1] ** 2 + x[2] ** 2
               + 2 * x[0] * x[1] + 2 * x[0] * x[2]),
    lambda x: _a(-8 + 4 * x[0] + 2 * x[1] + 2 * x[2], -6 + 4 * x[1] + 2 * x[0], -4 + 2 * x[2] + 2 * x[0]),
    ineq=lambda x: _a(x[0] + x[1] + 2 * x[2] - 3),
    ineq_jacobian=lambda x: _a([1.0, 1.0, 2.0]),
    lb=(0.0, 0.0, 0.0),
    x_opt=(4 / 3, 7 / 9, 4 / 9))

HS039 = HSProblem(
    "HS039", (2.0, 2.0, 2.0, 2.0), -1.0,
    lambda x: -x[0],
    lambda x: _a(-1.0, 0.0, 0.0, 0.0),
    eq=lambda x: _a(x[1] - x[0] ** 3 - x[2] ** 2, x[0] ** 2 - x[1] - x[3] ** 2),
    eq_jacobian=lambda x: _a([-3 * x[0] ** 2, 1.0, -2 * x[2], 0.0], [2 * x[0], -1.0, 0.0, -2 * x[3]]),
    x_opt=(1.0, 1.0, 0.0, 0.0))

HS040 = HSProblem(
    "HS040", (0.8, 0.8, 0.8, 0.8), -0.25,
    lambda x: -x[0] * x[1] * x[2] * x[3],
    lambda x: _a(-x[1] * x[2] * x[3], -x[0] * x[2] * x[3], -x[0] * x[1] * x[3], -x[0] * x[1] * x[2]),
    eq=lambda x: _a(x[0] ** 3 + x[1] ** 2 - 1, x[0] ** 2 * x[3] - x[2], x[3] ** 2 - x[1]),
    eq_jacobian=lambda x: _a([3 * x[0] ** 2, 2 * x[1], 0.0, 0.0],
                             [2 * x[0] * x[3], 0.0, -1.0, x[0] ** 2],
                             [0.0, -1.0, 0.0, 2 * x[3]]))

HS043 = HSProblem(
    "HS043", (0.0, 0.0, 0.0, 0.0), -44.0,
    lambda x: x[0] ** 2 + x[1] ** 2 + 2 * x[2] ** 2 + x[3] ** 2 - 5 * x[0] - 5 * x[1] - 21 * x[2] + 7 * x[3],
    lambda x: _a(2 * x[0] - 5, 2 * x[1] - 5, 4 * x[2] - 21, 2 * x[3] + 7),
    ineq=lambda x: _a(x[0] ** 2 + x[1] ** 2 + x[2] ** 2 + x[3] ** 2 + x[0] - x[1] + x[2] - x[3] - 8,
                      x[0] ** 2 + 2 * x[1] ** 2 + x[2] ** 2 + 2 * x[3] ** 2 - x[0] - x[3] - 10,
                      2 * x[0] ** 2 + x[1] ** 2 + x[2] ** 2 + 2 * x[0] - x[1] - x[3] - 5),
    ineq_jacobian=lambda x: _a([2 * x[0] + 1, 2 * x[1] - 1, 2 * x[2] + 1, 2 * x[3] - 1],
                               [2 * x[0] - 1, 4 * x[1], 2 * x[2], 4 * x[3] - 1],
                               [4 * x[0] + 2, 2 * x[1] - 1, 2 * x[2], -1.0]),
    x_opt=(0.0, 1.0, 2.0, -1.0))

_HS044_C = _a([1, 2, 0, 0], [4, 1, 0, 0], [3, 4, 0, 0], [0, 0, 2, 1], [0, 0, 1, 2], [0, 0, 1, 1])
_HS044_D = _a(8, 12, 12, 8, 8, 5)

HS044 = HSProblem(
    "HS044", (0.0, 0.0, 0.0, 0.0), -15.0,
    lambda x: x[0] - x[1] - x[2] - x[0] * x[2] + x[0] * x[3] + x[1] * x[2] - x[1] * x[3],
    lambda x: _a(1 - x[2] + x[3], -1 + x[2] - x[3], -1 - x[0] + x[1], x[0] - x[1]),
    ineq=lambda x: _HS044_C @ x - _HS044_D,
    ineq_jacobian=lambda x: _HS044_C,
    lb=(0.0, 0.0, 0.0, 0.0),
    x_opt=(0.0, 3.0, 0.0, 4.0))

HS048 = HSProblem(
    "HS048", (3.0, 5.0, -3.0, 2.0, -2.0), 0.0,
    lambda x: (x[0] - 1) ** 2 + (x[1] - x[2]) ** 2 + (x[3] - x[4]) ** 2,
    lambda x: _a(2 * (x[0] - 1), 2 * (x[1] - x[2]), -2 * (x[1] - x[2]), 2 * (x[3] - x[4]), -2 * (x[3] - x[4])),
    eq=lambda x: _a(x.sum() - 5, x[2] - 2 * (x[3] + x[4]) + 3),
    eq_jacobian=lambda x: _a([1.0, 1.0, 1.0, 1.0, 1.0], [0.0, 0.0, 1.0, -2.0, -2.0]),
    x_opt=(1.0, 1.0, 1.0, 1.0, 1.0))

HS065 = HSProblem(
    "HS065", (-5.0, 5.0, 0.0), 0.9535288567,
    lambda x: (x[0] - x[1]) ** 2 + (x[0] + x[1] - 10) ** 2 / 9 + (x[2] - 5) ** 2,
    lambda x: _a(2 * (x[0] - x[1]) + 2 * (x[0] + x[1] - 10) / 9,
                 -2 * (x[0] - x[1]) + 2 * (x[0] + x[1] - 10) / 9, 2 * (x[2] - 5)),
    ineq=lambda x: _a(x[0] ** 2 + x[1] ** 2 + x[2] ** 2 - 48),
    ineq_jacobian=lambda x: _a([2 * x[0], 2 * x[1], 2 * x[2]]),
    lb=(-4.5, -4.5, -5.0), ub=(4.5, 4.5, 5.0))

HS071 = HSProblem(
    "HS071", (1.0, 5.0, 5.0, 1.0), 17.0140173,
    lambda x: x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2],
    lambda x: _a(x[3] * (2 * x[0] + x[1] + x[2]), x[0] * x[3], x[0] * x[3] + 1, x[0] * (x[0] + x[1] + x[2])),
    eq=lambda x: _a((x ** 2).sum() - 40),
    eq_jacobian=lambda x: (2 * x).reshape(1, 4),
    ineq=lambda x: _a(25 - x[0] * x[1] * x[2] * x[3]),
    ineq_jacobian=lambda x: _a([-x[1] * x[2] * x[3], -x[0] * x[2] * x[3], -x[0] * x[1] * x[3], -x[0] * x[1] * x[2]]),
    lb=(1.0, 1.0, 1.0, 1.0), ub=(5.0, 5.0, 5.0, 5.0),
    x_opt=(1.0, 4.7429994, 3.8211503, 1.3794082))

_HS076_C = _a([1, 2, 1, 1], [3, 1, 2, -1], [0, -1, -4, 0])
_HS076_D = _a(5, 4, -1.5)

HS076 = HSProblem(
    "HS076", (0.5, 0.5, 0.5, 0.5), -4.681818181,
    lambda x: (x[0] ** 2 + 0.5 * x[1] ** 2 + x[2] ** 2 + 0.5 * x[3] ** 2 - x[0] * x[2] + x[2] * x[3]
               - x[0] - 3 * x[1] + x[2] - x[3]),
    lambda x: _a(2 * x[0] - x[2] - 1, x[1] - 3, 2 * x[2] - x[0] + x[3] + 1, x[3] + x[2] - 1),
    ineq=lambda x: _HS076_C @ x - _HS076_D,
    ineq_jacobian=lambda x: _HS076_C,
    lb=(0.0, 0.0, 0.0, 0.0))

HS100 = HSProblem(
    "HS100", (1.0, 2.0, 0.0, 4.0, 0.0, 1.0, 1.0), 680.6300573,
    lambda x: ((x[0] - 10) ** 2 + 5 * (x[1] - 12) ** 2 + x[2] ** 4 + 3 * (x[3] - 11) ** 2 + 10 * x[4] ** 6
               + 7 * x[5] ** 2 + x[6] ** 4 - 4 * x[5] * x[6] - 10 * x[5] - 8 * x[6]),
    lambda x: _a(2 * (x[0] - 10), 10 * (x[1] - 12), 4 * x[2] ** 3, 6 * (x[3] - 11), 60 * x[4] ** 5,
                 14 * x[5] - 4 * x[6] - 10, 4 * x[6] ** 3 - 4 * x[5] - 8),
    ineq=lambda x: _a(2 * x[0] ** 2 + 3 * x[1] ** 4 + x[2] + 4 * x[3] ** 2 + 5 * x[4] - 127,
                      7 * x[0] + 3 * x[1] + 10 * x[2] ** 2 + x[3] - x[4] - 282,
                      23 * x[0] + x[1] ** 2 + 6 * x[5] ** 2 - 8 * x[6] - 196,
                      4 * x[0] ** 2 + x[1] ** 2 - 3 * x[0] * x[1] + 2 * x[2] ** 2 + 5 * x[5] - 11 * x[6]),
    ineq_jacobian=lambda x: _a(
        [4 * x[0], 12 * x[1] ** 3, 1.0, 8 * x[3], 5.0, 0.0, 0.0],
        [7.0, 3.0, 20 * x[2], 1.0, -1.0, 0.0, 0.0],
        [23.0, 2 * x[1], 0.0, 0.0, 0.0, 12 * x[5], -8.0],
        [8 * x[0] - 3 * x[1], 2 * x[1] - 3 * x[0], 4 * x[2], 0.0, 0.0, 5.0, -11.0]))

LIBRARY: tuple[HSProblem, ...] = (
    HS006, HS007, HS010, HS011, HS012, HS014, HS015, HS021, HS026, HS035, HS039, HS040,
    HS043, HS044, HS048, HS065, HS071, HS076, HS100,
)
