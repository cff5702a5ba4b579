// The per-sample Pinocchio passes (passes.hpp): the same calls, in the same order, as the Python reference, but for
// the centroidal map and the centre of mass's Jacobian, read from the centroidal derivatives.
#include "biped_gaits/derivatives/passes.hpp"

#include <stdexcept>

#include <Eigen/LU>
#include <pinocchio/algorithm/centroidal-derivatives.hpp>
#include <pinocchio/algorithm/frames-derivatives.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics-derivatives.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/algorithm/rnea.hpp>

#include "biped_gaits/linear.hpp"

namespace biped_gaits {
namespace {

constexpr int kPlanar[3] = {0, 2, 4};  // x, z, pitch (about y) of a 6-D motion or Jacobian

using Matrix6x = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// The passes hold a state on the stack (Vector9): throws std::invalid_argument unless nq = nv = 9.
void require_planar(const Model &model) {
  if (model.nq != kNv || model.nv != kNv)
    throw std::invalid_argument("the compiled core is fixed to planar bipeds of nq = nv = 9");
}

}  // namespace

MotionRecordArrays record_motion(const Model &model, Data &data, const Matrix &q, const Matrix &v,
                                 const Matrix &a, const std::vector<int> &frames, bool dynamics,
                                 const Vector *momentum_point) {
  require_planar(model);
  const Eigen::Index n = q.rows(), nv = model.nv, count = static_cast<Eigen::Index>(frames.size());
  MotionRecordArrays out;
  out.frame_partials.resize(count * n * 12, nv);
  out.frame_placements.resize(count * n * 4, 4);
  if (dynamics) {
    out.by_q.resize(static_cast<std::size_t>(n));
    out.by_v.resize(static_cast<std::size_t>(n));
    out.mass.resize(static_cast<std::size_t>(n));
    out.rhs.resize(n, nv);
  }
  if (momentum_point != nullptr) {
    out.momentum_partials.resize(n * 24, nv);
    out.momentum.resize(n * 2, 6);
    out.centroidal_map.resize(n * 6, nv);
    out.com_jacobian.resize(n * 2, nv);
    out.lever.resize(n, 2);
  }
  Matrix6x partials[4];
  for (auto &partial : partials) partial.resize(6, nv);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Vector9 qk = q.row(k).transpose(), vk = v.row(k).transpose(), ak = a.row(k).transpose();
    if (count > 0) {
      pinocchio::computeForwardKinematicsDerivatives(model, data, qk, vk, ak);
      for (Eigen::Index i = 0; i < count; ++i) {
        const auto frame = static_cast<pinocchio::FrameIndex>(frames[i]);
        for (auto &partial : partials) partial.setZero();
        pinocchio::getFrameAccelerationDerivatives(model, data, frame, pinocchio::LOCAL, partials[0],
                                                   partials[1], partials[2], partials[3]);
        const Eigen::Index base = (i * n + k) * 12;
        for (int j = 0; j < 4; ++j)
          for (int r = 0; r < 3; ++r) out.frame_partials.row(base + 3 * j + r) = partials[j].row(kPlanar[r]);
        out.frame_placements.middleRows((i * n + k) * 4, 4) =
            pinocchio::updateFramePlacement(model, data, frame).toHomogeneousMatrix();
      }
    }
    if (dynamics) {
      pinocchio::computeRNEADerivatives(model, data, qk, vk, ak);
      const auto sample = static_cast<std::size_t>(k);
      out.by_q[sample] = data.dtau_dq;
      out.by_v[sample] = data.dtau_dv;
      // Pinocchio fills only the upper triangle of M: the reference makes it symmetric the same way.
      Matrix9 &mass = out.mass[sample];
      mass = data.M;
      mass.triangularView<Eigen::StrictlyLower>() = mass.transpose();
      out.rhs.row(k) = data.tau.transpose();
    }
    if (momentum_point != nullptr) {
      for (auto &partial : partials) partial.setZero();
      pinocchio::computeCentroidalDynamicsDerivatives(model, data, qk, vk, ak, partials[0], partials[1],
                                                      partials[2], partials[3]);
      for (int j = 0; j < 4; ++j) out.momentum_partials.middleRows(k * 24 + 6 * j, 6) = partials[j];
      out.momentum.row(2 * k) = data.hg.toVector().transpose();
      out.momentum.row(2 * k + 1) = data.dhg.toVector().transpose();
      out.lever(k, 0) = data.com[0][0] - (*momentum_point)[0];
      out.lever(k, 1) = data.com[0][2] - (*momentum_point)[1];
      // d(h_g dot)/da is the centroidal map A_g, and its linear rows over the mass are the centre of mass's
      // Jacobian: the reference's computeCentroidalMap and jacobianCenterOfMass give them again (to 1e-16).
      out.centroidal_map.middleRows(k * 6, 6) = partials[3];
      out.com_jacobian.row(2 * k) = partials[3].row(0) / data.mass[0];
      out.com_jacobian.row(2 * k + 1) = partials[3].row(2) / data.mass[0];
    }
  }
  return out;
}

Matrix inverse_dynamics(const Model &model, Data &data, const Matrix &q, const Matrix &v, const Matrix &a) {
  Matrix out(q.rows(), model.nv);
  for (Eigen::Index k = 0; k < q.rows(); ++k)
    out.row(k) = pinocchio::rnea(model, data, Vector(q.row(k).transpose()), Vector(v.row(k).transpose()),
                                 Vector(a.row(k).transpose()))
                     .transpose();
  return out;
}

Eigen::Index write_held_rows(const Model &model, Data &data, const std::vector<HeldRows> &contacts, Matrix &system) {
  Eigen::Matrix<double, 6, kNv> jacobian;
  Eigen::Index row = 0;
  for (const auto &contact : contacts) {
    jacobian.setZero();
    pinocchio::getFrameJacobian(model, data, static_cast<pinocchio::FrameIndex>(contact.frame),
                                pinocchio::LOCAL_WORLD_ALIGNED, jacobian);
    for (int r = 0; r < contact.rows; ++r) system.row(row + r) = jacobian.row(kPlanar[r]);
    row += contact.rows;
  }
  return row;
}

HeldMotionArrays held_motion(const Model &model, Data &data, const std::vector<HeldRows> &contacts,
                             const Matrix &selectors, const Matrix &q, const Matrix &rates,
                             const Matrix &accelerations, const std::vector<int> &points,
                             bool point_jacobians) {
  require_planar(model);
  const Eigen::Index n = q.rows(), nv = model.nv, count = static_cast<Eigen::Index>(points.size());
  Eigen::Index held = 0;
  for (const auto &contact : contacts) held += contact.rows;
  HeldMotionArrays out;
  out.v.resize(n, nv);
  out.a.resize(n, nv);
  out.jacobian.resize(n * held, nv);
  out.positions.resize(n * count, 2);
  if (point_jacobians) out.position_jacobians.resize(n * count * 2, nv);
  Matrix6x jacobian(6, nv);
  std::vector<Eigen::PartialPivLU<Matrix9>> systems;
  systems.reserve(static_cast<std::size_t>(n));
  Matrix system(nv, nv);
  system.bottomRows(nv - held) = selectors;
  Vector9 rhs;
  for (Eigen::Index k = 0; k < n; ++k) {
    const Vector9 qk = q.row(k).transpose();
    pinocchio::computeJointJacobians(model, data, qk);
    write_held_rows(model, data, contacts, system);
    out.jacobian.middleRows(k * held, held) = system.topRows(held);
    if (count > 0) {
      pinocchio::updateFramePlacements(model, data);
      for (Eigen::Index i = 0; i < count; ++i) {
        const auto frame = static_cast<pinocchio::FrameIndex>(points[i]);
        const auto &translation = data.oMf[frame].translation();
        out.positions(k * count + i, 0) = translation[0];
        out.positions(k * count + i, 1) = translation[2];
        if (point_jacobians) {
          jacobian.setZero();
          pinocchio::getFrameJacobian(model, data, frame, pinocchio::LOCAL_WORLD_ALIGNED, jacobian);
          out.position_jacobians.row((k * count + i) * 2) = jacobian.row(0);
          out.position_jacobians.row((k * count + i) * 2 + 1) = jacobian.row(2);
        }
      }
    }
    systems.emplace_back(Matrix9(system));
    if (singular(systems.back())) {
      out.singular = true;  // the reference's least-squares fallback (charts._solve) takes over
      return out;
    }
    rhs.head(held).setZero();
    rhs.tail(nv - held) = rates.row(k).transpose();
    out.v.row(k) = systems.back().solve(rhs).transpose();
  }
  const Vector9 zero = Vector9::Zero();
  for (Eigen::Index k = 0; k < n; ++k) {
    pinocchio::forwardKinematics(model, data, Vector9(q.row(k).transpose()), Vector9(out.v.row(k).transpose()),
                                 zero);
    Eigen::Index row = 0;
    for (const auto &contact : contacts) {
      const auto drift = pinocchio::getFrameClassicalAcceleration(
                             model, data, static_cast<pinocchio::FrameIndex>(contact.frame),
                             pinocchio::LOCAL_WORLD_ALIGNED)
                             .toVector();
      for (int r = 0; r < contact.rows; ++r) rhs[row + r] = -drift[kPlanar[r]];
      row += contact.rows;
    }
    rhs.tail(nv - held) = accelerations.row(k).transpose();
    out.a.row(k) = systems[static_cast<std::size_t>(k)].solve(rhs).transpose();
  }
  return out;
}

}  // namespace biped_gaits
