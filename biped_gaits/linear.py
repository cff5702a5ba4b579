"""Solves of single small dense systems (9×9 and smaller), by LAPACK's ``dgesv`` directly.

``numpy.linalg.solve`` and ``inv`` spend 5–12 µs on their machinery for a 9×9 system, ``dgesv`` 1.5–2.5 µs. The
one-state constrained velocities of ``charts`` (the transitions) use it; the phases' samples are batched systems
(a leading sample axis), which keep ``numpy.linalg``, looping in C.
"""

from __future__ import annotations

from functools import cache

import numpy as np
from scipy.linalg import lapack


def solve(matrix: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """``matrix⁻¹ rhs`` for a square ``matrix`` (k, k) and ``rhs`` (k,) or (k, m).

    Raises ``numpy.linalg.LinAlgError`` when ``matrix`` is exactly singular, as ``numpy.linalg.solve`` does.
    """
    _, _, solution, info = lapack.dgesv(matrix, rhs)
    if info > 0:
        raise np.linalg.LinAlgError(f"singular matrix (pivot {info} is zero)")
    return solution


def inverse(matrix: np.ndarray) -> np.ndarray:
    """``matrix⁻¹`` (k, k); raises ``numpy.linalg.LinAlgError`` when it is exactly singular."""
    return solve(matrix, _identity(len(matrix)))


@cache
def _identity(size: int) -> np.ndarray:
    """The read-only identity (size, size) (``dgesv`` copies its right-hand side)."""
    identity = np.eye(size)
    identity.setflags(write=False)
    return identity
