// The inequality constraints of a phase (paper section 3.4.1, `biped_gaits.motion.constraints`), each in its natural
// unit and feasible where <= 0, and their tangents; the phase's effort gradient (`PhaseMotion`'s criterion).
// Values are (N, k) over N samples, tangents (N k, n) sample-major.
#pragma once

#include "biped_gaits/derivatives/passes.hpp"

namespace biped_gaits {

/// The robot's limits as the constraints read them (`biped_gaits.robot.biped.Biped`).
struct Limits {
  Vector torque, velocity, lower, upper;  ///< (6) each: N m, rad/s, rad, rad
  double weight;                          ///< m g, N
  double friction;                        ///< mu
};

/// |tau| <= tau_max and |qdot| <= qdot_max: (N, 24); tangent from dtau (N 6, n) and dv (N nv, n).
Matrix actuator_limits(const Limits &limits, const Matrix &tau, const Matrix &v);
Matrix actuator_limits_tangent(const Limits &limits, const Matrix &dtau, const Matrix &dv);

/// lower <= q <= upper per joint: (N, 12); tangent from dq (N nv, n).
Matrix joint_limits(const Limits &limits, const Matrix &q);
Matrix joint_limits_tangent(const Limits &limits, const Matrix &dq);

/// fz >= min_normal and |fx| <= mu fz: (N, 3); tangent from dforce (N 2, n).
Matrix support_force(const Limits &limits, const Matrix &force, double min_normal);
Matrix support_force_tangent(const Limits &limits, const Matrix &dforce);

/// heel <= x_cop <= toe: (N, 2); tangent from dcop (N, n).
Matrix centre_of_pressure(const Vector &cop, double heel_x, double toe_x);
Matrix centre_of_pressure_tangent(const Matrix &dcop, double heel_x, double toe_x);

/// Gradient (n) of sum_k w_k |tau_k|^2 from dtau (N 6, n) and the weights' tangent (N, n).
Vector effort_gradient(const Matrix &tau, const Vector &weights, const Matrix &dtau, const Matrix &dweights);

}  // namespace biped_gaits
