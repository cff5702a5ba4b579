// The robots of the C++ tests and benchmark, as core/tests/write_fixtures.py writes them from the Python package's
// `load_robot`: the same joints, bodies, frames and limits, checked against the Python model's rnea (fixture.cpp).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "biped_gaits/derivatives/passes.hpp"

namespace biped_gaits::testing {

/// The robots that write_fixtures.py writes.
inline const std::vector<std::string> kRobots = {"table3", "phema", "rabbit"};

/// A robot of the fixtures: its model and, by name (`left_toe`, `right_heel`, `left_toe_chain`, ...), integers.
struct Robot {
  Model model;
  std::map<std::string, std::vector<int>> frames;

  int frame(const std::string &name) const { return frames.at(name).front(); }
};

/// The robot `name` from the folder BIPED_GAITS_FIXTURES (CTest sets it); throws where the C++ model is not the
/// Python one.
Robot load(const std::string &name);

}  // namespace biped_gaits::testing
