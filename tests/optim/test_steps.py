"""Step-level behaviour: BFGS scaling and the evaluations spent by the line search."""

from __future__ import annotations

import numpy as np

from optim import solve
from optim.bfgs import DampedBFGS
from tests.optim.hs_problems import LIBRARY


def test_first_bfgs_update_scale_is_below_shanno_phua() -> None:
    """The initial scale is ``|y| / |s|``, well below the largest curvature ``y'y / s'y``."""
    hessian = np.diag([1.0, 1e4, 1.0])
    s = np.array([1.0, 1e-2, 0.0])
    y = hessian @ s
    bfgs = DampedBFGS(3)
    bfgs.update(s, y)
    assert np.all(np.linalg.eigvalsh(bfgs.matrix) > 0.0)
    # The unexplored third axis keeps the scale |y|/|s| (about 100), not y'y/s'y (about 5000).
    assert np.isclose(bfgs.matrix[2, 2], np.linalg.norm(y) / np.linalg.norm(s))
    assert bfgs.matrix[2, 2] < 0.1 * (y @ y) / (s @ y)


def test_no_second_order_correction_with_linear_constraints() -> None:
    """With linear constraints a rejected full step never costs a correction evaluation."""
    hs = next(p for p in LIBRARY if p.name == "HS048")
    result = solve(hs.problem(), np.array(hs.x0))
    assert result.status == "optimal"
    assert not any(record.second_order_correction for record in result.history)
    # One evaluation at x0 and one per iteration, plus the backtracks of the first step.
    assert result.nfev <= result.nit + 3
