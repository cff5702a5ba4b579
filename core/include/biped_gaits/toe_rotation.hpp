// The toe rotation's samples (paper section 3.2.2) in two passes around the time law, which the Python side
// integrates (eqs. (22), (23)): the path pass (the motion per unit s-rate along the path, the momenta about
// the toe, eq. (21)) and the dynamics pass (the torques and the toe force, eqs. (5), (28)). The C++ twins of
// the two halves of `biped_gaits.phases.toe_rotation.toe_rotation`.
#pragma once

#include <optional>

#include "biped_gaits/passes.hpp"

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

}  // namespace biped_gaits
