// The toe rotation's two passes (toe_rotation.hpp), in the order of the reference `phases.toe_rotation`.
#include "biped_gaits/toe_rotation.hpp"

#include <Eigen/LU>
#include <pinocchio/algorithm/centroidal.hpp>
#include <pinocchio/algorithm/rnea.hpp>

#include "biped_gaits/point_motion.hpp"

namespace biped_gaits {
namespace {

/// L_y + (c - p)_z h_x - (c - p)_x h_z: the y moment about a point of a momentum (6) or of its tangent (6, n),
/// with the tangent of the lever (2, n): `derivatives.momentum_tangents`' about_point.
Eigen::RowVectorXd about_point(const Vector &value, const Matrix &tangent, const Eigen::Vector2d &lever,
                               const Matrix &lever_tangent) {
  return tangent.row(4) + lever_tangent.row(1) * value[0] + lever[1] * tangent.row(0) -
         lever_tangent.row(0) * value[2] - lever[0] * tangent.row(2);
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
  for (Eigen::Index k = 0; k < count; ++k) {
    const Vector vk = held.v.row(k).transpose(), ak = held.a.row(k).transpose();
    out.momentum.row(k) = records.momentum.row(2 * k);
    out.momentum_rate.row(k) = records.momentum.row(2 * k + 1);
    const FrameRecord record = FrameRecord::of(records, 0, k, count, vk, ak);
    const HeldRowsMotion toe({PointMotion(record)}, {2});
    const auto state = constrained_tangents(toe.jacobian, toe.velocity_q, toe.acceleration_q, toe.acceleration_v,
                                            selectors, path_tangents->middleRows(k * path, path),
                                            path_tangents->middleRows((count + k) * path, path),
                                            path_tangents->middleRows((2 * count + k) * path, path));
    out.dq.middleRows(k * nv, nv) = state.dq;
    out.dv1.middleRows(k * nv, nv) = state.dv;
    out.da1.middleRows(k * nv, nv) = state.da;
    for (Eigen::Index i = 0; i < swing; ++i)
      out.dpoints.middleRows((k * swing + i) * 2, 2) =
          held.position_jacobians.middleRows((k * swing + i) * 2, 2) * state.dq;
    // The momenta about the toe: `derivatives.momentum_tangents`.
    const auto partials = records.momentum_partials.middleRows(k * 24, 24);
    const Matrix com = records.com_jacobian.middleRows(k * 2, 2) * state.dq;
    const Matrix d_momentum = partials.topRows(6) * state.dq + records.centroidal_map.middleRows(k * 6, 6) * state.dv;
    const Matrix d_rate = partials.middleRows(6, 6) * state.dq + partials.middleRows(12, 6) * state.dv +
                          partials.middleRows(18, 6) * state.da;
    const Eigen::Vector2d lever = records.lever.row(k).transpose();
    out.dinertia.row(k) = about_point(records.momentum.row(2 * k).transpose(), d_momentum, lever, com);
    out.dinertia_rate.row(k) = about_point(records.momentum.row(2 * k + 1).transpose(), d_rate, lever, com);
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
    for (Eigen::Index k = 0; k < count; ++k)
      rhs.row(k) = pinocchio::rnea(model, data, Vector(q.row(k).transpose()), Vector(v.row(k).transpose()),
                                   Vector(a.row(k).transpose()))
                       .transpose();
  }
  ToeDynamicsArrays out;
  out.tau.resize(count, joints);
  out.force.resize(count, 2);
  for (Eigen::Index k = 0; k < count; ++k) {
    // The x, z base columns of a point Jacobian are the identity: the base x, z rows give the toe force (5).
    const Eigen::Vector2d force = rhs.row(k).head(2).transpose();
    out.force.row(k) = force.transpose();
    out.tau.row(k) = rhs.row(k).tail(joints) -
                     (held_jacobian.middleRows(k * 2, 2).rightCols(joints).transpose() * force).transpose();
  }
  if (!tangents) return out;
  const Eigen::Index n = state_tangents->cols();
  const auto chain_rows = static_cast<Eigen::Index>(frames.toe_chain.size()) + 1;
  out.dtau.resize(count * joints, n);
  out.dforce.resize(count * 2, n);
  // The equations that give the toe force and the torques; the base pitch row is the under-actuated one.
  const int actuated[8] = {0, 1, 3, 4, 5, 6, 7, 8};
  Matrix columns(nv, joints + 2), system(8, joints + 2), right(8, n);
  columns.leftCols(joints) = Matrix::Identity(nv, nv).rightCols(joints);
  for (Eigen::Index k = 0; k < count; ++k) {
    const auto dq = state_tangents->middleRows(k * nv, nv);
    const auto dv = state_tangents->middleRows((count + k) * nv, nv);
    const auto da = state_tangents->middleRows((2 * count + k) * nv, nv);
    columns.rightCols(2) = toe_jacobian->middleRows(k * 2, 2).transpose();
    const Matrix bending = force_hessian(toe_chains->middleRows(k * chain_rows, chain_rows), frames.toe_chain,
                                         out.force.row(k).transpose(), nv);
    Matrix dynamics(nv, n);
    dynamics.noalias() = (records.by_q.middleRows(k * nv, nv) - bending) * dq;
    dynamics.noalias() += records.by_v.middleRows(k * nv, nv) * dv;
    dynamics.noalias() += records.mass.middleRows(k * nv, nv) * da;
    for (int r = 0; r < 8; ++r) {
      system.row(r) = columns.row(actuated[r]);
      right.row(r) = dynamics.row(actuated[r]);
    }
    const Matrix unknowns = system.partialPivLu().solve(right);
    out.dtau.middleRows(k * joints, joints) = unknowns.topRows(joints);
    out.dforce.middleRows(k * 2, 2) = unknowns.bottomRows(2);
  }
  return out;
}

}  // namespace biped_gaits
