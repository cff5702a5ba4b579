// The flat-foot impact and its tangents (impact.hpp), in the order of the reference `transitions`.
#include "biped_gaits/transitions/impact.hpp"

#include <Eigen/LU>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>

#include "biped_gaits/linear.hpp"
#include "biped_gaits/derivatives/point_motion.hpp"

namespace biped_gaits {
namespace {

using Matrix6x = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// The symmetric inertia matrix (armature included) from `crba`'s upper triangle: `dynamics.mass_matrix`.
Matrix mass_matrix(const Model &model, Data &data, const Vector &q) {
  Matrix mass = pinocchio::crba(model, data, q);
  mass.triangularView<Eigen::StrictlyLower>() = mass.transpose();
  return mass;
}

/// The LOCAL_WORLD_ALIGNED Jacobian of a frame origin (6, nv), after `computeJointJacobians`.
Matrix6x frame_jacobian(const Model &model, Data &data, int frame) {
  Matrix6x jacobian = Matrix6x::Zero(6, model.nv);
  pinocchio::getFrameJacobian(model, data, static_cast<pinocchio::FrameIndex>(frame), pinocchio::LOCAL_WORLD_ALIGNED,
                              jacobian);
  return jacobian;
}

/// The KKT matrix [[M, -J^T], [J, 0]] of the impact.
Matrix kkt_matrix(const Matrix &mass, const Matrix &jacobian) {
  const Eigen::Index nv = mass.rows(), rows = jacobian.rows();
  Matrix kkt = Matrix::Zero(nv + rows, nv + rows);
  kkt.topLeftCorner(nv, nv) = mass;
  kkt.topRightCorner(nv, rows) = -jacobian.transpose();
  kkt.bottomLeftCorner(rows, nv) = jacobian;
  return kkt;
}

}  // namespace

ImpactArrays impact(const Model &model, Data &data, const ImpactFrames &frames, const Vector &q,
                    const Vector &v_minus) {
  const Eigen::Index nv = model.nv;
  pinocchio::computeJointJacobians(model, data, q);
  pinocchio::updateFramePlacements(model, data);
  const Matrix mass = mass_matrix(model, data, q);
  const Matrix6x landing = frame_jacobian(model, data, frames.landing);
  Matrix jacobian(3, nv);
  jacobian << landing.row(0), landing.row(2), landing.row(4);
  Vector rhs = Vector::Zero(nv + 3);
  rhs.head(nv) = mass * v_minus;
  const Vector solution = solve(kkt_matrix(mass, jacobian), rhs);
  ImpactArrays out;
  out.v_plus = solution.head(nv);
  out.impulse = solution.tail(3);
  const auto &translation = data.oMf[static_cast<pinocchio::FrameIndex>(frames.landing)].translation();
  out.landing = Eigen::Vector2d(translation[0], translation[2]);
  out.take_off.resize(static_cast<Eigen::Index>(frames.leaving.size()));
  for (std::size_t i = 0; i < frames.leaving.size(); ++i)
    out.take_off[static_cast<Eigen::Index>(i)] = frame_jacobian(model, data, frames.leaving[i]).row(2).dot(out.v_plus);
  out.approach.resize(static_cast<Eigen::Index>(frames.approaching.size()));
  for (std::size_t i = 0; i < frames.approaching.size(); ++i)
    out.approach[static_cast<Eigen::Index>(i)] =
        frame_jacobian(model, data, frames.approaching[i]).row(2).dot(v_minus);
  return out;
}

ImpactTangents impact_tangents(const Model &model, Data &data, const ImpactFrames &frames, const Vector &q,
                               const Vector &v_minus, const ImpactArrays &at, const Matrix &dq,
                               const Matrix &dv_minus) {
  const Eigen::Index nv = model.nv, n = dq.cols();
  const Vector zero = Vector::Zero(nv);
  const auto before = record_motion(model, data, q.transpose(), v_minus.transpose(), zero.transpose(),
                                    frames.approaching, false, nullptr);
  std::vector<int> after_frames = frames.leaving;
  after_frames.push_back(frames.landing);
  const auto after = record_motion(model, data, q.transpose(), at.v_plus.transpose(), zero.transpose(),
                                   after_frames, false, nullptr);
  const auto leaving = static_cast<Eigen::Index>(frames.leaving.size());
  const FrameRecord landing_record = FrameRecord::of(after, leaving, 0, 1, at.v_plus, zero);
  const PointMotion landing(landing_record);
  const Matrix mass = mass_matrix(model, data, q);
  // d(M w)/dq at w = v+ - v-: the q-derivative of rnea(q, 0, w) less that of gravity (`mass_product_q`).
  const Vector change = at.v_plus - v_minus;
  pinocchio::computeRNEADerivatives(model, data, q, zero, change);
  const Matrix by_q = data.dtau_dq;
  Matrix gravity_q = Matrix::Zero(nv, nv);
  pinocchio::computeGeneralizedGravityDerivatives(model, data, q, gravity_q);
  const Matrix bending = by_q - gravity_q -
                         force_hessian(joint_chain(landing_record, frames.landing_chain), frames.landing_chain,
                                       at.impulse.head<2>());
  Matrix rhs(nv + 3, n);
  rhs.topRows(nv) = mass * dv_minus - bending * dq;
  rhs.bottomRows(3) = -landing.velocity_q * dq;
  const Matrix solution = solve(kkt_matrix(mass, landing.jacobian), rhs);
  ImpactTangents out;
  out.dv_plus = solution.topRows(nv);
  out.dimpulse = solution.bottomRows(3);
  out.dtake_off.resize(leaving, n);
  for (Eigen::Index i = 0; i < leaving; ++i) {
    const PointMotion point(FrameRecord::of(after, i, 0, 1, at.v_plus, zero));
    out.dtake_off.row(i) = point.velocity_q.row(1) * dq + point.jacobian.row(1) * out.dv_plus;
  }
  const auto approaching = static_cast<Eigen::Index>(frames.approaching.size());
  out.dapproach.resize(approaching, n);
  for (Eigen::Index i = 0; i < approaching; ++i) {
    const PointMotion point(FrameRecord::of(before, i, 0, 1, v_minus, zero));
    out.dapproach.row(i) = point.velocity_q.row(1) * dq + point.jacobian.row(1) * dv_minus;
  }
  return out;
}

}  // namespace biped_gaits
