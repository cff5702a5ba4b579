// The robots of the C++ tests and benchmark, as core/tests/write_fixtures.py writes them from the Python package's
// `load_robot`: the same joints, bodies, frames and limits, checked against the Python model's rnea (fixture.cpp).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "biped_gaits/charts.hpp"
#include "biped_gaits/derivatives/passes.hpp"
#include "biped_gaits/gaits.hpp"

namespace biped_gaits::testing {

/// The robots that write_fixtures.py writes.
inline const std::vector<std::string> kRobots = {"table3", "phema", "rabbit"};

/// A robot of the fixtures: its model and its quantities by name (`left_toe`, `left_toe_chain`, `left_leg`, ...).
struct Robot {
  Model model;
  std::map<std::string, Vector> quantities;

  /// A frame index (`left_toe`, `right_heel`, ...).
  int frame(const std::string &name) const { return static_cast<int>(quantities.at(name)[0]); }
  /// Velocity indices (`left_toe_chain`, ...).
  std::vector<int> indices(const std::string &name) const;
  /// The geometry of the leg of `side` (`left`, `right`).
  LegGeometry leg(const std::string &side) const;
  /// Its toe's distance ahead of the ankle, m.
  double toe_length(const std::string &side) const { return quantities.at(side + "_leg")[13]; }
};

/// The robot `name` from the folder BIPED_GAITS_FIXTURES (CTest sets it); throws where the C++ model is not the
/// Python one.
Robot load(const std::string &name);

/// A half step of the fixtures (ROBOT_gaitG.halfstep): its model's fields, a point near the kinematic start and the
/// Python reference's values there.
struct HalfStepCase {
  Fields fields;
  Vector x;           ///< the parameters, SI
  double cost, duration;
  bool regular;
  Vector inequalities;
};

/// The half step of `gait` on the robot `name` from the folder BIPED_GAITS_FIXTURES.
HalfStepCase load_half_step(const std::string &name, int gait);

}  // namespace biped_gaits::testing
