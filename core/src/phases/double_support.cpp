// The double-support dynamics (double_support.hpp), in the order of the reference `phases.double_support`.
#include "biped_gaits/phases/double_support.hpp"

#include <Eigen/LU>

#include "biped_gaits/linear.hpp"
#include "biped_gaits/derivatives/dynamics_tangent.hpp"
#include "biped_gaits/derivatives/point_motion.hpp"

namespace biped_gaits {

std::optional<DoubleSupportArrays> double_support(const Model &model, Data &data, const DoubleSupportFrames &frames,
                                                  const Matrix &selectors, const Matrix &q, const Matrix &rates,
                                                  const Matrix &accelerations, const Vector &front_fx,
                                                  const DoubleSupportTangents *tangents) {
  const Eigen::Index count = q.rows(), nv = model.nv, joints = nv - 3, chart = selectors.rows();
  auto held = held_motion(model, data, {{frames.toe, 2}, {frames.heel, 2}}, selectors, q, rates, accelerations, {},
                          false);
  if (held.singular) return std::nullopt;
  DoubleSupportArrays out;
  out.v = held.v;
  out.a = held.a;
  MotionRecordArrays records;
  Matrix rhs(count, nv);
  if (tangents != nullptr) {
    records = record_motion(model, data, q, held.v, held.a, {frames.toe, frames.heel}, true, nullptr);
    rhs = records.rhs;
  } else {
    rhs = inverse_dynamics(model, data, q, held.v, held.a);
  }
  out.tau.resize(count, joints);
  out.back_force.resize(count, 2);
  out.front_force.resize(count, 2);
  for (Eigen::Index k = 0; k < count; ++k) {
    const auto toe = held.jacobian.middleRows(k * 4, 2), heel = held.jacobian.middleRows(k * 4 + 2, 2);
    // Unknowns (R1x, R1z, R2z); R2x moves to the right-hand side.
    Eigen::Matrix3d base;
    base << toe.leftCols(3), heel.row(1).head(3);
    const Eigen::Vector3d known = rhs.row(k).head(3).transpose() - heel.row(0).head(3).transpose() * front_fx[k];
    const Eigen::Matrix3d transposed = base.transpose();
    Eigen::Vector3d unknown;
    solve_into(transposed, known, unknown);
    out.back_force.row(k) = unknown.head<2>().transpose();
    out.front_force(k, 0) = front_fx[k];
    out.front_force(k, 1) = unknown[2];
    out.tau.row(k) = rhs.row(k).tail(joints) -
                     toe.rightCols(joints).transpose().lazyProduct(out.back_force.row(k).transpose()).transpose() -
                     heel.rightCols(joints).transpose().lazyProduct(out.front_force.row(k).transpose()).transpose();
  }
  if (tangents == nullptr) return out;
  const Eigen::Index n = tangents->charts.cols();
  out.dq.resize(count * nv, n);
  out.dv.resize(count * nv, n);
  out.da.resize(count * nv, n);
  out.dtau.resize(count * joints, n);
  out.dback.resize(count * 2, n);
  out.dfront.resize(count * 2, n);
  Matrix9 columns;
  columns.leftCols(joints) = Matrix9::Identity().rightCols(joints);
  DynamicsTangent dynamics(nv, n);
  HeldSystem system(n);
  StateTangents state(n);
  Tangent9 unknowns(kNv, n);
  for (Eigen::Index k = 0; k < count; ++k) {
    const Vector9 vk = held.v.row(k).transpose(), ak = held.a.row(k).transpose();
    const FrameRecord toe_record = FrameRecord::of(records, 0, k, count, vk, ak);
    const FrameRecord heel_record = FrameRecord::of(records, 1, k, count, vk, ak);
    HeldRowsMotion contacts;
    contacts.add(PointMotion(toe_record), 2);
    contacts.add(PointMotion(heel_record), 2);
    constrained_tangents(system, contacts.jacobian, contacts.velocity_q, contacts.acceleration_q,
                         contacts.acceleration_v, selectors, tangents->charts.middleRows(k * chart, chart),
                         tangents->charts.middleRows((count + k) * chart, chart),
                         tangents->charts.middleRows((2 * count + k) * chart, chart), state, &tangents->heel_moves);
    const Eigen::Matrix<double, kNv, 4> transposed = contacts.jacobian.transpose();
    columns.middleCols(joints, 2) = transposed.leftCols(2);
    columns.col(joints + 2) = transposed.col(3);
    const Matrix9 bending =
        force_hessian(joint_chain(toe_record, frames.toe_chain), frames.toe_chain, out.back_force.row(k).transpose()) +
        force_hessian(joint_chain(heel_record, frames.heel_chain), frames.heel_chain,
                      out.front_force.row(k).transpose());
    Tangent9 &rhs = dynamics(records, k, bending, state.dq, state.dv, state.da);
    rhs.noalias() -= transposed.col(2) * tangents->front_fx.row(k);  // the front heel's given horizontal force
    solve_into(columns, rhs, unknowns);
    out.dq.middleRows(k * nv, nv) = state.dq;
    out.dv.middleRows(k * nv, nv) = state.dv;
    out.da.middleRows(k * nv, nv) = state.da;
    out.dtau.middleRows(k * joints, joints) = unknowns.topRows(joints);
    out.dback.middleRows(k * 2, 2) = unknowns.middleRows(joints, 2);
    out.dfront.row(k * 2) = tangents->front_fx.row(k);
    out.dfront.row(k * 2 + 1) = unknowns.row(joints + 2);
  }
  return out;
}

std::optional<DoubleSupportPhase> double_support_phase(const Model &model, Data &data, const LegGeometry &rear,
                                                       const LegGeometry &fore, const DoubleSupportFrames &frames,
                                                       const Matrix &selectors, const Limits &limits,
                                                       double min_normal, double leg_scale, const Basis &basis,
                                                       const Vector &tau, const Vector &weights,
                                                       const DoubleSupportBoundary &boundary) {
  const Eigen::Index count = tau.size(), chart = selectors.rows();
  const double duration = boundary.duration;
  const Vector start_chart = selectors * boundary.start_q, start_rates = selectors * boundary.start_v;
  Matrix conditions(4, chart);  // eq. (29): c(0), c'(0) T, c(T), c'(T) T
  conditions << start_chart.transpose(), start_rates.transpose() * duration, boundary.end_chart.transpose(),
      boundary.end_rates.transpose() * duration;
  const auto motion = timed_motion(basis, conditions, duration);
  Vector fx(count);  // eq. (30) at t = tau T
  for (Eigen::Index k = 0; k < count; ++k) {
    const double t = tau[k] * duration;
    fx[k] = boundary.front_force[0] + boundary.front_force[1] * t + boundary.front_force[2] * t * t;
  }
  const auto contact = double_contact_configuration(rear, fore, model.nq, boundary.step, motion.values);
  DoubleSupportPhase out;
  out.q = contact.q;
  const bool differentiate = boundary.d_duration != nullptr;
  DoubleSupportTangents given;
  Matrix reach_gradient;
  if (differentiate) {
    const Vector &d_duration = *boundary.d_duration;
    const Eigen::Index n = d_duration.size();
    given.charts = timed_tangents(
        basis, motion,
        {selectors * *boundary.d_start_q,
         times_duration_tangent(start_rates, selectors * *boundary.d_start_v, duration, d_duration),
         *boundary.d_end_chart, times_duration_tangent(boundary.end_rates, *boundary.d_end_rates, duration, d_duration)},
        duration, d_duration);
    given.heel_moves = Matrix::Zero(4, n);  // the front heel is at x = step + const: it moves with the step
    given.heel_moves.row(2) = boundary.d_step->transpose();
    given.front_fx.resize(count, n);  // fx(tau) = f0 (1 - 3 tau + 2 tau^2) + f1/2 (4 tau - 4 tau^2) + f1 (2 tau^2 - tau)
    for (Eigen::Index k = 0; k < count; ++k) {
      const double s = tau[k];
      given.front_fx.row(k) = (1 - 3 * s + 2 * s * s) * boundary.d_front_force->row(0) +
                              (4 * s - 4 * s * s) * boundary.d_front_force->row(1) +
                              (2 * s * s - s) * boundary.d_front_force->row(2);
    }
    reach_gradient = reach_margin_gradient(rear, fore, boundary.step, motion.values);
  }
  auto samples = double_support(model, data, frames, selectors, out.q, motion.rates, motion.accelerations, fx,
                                differentiate ? &given : nullptr);
  if (!samples) return std::nullopt;
  out.samples = std::move(*samples);
  const auto &s = out.samples;
  out.t = boundary.t0 + tau.array() * duration;
  out.weights = weights * duration;
  out.actuators = actuator_limits(limits, s.tau, s.v);
  out.joint_range = joint_limits(limits, out.q);
  out.back_support = support_force(limits, s.back_force, min_normal);
  out.front_support = support_force(limits, s.front_force, min_normal);
  // The back heel and the front toe stay above the ground: back pitch >= 0, front pitch <= 0.
  out.feet_above_ground.resize(count, 2);
  out.feet_above_ground.col(0) = -motion.values.col(0);
  out.feet_above_ground.col(1) = motion.values.col(1);
  out.reach = -contact.margin / leg_scale;
  if (!differentiate) return out;
  const Vector &d_duration = *boundary.d_duration;
  const Eigen::Index n = d_duration.size();
  out.times = Vector::Ones(count) * boundary.d_t0->transpose() + tau * d_duration.transpose();
  out.d_weights = weights * d_duration.transpose();
  out.d_actuators = actuator_limits_tangent(limits, s.dtau, s.dv);
  out.d_joint_range = joint_limits_tangent(limits, s.dq);
  out.d_back_support = support_force_tangent(limits, s.dback);
  out.d_front_support = support_force_tangent(limits, s.dfront);
  out.d_feet_above_ground.resize(count * 2, n);
  out.d_reach.resize(count, n);
  for (Eigen::Index k = 0; k < count; ++k) {
    const auto coordinates = given.charts.middleRows(k * chart, chart);
    out.d_feet_above_ground.row(2 * k) = -coordinates.row(0);
    out.d_feet_above_ground.row(2 * k + 1) = coordinates.row(1);
    out.d_reach.row(k) = -(reach_gradient(k, 0) * boundary.d_step->transpose() +
                           reach_gradient.row(k).tail(5) * coordinates) /
                         leg_scale;
  }
  out.effort = effort_gradient(s.tau, out.weights, s.dtau, out.d_weights);
  return out;
}

}  // namespace biped_gaits
