// The dynamics of a finite double support at all of its samples (paper section 3.2.3): back toe and front
// heel held, the front heel's horizontal force given (eq. (30)); the torques and the other reactions
// (eqs. (14), (16)), and with tangents their derivatives. The C++ twin of the middle of
// `biped_gaits.motion.phases.double_support.double_support`.
#pragma once

#include <optional>

#include "biped_gaits/charts.hpp"
#include "biped_gaits/derivatives/passes.hpp"
#include "biped_gaits/constraints/phase.hpp"
#include "biped_gaits/polynomials.hpp"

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

/// The boundary data of a double support (eqs. (29), (30)) and, with tangents, theirs (rows, n).
struct DoubleSupportBoundary {
  Vector start_q, start_v;      ///< (nv): the state at touchdown
  Vector end_chart, end_rates;  ///< (5): chart coordinates and rates at the end
  double duration, t0, step;
  Eigen::Vector3d front_force;  ///< the front heel's horizontal force d0 + d1 t + d2 t^2: N, N/s, N/s^2
  const Matrix *d_start_q = nullptr, *d_start_v = nullptr;      ///< (nv, n)
  const Matrix *d_end_chart = nullptr, *d_end_rates = nullptr;  ///< (5, n)
  const Vector *d_duration = nullptr, *d_t0 = nullptr, *d_step = nullptr;  ///< (n)
  const Matrix *d_front_force = nullptr;  ///< (3, n): of the force's values at tau = 0, 1/2, 1
};

/// Everything a `PhaseMotion` of a double support holds, with its `PhaseJacobians` with tangents.
struct DoubleSupportPhase {
  Vector t, weights;                  ///< (N), s
  Matrix q;                           ///< (N, nq)
  DoubleSupportArrays samples;        ///< the dynamics (double_support)
  Matrix actuators, joint_range, back_support, front_support, feet_above_ground;  ///< (N, k)
  Vector reach;                       ///< (N): -h^2 / leg^2
  Matrix d_actuators, d_joint_range, d_back_support, d_front_support, d_feet_above_ground;  ///< (N k, n)
  Matrix d_reach;                     ///< (N, n)
  Vector effort;                      ///< (n)
  Matrix d_weights, times;            ///< (N, n)
};

/// A double support (`phases.double_support.double_support`) on the grid `tau` (N) with the cubic `basis`
/// and the quadrature `weights`, the chart's `selectors` (5, nv), `leg_scale` = leg length^2; empty where a
/// sample's held system is singular.
std::optional<DoubleSupportPhase> double_support_phase(const Model &model, Data &data, const LegGeometry &rear,
                                                       const LegGeometry &fore, const DoubleSupportFrames &frames,
                                                       const Matrix &selectors, const Limits &limits,
                                                       double min_normal, double leg_scale, const Basis &basis,
                                                       const Vector &tau, const Vector &weights,
                                                       const DoubleSupportBoundary &boundary);

}  // namespace biped_gaits
