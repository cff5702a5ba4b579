// The double-support dynamics' tangents against finite differences (phases/double_support.hpp, eqs. (14), (16),
// (30)): the held motion, the torques and the reactions along a direction of the step length, the chart
// coordinates, their rates and accelerations and the front heel's horizontal force, at five samples with the left
// toe and the right heel on the ground, on the three robots.
#include <doctest/doctest.h>

#include "biped_gaits/phases/double_support.hpp"
#include "finite_differences.hpp"
#include "fixture.hpp"

namespace biped_gaits::testing {
namespace {

/// The chart coordinates' rows of q (5, nv): `charts.coordinate_selectors` (foot pitches, knees, torso).
Matrix coordinate_selectors(const LegGeometry &back, const LegGeometry &front) {
  Matrix rows = Matrix::Zero(5, kNv);
  for (const auto &[row, leg] : {std::pair{0, back}, std::pair{1, front}}) {
    rows(row, 2) = 1.0;
    rows(row, leg.hip) = rows(row, leg.knee) = rows(row, leg.ankle) = 1.0;
  }
  rows(2, back.knee) = rows(3, front.knee) = rows(4, 2) = 1.0;
  return rows;
}

}  // namespace

TEST_CASE("the double support's torques and reactions have their finite differences as tangents") {
  constexpr Eigen::Index kSamples = 5, kChart = 5;
  for (const auto &name : kRobots) {
    CAPTURE(name);
    const Robot robot = load(name);
    const Model &model = robot.model;
    Data data(model);
    const LegGeometry back = robot.leg("left"), front = robot.leg("right");
    const DoubleSupportFrames frames{robot.frame("left_toe"), robot.frame("right_heel"),
                                     robot.indices("left_toe_chain"), robot.indices("right_heel_chain")};
    const Matrix selectors = coordinate_selectors(back, front);
    std::srand(9);
    // Back heel up, front toe up, knees bent, the torso upright: a reachable stance with the step a third of a leg.
    const double step = (back.thigh + back.shank) / 3.0, d_step = 1.0;
    Matrix charts = Matrix::Constant(kSamples, kChart, 0.0);
    charts.col(0).setConstant(0.3);
    charts.col(1).setConstant(-0.2);
    charts.col(2).setConstant(0.4);
    charts.col(3).setConstant(0.3);
    charts += 0.05 * Matrix::Random(kSamples, kChart);
    const Matrix rates = Matrix::Random(kSamples, kChart), accelerations = Matrix::Random(kSamples, kChart),
                 d_charts = Matrix::Random(kSamples, kChart), d_rates = Matrix::Random(kSamples, kChart),
                 d_accelerations = Matrix::Random(kSamples, kChart);
    const Vector front_fx = 20.0 * Vector::Random(kSamples), d_front_fx = 20.0 * Vector::Random(kSamples);
    DoubleSupportTangents tangents;
    tangents.charts.resize(3 * kSamples * kChart, 1);
    tangents.charts << flattened(d_charts), flattened(d_rates), flattened(d_accelerations);
    tangents.heel_moves = Matrix::Zero(4, 1);
    tangents.heel_moves(2, 0) = d_step;  // the front heel's x moves with the step length
    tangents.front_fx = d_front_fx;
    const auto at = [&](double h) {
      const auto stance = double_contact_configuration(back, front, model.nq, step + h * d_step, charts + h * d_charts);
      REQUIRE((stance.margin.array() > 0.0).all());
      return double_support(model, data, frames, selectors, stance.q, rates + h * d_rates,
                            accelerations + h * d_accelerations, front_fx + h * d_front_fx,
                            h == 0.0 ? &tangents : nullptr);
    };
    const auto analytic = at(0.0);
    REQUIRE(analytic.has_value());
    const auto along = [&](double h) {
      const auto moved = at(h);
      Vector out(kSamples * (2 * model.nv + 6 + 4));
      out << flattened(moved->v), flattened(moved->a), flattened(moved->tau), flattened(moved->back_force),
          flattened(moved->front_force);
      return out;
    };
    Vector tangent(kSamples * (2 * model.nv + 6 + 4));
    tangent << analytic->dv, analytic->da, analytic->dtau, analytic->dback, analytic->dfront;
    check_tangent(tangent, central_difference(along));
  }
}

}  // namespace biped_gaits::testing
