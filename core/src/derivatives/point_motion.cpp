// PointMotion, the joint chain, the force Hessian and the constrained tangents (point_motion.hpp).
#include "biped_gaits/derivatives/point_motion.hpp"

#include <algorithm>
#include <stdexcept>

#include <Eigen/LU>
#include <Eigen/QR>

#include "biped_gaits/linear.hpp"
#include "biped_gaits/products.hpp"

namespace biped_gaits {
namespace {

/// Omega (x, z) = (z, -x): e_y x r in the plane.
Eigen::Vector2d turned(const Eigen::Vector2d &r) { return {r[1], -r[0]}; }

/// Omega applied to the two rows of a (2, nv) block.
Rows2 turned_rows(const Rows2 &rows) {
  Rows2 out;
  out.row(0) = rows.row(1);
  out.row(1) = -rows.row(0);
  return out;
}

Rows3 stacked(const Rows2 &top, const Eigen::Matrix<double, 1, kNv> &last) {
  Rows3 out;
  out.topRows<2>() = top;
  out.row(2) = last;
  return out;
}

}  // namespace

FrameRecord FrameRecord::of(const MotionRecordArrays &records, Eigen::Index frame, Eigen::Index k,
                            Eigen::Index count, const Vector9 &v, const Vector9 &a) {
  FrameRecord out;
  const Eigen::Index base = (frame * count + k) * 12;
  const auto &partials = records.frame_partials;
  out.velocity_q = partials.middleRows(base, 3);
  out.acceleration_q = partials.middleRows(base + 3, 3);
  out.acceleration_v = partials.middleRows(base + 6, 3);
  out.jacobian = partials.middleRows(base + 9, 3);
  out.velocity = out.jacobian * v;
  out.acceleration = out.jacobian * a + 0.5 * (out.acceleration_v * v);
  const auto placement = records.frame_placements.middleRows((frame * count + k) * 4, 4);
  out.rotation << placement(0, 0), placement(0, 2), placement(2, 0), placement(2, 2);
  out.origin << placement(0, 3), placement(2, 3);
  return out;
}

PointMotion::PointMotion(const FrameRecord &record) {
  const Eigen::Matrix<double, 1, kNv> pitch = record.jacobian.row(2);
  const double rate = record.velocity[2];
  const Eigen::Vector2d local_turned = turned(record.velocity.head<2>());
  const Eigen::Vector2d world_velocity = record.rotation * record.velocity.head<2>();
  const Eigen::Vector2d classical = record.acceleration.head<2>() + rate * local_turned;
  const Eigen::Vector2d world_acceleration = record.rotation * classical;
  const Rows2 linear = record.jacobian.topRows<2>();
  jacobian = stacked(record.rotation * linear, pitch);
  const Rows2 v_dq = record.velocity_q.topRows<2>();
  velocity_q = stacked(record.rotation * v_dq + turned(world_velocity) * pitch, record.velocity_q.row(2));
  const Rows2 classical_q = record.acceleration_q.topRows<2>() + local_turned * record.velocity_q.row(2) +
                            rate * turned_rows(v_dq);
  acceleration_q =
      stacked(record.rotation * classical_q + turned(world_acceleration) * pitch, record.acceleration_q.row(2));
  const Rows2 classical_v = record.acceleration_v.topRows<2>() + local_turned * pitch + rate * turned_rows(linear);
  acceleration_v = stacked(record.rotation * classical_v, record.acceleration_v.row(2));
}

Chain joint_chain(const FrameRecord &record, const std::vector<int> &index) {
  const auto count = static_cast<Eigen::Index>(index.size());
  Chain chain(count + 1, 2);
  for (Eigen::Index i = 0; i < count; ++i) {
    const Eigen::Vector2d column = record.jacobian.block(0, index[static_cast<std::size_t>(i)], 2, 1);
    const Eigen::Vector2d world = record.rotation * column;
    // origin - world^T Omega = origin - (-w_z, w_x)
    chain(i, 0) = record.origin[0] + world[1];
    chain(i, 1) = record.origin[1] - world[0];
  }
  chain.row(count) = record.origin.transpose();
  return chain;
}

Matrix9 force_hessian(const ConstRef &chain, const std::vector<int> &index, const Eigen::Vector2d &force) {
  const auto count = static_cast<Eigen::Index>(index.size());
  Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kNv, 1> lever(count);
  for (Eigen::Index i = 0; i < count; ++i) lever[i] = (chain.row(count) - chain.row(i)).dot(force.transpose());
  Matrix9 hessian = Matrix9::Zero();
  for (Eigen::Index i = 0; i < count; ++i)
    for (Eigen::Index j = 0; j < count; ++j)
      hessian(index[static_cast<std::size_t>(i)], index[static_cast<std::size_t>(j)]) = -lever[std::max(i, j)];
  return hessian;
}

HeldSystem::HeldSystem(Eigen::Index n) : stacked_(kNv, n) {}

void HeldSystem::factor(const ConstRef &jacobian, const ConstRef &selectors) {
  if (jacobian.cols() != kNv) throw std::invalid_argument("the compiled core is fixed to planar bipeds of nv = 9");
  held_ = jacobian.rows();
  Matrix9 system;
  system << jacobian, selectors;
  const Eigen::PartialPivLU<Matrix9> lu(system);
  if (singular(lu))
    inverse_ = Matrix(system).completeOrthogonalDecomposition().pseudoInverse();  // a degenerate chart: stay finite
  else
    inverse_ = lu.inverse();
}

// The products by the inverse are column products (products.hpp); those by the few held rows stay coefficient-based.

void HeldSystem::configuration(const ConstRef &coordinates, const Matrix *held_position, Tangent9 &dq) {
  if (held_position == nullptr) {
    multiply(inverse_.rightCols(kNv - held_), coordinates, dq);
    return;
  }
  stacked_.topRows(held_) = *held_position;
  stacked_.bottomRows(kNv - held_) = coordinates;
  multiply(inverse_, stacked_, dq);
}

void HeldSystem::velocity(const ConstRef &velocity_q, const Tangent9 &dq, const ConstRef &rates, Tangent9 &dv) {
  stacked_.topRows(held_).noalias() = -velocity_q.lazyProduct(dq);
  stacked_.bottomRows(kNv - held_) = rates;
  multiply(inverse_, stacked_, dv);
}

void HeldSystem::acceleration(const ConstRef &acceleration_q, const ConstRef &acceleration_v, const Tangent9 &dq,
                              const Tangent9 &dv, const ConstRef &accelerations, Tangent9 &da) {
  stacked_.topRows(held_).noalias() = -acceleration_q.lazyProduct(dq);
  stacked_.topRows(held_).noalias() -= acceleration_v.lazyProduct(dv);
  stacked_.bottomRows(kNv - held_) = accelerations;
  multiply(inverse_, stacked_, da);
}

void constrained_tangents(HeldSystem &system, const ConstRef &jacobian, const ConstRef &velocity_q,
                          const ConstRef &acceleration_q, const ConstRef &acceleration_v, const ConstRef &selectors,
                          const ConstRef &coordinates, const ConstRef &rates, const ConstRef &accelerations,
                          StateTangents &out, const Matrix *held_position) {
  system.factor(jacobian, selectors);
  system.configuration(coordinates, held_position, out.dq);
  system.velocity(velocity_q, out.dq, rates, out.dv);
  system.acceleration(acceleration_q, acceleration_v, out.dq, out.dv, accelerations, out.da);
}

void HeldRowsMotion::add(const PointMotion &motion, int rows) {
  const Eigen::Index first = jacobian.rows();
  for (HeldRowsMatrix *matrix : {&jacobian, &velocity_q, &acceleration_q, &acceleration_v})
    matrix->conservativeResize(first + rows, kNv);
  jacobian.middleRows(first, rows) = motion.jacobian.topRows(rows);
  velocity_q.middleRows(first, rows) = motion.velocity_q.topRows(rows);
  acceleration_q.middleRows(first, rows) = motion.acceleration_q.topRows(rows);
  acceleration_v.middleRows(first, rows) = motion.acceleration_v.topRows(rows);
}

}  // namespace biped_gaits
