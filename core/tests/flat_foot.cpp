// The flat-foot dynamics' tangents against finite differences (phases/flat_foot.hpp, eqs. (3), (5), (7)): the held
// motion, the torques, the reaction and the ZMP along a direction of the joints, their rates and accelerations, at
// five samples of a single support on the left foot, on the three robots.
#include <doctest/doctest.h>

#include "biped_gaits/phases/flat_foot.hpp"
#include "finite_differences.hpp"
#include "each_robot.hpp"

namespace biped_gaits::testing {

TEST_CASE("the flat foot's torques, reaction and ZMP have their finite differences as tangents") {
  constexpr Eigen::Index kSamples = 5, kJoints = 6;
  on_each_robot([&](const Robot &robot, Data &data) {
    const Model &model = robot.model;
    const LegGeometry leg = robot.leg("left");
    const FlatFootFrames frames{robot.frame("left_toe"), robot.indices("left_toe_chain"), robot.toe_length("left"),
                                {robot.frame("right_toe"), robot.frame("right_heel")}};
    std::srand(5);
    const Matrix joints = 0.3 * Matrix::Random(kSamples, kJoints), rates = Matrix::Random(kSamples, kJoints),
                 accelerations = Matrix::Random(kSamples, kJoints), d_joints = Matrix::Random(kSamples, kJoints),
                 d_rates = Matrix::Random(kSamples, kJoints), d_accelerations = Matrix::Random(kSamples, kJoints);
    const Vector flat = Vector::Zero(kSamples);
    Matrix joint_tangents(3 * kSamples * kJoints, 1);
    joint_tangents << flattened(d_joints), flattened(d_rates), flattened(d_accelerations);
    const auto at = [&](double h) {
      const Matrix q = stance_configuration(leg, model.nq, flat, joints + h * d_joints, frames.toe_x);
      return flat_foot(model, data, frames, q, rates + h * d_rates, accelerations + h * d_accelerations,
                       h == 0.0 ? &joint_tangents : nullptr);
    };
    const auto analytic = at(0.0);
    REQUIRE(analytic.has_value());
    const auto along = [&](double h) {
      const auto moved = at(h);
      Vector out(kSamples * (2 * model.nv + kJoints + 3));
      out << flattened(moved->v), flattened(moved->a), flattened(moved->tau), flattened(moved->force), moved->cop;
      return out;
    };
    Vector tangent(kSamples * (2 * model.nv + kJoints + 3));
    tangent << analytic->dv, analytic->da, analytic->dtau, analytic->dforce, analytic->dcop;
    check_tangent(tangent, central_difference(along));
  });
}

}  // namespace biped_gaits::testing
