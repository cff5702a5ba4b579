// The per-sample Pinocchio passes of a phase evaluation, over all of a phase's samples in one call.
//
// The twins of the Python reference's loops `biped_gaits.motion.derivatives.record_motion` and
// `biped_gaits.motion.charts.held_motion`, which every phase of the core runs: the same Pinocchio calls in the same
// order on the same `Data`, so that the phases agree with the reference to round-off. Planar rows are
// (x, z, pitch): rows 0, 2, 4 of Pinocchio's 6-D motions. Arrays over samples are laid out sample-major.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <pinocchio/multibody.hpp>

namespace biped_gaits {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;
using Model = pinocchio::Model;
using Data = pinocchio::Data;

constexpr int kNv = 9;  ///< the planar bipeds' velocity dimension (base x, z, pitch and six joints; load_robot checks)
using Matrix9 = Eigen::Matrix<double, kNv, kNv>;
using Vector9 = Eigen::Matrix<double, kNv, 1>;  ///< a velocity or an acceleration, on the stack
using Tangent9 = Eigen::Matrix<double, kNv, Eigen::Dynamic>;  ///< (nv, n): a state's tangent along n parameters

/// Pinocchio's partial derivatives at N states, laid out for the Python side's reshapes (C order).
struct MotionRecordArrays {
  Matrix frame_partials;    ///< (F N 4 3, nv): v_dq, a_dq, a_dv, a_da planar rows, LOCAL, per frame and sample
  Matrix frame_placements;  ///< (F N 4, 4): the frames' homogeneous placements
  std::vector<Matrix9> by_q, by_v, mass;  ///< N of (nv, nv): computeRNEADerivatives, `mass` made symmetric
  Matrix rhs;               ///< (N, nv): rnea(q, v, a)
  Matrix momentum_partials; ///< (N 4 6, nv): computeCentroidalDynamicsDerivatives
  Matrix momentum;          ///< (N 2, 6): h_g and its rate
  Matrix centroidal_map;    ///< (N 6, nv)
  Matrix com_jacobian;      ///< (N 2, nv): the (x, z) rows of jacobianCenterOfMass
  Matrix lever;             ///< (N, 2): centre of mass (x, z) less the momentum point
};

/// The loop of `derivatives.record_motion`: states are rows of q, v, a (N, nv).
MotionRecordArrays record_motion(const Model &model, Data &data, const Matrix &q, const Matrix &v,
                                 const Matrix &a, const std::vector<int> &frames, bool dynamics,
                                 const Vector *momentum_point);

/// rnea (M a + h, armature included) at each of N states (N, nv): `dynamics.inverse_dynamics_at`.
Matrix inverse_dynamics(const Model &model, Data &data, const Matrix &q, const Matrix &v, const Matrix &a);

/// Velocities and accelerations of `charts.held_motion`, with the held contacts' Jacobian rows.
struct HeldMotionArrays {
  Matrix v, a;                   ///< (N, nv)
  Matrix jacobian;               ///< (N m, nv): the held rows of each sample's system
  Matrix positions;              ///< (N P, 2): world (x, z) of the frames `points`
  Matrix position_jacobians;     ///< (N P 2, nv): their (x, z) LOCAL_WORLD_ALIGNED Jacobian rows
  bool singular = false;         ///< a sample's system was singular: the caller takes the reference path
};

/// One held contact: a frame and how many of its planar rows (x, z, pitch) are held.
struct HeldRows {
  int frame;
  int rows;
};

/// Write the held contacts' LOCAL_WORLD_ALIGNED planar rows into the first rows of `system` (m, nv), after
/// `computeJointJacobians` at the state (`contact.constraint_jacobian`); returns m.
Eigen::Index write_held_rows(const Model &model, Data &data, const std::vector<HeldRows> &contacts, Matrix &system);

/// The two passes of `charts.held_motion` over the samples q (N, nv), with the selected rates and
/// accelerations (N, k) given through `selectors` (k, nv).
HeldMotionArrays held_motion(const Model &model, Data &data, const std::vector<HeldRows> &contacts,
                             const Matrix &selectors, const Matrix &q, const Matrix &rates,
                             const Matrix &accelerations, const std::vector<int> &points,
                             bool point_jacobians);

}  // namespace biped_gaits
