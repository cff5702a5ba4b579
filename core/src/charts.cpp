// The double-contact chart (charts.hpp), in the order of operations of the reference `biped_gaits.motion.charts`.
#include "biped_gaits/charts.hpp"

#include <algorithm>
#include <cmath>

namespace biped_gaits {
namespace {

/// Rotate a planar (x, z) vector by `angle` about +y (positive turns +x towards -z).
Eigen::Vector2d rotate(double angle, const Eigen::Vector2d &vector) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * vector[0] + s * vector[1], -s * vector[0] + c * vector[1]};
}

/// Hip-to-ankle distance (m) and its angle from the thigh (rad) for a knee angle: `charts.leg_reach`.
Eigen::Vector2d leg_reach(const LegGeometry &leg, double knee) {
  const double relative = knee + (leg.shank_angle0 - leg.thigh_angle0);
  const double along = leg.thigh + leg.shank * std::cos(relative), across = leg.shank * std::sin(relative);
  return {std::hypot(along, across), std::atan2(across, along)};
}

/// d(hip-to-ankle distance)/d(knee angle), m/rad: `charts._reach_slope`.
double reach_slope(const LegGeometry &leg, double knee, double reach) {
  return -leg.thigh * leg.shank * std::sin(knee + leg.shank_angle0 - leg.thigh_angle0) / reach;
}

/// The ankles and the circles the hip lies on: `charts._hip_circles` at one chart (5).
struct HipCircles {
  Eigen::Vector2d back_ankle, front_ankle, c1, c2;
  double r1, r2;
};

HipCircles hip_circles(const LegGeometry &rear, const LegGeometry &fore, double step,
                       const Eigen::Ref<const Eigen::RowVectorXd> &chart) {
  const double back_pitch = chart[0], front_pitch = chart[1], back_knee = chart[2], front_knee = chart[3],
               torso_pitch = chart[4];
  const Eigen::Vector2d toe = rotate(back_pitch, rear.toe_from_ankle);
  const Eigen::Vector2d heel = rotate(front_pitch, fore.heel_from_ankle);
  HipCircles out;
  out.back_ankle = {rear.toe_from_ankle[0] - toe[0], 0.0 - toe[1]};
  out.front_ankle = {step + fore.heel_from_ankle[0] - heel[0], 0.0 - heel[1]};
  out.r1 = leg_reach(rear, back_knee)[0];
  out.r2 = leg_reach(fore, front_knee)[0];
  out.c1 = out.back_ankle - rotate(torso_pitch, rear.hip_point);
  out.c2 = out.front_ankle - rotate(torso_pitch, fore.hip_point);
  return out;
}

/// Hip-to-ankle vector (x, z) for an absolute thigh angle and a knee angle: `charts.leg_vector`.
Eigen::Vector2d leg_vector(const LegGeometry &leg, double thigh_angle, double knee) {
  const double shank_angle = thigh_angle + knee + (leg.shank_angle0 - leg.thigh_angle0);
  return {-leg.thigh * std::sin(thigh_angle) - leg.shank * std::sin(shank_angle),
          -leg.thigh * std::cos(thigh_angle) - leg.shank * std::cos(shank_angle)};
}

}  // namespace

Matrix stance_configuration(const LegGeometry &leg, Eigen::Index nq, const Vector &foot_pitch, const Matrix &joints,
                            double toe_x) {
  const Eigen::Index count = joints.rows();
  Matrix q(count, nq);
  q.rightCols(joints.cols()) = joints;
  for (Eigen::Index k = 0; k < count; ++k) {
    const double hip = q(k, leg.hip), knee = q(k, leg.knee);
    const double base_pitch = foot_pitch[k] - (hip + knee + q(k, leg.ankle));
    const Eigen::Vector2d toe = rotate(foot_pitch[k], leg.toe_from_ankle);
    const Eigen::Vector2d thigh = leg_vector(leg, base_pitch + hip + leg.thigh_angle0, knee);
    const Eigen::Vector2d hip_point = rotate(base_pitch, leg.hip_point);
    q(k, 0) = toe_x - toe[0] - thigh[0] - hip_point[0];
    q(k, 1) = 0.0 - toe[1] - thigh[1] - hip_point[1];
    q(k, 2) = base_pitch;
  }
  return q;
}

DoubleContact double_contact_configuration(const LegGeometry &rear, const LegGeometry &fore, Eigen::Index nq,
                                           double step, const Matrix &chart) {
  const Eigen::Index count = chart.rows();
  DoubleContact out{Matrix(count, nq), Vector(count)};
  for (Eigen::Index k = 0; k < count; ++k) {
    const auto circles = hip_circles(rear, fore, step, chart.row(k));
    const double torso_pitch = chart(k, 4);
    const Eigen::Vector2d between = circles.c2 - circles.c1;
    const double distance = std::hypot(between[0], between[1]);
    const Eigen::Vector2d unit = between / distance;
    const double along =
        (distance * distance + circles.r1 * circles.r1 - circles.r2 * circles.r2) / (2.0 * distance);
    const double margin = circles.r1 * circles.r1 - along * along;
    const double height = std::sqrt(std::max(margin, 0.0));
    const Eigen::Vector2d base{circles.c1[0] + along * unit[0] + height * -unit[1],
                               circles.c1[1] + along * unit[1] + height * unit[0]};
    out.margin[k] = margin;
    out.q(k, 0) = base[0];
    out.q(k, 1) = base[1];
    out.q(k, 2) = torso_pitch;
    const struct {
      const LegGeometry &leg;
      const Eigen::Vector2d &ankle;
      double knee, pitch;
    } legs[2] = {{rear, circles.back_ankle, chart(k, 2), chart(k, 0)},
                 {fore, circles.front_ankle, chart(k, 3), chart(k, 1)}};
    for (const auto &side : legs) {
      const Eigen::Vector2d hip = rotate(torso_pitch, side.leg.hip_point);
      const Eigen::Vector2d hip_to_ankle{side.ankle[0] - (base[0] + hip[0]), side.ankle[1] - (base[1] + hip[1])};
      // `charts._leg_joints`
      const double gamma = std::atan2(-hip_to_ankle[0], -hip_to_ankle[1]);
      const double offset = leg_reach(side.leg, side.knee)[1];
      const double hip_angle = gamma - offset - torso_pitch - side.leg.thigh_angle0;
      out.q(k, side.leg.hip) = hip_angle;
      out.q(k, side.leg.knee) = side.knee;
      out.q(k, side.leg.ankle) = side.pitch - torso_pitch - hip_angle - side.knee;
    }
  }
  return out;
}

Matrix reach_margin_gradient(const LegGeometry &rear, const LegGeometry &fore, double step, const Matrix &chart) {
  const Eigen::Index count = chart.rows();
  Matrix gradient(count, 6);
  for (Eigen::Index k = 0; k < count; ++k) {
    const double back_pitch = chart(k, 0), front_pitch = chart(k, 1), back_knee = chart(k, 2),
                 front_knee = chart(k, 3), torso_pitch = chart(k, 4);
    const auto circles = hip_circles(rear, fore, step, chart.row(k));
    const Eigen::Vector2d between = circles.c2 - circles.c1;
    // d(c2 - c1) per variable (step, chart): d rotate(t, r)/dt = Omega rotate(t, r), and the centres move
    // against their ankle-to-hip offsets.
    const Eigen::Vector2d toe = rotate(back_pitch, rear.toe_from_ankle);
    const Eigen::Vector2d heel = rotate(front_pitch, fore.heel_from_ankle);
    const Eigen::Vector2d rear_hip = rotate(torso_pitch, rear.hip_point), fore_hip = rotate(torso_pitch, fore.hip_point);
    const double d_between[6][2] = {{1.0, 0.0},       {toe[1], -toe[0]}, {-heel[1], heel[0]}, {0.0, 0.0},
                                    {0.0, 0.0},       {rear_hip[1] - fore_hip[1], fore_hip[0] - rear_hip[0]}};
    const double d_r1[6] = {0.0, 0.0, 0.0, reach_slope(rear, back_knee, circles.r1), 0.0, 0.0};
    const double d_r2[6] = {0.0, 0.0, 0.0, 0.0, reach_slope(fore, front_knee, circles.r2), 0.0};
    const double distance = std::hypot(between[0], between[1]);
    const double along =
        (distance * distance + circles.r1 * circles.r1 - circles.r2 * circles.r2) / (2.0 * distance);
    for (int i = 0; i < 6; ++i) {
      const double d_distance = (between[0] * d_between[i][0] + between[1] * d_between[i][1]) / distance;
      const double d_along = (distance * d_distance + circles.r1 * d_r1[i] - circles.r2 * d_r2[i]) / distance -
                             along * d_distance / distance;
      gradient(k, i) = 2.0 * circles.r1 * d_r1[i] - 2.0 * along * d_along;
    }
  }
  return gradient;
}

}  // namespace biped_gaits
