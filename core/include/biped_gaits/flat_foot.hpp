// The dynamics of a flat-foot single support at all of its samples (paper section 3.2.1): the held motion,
// the torques, the reaction and the ZMP (eqs. (3), (5), (7)), and with tangents their derivatives.
// The C++ twin of the middle of `biped_gaits.phases.flat_foot.flat_foot`.
#pragma once

#include <optional>

#include "biped_gaits/passes.hpp"

namespace biped_gaits {

/// What a flat-foot phase needs beyond its samples: the stance toe frame, held as (x, z, pitch) with its
/// revolute chain's velocity indices, where it is (x), and the swing toe and heel frames.
struct FlatFootFrames {
  int toe;
  std::vector<int> toe_chain;
  double toe_x;
  std::vector<int> swing;
};

/// The samples' outputs (N samples, n parameters); the tangents are empty without joint tangents.
struct FlatFootArrays {
  Matrix v, a;               ///< (N, nv)
  Matrix points;             ///< (N 2, 2): swing toe and heel (x, z)
  Matrix tau;                ///< (N, 6)
  Matrix force;              ///< (N, 2): the reaction (fx, fz)
  Vector moment, cop;        ///< (N): its moment about the toe, the ZMP's x
  Matrix dq, dv, da;         ///< (N nv, n)
  Matrix dtau;               ///< (N 6, n)
  Matrix dforce;             ///< (N 2, n)
  Matrix dcop;               ///< (N, n)
  Matrix dpoints;            ///< (N 2 2, n)
};

/// The flat-foot dynamics at the configurations q (N, nv) with the joint rates and accelerations (N, 6);
/// `joint_tangents` holds the tangents (N 6, n) of the joints, their rates and accelerations, or nothing.
/// Empty where a sample's held system is singular (the reference's least squares takes over).
std::optional<FlatFootArrays> flat_foot(const Model &model, Data &data, const FlatFootFrames &frames,
                                        const Matrix &q, const Matrix &rates, const Matrix &accelerations,
                                        const Matrix *joint_tangents);

}  // namespace biped_gaits
