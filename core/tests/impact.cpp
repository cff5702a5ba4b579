// The flat-foot impact's tangents against finite differences of the impact (transitions/impact.hpp), on the
// three robots: the right foot lands flat, the left one leaves from its toe and heel.
#include <doctest/doctest.h>

#include "biped_gaits/transitions/impact.hpp"
#include "finite_differences.hpp"
#include "each_robot.hpp"

namespace biped_gaits::testing {

TEST_CASE("the impact's tangents are its finite differences") {
  on_each_robot([&](const Robot &robot, Data &data) {
    const Model &model = robot.model;
    const ImpactFrames frames{robot.frame("right_toe"), robot.indices("right_toe_chain"),
                              {robot.frame("left_toe"), robot.frame("left_heel")},
                              {robot.frame("right_toe"), robot.frame("right_heel")}};
    std::srand(11);
    const Vector q = 0.3 * Vector::Random(model.nq), v = Vector::Random(model.nv);
    const Vector dq = Vector::Random(model.nv), dv = Vector::Random(model.nv);
    const auto at = impact(model, data, frames, q, v);
    const auto tangents = impact_tangents(model, data, frames, q, v, at, Matrix(dq), Matrix(dv));
    const auto along = [&](double h) {
      const auto moved = impact(model, data, frames, q + h * dq, v + h * dv);
      Vector out(moved.v_plus.size() + 3 + moved.take_off.size() + moved.approach.size());
      out << moved.v_plus, moved.impulse, moved.take_off, moved.approach;
      return out;
    };
    Vector analytic(along(0.0).size());
    analytic << tangents.dv_plus, tangents.dimpulse, tangents.dtake_off, tangents.dapproach;
    check_tangent(analytic, central_difference(along));
  });
}

}  // namespace biped_gaits::testing
