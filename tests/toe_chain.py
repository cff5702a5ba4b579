"""An independent model of the paper's biped: the 7-coordinate serial chain rooted at the stance toe.

Built from the published parameters (``biped_gaits.robot.paper_robots``), not from the URDF nor from Pinocchio:
positions of the mass centres are sums of rotated offsets, ``p = Σ R(w·q) c``, so velocities and
accelerations are exact closed forms, and the generalized forces follow from d'Alembert's principle,
``Q = Σ mᵢ Jᵢᵀ (aᵢ + g e_z) + Iᵢ wᵢ θ̈ᵢ + armature ⊙ q̈``.

Coordinates ``q_r = [θ0, ankle1, knee1, hip1, hip2, knee2, ankle2]``: θ0 the stance foot's world pitch, then
the joint angles of the stance leg (ankle up to hip) and the swing leg (hip down to ankle), each turning its
child about +y as in the URDF.
"""

from __future__ import annotations

import numpy as np

from biped_gaits.robot.paper_robots import PaperRobot

GRAVITY = 9.81


def _rotate(theta: float, c: np.ndarray) -> np.ndarray:
    return np.array([np.cos(theta) * c[0] + np.sin(theta) * c[1], -np.sin(theta) * c[0] + np.cos(theta) * c[1]])


def _rotate_prime(theta: float, c: np.ndarray) -> np.ndarray:
    return np.array([-np.sin(theta) * c[0] + np.cos(theta) * c[1], -np.cos(theta) * c[0] - np.sin(theta) * c[1]])


class ToeChain:
    """Planar biped rooted at the stance toe (stance leg first)."""

    def __init__(self, robot: PaperRobot):
        f, s, t, foot, fl = robot.femur, robot.tibia, robot.torso, robot.foot, robot.foot_link
        e = np.eye(7)
        # Absolute pitch of each body as a linear function of q_r (pitch of a child = parent + joint angle,
        # so going up the stance leg the joint angle is subtracted).
        w_foot1 = e[0]
        w_tibia1 = w_foot1 - e[1]
        w_femur1 = w_tibia1 - e[2]
        w_torso = w_femur1 - e[3]
        w_femur2 = w_torso + e[4]
        w_tibia2 = w_femur2 + e[5]
        w_foot2 = w_tibia2 + e[6]
        ankle1 = [(w_foot1, np.array([-foot.l_d, foot.h_p]))]
        knee1 = [*ankle1, (w_tibia1, np.array([0.0, s.length]))]
        hip = [*knee1, (w_femur1, np.array([0.0, f.length]))]
        knee2 = [*hip, (w_femur2, np.array([0.0, -f.length]))]
        ankle2 = [*knee2, (w_tibia2, np.array([0.0, -s.length]))]
        foot_com = np.array([fl.com, -foot.h_p / 2])
        self.bodies = [  # (mass, inertia, pitch weights, mass-centre terms)
            (fl.mass, fl.inertia, w_foot1, [*ankle1, (w_foot1, foot_com)]),
            (s.mass, s.inertia, w_tibia1, [*knee1, (w_tibia1, np.array([0.0, -s.com]))]),
            (f.mass, f.inertia, w_femur1, [*hip, (w_femur1, np.array([0.0, -f.com]))]),
            (t.mass, t.inertia, w_torso, [*hip, (w_torso, np.array([0.0, t.com]))]),
            (f.mass, f.inertia, w_femur2, [*hip, (w_femur2, np.array([0.0, -f.com]))]),
            (s.mass, s.inertia, w_tibia2, [*knee2, (w_tibia2, np.array([0.0, -s.com]))]),
            (fl.mass, fl.inertia, w_foot2, [*ankle2, (w_foot2, foot_com)]),
        ]
        m = robot.motors
        self.armature = np.array([0.0, m["ankle"].armature, m["knee"].armature, m["hip"].armature,
                                  m["hip"].armature, m["knee"].armature, m["ankle"].armature])
        self.mass = sum(b[0] for b in self.bodies)

    def _com(self, terms, q, dq, ddq):
        p, jac, acc = np.zeros(2), np.zeros((2, 7)), np.zeros(2)
        for w, c in terms:
            th, thd, thdd = w @ q, w @ dq, w @ ddq
            rp = _rotate_prime(th, c)
            p += _rotate(th, c)
            jac += np.outer(rp, w)
            acc += -_rotate(th, c) * thd**2 + rp * thdd
        return p, jac, acc

    def generalized_forces(self, q, dq, ddq) -> np.ndarray:
        """``M_r q̈ + h_r`` (7,)."""
        out = self.armature * ddq
        for mass, inertia, w, terms in self.bodies:
            _, jac, acc = self._com(terms, q, dq, ddq)
            out = out + mass * jac.T @ (acc + np.array([0.0, GRAVITY])) + inertia * w * (w @ ddq)
        return out

    def mass_matrix(self, q) -> np.ndarray:
        """``M_r`` (7, 7) (columns from unit accelerations, velocity and gravity terms removed)."""
        zero = np.zeros(7)
        h = self.generalized_forces(q, zero, zero)
        return np.column_stack([self.generalized_forces(q, zero, e) - h for e in np.eye(7)])

    def center_of_mass(self, q) -> np.ndarray:
        """World (x, z) of the mass centre relative to the toe."""
        zero = np.zeros(7)
        return sum(m * self._com(terms, q, zero, zero)[0] for m, _, _, terms in self.bodies) / self.mass
