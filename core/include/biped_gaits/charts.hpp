// The double-contact chart (`biped_gaits.motion.charts`): configurations with the back toe at its flat-stance place
// and the front heel a step further on, from the chart coordinates (back and front foot pitch, the knees, the
// torso pitch), the circle-crossing margin h^2 where the legs reach, and its gradient. Over N samples at once.
#pragma once

#include "biped_gaits/derivatives/passes.hpp"

namespace biped_gaits {

/// A leg's indices into q and its zero-pose geometry (`biped_gaits.robot.biped.Leg`): lengths in m, angles in rad.
struct LegGeometry {
  int hip, knee, ankle;
  Eigen::Vector2d hip_point;
  double thigh, shank, thigh_angle0, shank_angle0;
  Eigen::Vector2d toe_from_ankle, heel_from_ankle;
};

/// Configurations (N, nq) of a single support on `leg`, its toe at (toe_x, 0), its foot at the pitches (N), the
/// joints (N, 6) given: `charts.stance_configuration`.
Matrix stance_configuration(const LegGeometry &leg, Eigen::Index nq, const Vector &foot_pitch, const Matrix &joints,
                            double toe_x);

/// Configurations (N, nq) and margins h^2 (N) of `charts.double_contact_configuration` for the charts (N, 5).
struct DoubleContact {
  Matrix q;
  Vector margin;
};
DoubleContact double_contact_configuration(const LegGeometry &rear, const LegGeometry &fore, Eigen::Index nq,
                                           double step, const Matrix &chart);

/// The gradient (N, 6) of the margin with respect to (step, chart): `charts.reach_margin_gradient`.
Matrix reach_margin_gradient(const LegGeometry &rear, const LegGeometry &fore, double step, const Matrix &chart);

}  // namespace biped_gaits
