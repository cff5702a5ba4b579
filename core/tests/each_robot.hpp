// A test's body on each robot of the fixtures (fixture.hpp), and a phase's tangents against finite differences on each,
// for the doctest tests; the floor benchmark, which links the fixtures without doctest, does not include it.
#pragma once

#include <doctest/doctest.h>

#include "finite_differences.hpp"
#include "fixture.hpp"

namespace biped_gaits::testing {

/// check(robot, data) on each robot of kRobots with a fresh Data, the robot's name in the messages of its failures.
template <typename Check>
void on_each_robot(const Check &check) {
  for (const auto &name : kRobots) {
    CAPTURE(name);
    const Robot robot = load(name);
    Data data(robot.model);
    check(robot, data);
  }
}

/// On each robot, a phase's `Case` at `samples` states, whose at(data, h) gives its arrays a step h along its
/// direction (with their tangents at h = 0): `tangents(state, arrays)` at h = 0 is the central difference of
/// `values(state, arrays)` along the direction, both vectors.
template <typename Case, typename Values, typename Tangents>
void check_along_direction(Eigen::Index samples, const Values &values, const Tangents &tangents) {
  on_each_robot([&](const Robot &robot, Data &data) {
    const Case state(robot, samples);
    const auto analytic = state.at(data, 0.0);
    REQUIRE(analytic.has_value());
    check_tangent(tangents(state, *analytic), central_difference([&](double h) { return values(state, *state.at(data, h)); }));
  });
}

}  // namespace biped_gaits::testing
