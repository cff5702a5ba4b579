// The motion of a held frame origin in world rows (x, z, pitch) and its partial derivatives at one state:
// the C++ twin of `biped_gaits.motion.derivatives.PointMotion` (same formulas, same order of operations).
#pragma once

#include "biped_gaits/derivatives/passes.hpp"

namespace biped_gaits {

using Rows2 = Eigen::Matrix<double, 2, kNv>;  ///< two planar rows (x, z) over the velocity
using Rows3 = Eigen::Matrix<double, 3, kNv>;  ///< the three planar rows (x, z, pitch) over the velocity
using ConstRef = Eigen::Ref<const Matrix>;    ///< a matrix argument, fixed-size or a block, without a copy
/// Held rows over the velocity (m <= nv, nv), on the stack.
using HeldRowsMatrix = Eigen::Matrix<double, Eigen::Dynamic, kNv, Eigen::ColMajor, kNv, kNv>;
/// The (x, z) points of a revolute chain (J + 1 <= nv + 1, 2), on the stack.
using Chain = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::ColMajor, kNv + 1, 2>;

/// One frame's record at one sample, read from `MotionRecordArrays` (LOCAL planar rows of Pinocchio).
struct FrameRecord {
  Rows3 velocity_q, acceleration_q, acceleration_v, jacobian;
  Eigen::Vector3d velocity, acceleration;                       ///< local (vx, vz, wy), spatial acceleration
  Eigen::Matrix2d rotation;                                     ///< the (x, z) block of the placement
  Eigen::Vector2d origin;                                       ///< world (x, z)

  /// Frame `frame` (index into the record's frames) at sample `k` of `count` samples, state (v, a).
  static FrameRecord of(const MotionRecordArrays &records, Eigen::Index frame, Eigen::Index k, Eigen::Index count,
                        const Vector9 &v, const Vector9 &a);
};

/// World rows of a frame origin's motion: J, and the partial derivatives of its velocity and classical
/// acceleration, (3, nv) each.
struct PointMotion {
  Rows3 jacobian, velocity_q, acceleration_q, acceleration_v;

  explicit PointMotion(const FrameRecord &record);
};

/// The origins (x, z) of the revolute joints from the world to the frame (the columns `index` of its
/// Jacobian), then of the frame: `FrameRecord.chain` of the reference, (J + 1, 2).
Chain joint_chain(const FrameRecord &record, const std::vector<int> &index);

/// d(J^T f)/dq (nv, nv) for a constant world force f at the chain's last point: `derivatives.force_hessian`.
Matrix9 force_hessian(const ConstRef &chain, const std::vector<int> &index, const Eigen::Vector2d &force);

/// The held rows and the selectors of a constrained state, inverted once a state: the tangents of q, v, a that hold
/// the contacts (J dq = dp, d(J v) = 0, d(J a + Jdot v) = 0) and give the selected coordinates' tangents. A
/// workspace for n tangent columns: once built, it allocates nothing.
class HeldSystem {
 public:
  explicit HeldSystem(Eigen::Index n);
  /// Factor [jacobian; selectors] (m + k = nv rows); throws std::invalid_argument unless nv = 9.
  void factor(const ConstRef &jacobian, const ConstRef &selectors);
  /// dq (nv, n) from the coordinates' tangent (k, n) and where the held points move (m, n) or fixed.
  void configuration(const ConstRef &coordinates, const Matrix *held_position, Tangent9 &dq);
  /// dv (nv, n) from dq and the rates' tangent (k, n).
  void velocity(const ConstRef &velocity_q, const Tangent9 &dq, const ConstRef &rates, Tangent9 &dv);
  /// da (nv, n) from dq, dv and the accelerations' tangent (k, n).
  void acceleration(const ConstRef &acceleration_q, const ConstRef &acceleration_v, const Tangent9 &dq,
                    const Tangent9 &dv, const ConstRef &accelerations, Tangent9 &da);

 private:
  Matrix9 inverse_;
  Eigen::Index held_ = 0;
  Tangent9 stacked_;  ///< [held rows; selected rows] (nv, n), the right-hand side of the product by inverse_
};

/// (dq, dv, da) of constrained states, (nv, n) each.
struct StateTangents {
  Tangent9 dq, dv, da;
  explicit StateTangents(Eigen::Index n) : dq(kNv, n), dv(kNv, n), da(kNv, n) {}
};

/// `out` = (dq, dv, da) of a constrained state from the tangents of the selected coordinates (rows of
/// `selectors`), their rates and accelerations (k, n), with the held rows (m + k = nv), the held points moving with
/// the tangent `held_position` (m, n) or fixed (nullptr), on the workspace `system`:
/// `derivatives.constrained_tangents`.
void constrained_tangents(HeldSystem &system, const ConstRef &jacobian, const ConstRef &velocity_q,
                          const ConstRef &acceleration_q, const ConstRef &acceleration_v, const ConstRef &selectors,
                          const ConstRef &coordinates, const ConstRef &rates, const ConstRef &accelerations,
                          StateTangents &out, const Matrix *held_position = nullptr);

/// The stacked world rows (x, z) of point contacts, or (x, z, pitch) of a flat one: `derivatives.HeldContacts`.
struct HeldRowsMotion {
  HeldRowsMatrix jacobian{0, kNv}, velocity_q{0, kNv}, acceleration_q{0, kNv}, acceleration_v{0, kNv};  ///< (m, nv)

  /// Append the first `rows` rows of a contact's motion.
  void add(const PointMotion &motion, int rows);
};

}  // namespace biped_gaits
