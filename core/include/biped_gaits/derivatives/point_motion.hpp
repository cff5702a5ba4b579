// The motion of a held frame origin in world rows (x, z, pitch) and its partial derivatives at one state:
// the C++ twin of `biped_gaits.motion.derivatives.PointMotion` (same formulas, same order of operations).
#pragma once

#include "biped_gaits/derivatives/passes.hpp"

namespace biped_gaits {

using Rows2 = Eigen::Matrix<double, 2, kNv>;  ///< two planar rows (x, z) over the velocity
using Rows3 = Eigen::Matrix<double, 3, kNv>;  ///< the three planar rows (x, z, pitch) over the velocity
using ConstRef = Eigen::Ref<const Matrix>;    ///< a matrix argument, fixed-size or a block, without a copy

/// One frame's record at one sample, read from `MotionRecordArrays` (LOCAL planar rows of Pinocchio).
struct FrameRecord {
  Rows3 velocity_q, acceleration_q, acceleration_v, jacobian;
  Eigen::Vector3d velocity, acceleration;                       ///< local (vx, vz, wy), spatial acceleration
  Eigen::Matrix2d rotation;                                     ///< the (x, z) block of the placement
  Eigen::Vector2d origin;                                       ///< world (x, z)

  /// Frame `frame` (index into the record's frames) at sample `k` of `count` samples, state (v, a).
  static FrameRecord of(const MotionRecordArrays &records, Eigen::Index frame, Eigen::Index k, Eigen::Index count,
                        const Vector &v, const Vector &a);
};

/// World rows of a frame origin's motion: J, and the partial derivatives of its velocity and classical
/// acceleration, (3, nv) each.
struct PointMotion {
  Rows3 jacobian, velocity_q, acceleration_q, acceleration_v;

  explicit PointMotion(const FrameRecord &record);
};

/// The origins (x, z) of the revolute joints from the world to the frame (the columns `index` of its
/// Jacobian), then of the frame: `FrameRecord.chain` of the reference, (J + 1, 2).
Matrix joint_chain(const FrameRecord &record, const std::vector<int> &index);

/// d(J^T f)/dq (nv, nv) for a constant world force f at the chain's last point: `derivatives.force_hessian`.
Matrix force_hessian(const Matrix &chain, const std::vector<int> &index, const Eigen::Vector2d &force,
                     Eigen::Index nv);

/// The held rows and the selectors of a constrained state, inverted once: the tangents of q, v, a that hold the
/// contacts (J dq = dp, d(J v) = 0, d(J a + Jdot v) = 0) and give the selected coordinates' tangents.
class HeldSystem {
 public:
  HeldSystem(const ConstRef &jacobian, const ConstRef &selectors);
  /// dq (nv, n) from the coordinates' tangent (k, n) and where the held points move (m, n) or fixed.
  Matrix configuration(const ConstRef &coordinates, const Matrix *held_position) const;
  /// dv (nv, n) from dq and the rates' tangent (k, n).
  Matrix velocity(const ConstRef &velocity_q, const Matrix &dq, const ConstRef &rates) const;
  /// da (nv, n) from dq, dv and the accelerations' tangent (k, n).
  Matrix acceleration(const ConstRef &acceleration_q, const ConstRef &acceleration_v, const Matrix &dq,
                      const Matrix &dv, const ConstRef &accelerations) const;

 private:
  Matrix solved(const ConstRef &held_rows, const ConstRef &selected) const;
  Matrix9 inverse_;
  Eigen::Index held_;
};

/// (dq, dv, da) of constrained states from the tangents of the selected coordinates (rows of `selectors`),
/// their rates and accelerations (k, n), with the held rows (m + k = nv), the held points moving with the
/// tangent `held_position` (m, n) or fixed (nullptr): `derivatives.constrained_tangents`.
struct StateTangents {
  Matrix dq, dv, da;  ///< (nv, n)
};
StateTangents constrained_tangents(const ConstRef &jacobian, const ConstRef &velocity_q,
                                   const ConstRef &acceleration_q, const ConstRef &acceleration_v,
                                   const ConstRef &selectors, const ConstRef &coordinates, const ConstRef &rates,
                                   const ConstRef &accelerations, const Matrix *held_position = nullptr);

/// The stacked world rows (x, z) of point contacts, or (x, z, pitch) of a flat one: `derivatives.HeldContacts`.
struct HeldRowsMotion {
  Matrix jacobian, velocity_q, acceleration_q, acceleration_v;  ///< (m, nv) each

  /// The first `rows[i]` rows of each motion, in order.
  HeldRowsMotion(const std::vector<PointMotion> &motions, const std::vector<int> &rows);
};

}  // namespace biped_gaits
