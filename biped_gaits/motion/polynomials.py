"""Polynomial joint motions through boundary conditions (paper eqs. (19), (20), (29)).

A motion on a normalized time ``τ ∈ [0, 1]`` is a combination of basis polynomials, one per boundary
condition. Precomputing the basis on a grid turns every phase evaluation into three small matrix products:
``values = B @ conditions`` where ``conditions`` stacks the boundary data (one column per coordinate).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np


@dataclass(frozen=True)
class Basis:
    """Basis polynomials and their first two τ-derivatives on a grid: each (N, number of conditions), read-only."""

    values: np.ndarray
    first: np.ndarray
    second: np.ndarray


def _basis(tau: np.ndarray, conditions: np.ndarray) -> Basis:
    """Basis of the polynomials of degree ``len(conditions) - 1`` with the given condition rows.

    ``conditions`` (k, k): row i evaluates the monomial coefficients to the i-th boundary datum.
    """
    degree = conditions.shape[0]
    coefficients = np.linalg.inv(conditions)  # column j: the polynomial with datum j = 1, the others 0
    powers = np.arange(degree)
    monomials = tau[:, None] ** powers
    first = np.zeros_like(monomials)
    second = np.zeros_like(monomials)
    first[:, 1:] = powers[1:] * tau[:, None] ** (powers[1:] - 1)
    second[:, 2:] = powers[2:] * (powers[2:] - 1) * tau[:, None] ** (powers[2:] - 2)
    basis = Basis(monomials @ coefficients, first @ coefficients, second @ coefficients)
    for array in (basis.values, basis.first, basis.second):
        array.setflags(write=False)
    return basis


def _value_row(tau: float, degree: int) -> np.ndarray:
    return np.array([tau**k for k in range(degree)], dtype=float)


def _slope_row(tau: float, degree: int) -> np.ndarray:
    return np.array([k * tau ** (k - 1) if k else 0.0 for k in range(degree)], dtype=float)


def cubic(tau: np.ndarray) -> Basis:
    """Cubic through ``[y(0), y'(0), y(1), y'(1)]`` (eqs. (20), (29)); shared between calls on the same grid."""
    return _cubic(tuple(np.asarray(tau, dtype=float).tolist()))


def quartic(tau: np.ndarray) -> Basis:
    """Quartic through ``[y(0), y'(0), y(1/2), y(1), y'(1)]`` (eq. (19), intermediate configuration at T/2).

    Shared between calls on the same grid.
    """
    return _quartic(tuple(np.asarray(tau, dtype=float).tolist()))


@cache
def _cubic(tau: tuple[float, ...]) -> Basis:
    rows = [_value_row(0.0, 4), _slope_row(0.0, 4), _value_row(1.0, 4), _slope_row(1.0, 4)]
    return _basis(np.array(tau), np.array(rows))


@cache
def _quartic(tau: tuple[float, ...]) -> Basis:
    rows = [_value_row(0.0, 5), _slope_row(0.0, 5), _value_row(0.5, 5), _value_row(1.0, 5), _slope_row(1.0, 5)]
    return _basis(np.array(tau), np.array(rows))


def quadratic_in_time(tau: np.ndarray, duration: float, coefficients: np.ndarray) -> np.ndarray:
    """``d0 + d1 t + d2 t²`` at ``t = τ T`` (eq. (30)), coefficients in N, N/s, N/s²."""
    t = np.asarray(tau) * duration
    return coefficients[0] + coefficients[1] * t + coefficients[2] * t * t


def timed_tangents(basis: Basis, data: np.ndarray, data_tangent: np.ndarray, duration: float,
                   duration_tangent: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Tangents (N, m, n) of a motion in time ``t = τ T``: ``B @ data``, ``B′ @ data / T``, ``B″ @ data / T²``.

    Args:
        basis: the basis on the grid.
        data: (r, m) boundary data (velocities already multiplied by T).
        data_tangent: (r, m, n) its tangent.
        duration: T, s.
        duration_tangent: (n,) tangent of T.
    """
    rates = basis.first @ data / duration
    accelerations = basis.second @ data / duration**2
    ratio = duration_tangent / duration
    return (np.einsum("kr,rjn->kjn", basis.values, data_tangent),
            np.einsum("kr,rjn->kjn", basis.first, data_tangent) / duration - rates[:, :, None] * ratio,
            np.einsum("kr,rjn->kjn", basis.second, data_tangent) / duration**2
            - 2.0 * accelerations[:, :, None] * ratio)


def times_duration_tangent(rate: np.ndarray, rate_tangent: np.ndarray, duration: float,
                           duration_tangent: np.ndarray) -> np.ndarray:
    """Tangent (m, n) of a boundary datum ``rate · T`` (a velocity in units of the normalized time)."""
    return rate_tangent * duration + np.outer(rate, duration_tangent)
