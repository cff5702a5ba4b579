// The dynamics of a finite double support at all of its samples (paper section 3.2.3): back toe and front
// heel held, the front heel's horizontal force given (eq. (30)); the torques and the other reactions
// (eqs. (14), (16)), and with tangents their derivatives. The C++ twin of the middle of
// `biped_gaits.phases.double_support.double_support`.
#pragma once

#include <optional>

#include "biped_gaits/passes.hpp"

namespace biped_gaits {

/// The back toe and the front heel, each with its revolute chain's velocity indices.
struct DoubleSupportFrames {
  int toe, heel;
  std::vector<int> toe_chain, heel_chain;
};

/// The tangents a double support needs besides its samples, each (rows, n).
struct DoubleSupportTangents {
  Matrix charts;      ///< (3 N 5, n): the chart coordinates, their rates and accelerations, sample-major
  Matrix heel_moves;  ///< (4, n): where the held points move (the front heel with the step length)
  Matrix front_fx;    ///< (N, n): the front heel's horizontal force
};

struct DoubleSupportArrays {
  Matrix v, a;                     ///< (N, nv)
  Matrix tau;                      ///< (N, 6)
  Matrix back_force, front_force;  ///< (N, 2)
  Matrix dq, dv, da;               ///< (N nv, n)
  Matrix dtau;                     ///< (N 6, n)
  Matrix dback, dfront;            ///< (N 2, n)
};

/// The double-support dynamics at q (N, nv), the chart rates and accelerations (N, 5) along `selectors`
/// (5, nv), the front heel's horizontal force (N); empty where a sample's held system is singular.
std::optional<DoubleSupportArrays> double_support(const Model &model, Data &data, const DoubleSupportFrames &frames,
                                                  const Matrix &selectors, const Matrix &q, const Matrix &rates,
                                                  const Matrix &accelerations, const Vector &front_fx,
                                                  const DoubleSupportTangents *tangents);

}  // namespace biped_gaits
