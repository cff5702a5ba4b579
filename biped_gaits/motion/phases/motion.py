"""The sampled motion of one phase, as every phase kind returns it."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class ContactForce:
    """Ground force on a link: where it acts (N, 2) world (x, z), m, and its value (N, 2) (fx, fz), N."""

    body: str
    point: np.ndarray
    force: np.ndarray


@dataclass
class PhaseJacobians:
    """Derivatives of a phase's outputs with respect to the n gait parameters (``derivatives``).

    Attributes:
        constraints: per name, (N, k, n): the tangent of each value of ``PhaseMotion.constraints``.
        effort: (n,) gradient of ``PhaseMotion.effort``.
        duration: (n,) gradient of the duration.
        final_q, final_v: (9, n) tangents of ``final_state()``.
        torque: (N, 6, n) tangents of ``PhaseMotion.tau``.
        weights: (N, n) tangents of ``PhaseMotion.weights``.
        times: (N, n) tangents of ``PhaseMotion.t``.
        swing_points: (N, 2, 2, n) tangents of ``PhaseMotion.swing_points`` (single support).
    """

    constraints: dict[str, np.ndarray]
    effort: np.ndarray
    duration: np.ndarray
    final_q: np.ndarray
    final_v: np.ndarray
    torque: np.ndarray
    weights: np.ndarray
    times: np.ndarray
    swing_points: np.ndarray | None = None

    @classmethod
    def of(cls, motion: PhaseMotion, torque: np.ndarray, weights: np.ndarray, duration: np.ndarray,
           final_q: np.ndarray, final_v: np.ndarray, constraints: dict[str, np.ndarray], times: np.ndarray,
           swing_points: np.ndarray | None = None) -> PhaseJacobians:
        """From the tangents of the torques (N, 6, n) and of the quadrature weights (N, n) of ``motion``."""
        squares = np.einsum("ij,ij->i", motion.tau, motion.tau)
        effort = squares @ weights + 2.0 * np.einsum("i,ij,ijn->n", motion.weights, motion.tau, torque)
        return cls(constraints, effort, duration, final_q, final_v, torque, weights, times, swing_points)


@dataclass
class PhaseMotion:
    """A phase sampled on a grid.

    Attributes:
        kind: ``"flat_foot"``, ``"toe_rotation"`` or ``"double_support"``.
        stance: the stance leg (the back leg in double support).
        t: (N,) times from the start of the half step, s.
        q, v, a: (N, 9) configuration, velocity, acceleration.
        tau: (N, 6) joint torques, N m, in ``joint_names`` order.
        contacts: ground forces on the links in contact.
        duration: s.
        weights: (N,) quadrature weights for ``∫ f dt`` over the phase, s.
        constraints: named (N,) or (N, k) arrays of inequality values, feasible where ``<= 0``, each in its
            own scaled unit (see ``constraints.py``).
        rows: for a constraint not imposed at every sample (the clearance), the sample (index) of each row.
        swing_points: (N, 2, 2) world x, z of the swing foot's toe and heel in single support, m (for the
            clearance, which ``gaits.half_step`` adds to ``constraints`` once the single support's window is known).
        jacobians: their derivatives, when the phase was sampled with tangents.
    """

    kind: str
    stance: str
    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    tau: np.ndarray
    contacts: list[ContactForce]
    duration: float
    weights: np.ndarray
    constraints: dict[str, np.ndarray] = field(default_factory=dict)
    rows: dict[str, np.ndarray] = field(default_factory=dict)
    swing_points: np.ndarray | None = None
    jacobians: PhaseJacobians | None = None

    @property
    def effort(self) -> float:
        """``∫ τᵀ τ dt`` over the phase, N² m² s (the integral of eq. (32))."""
        return float(self.weights @ np.einsum("ij,ij->i", self.tau, self.tau))

    def final_state(self) -> tuple[np.ndarray, np.ndarray]:
        """``(q, v)`` at the end of the phase."""
        return self.q[-1].copy(), self.v[-1].copy()

    def constraint_samples(self, name: str) -> np.ndarray:
        """The sample (index) of each row of ``constraints[name]``."""
        return self.rows.get(name, np.arange(len(self.t)))

    def at(self, samples: np.ndarray) -> PhaseMotion:
        """The motion at some of its samples (indices): times, states, torques, forces, weights; no constraints."""
        return PhaseMotion(self.kind, self.stance, self.t[samples], self.q[samples], self.v[samples],
                           self.a[samples], self.tau[samples],
                           [ContactForce(c.body, c.point[samples], c.force[samples]) for c in self.contacts],
                           self.duration, self.weights[samples])
