// The toe rotation's samples (paper section 3.2.2) in two passes around the time law, which the Python side
// integrates (eqs. (22), (23)): the path pass (the motion per unit s-rate along the path, the momenta about
// the toe, eq. (21)) and the dynamics pass (the torques and the toe force, eqs. (5), (28)). The C++ twins of
// the two halves of `biped_gaits.motion.phases.toe_rotation.toe_rotation`.
#pragma once

#include <optional>

#include "biped_gaits/charts.hpp"
#include "biped_gaits/derivatives/passes.hpp"
#include "biped_gaits/constraints/phase.hpp"
#include "biped_gaits/polynomials.hpp"

namespace biped_gaits {

/// The stance toe held as a point at `toe_point` (x, z), its revolute chain, and the swing toe and heel.
struct ToeFrames {
  int toe;
  std::vector<int> toe_chain;
  Eigen::Vector2d toe_point;
  std::vector<int> swing;
  double weight;  ///< m g, N
};

struct ToePathArrays {
  Matrix v1, a1;                   ///< (N, nv): velocity per unit s-rate, acceleration at unit s-rate, no s-acceleration
  Matrix points;                   ///< (N 2, 2): swing toe and heel (x, z)
  Matrix momentum, momentum_rate;  ///< (N, 6): centroidal momentum and its rate at (q, v1, a1)
  Matrix lever;                    ///< (N, 2): centre of mass less the toe
  Matrix held_jacobian;            ///< (N 2, nv): the toe's rows of the held system
  // with tangents:
  Matrix dq, dv1, da1;                          ///< (N nv, n)
  Matrix dpoints;                               ///< (N 2 2, n)
  Matrix dinertia, dinertia_rate, dgravity;     ///< (N, n): eq. (21)'s I, I' and G = m g (x_G - x_toe)
  Matrix toe_jacobian;                          ///< (N 2, nv): the toe's world rows from its record
  Matrix toe_chains;                            ///< (N (J + 1), 2): its joint chain
};

/// The path pass at q (N, nv), path slopes and curvatures (N, 7) along `selectors` (7, nv), with the path's
/// tangents (3 N 7, n: values, slopes, curvatures) or none; empty where a held system is singular.
std::optional<ToePathArrays> toe_path(const Model &model, Data &data, const ToeFrames &frames, const Matrix &selectors,
                                      const Matrix &q, const Matrix &slope, const Matrix &curvature,
                                      const Matrix *path_tangents);

struct ToeDynamicsArrays {
  Matrix tau;     ///< (N, 6)
  Matrix force;   ///< (N, 2): the toe force
  Matrix dtau;    ///< (N 6, n)
  Matrix dforce;  ///< (N 2, n)
};

/// The dynamics pass at (q, v, a) (N, nv) with the held toe rows (N 2, nv); with the tangents of q, v, a
/// (3 N nv, n), the toe's world rows and chains from `toe_path`.
ToeDynamicsArrays toe_dynamics(const Model &model, Data &data, const ToeFrames &frames, const Matrix &q,
                               const Matrix &v, const Matrix &a, const Matrix &held_jacobian, const Matrix *state_tangents,
                               const Matrix *toe_jacobian, const Matrix *toe_chains);

/// The grid in s of a toe rotation (`quadrature.PhaseGrid`): the instants, the criterion's weights for the
/// integral over [0, 1], and the time law's integrals `law` (N, M) of the cubic spline through the `nodes` (M).
struct ToeGrid {
  Vector points, weights;
  Matrix law;
  std::vector<int> nodes;
};

/// The boundary data of a toe rotation (eq. (20)) and, with tangents, theirs (rows, n).
struct ToeBoundary {
  Vector start_q, start_v;      ///< (nv): the state at heel-off
  Vector end_path, end_slope;   ///< (7): q_r(1) and dq_r/ds(1)
  double initial_rate, t0;      ///< sdot(0), 1/s; the start time, s
  const Matrix *d_start_q = nullptr, *d_start_v = nullptr, *d_end_path = nullptr, *d_end_slope = nullptr;
  const Vector *d_initial_rate = nullptr, *d_t0 = nullptr;
};

/// Everything a `PhaseMotion` of a toe rotation holds, with its `PhaseJacobians` with tangents.
struct ToeRotationPhase {
  Vector t, weights;        ///< (N), s
  Matrix q, v, a, points;   ///< (N, nq), (N, nv) twice, (N 2, 2)
  ToeDynamicsArrays dynamics;
  double duration;
  Matrix actuators, joint_range, support;               ///< (N, k)
  Vector heel_above_ground, path_inertia, path_momentum;  ///< (N)
  Matrix d_actuators, d_joint_range, d_support;          ///< (N k, n)
  Matrix d_heel_above_ground, d_path_inertia, d_path_momentum;  ///< (N, n)
  Matrix dq, dv, d_points;  ///< (N nv, n) twice, (N 2 2, n)
  Vector effort, d_duration;  ///< (n)
  Matrix d_weights, times;  ///< (N, n)
};

/// A toe rotation (`phases.toe_rotation.toe_rotation`): the cubic path on the grid in s, the time law
/// integrated on its nodes with the floor `floor` of sigma^2 and I (eqs. (22)-(24), (28)); `momentum_scale`
/// = m l^2. Empty where a sample's held system is singular.
std::optional<ToeRotationPhase> toe_rotation_phase(const Model &model, Data &data, const LegGeometry &stance,
                                                   const ToeFrames &frames, const Matrix &selectors,
                                                   const Limits &limits, double min_normal, double momentum_scale,
                                                   double floor, const Basis &basis, const ToeGrid &grid,
                                                   const ToeBoundary &boundary);

}  // namespace biped_gaits
