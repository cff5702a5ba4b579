// A test's body on each robot of the fixtures (fixture.hpp), for the doctest tests; the floor benchmark, which links
// the fixtures without doctest, does not include it.
#pragma once

#include <doctest/doctest.h>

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

}  // namespace biped_gaits::testing
