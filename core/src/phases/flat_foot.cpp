// The flat-foot dynamics (flat_foot.hpp), in the order of the reference `phases.flat_foot`.
#include "biped_gaits/phases/flat_foot.hpp"

#include <Eigen/LU>

#include "biped_gaits/linear.hpp"
#include "biped_gaits/products.hpp"
#include "biped_gaits/derivatives/dynamics_tangent.hpp"
#include "biped_gaits/derivatives/point_motion.hpp"

namespace biped_gaits {

std::optional<FlatFootArrays> flat_foot(const Model &model, Data &data, const FlatFootFrames &frames,
                                        const Matrix &q, const Matrix &rates, const Matrix &accelerations,
                                        const Matrix *joint_tangents) {
  const Eigen::Index count = q.rows(), nv = model.nv, joints = nv - 3;
  const Matrix selectors = Matrix::Identity(nv, nv).bottomRows(joints);
  const bool tangents = joint_tangents != nullptr;
  auto held = held_motion(model, data, {{frames.toe, 3}}, selectors, q, rates, accelerations, frames.swing,
                          tangents);
  if (held.singular) return std::nullopt;
  FlatFootArrays out;
  out.v = held.v;
  out.a = held.a;
  out.points = held.positions;
  MotionRecordArrays records;
  Matrix rhs(count, nv);
  if (tangents) {
    records = record_motion(model, data, q, held.v, held.a, {frames.toe}, true, nullptr);
    rhs = records.rhs;
  } else {
    rhs = inverse_dynamics(model, data, q, held.v, held.a);
  }
  out.tau.resize(count, joints);
  out.force.resize(count, 2);
  out.moment.resize(count);
  out.cop.resize(count);
  for (Eigen::Index k = 0; k < count; ++k) {
    const auto jacobian = held.jacobian.middleRows(k * 3, 3);
    const Eigen::Matrix3d base = jacobian.leftCols(3).transpose();
    Eigen::Vector3d wrench;
    solve_into(base, rhs.row(k).head(3).transpose(), wrench);
    out.tau.row(k) = rhs.row(k).tail(joints) - jacobian.rightCols(joints).transpose().lazyProduct(wrench).transpose();
    out.force.row(k) = wrench.head<2>().transpose();
    out.moment[k] = wrench[2];
    out.cop[k] = frames.toe_x - wrench[2] / wrench[1];
  }
  if (!tangents) return out;
  const Eigen::Index n = joint_tangents->cols(), swing = static_cast<Eigen::Index>(frames.swing.size());
  out.dq.resize(count * nv, n);
  out.dv.resize(count * nv, n);
  out.da.resize(count * nv, n);
  out.dtau.resize(count * joints, n);
  out.dforce.resize(count * 2, n);
  out.dcop.resize(count, n);
  out.dpoints.resize(count * swing * 2, n);
  Matrix9 columns;
  columns.leftCols(joints) = selectors.transpose();
  DynamicsTangent dynamics(nv, n);
  HeldSystem system(n);
  StateTangents state(n);
  Tangent9 unknowns(kNv, n);
  for (Eigen::Index k = 0; k < count; ++k) {
    const Vector9 vk = held.v.row(k).transpose(), ak = held.a.row(k).transpose();
    const FrameRecord record = FrameRecord::of(records, 0, k, count, vk, ak);
    const PointMotion toe(record);
    constrained_tangents(system, toe.jacobian, toe.velocity_q, toe.acceleration_q, toe.acceleration_v, selectors,
                         joint_tangents->middleRows(k * joints, joints),
                         joint_tangents->middleRows((count + k) * joints, joints),
                         joint_tangents->middleRows((2 * count + k) * joints, joints), state);
    columns.rightCols(3) = toe.jacobian.transpose();
    const Matrix9 bending =
        force_hessian(joint_chain(record, frames.toe_chain), frames.toe_chain, out.force.row(k).transpose());
    solve_into(columns, dynamics(records, k, bending, state.dq, state.dv, state.da), unknowns);
    out.dq.middleRows(k * nv, nv) = state.dq;
    out.dv.middleRows(k * nv, nv) = state.dv;
    out.da.middleRows(k * nv, nv) = state.da;
    out.dtau.middleRows(k * joints, joints) = unknowns.topRows(joints);
    out.dforce.middleRows(k * 2, 2) = unknowns.middleRows(joints, 2);
    // cop = x_toe - m_y / f_z with the toe fixed
    const double fz = out.force(k, 1);
    out.dcop.row(k) = -(unknowns.row(joints + 2) * fz - out.moment[k] * unknowns.row(joints + 1)) / (fz * fz);
    for (Eigen::Index i = 0; i < swing; ++i)
      multiply(held.position_jacobians.middleRows<2>((k * swing + i) * 2), state.dq,
               out.dpoints.middleRows((k * swing + i) * 2, 2));
  }
  return out;
}

std::optional<FlatFootPhase> flat_foot_phase(const Model &model, Data &data, const LegGeometry &stance,
                                             const FlatFootFrames &frames, double heel_length, const Limits &limits,
                                             double min_normal, const Basis &basis, const Vector &tau,
                                             const Vector &weights, const FlatFootBoundary &boundary) {
  const Eigen::Index count = tau.size(), joints = model.nv - 3;
  const double duration = boundary.duration;
  Matrix conditions(5, joints);  // eq. (19): q(0), q'(0) T, q(T/2), q(T), q'(T) T
  conditions << boundary.start_q.tail(joints).transpose(), boundary.start_v.tail(joints).transpose() * duration,
      boundary.middle.transpose(), boundary.end_q.transpose(), boundary.end_v.transpose() * duration;
  const auto motion = timed_motion(basis, conditions, duration);
  FlatFootPhase out;
  out.q = stance_configuration(stance, model.nq, Vector::Zero(count), motion.values, frames.toe_x);
  const bool tangents = boundary.d_duration != nullptr;
  Matrix joint_tangents;
  if (tangents) {
    const Vector &d_duration = *boundary.d_duration;
    joint_tangents = timed_tangents(
        basis, motion,
        {boundary.d_start_q->bottomRows(joints),
         times_duration_tangent(boundary.start_v.tail(joints), boundary.d_start_v->bottomRows(joints), duration,
                                d_duration),
         *boundary.d_middle, *boundary.d_end_q,
         times_duration_tangent(boundary.end_v, *boundary.d_end_v, duration, d_duration)},
        duration, d_duration);
  }
  auto samples = flat_foot(model, data, frames, out.q, motion.rates, motion.accelerations,
                           tangents ? &joint_tangents : nullptr);
  if (!samples) return std::nullopt;
  out.samples = std::move(*samples);
  const auto &s = out.samples;
  out.t = boundary.t0 + tau.array() * duration;
  out.weights = weights * duration;
  out.actuators = actuator_limits(limits, s.tau, s.v);
  out.joint_range = joint_limits(limits, out.q);
  out.support = support_force(limits, s.force, min_normal);
  out.zmp = centre_of_pressure(s.cop, -heel_length, frames.toe_x);
  if (!tangents) return out;
  const Vector &d_duration = *boundary.d_duration;
  out.times = Vector::Ones(count) * boundary.d_t0->transpose() + tau * d_duration.transpose();
  out.d_weights = weights * d_duration.transpose();
  out.d_duration = d_duration;
  out.d_actuators = actuator_limits_tangent(limits, s.dtau, s.dv);
  out.d_joint_range = joint_limits_tangent(limits, s.dq);
  out.d_support = support_force_tangent(limits, s.dforce);
  out.d_zmp = centre_of_pressure_tangent(s.dcop, -heel_length, frames.toe_x);
  out.effort = effort_gradient(s.tau, out.weights, s.dtau, out.d_weights);
  return out;
}

}  // namespace biped_gaits
