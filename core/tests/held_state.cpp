// held_state_tangents against finite differences of held_velocity (derivatives/held_state.hpp), on the three
// robots: a flat stance foot with the joints selected, and the back toe and front heel held with five joints.
#include <doctest/doctest.h>

#include "biped_gaits/derivatives/held_state.hpp"
#include "finite_differences.hpp"
#include "fixture.hpp"

namespace biped_gaits::testing {
namespace {

/// The unit rows `rows` of the nv-identity.
Matrix unit_rows(Eigen::Index nv, const std::vector<int> &rows) {
  Matrix out = Matrix::Zero(static_cast<Eigen::Index>(rows.size()), nv);
  for (std::size_t i = 0; i < rows.size(); ++i) out(static_cast<Eigen::Index>(i), rows[i]) = 1.0;
  return out;
}

void check_held_velocity(const Robot &robot, const std::vector<HeldRows> &contacts, const Matrix &selectors) {
  const Model &model = robot.model;
  Data data(model);
  std::srand(7);
  const Vector q = 0.3 * Vector::Random(model.nq), dq = Vector::Random(model.nv);
  const Vector rates = Vector::Random(selectors.rows()), d_rates = Vector::Random(selectors.rows());
  const auto v = held_velocity(model, data, contacts, q, selectors, rates);
  REQUIRE(v.has_value());
  const Matrix dq_matrix = dq, d_rates_matrix = d_rates;
  const auto tangents = held_state_tangents(model, data, contacts, q, *v, selectors, nullptr, &d_rates_matrix,
                                            nullptr, &dq_matrix);
  REQUIRE(tangents.dv.has_value());
  const auto along = [&](double h) {
    return *held_velocity(model, data, contacts, q + h * dq, selectors, rates + h * d_rates);
  };
  check_tangent(tangents.dv->col(0), central_difference(along));
}

}  // namespace

TEST_CASE("held velocity's tangent is its finite difference") {
  for (const auto &name : kRobots) {
    CAPTURE(name);
    const Robot robot = load(name);
    const Eigen::Index nv = robot.model.nv;
    check_held_velocity(robot, {{robot.frame("left_toe"), 3}}, unit_rows(nv, {3, 4, 5, 6, 7, 8}));
    check_held_velocity(robot, {{robot.frame("left_toe"), 2}, {robot.frame("right_heel"), 2}},
                        unit_rows(nv, {4, 5, 6, 7, 8}));
  }
}

}  // namespace biped_gaits::testing
