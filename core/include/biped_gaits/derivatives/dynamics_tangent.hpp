// The tangent of a sample's inverse dynamics along its state's tangents, eq. (3) differentiated: the right-hand side
// of the systems that give the torques' and contact forces' tangents in every phase. Fixed to the planar bipeds'
// nv = 9, on a workspace: no heap allocation once built (core/tests/no_allocation.cpp holds it).
#pragma once

#include "biped_gaits/derivatives/passes.hpp"

namespace biped_gaits {

/// (dtau/dq - H) dq + dtau/dv dv + M da (nv, n) at sample k of `records` (record_motion with dynamics), with H the
/// force Hessian of the held contacts (nv, nv, `force_hessian`), N m per unit parameter.
class DynamicsTangent {
 public:
  /// A workspace for n tangent columns; throws std::invalid_argument unless the model's nv is 9.
  DynamicsTangent(Eigen::Index nv, Eigen::Index n);

  /// The tangent at sample k, in the workspace (valid until the next call; the caller may add terms to it).
  Tangent9 &operator()(const MotionRecordArrays &records, Eigen::Index k, const Matrix9 &bending,
                       const Eigen::Ref<const Matrix> &dq, const Eigen::Ref<const Matrix> &dv,
                       const Eigen::Ref<const Matrix> &da);

 private:
  Matrix9 bent_;
  Tangent9 out_;
};

}  // namespace biped_gaits
