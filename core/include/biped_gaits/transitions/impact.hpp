// The flat-foot impact (paper section 2.3.8, eq. (17)): M (v+ - v-) = J^T L, J v+ = 0 for the landing foot
// held flat at its toe frame, the old stance foot leaving; and its tangents from those of q and v-.
// The C++ twin of the Pinocchio work of `biped_gaits.motion.transitions.flat_impact` and `flat_impact_tangent`.
#pragma once

#include "biped_gaits/derivatives/passes.hpp"

namespace biped_gaits {

/// The landing toe frame (held flat) and its revolute chain, the old stance foot's points that leave, and the
/// landing foot's toe and heel that come down.
struct ImpactFrames {
  int landing;
  std::vector<int> landing_chain;
  std::vector<int> leaving, approaching;
};

struct ImpactArrays {
  Vector v_plus;     ///< (nv)
  Vector impulse;    ///< (3): Ix, Iz (N s) and the impulsive moment about the landing toe (N m s)
  Vector landing;    ///< (2): world (x, z) of the landing toe frame
  Vector take_off;   ///< (leaving): the vertical velocities of the leaving points after, m/s
  Vector approach;   ///< (approaching): those of the landing sole's points before, m/s
};

/// The impact at (q, v-) (nv each).
ImpactArrays impact(const Model &model, Data &data, const ImpactFrames &frames, const Vector &q,
                    const Vector &v_minus);

struct ImpactTangents {
  Matrix dv_plus;    ///< (nv, n)
  Matrix dimpulse;   ///< (3, n)
  Matrix dtake_off;  ///< (leaving, n): of `take_off`
  Matrix dapproach;  ///< (approaching, n)
};

/// The tangents of `impact` from those of q and v- (nv, n) at its solution.
ImpactTangents impact_tangents(const Model &model, Data &data, const ImpactFrames &frames, const Vector &q,
                               const Vector &v_minus, const ImpactArrays &at, const Matrix &dq,
                               const Matrix &dv_minus);

}  // namespace biped_gaits
