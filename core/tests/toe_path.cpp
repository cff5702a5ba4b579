// The toe rotation's path pass against finite differences (phases/toe_rotation.hpp, eq. (21)): the motion per
// unit s-rate and the momenta about the toe, I, I' and G = m g (x_G - x_toe), along a direction of the path
// (foot pitch and joints), its slopes and curvatures, at five samples on the left toe, on the three robots.
#include <doctest/doctest.h>

#include <pinocchio/algorithm/center-of-mass.hpp>

#include "biped_gaits/phases/toe_rotation.hpp"
#include "finite_differences.hpp"
#include "fixture.hpp"

namespace biped_gaits::testing {
namespace {

/// The y moments (N) of momenta (N, 6) about the toe, with the centre of mass's lever (N, 2): `dynamics.moment_about`.
Vector about_toe(const Matrix &momentum, const Matrix &lever) {
  return momentum.col(4).array() + lever.col(1).array() * momentum.col(0).array() -
         lever.col(0).array() * momentum.col(2).array();
}

}  // namespace

TEST_CASE("the toe rotation's path pass has its finite differences as tangents") {
  constexpr Eigen::Index kSamples = 5, kPath = 7;
  for (const auto &name : kRobots) {
    CAPTURE(name);
    const Robot robot = load(name);
    const Model &model = robot.model;
    Data data(model);
    const LegGeometry leg = robot.leg("left");
    const double weight = -model.gravity.linear()[2] * pinocchio::computeTotalMass(model);  // m g, N
    const ToeFrames frames{robot.frame("left_toe"), robot.indices("left_toe_chain"),
                           Eigen::Vector2d(robot.toe_length("left"), 0.0),
                           {robot.frame("right_toe"), robot.frame("right_heel")}, weight};
    Matrix selectors = Matrix::Zero(kPath, kNv);  // `charts.joint_selectors`: the foot's pitch, the joints
    selectors(0, 2) = selectors(0, leg.hip) = selectors(0, leg.knee) = selectors(0, leg.ankle) = 1.0;
    selectors.bottomRows(6).rightCols(6).setIdentity();
    std::srand(13);
    Matrix path = 0.3 * Matrix::Random(kSamples, kPath);
    path.col(0) = 0.2 + 0.1 * path.col(0).array();  // the heel up
    const Matrix slope = Matrix::Random(kSamples, kPath), curvature = Matrix::Random(kSamples, kPath),
                 d_path = Matrix::Random(kSamples, kPath), d_slope = Matrix::Random(kSamples, kPath),
                 d_curvature = Matrix::Random(kSamples, kPath);
    Matrix path_tangents(3 * kSamples * kPath, 1);
    path_tangents << flattened(d_path), flattened(d_slope), flattened(d_curvature);
    const auto at = [&](double h) {
      const Matrix moved = path + h * d_path;
      const Matrix q = stance_configuration(leg, model.nq, moved.col(0), moved.rightCols(6), frames.toe_point[0]);
      return toe_path(model, data, frames, selectors, q, slope + h * d_slope, curvature + h * d_curvature,
                      h == 0.0 ? &path_tangents : nullptr);
    };
    const auto analytic = at(0.0);
    REQUIRE(analytic.has_value());
    const auto along = [&](double h) {
      const auto moved = at(h);
      Vector out(kSamples * (2 * model.nv + 3));
      out << flattened(moved->v1), flattened(moved->a1), about_toe(moved->momentum, moved->lever),
          about_toe(moved->momentum_rate, moved->lever), weight * moved->lever.col(0);
      return out;
    };
    Vector tangent(kSamples * (2 * model.nv + 3));
    tangent << analytic->dv1, analytic->da1, analytic->dinertia, analytic->dinertia_rate, analytic->dgravity;
    check_tangent(tangent, central_difference(along));
  }
}

}  // namespace biped_gaits::testing
