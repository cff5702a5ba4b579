// The double-support dynamics' tangents against finite differences (phases/double_support.hpp, eqs. (14), (16),
// (30)): the held motion, the torques and the reactions along a direction of the step length, the chart
// coordinates, their rates and accelerations and the front heel's horizontal force, at five samples with the left
// toe and the right heel on the ground, on the three robots.
#include <doctest/doctest.h>

#include "allocations.hpp"
#include "biped_gaits/phases/double_support.hpp"
#include "finite_differences.hpp"
#include "each_robot.hpp"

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

/// A double support at `samples` random states with the left toe and the right heel on the ground, and a
/// direction of its inputs (the step, the chart, its rates and accelerations, the front heel's force).
struct Case {
  const Robot &robot;
  LegGeometry back, front;
  DoubleSupportFrames frames;
  Matrix selectors;
  double step, d_step = 1.0;
  Matrix charts, rates, accelerations, d_charts, d_rates, d_accelerations;
  Vector front_fx, d_front_fx;
  DoubleSupportTangents tangents;

  Case(const Robot &robot, Eigen::Index samples)
      : robot(robot), back(robot.leg("left")), front(robot.leg("right")),
        frames{robot.frame("left_toe"), robot.frame("right_heel"), robot.indices("left_toe_chain"),
               robot.indices("right_heel_chain")},
        selectors(coordinate_selectors(back, front)), step((back.thigh + back.shank) / 3.0) {
    constexpr Eigen::Index kChart = 5;
    std::srand(9);
    // Back heel up, front toe up, knees bent, the torso upright: a reachable stance, the step a third of a leg.
    charts = Matrix::Constant(samples, kChart, 0.0);
    charts.col(0).setConstant(0.3);
    charts.col(1).setConstant(-0.2);
    charts.col(2).setConstant(0.4);
    charts.col(3).setConstant(0.3);
    charts += 0.05 * Matrix::Random(samples, kChart);
    rates = Matrix::Random(samples, kChart);
    accelerations = Matrix::Random(samples, kChart);
    d_charts = Matrix::Random(samples, kChart);
    d_rates = Matrix::Random(samples, kChart);
    d_accelerations = Matrix::Random(samples, kChart);
    front_fx = 20.0 * Vector::Random(samples);
    d_front_fx = 20.0 * Vector::Random(samples);
    tangents.charts.resize(3 * samples * kChart, 1);
    tangents.charts << flattened(d_charts), flattened(d_rates), flattened(d_accelerations);
    tangents.heel_moves = Matrix::Zero(4, 1);
    tangents.heel_moves(2, 0) = d_step;  // the front heel's x moves with the step length
    tangents.front_fx = d_front_fx;
  }

  /// The configurations (samples, nq) a step h along the direction.
  Matrix configurations(double h) const {
    const auto stance =
        double_contact_configuration(back, front, robot.model.nq, step + h * d_step, charts + h * d_charts);
    REQUIRE((stance.margin.array() > 0.0).all());
    return stance.q;
  }

  /// The dynamics at the configurations q a step h along the direction, with their tangents at h = 0.
  std::optional<DoubleSupportArrays> dynamics(Data &data, const Matrix &q, const Matrix &moved_rates,
                                              const Matrix &moved_accelerations, const Vector &moved_fx,
                                              double h) const {
    return double_support(robot.model, data, frames, selectors, q, moved_rates, moved_accelerations, moved_fx,
                          h == 0.0 ? &tangents : nullptr);
  }

  /// The dynamics a step h along the direction, with their tangents at h = 0.
  std::optional<DoubleSupportArrays> at(Data &data, double h) const {
    return dynamics(data, configurations(h), rates + h * d_rates, accelerations + h * d_accelerations,
                    front_fx + h * d_front_fx, h);
  }
};

}  // namespace

TEST_CASE("the double support's torques and reactions have their finite differences as tangents") {
  check_along_direction<Case>(
      5,
      [](const Case &, const DoubleSupportArrays &moved) {
        return stacked({flattened(moved.v), flattened(moved.a), flattened(moved.tau), flattened(moved.back_force),
                        flattened(moved.front_force)});
      },
      [](const Case &, const DoubleSupportArrays &analytic) {
        return stacked({analytic.dv, analytic.da, analytic.dtau, analytic.dback, analytic.dfront});
      });
}

TEST_CASE("the double support's dynamics with tangents allocate as much at 20 samples as at 5: none a sample") {
  on_each_robot([&](const Robot &robot, Data &data) {
    const auto allocations_at = [&](Eigen::Index samples) {
      const Case state(robot, samples);
      const Matrix q = state.configurations(0.0);
      std::optional<DoubleSupportArrays> out;
      const long made = allocations_of(
          [&] { out = state.dynamics(data, q, state.rates, state.accelerations, state.front_fx, 0.0); });
      REQUIRE(out.has_value());
      return made;
    };
    CHECK(allocations_at(20) == allocations_at(5));
  });
}

}  // namespace biped_gaits::testing
