// The double-support dynamics (double_support.hpp), in the order of the reference `phases.double_support`.
#include "biped_gaits/double_support.hpp"

#include <Eigen/LU>
#include <pinocchio/algorithm/rnea.hpp>

#include "biped_gaits/point_motion.hpp"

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
    for (Eigen::Index k = 0; k < count; ++k)
      rhs.row(k) = pinocchio::rnea(model, data, Vector(q.row(k).transpose()), Vector(held.v.row(k).transpose()),
                                   Vector(held.a.row(k).transpose()))
                       .transpose();
  }
  out.tau.resize(count, joints);
  out.back_force.resize(count, 2);
  out.front_force.resize(count, 2);
  for (Eigen::Index k = 0; k < count; ++k) {
    const Matrix toe = held.jacobian.middleRows(k * 4, 2), heel = held.jacobian.middleRows(k * 4 + 2, 2);
    // Unknowns (R1x, R1z, R2z); R2x moves to the right-hand side.
    Eigen::Matrix3d base;
    base << toe.leftCols(3), heel.row(1).head(3);
    const Eigen::Vector3d known = rhs.row(k).head(3).transpose() - heel.row(0).head(3).transpose() * front_fx[k];
    const Eigen::Vector3d unknown = base.transpose().partialPivLu().solve(known);
    out.back_force.row(k) = unknown.head<2>().transpose();
    out.front_force(k, 0) = front_fx[k];
    out.front_force(k, 1) = unknown[2];
    out.tau.row(k) = rhs.row(k).tail(joints) -
                     (toe.rightCols(joints).transpose() * out.back_force.row(k).transpose()).transpose() -
                     (heel.rightCols(joints).transpose() * out.front_force.row(k).transpose()).transpose();
  }
  if (tangents == nullptr) return out;
  const Eigen::Index n = tangents->charts.cols();
  out.dq.resize(count * nv, n);
  out.dv.resize(count * nv, n);
  out.da.resize(count * nv, n);
  out.dtau.resize(count * joints, n);
  out.dback.resize(count * 2, n);
  out.dfront.resize(count * 2, n);
  Matrix columns(nv, nv);
  columns.leftCols(joints) = Matrix::Identity(nv, nv).rightCols(joints);
  for (Eigen::Index k = 0; k < count; ++k) {
    const Vector vk = held.v.row(k).transpose(), ak = held.a.row(k).transpose();
    const FrameRecord toe_record = FrameRecord::of(records, 0, k, count, vk, ak);
    const FrameRecord heel_record = FrameRecord::of(records, 1, k, count, vk, ak);
    const HeldRowsMotion contacts({PointMotion(toe_record), PointMotion(heel_record)}, {2, 2});
    const auto state = constrained_tangents(
        contacts.jacobian, contacts.velocity_q, contacts.acceleration_q, contacts.acceleration_v, selectors,
        tangents->charts.middleRows(k * chart, chart), tangents->charts.middleRows((count + k) * chart, chart),
        tangents->charts.middleRows((2 * count + k) * chart, chart), &tangents->heel_moves);
    const Matrix transposed = contacts.jacobian.transpose();
    columns.middleCols(joints, 2) = transposed.leftCols(2);
    columns.col(joints + 2) = transposed.col(3);
    const Matrix bending =
        force_hessian(joint_chain(toe_record, frames.toe_chain), frames.toe_chain,
                      out.back_force.row(k).transpose(), nv) +
        force_hessian(joint_chain(heel_record, frames.heel_chain), frames.heel_chain,
                      out.front_force.row(k).transpose(), nv);
    Matrix dynamics(nv, n);
    dynamics.noalias() = (records.by_q.middleRows(k * nv, nv) - bending) * state.dq;
    dynamics.noalias() += records.by_v.middleRows(k * nv, nv) * state.dv;
    dynamics.noalias() += records.mass.middleRows(k * nv, nv) * state.da;
    dynamics.noalias() -= transposed.col(2) * tangents->front_fx.row(k);
    const Matrix unknowns = columns.partialPivLu().solve(dynamics);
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

}  // namespace biped_gaits
