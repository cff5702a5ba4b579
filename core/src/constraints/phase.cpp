// The phases' constraints and effort gradient (constraints/phase.hpp), as `biped_gaits.motion.constraints` has them.
#include "biped_gaits/constraints/phase.hpp"

namespace biped_gaits {

Matrix actuator_limits(const Limits &limits, const Matrix &tau, const Matrix &v) {
  const Eigen::Index count = tau.rows(), joints = tau.cols();
  Matrix out(count, 4 * joints);
  for (Eigen::Index k = 0; k < count; ++k)
    for (Eigen::Index j = 0; j < joints; ++j) {
      const double torque = tau(k, j) / limits.torque[j], speed = v(k, 3 + j) / limits.velocity[j];
      out(k, j) = torque - 1.0;
      out(k, joints + j) = -torque - 1.0;
      out(k, 2 * joints + j) = speed - 1.0;
      out(k, 3 * joints + j) = -speed - 1.0;
    }
  return out;
}

Matrix actuator_limits_tangent(const Limits &limits, const Matrix &dtau, const Matrix &dv) {
  const Eigen::Index joints = limits.torque.size(), nv = joints + 3, count = dtau.rows() / joints, n = dtau.cols();
  Matrix out(count * 4 * joints, n);
  for (Eigen::Index k = 0; k < count; ++k)
    for (Eigen::Index j = 0; j < joints; ++j) {
      const auto torque = dtau.row(k * joints + j) / limits.torque[j];
      const auto speed = dv.row(k * nv + 3 + j) / limits.velocity[j];
      const Eigen::Index base = k * 4 * joints;
      out.row(base + j) = torque;
      out.row(base + joints + j) = -torque;
      out.row(base + 2 * joints + j) = speed;
      out.row(base + 3 * joints + j) = -speed;
    }
  return out;
}

Matrix joint_limits(const Limits &limits, const Matrix &q) {
  const Eigen::Index count = q.rows(), joints = limits.lower.size();
  Matrix out(count, 2 * joints);
  for (Eigen::Index k = 0; k < count; ++k)
    for (Eigen::Index j = 0; j < joints; ++j) {
      const double span = limits.upper[j] - limits.lower[j], joint = q(k, 3 + j);
      out(k, j) = (joint - limits.upper[j]) / span;
      out(k, joints + j) = (limits.lower[j] - joint) / span;
    }
  return out;
}

Matrix joint_limits_tangent(const Limits &limits, const Matrix &dq) {
  const Eigen::Index joints = limits.lower.size(), nv = joints + 3, count = dq.rows() / nv, n = dq.cols();
  Matrix out(count * 2 * joints, n);
  for (Eigen::Index k = 0; k < count; ++k)
    for (Eigen::Index j = 0; j < joints; ++j) {
      const auto joint = dq.row(k * nv + 3 + j) / (limits.upper[j] - limits.lower[j]);
      out.row(k * 2 * joints + j) = joint;
      out.row(k * 2 * joints + joints + j) = -joint;
    }
  return out;
}

Matrix support_force(const Limits &limits, const Matrix &force, double min_normal) {
  const Eigen::Index count = force.rows();
  Matrix out(count, 3);
  const double mu = limits.friction;
  for (Eigen::Index k = 0; k < count; ++k) {
    const double fx = force(k, 0), fz = force(k, 1);
    out(k, 0) = (min_normal - fz) / limits.weight;
    out(k, 1) = (fx - mu * fz) / limits.weight;
    out(k, 2) = (-fx - mu * fz) / limits.weight;
  }
  return out;
}

Matrix support_force_tangent(const Limits &limits, const Matrix &dforce) {
  const Eigen::Index count = dforce.rows() / 2, n = dforce.cols();
  Matrix out(count * 3, n);
  const double mu = limits.friction;
  for (Eigen::Index k = 0; k < count; ++k) {
    const auto fx = dforce.row(2 * k), fz = dforce.row(2 * k + 1);
    out.row(3 * k) = -fz / limits.weight;
    out.row(3 * k + 1) = (fx - mu * fz) / limits.weight;
    out.row(3 * k + 2) = (-fx - mu * fz) / limits.weight;
  }
  return out;
}

Matrix centre_of_pressure(const Vector &cop, double heel_x, double toe_x) {
  const double length = toe_x - heel_x;
  Matrix out(cop.size(), 2);
  out.col(0) = (cop.array() - toe_x) / length;
  out.col(1) = (heel_x - cop.array()) / length;
  return out;
}

Matrix centre_of_pressure_tangent(const Matrix &dcop, double heel_x, double toe_x) {
  const double length = toe_x - heel_x;
  Matrix out(dcop.rows() * 2, dcop.cols());
  for (Eigen::Index k = 0; k < dcop.rows(); ++k) {
    out.row(2 * k) = dcop.row(k) / length;
    out.row(2 * k + 1) = -dcop.row(k) / length;
  }
  return out;
}

Vector effort_gradient(const Matrix &tau, const Vector &weights, const Matrix &dtau, const Matrix &dweights) {
  const Eigen::Index count = tau.rows(), joints = tau.cols();
  Vector out = dweights.transpose() * tau.rowwise().squaredNorm();
  for (Eigen::Index k = 0; k < count; ++k)
    out += 2.0 * weights[k] * (tau.row(k) * dtau.middleRows(k * joints, joints)).transpose();
  return out;
}

}  // namespace biped_gaits
