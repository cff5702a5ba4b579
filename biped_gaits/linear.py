"""Solves of single small dense systems (9×9 and smaller): the transitions' constrained velocities (``charts``).

By ``numpy.linalg.solve``. LAPACK's ``dgesv`` called through SciPy was 3.5 µs faster on a 9×9 system (1.5 µs
against 5), under 0.5 % of a Python reference evaluation (1 to 3 such solves in 1–14 ms,
``benchmarks/evaluation.py``), and not worth SciPy's import on the optimize path (0.2–0.5 s, issue 30). The
phases' samples are batched systems (a leading sample axis), solved by ``numpy.linalg`` in one call; the compiled
core does its own solves.
"""

from __future__ import annotations

import numpy as np


def solve(matrix: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """``matrix⁻¹ rhs`` for a square ``matrix`` (k, k) and ``rhs`` (k,) or (k, m).

    Raises ``numpy.linalg.LinAlgError`` ("Singular matrix") when ``matrix`` is exactly singular (a zero pivot).
    """
    return np.linalg.solve(matrix, rhs)
