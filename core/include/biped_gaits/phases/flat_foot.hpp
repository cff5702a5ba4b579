// The dynamics of a flat-foot single support at all of its samples (paper section 3.2.1): the held motion,
// the torques, the reaction and the ZMP (eqs. (3), (5), (7)), and with tangents their derivatives.
// The C++ twin of the middle of `biped_gaits.motion.phases.flat_foot.flat_foot`.
#pragma once

#include <optional>

#include "biped_gaits/charts.hpp"
#include "biped_gaits/derivatives/passes.hpp"
#include "biped_gaits/constraints/phase.hpp"
#include "biped_gaits/polynomials.hpp"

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

/// The boundary data of a flat-foot phase (eq. (19)) and, with tangents, theirs (rows, n).
struct FlatFootBoundary {
  Vector start_q, start_v;  ///< (nv)
  Vector middle, end_q, end_v;  ///< (6)
  double duration, t0;
  const Matrix *d_start_q = nullptr, *d_start_v = nullptr;             ///< (nv, n)
  const Matrix *d_middle = nullptr, *d_end_q = nullptr, *d_end_v = nullptr;  ///< (6, n)
  const Vector *d_duration = nullptr, *d_t0 = nullptr;                 ///< (n)
};

/// Everything a `PhaseMotion` of a flat foot holds, with its `PhaseJacobians` when the boundary has tangents.
struct FlatFootPhase {
  Vector t, weights;                    ///< (N): times from the start of the half step, quadrature weights, s
  Matrix q;                             ///< (N, nq)
  FlatFootArrays samples;               ///< the dynamics (flat_foot)
  Matrix actuators, joint_range, support, zmp;  ///< constraint values (N, k)
  Matrix d_actuators, d_joint_range, d_support, d_zmp;  ///< their tangents (N k, n)
  Vector effort, d_duration;            ///< (n)
  Matrix d_weights, times;              ///< (N, n)
};

/// A flat-foot phase (`phases.flat_foot.flat_foot`) on the normalized grid `tau` (N) with quadrature weights
/// for the integral over [0, 1]; empty where a sample's held system is singular.
std::optional<FlatFootPhase> flat_foot_phase(const Model &model, Data &data, const LegGeometry &stance,
                                             const FlatFootFrames &frames, double heel_length, const Limits &limits,
                                             double min_normal, const Basis &basis, const Vector &tau,
                                             const Vector &weights, const FlatFootBoundary &boundary);

}  // namespace biped_gaits
