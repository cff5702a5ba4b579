// The toe rotation's two passes (toe_rotation.hpp), in the order of the reference `phases.toe_rotation`.
#include "biped_gaits/phases/toe_rotation.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>
#include <pinocchio/algorithm/centroidal.hpp>

#include "biped_gaits/linear.hpp"
#include "biped_gaits/products.hpp"
#include "biped_gaits/derivatives/dynamics_tangent.hpp"
#include "biped_gaits/derivatives/point_motion.hpp"

namespace biped_gaits {
namespace {

/// L_y + (c - p)_z h_x - (c - p)_x h_z: the y moment about a point of a momentum (6) or of its tangent (6, n),
/// with the tangent of the lever (2, n), into the row `out` (n): `derivatives.momentum_tangents`' about_point.
template <typename Row>
void about_point(const Eigen::Matrix<double, 6, 1> &value, const Eigen::Ref<const Matrix> &tangent,
                 const Eigen::Vector2d &lever, const Eigen::Ref<const Matrix> &lever_tangent, Row &&out) {
  out = tangent.row(4) + lever_tangent.row(1) * value[0] + lever[1] * tangent.row(0) -
        lever_tangent.row(0) * value[2] - lever[0] * tangent.row(2);
}

/// L_y + (c - p)_z h_x - (c - p)_x h_z at each sample: `dynamics.moment_about`.
Vector moment_about(const Matrix &momentum, const Matrix &lever) {
  return momentum.col(4).array() + lever.col(1).array() * momentum.col(0).array() -
         lever.col(0).array() * momentum.col(2).array();
}

/// The values at the nodes of a grid's samples (N) or of their tangents (N, n).
Matrix at_nodes(const Matrix &values, const std::vector<int> &nodes) {
  Matrix out(static_cast<Eigen::Index>(nodes.size()), values.cols());
  for (std::size_t i = 0; i < nodes.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = values.row(nodes[i]);
  return out;
}

}  // namespace

std::optional<ToePathArrays> toe_path(const Model &model, Data &data, const ToeFrames &frames, const Matrix &selectors,
                                      const Matrix &q, const Matrix &slope, const Matrix &curvature,
                                      const Matrix *path_tangents) {
  const Eigen::Index count = q.rows(), nv = model.nv, path = selectors.rows();
  const bool tangents = path_tangents != nullptr;
  auto held = held_motion(model, data, {{frames.toe, 2}}, selectors, q, slope, curvature, frames.swing, tangents);
  if (held.singular) return std::nullopt;
  ToePathArrays out;
  out.v1 = held.v;
  out.a1 = held.a;
  out.points = held.positions;
  out.held_jacobian = held.jacobian;
  out.momentum.resize(count, 6);
  out.momentum_rate.resize(count, 6);
  out.lever.resize(count, 2);
  if (!tangents) {
    for (Eigen::Index k = 0; k < count; ++k) {
      pinocchio::computeCentroidalMomentumTimeVariation(model, data, Vector(q.row(k).transpose()),
                                                        Vector(held.v.row(k).transpose()),
                                                        Vector(held.a.row(k).transpose()));
      out.momentum.row(k) = data.hg.toVector().transpose();
      out.momentum_rate.row(k) = data.dhg.toVector().transpose();
      out.lever(k, 0) = data.com[0][0] - frames.toe_point[0];
      out.lever(k, 1) = data.com[0][2] - frames.toe_point[1];
    }
    return out;
  }
  const Vector point = frames.toe_point;
  const auto records = record_motion(model, data, q, held.v, held.a, {frames.toe}, false, &point);
  out.lever = records.lever;
  const Eigen::Index n = path_tangents->cols(), swing = static_cast<Eigen::Index>(frames.swing.size());
  const auto chain_rows = static_cast<Eigen::Index>(frames.toe_chain.size()) + 1;
  out.dq.resize(count * nv, n);
  out.dv1.resize(count * nv, n);
  out.da1.resize(count * nv, n);
  out.dpoints.resize(count * swing * 2, n);
  out.dinertia.resize(count, n);
  out.dinertia_rate.resize(count, n);
  out.dgravity.resize(count, n);
  out.toe_jacobian.resize(count * 2, nv);
  out.toe_chains.resize(count * chain_rows, 2);
  HeldSystem system(n);
  StateTangents state(n);
  Eigen::Matrix<double, 2, Eigen::Dynamic> com(2, n);
  Eigen::Matrix<double, 6, Eigen::Dynamic> d_momentum(6, n), d_rate(6, n);
  for (Eigen::Index k = 0; k < count; ++k) {
    const Vector9 vk = held.v.row(k).transpose(), ak = held.a.row(k).transpose();
    out.momentum.row(k) = records.momentum.row(2 * k);
    out.momentum_rate.row(k) = records.momentum.row(2 * k + 1);
    const FrameRecord record = FrameRecord::of(records, 0, k, count, vk, ak);
    HeldRowsMotion toe;
    toe.add(PointMotion(record), 2);
    constrained_tangents(system, toe.jacobian, toe.velocity_q, toe.acceleration_q, toe.acceleration_v, selectors,
                         path_tangents->middleRows(k * path, path), path_tangents->middleRows((count + k) * path, path),
                         path_tangents->middleRows((2 * count + k) * path, path), state);
    out.dq.middleRows(k * nv, nv) = state.dq;
    out.dv1.middleRows(k * nv, nv) = state.dv;
    out.da1.middleRows(k * nv, nv) = state.da;
    for (Eigen::Index i = 0; i < swing; ++i)
      multiply(held.position_jacobians.middleRows<2>((k * swing + i) * 2), state.dq,
               out.dpoints.middleRows((k * swing + i) * 2, 2));
    // The momenta about the toe: `derivatives.momentum_tangents`.
    const auto partial = [&](int j) { return records.momentum_partials.middleRows<6>(k * 24 + 6 * j); };
    multiply(records.com_jacobian.middleRows<2>(k * 2), state.dq, com);
    multiply(partial(0), state.dq, d_momentum);
    multiply(records.centroidal_map.middleRows<6>(k * 6), state.dv, d_momentum, Into::add);
    multiply(partial(1), state.dq, d_rate);
    multiply(partial(2), state.dv, d_rate, Into::add);
    multiply(partial(3), state.da, d_rate, Into::add);
    const Eigen::Vector2d lever = records.lever.row(k).transpose();
    about_point(records.momentum.row(2 * k).transpose(), d_momentum, lever, com, out.dinertia.row(k));
    about_point(records.momentum.row(2 * k + 1).transpose(), d_rate, lever, com, out.dinertia_rate.row(k));
    out.dgravity.row(k) = frames.weight * com.row(0);
    out.toe_jacobian.middleRows(k * 2, 2) = toe.jacobian;
    out.toe_chains.middleRows(k * chain_rows, chain_rows) = joint_chain(record, frames.toe_chain);
  }
  return out;
}

ToeDynamicsArrays toe_dynamics(const Model &model, Data &data, const ToeFrames &frames, const Matrix &q,
                               const Matrix &v, const Matrix &a, const Matrix &held_jacobian, const Matrix *state_tangents,
                               const Matrix *toe_jacobian, const Matrix *toe_chains) {
  const Eigen::Index count = q.rows(), nv = model.nv, joints = nv - 3;
  const bool tangents = state_tangents != nullptr;
  MotionRecordArrays records;
  Matrix rhs(count, nv);
  if (tangents) {
    records = record_motion(model, data, q, v, a, {}, true, nullptr);
    rhs = records.rhs;
  } else {
    rhs = inverse_dynamics(model, data, q, v, a);
  }
  ToeDynamicsArrays out;
  out.tau.resize(count, joints);
  out.force.resize(count, 2);
  for (Eigen::Index k = 0; k < count; ++k) {
    // The x, z base columns of a point Jacobian are the identity: the base x, z rows give the toe force (5).
    const Eigen::Vector2d force = rhs.row(k).head(2).transpose();
    out.force.row(k) = force.transpose();
    out.tau.row(k) = rhs.row(k).tail(joints) -
                     held_jacobian.middleRows(k * 2, 2).rightCols(joints).transpose().lazyProduct(force).transpose();
  }
  if (!tangents) return out;
  const Eigen::Index n = state_tangents->cols();
  const auto chain_rows = static_cast<Eigen::Index>(frames.toe_chain.size()) + 1;
  out.dtau.resize(count * joints, n);
  out.dforce.resize(count * 2, n);
  // The equations that give the toe force and the torques; the base pitch row is the under-actuated one.
  const int actuated[kNv - 1] = {0, 1, 3, 4, 5, 6, 7, 8};
  Eigen::Matrix<double, kNv, kNv - 1> columns;
  Eigen::Matrix<double, kNv - 1, kNv - 1> system;
  Eigen::Matrix<double, kNv - 1, Eigen::Dynamic> right(kNv - 1, n), unknowns(kNv - 1, n);
  columns.leftCols(joints) = Matrix9::Identity().rightCols(joints);
  DynamicsTangent dynamics(nv, n);
  for (Eigen::Index k = 0; k < count; ++k) {
    const auto dq = state_tangents->middleRows(k * nv, nv);
    const auto dv = state_tangents->middleRows((count + k) * nv, nv);
    const auto da = state_tangents->middleRows((2 * count + k) * nv, nv);
    columns.rightCols(2) = toe_jacobian->middleRows(k * 2, 2).transpose();
    const Matrix9 bending = force_hessian(toe_chains->middleRows(k * chain_rows, chain_rows), frames.toe_chain,
                                          out.force.row(k).transpose());
    const Tangent9 &rhs = dynamics(records, k, bending, dq, dv, da);
    for (int r = 0; r < kNv - 1; ++r) {
      system.row(r) = columns.row(actuated[r]);
      right.row(r) = rhs.row(actuated[r]);
    }
    solve_into(system, right, unknowns);
    out.dtau.middleRows(k * joints, joints) = unknowns.topRows(joints);
    out.dforce.middleRows(k * 2, 2) = unknowns.bottomRows(2);
  }
  return out;
}

std::optional<ToeRotationPhase> toe_rotation_phase(const Model &model, Data &data, const LegGeometry &stance,
                                                   const ToeFrames &frames, const Matrix &selectors,
                                                   const Limits &limits, double min_normal, double momentum_scale,
                                                   double floor, const Basis &basis, const ToeGrid &grid,
                                                   const ToeBoundary &boundary) {
  const Eigen::Index count = grid.points.size(), nv = model.nv, path_size = selectors.rows();
  const double initial_rate = boundary.initial_rate;
  Matrix conditions(4, path_size);  // eq. (20) in s: q_r(0), dq_r/ds(0), q_r(1), dq_r/ds(1)
  conditions << (selectors * boundary.start_q).transpose(), (selectors * boundary.start_v).transpose() / initial_rate,
      boundary.end_path.transpose(), boundary.end_slope.transpose();
  const Matrix path = basis.values * conditions, slope = basis.first * conditions,
               curvature = basis.second * conditions;
  ToeRotationPhase out;
  out.q = stance_configuration(stance, model.nq, path.col(0), path.rightCols(path_size - 1), frames.toe_point[0]);
  const bool differentiate = boundary.d_initial_rate != nullptr;
  Matrix path_tangents;
  if (differentiate) {
    const Vector &d_initial = *boundary.d_initial_rate;
    const Matrix d_conditions[4] = {
        selectors * *boundary.d_start_q,
        (selectors * *boundary.d_start_v - (selectors * boundary.start_v) * d_initial.transpose() / initial_rate) /
            initial_rate,
        *boundary.d_end_path, *boundary.d_end_slope};
    path_tangents = Matrix::Zero(3 * count * path_size, d_initial.size());
    for (Eigen::Index k = 0; k < count; ++k)
      for (int r = 0; r < 4; ++r) {
        path_tangents.middleRows(k * path_size, path_size) += basis.values(k, r) * d_conditions[r];
        path_tangents.middleRows((count + k) * path_size, path_size) += basis.first(k, r) * d_conditions[r];
        path_tangents.middleRows((2 * count + k) * path_size, path_size) += basis.second(k, r) * d_conditions[r];
      }
  }
  auto along = toe_path(model, data, frames, selectors, out.q, slope, curvature,
                        differentiate ? &path_tangents : nullptr);
  if (!along) return std::nullopt;
  // The time law, eqs. (22), (23), (28), on the nodes.
  const Vector inertia = moment_about(along->momentum, along->lever);
  const Vector inertia_rate = moment_about(along->momentum_rate, along->lever);
  const Vector gravity_moment = frames.weight * along->lever.col(0);
  const Vector integral = grid.law * at_nodes(gravity_moment.cwiseProduct(inertia), grid.nodes);
  const Vector momentum_squared =
      Vector::Constant(count, (inertia[0] * initial_rate) * (inertia[0] * initial_rate)) + 2.0 * integral;
  const Vector floored = inertia.cwiseMax(floor);
  const Vector root = momentum_squared.cwiseMax(floor).cwiseSqrt();
  const Vector rate = root.cwiseQuotient(floored);
  const Vector acceleration =
      (gravity_moment - inertia_rate.cwiseProduct(rate.cwiseAbs2())).cwiseQuotient(floored);
  const Vector elapsed = grid.law * at_nodes(rate.cwiseInverse(), grid.nodes);
  out.duration = elapsed[count - 1];
  out.v = along->v1.array().colwise() * rate.array();
  out.a = along->a1.array().colwise() * rate.cwiseAbs2().array() +
          along->v1.array().colwise() * acceleration.array();
  Matrix state_tangents;
  Matrix d_momentum_squared, d_rate;
  Vector d_elapsed_last;
  Matrix d_elapsed;
  if (differentiate) {
    const Vector &d_initial = *boundary.d_initial_rate;
    const Eigen::Index n = d_initial.size();
    const Matrix &d_inertia = along->dinertia, &d_inertia_rate = along->dinertia_rate, &d_gravity = along->dgravity;
    const Matrix d_integral = grid.law * at_nodes(d_gravity.array().colwise() * inertia.array() +
                                                      d_inertia.array().colwise() * gravity_moment.array(),
                                                  grid.nodes);
    d_momentum_squared = (2.0 * inertia[0] * initial_rate *
                          (d_inertia.row(0) * initial_rate + inertia[0] * d_initial.transpose()))
                             .replicate(count, 1) +
                         2.0 * d_integral;
    Matrix d_root = Matrix::Zero(count, n), d_floor = Matrix::Zero(count, n);
    for (Eigen::Index k = 0; k < count; ++k) {
      if (momentum_squared[k] > floor) d_root.row(k) = d_momentum_squared.row(k) / (2.0 * root[k]);
      if (inertia[k] > floor) d_floor.row(k) = d_inertia.row(k);
    }
    d_rate.resize(count, n);
    Matrix d_acceleration(count, n);
    for (Eigen::Index k = 0; k < count; ++k) {
      d_rate.row(k) = (d_root.row(k) - rate[k] * d_floor.row(k)) / floored[k];
      d_acceleration.row(k) = ((d_gravity.row(k) - d_inertia_rate.row(k) * rate[k] * rate[k] -
                                2.0 * inertia_rate[k] * rate[k] * d_rate.row(k)) -
                               acceleration[k] * d_floor.row(k)) /
                              floored[k];
    }
    Matrix slowness(count, n);
    for (Eigen::Index k = 0; k < count; ++k) slowness.row(k) = d_rate.row(k) / (rate[k] * rate[k]);
    d_elapsed = -(grid.law * at_nodes(slowness, grid.nodes));
    state_tangents.resize(3 * count * nv, n);
    for (Eigen::Index k = 0; k < count; ++k) {
      const auto dv1 = along->dv1.middleRows(k * nv, nv), da1 = along->da1.middleRows(k * nv, nv);
      const Vector v1 = along->v1.row(k).transpose(), a1 = along->a1.row(k).transpose();
      state_tangents.middleRows(k * nv, nv) = along->dq.middleRows(k * nv, nv);
      state_tangents.middleRows((count + k) * nv, nv) = dv1 * rate[k] + v1 * d_rate.row(k);
      state_tangents.middleRows((2 * count + k) * nv, nv) =
          da1 * (rate[k] * rate[k]) + 2.0 * a1 * (rate[k] * d_rate.row(k)) + dv1 * acceleration[k] +
          v1 * d_acceleration.row(k);
    }
    out.dq = along->dq;
    out.dv = state_tangents.middleRows(count * nv, count * nv);
    out.d_points = along->dpoints;
  }
  out.dynamics = toe_dynamics(model, data, frames, out.q, out.v, out.a, along->held_jacobian,
                              differentiate ? &state_tangents : nullptr,
                              differentiate ? &along->toe_jacobian : nullptr,
                              differentiate ? &along->toe_chains : nullptr);
  out.points = along->points;
  out.t = boundary.t0 + elapsed.array();
  out.weights = grid.weights.cwiseQuotient(rate);
  out.actuators = actuator_limits(limits, out.dynamics.tau, out.v);
  out.joint_range = joint_limits(limits, out.q);
  out.support = support_force(limits, out.dynamics.force, min_normal);
  // Existence of s(t), eq. (24): I(s) > 0 and sigma(0)^2 + 2 W(s) > 0, in units of m l^2 and (m l^2 / s)^2.
  out.heel_above_ground = -path.col(0);
  out.path_inertia = -inertia / momentum_scale;
  out.path_momentum = -momentum_squared / (momentum_scale * momentum_scale);
  if (!differentiate) return out;
  const Eigen::Index n = boundary.d_initial_rate->size();
  out.times = Vector::Ones(count) * boundary.d_t0->transpose() + d_elapsed;
  out.d_duration = d_elapsed.row(count - 1).transpose();
  out.d_weights.resize(count, n);
  for (Eigen::Index k = 0; k < count; ++k) out.d_weights.row(k) = -grid.weights[k] * d_rate.row(k) / (rate[k] * rate[k]);
  out.d_actuators = actuator_limits_tangent(limits, out.dynamics.dtau, out.dv);
  out.d_joint_range = joint_limits_tangent(limits, out.dq);
  out.d_support = support_force_tangent(limits, out.dynamics.dforce);
  out.d_heel_above_ground.resize(count, n);
  for (Eigen::Index k = 0; k < count; ++k) out.d_heel_above_ground.row(k) = -path_tangents.row(k * path_size);
  out.d_path_inertia = -along->dinertia / momentum_scale;
  out.d_path_momentum = -d_momentum_squared / (momentum_scale * momentum_scale);
  out.effort = effort_gradient(out.dynamics.tau, out.weights, out.dynamics.dtau, out.d_weights);
  return out;
}

}  // namespace biped_gaits
