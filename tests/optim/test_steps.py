"""Step-level behaviour: BFGS scaling and the evaluations spent by the line search."""

from __future__ import annotations

import numpy as np

from optim import solve
from optim.bfgs import DampedBFGS
from tests.optim.hs_problems import LIBRARY


def test_first_bfgs_update_uses_curvature_along_the_step() -> None:
    """The initial scale is ``s'y / s's``, not the largest curvature ``y'y / s'y``."""
    hessian = np.diag([1.0, 1e4, 1.0])
    s = np.array([1.0, 1e-2, 0.0])
    bfgs = DampedBFGS(3)
    bfgs.update(s, hessian @ s)
    assert np.allclose(bfgs.matrix @ s, hessian @ s)
    # The unexplored third axis gets the scale s'y/s's (about 2), not y'y/s'y (about 5000).
    assert bfgs.matrix[2, 2] < 10.0


def test_no_second_order_correction_with_linear_constraints() -> None:
    """With linear constraints a rejected full step never costs a correction evaluation."""
    hs = next(p for p in LIBRARY if p.name == "HS048")
    result = solve(hs.problem(), np.array(hs.x0))
    assert result.status == "optimal"
    assert not any(record.second_order_correction for record in result.history)
    # One evaluation at x0 and one per iteration, plus the backtracks of the first step.
    assert result.nfev <= result.nit + 3
