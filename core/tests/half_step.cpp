// A whole half step in one call (gaits.hpp) on the six gaits of the three robots: its values against the Python
// reference's, written with the fixtures, and its derivatives along a direction of the parameters against central
// finite differences of its own values.
#include <doctest/doctest.h>

#include "biped_gaits/gaits.hpp"
#include "finite_differences.hpp"
#include "fixture.hpp"

namespace biped_gaits::testing {
namespace {

constexpr double kSame = 1e-10;  ///< the core against the reference, relative to max(1, |reference|)

/// The criterion, the duration and the inequalities one after the other.
Vector outputs(const HalfStepValues &values) {
  Vector out(2 + values.inequalities.size());
  out << values.cost, values.duration, values.inequalities;
  return out;
}

/// Each case in turn, with its robot's model and a data.
template <typename Check>
void on_each_half_step(const Check &check) {
  for (const auto &name : kRobots) {
    const Robot robot = load(name);
    for (int gait = 1; gait <= 6; ++gait) {
      CAPTURE(name);
      CAPTURE(gait);
      const HalfStepCase c = load_half_step(name, gait);
      const HalfStepModel model = half_step_model(c.fields);
      HalfStepData data(robot.model);
      check(robot.model, c, model, data);
    }
  }
}

TEST_CASE("a half step in one call has the Python reference's values") {
  on_each_half_step([](const Model &model, const HalfStepCase &c, const HalfStepModel &half_step, HalfStepData &data) {
    REQUIRE(evaluate_half_step(model, half_step, data, c.x, nullptr));
    const HalfStepValues &v = data.values;
    CHECK(std::abs(v.cost - c.cost) <= kSame * std::max(1.0, std::abs(c.cost)));
    CHECK(std::abs(v.duration - c.duration) <= kSame * std::max(1.0, c.duration));
    CHECK(v.regular == c.regular);
    REQUIRE(v.inequalities.size() == c.inequalities.size());
    const Vector scale = c.inequalities.cwiseAbs().cwiseMax(1.0);
    CHECK(((v.inequalities - c.inequalities).cwiseAbs().array() <= kSame * scale.array()).all());
  });
}

TEST_CASE("a half step's derivatives in one call are the central differences of its values") {
  on_each_half_step([](const Model &model, const HalfStepCase &c, const HalfStepModel &half_step, HalfStepData &data) {
    std::srand(3);
    // A direction of every parameter on its own scale: a tenth of its size, or of 0.1 near zero.
    const Matrix direction = Vector::Random(c.x.size()).cwiseProduct(0.1 * (c.x.cwiseAbs().array() + 0.1).matrix());
    REQUIRE(evaluate_half_step(model, half_step, data, c.x, &direction));
    const HalfStepValues &v = data.values;
    Vector analytic(2 + v.inequalities.size());
    analytic << v.cost_gradient[0], v.duration_gradient[0], v.inequality_jacobian.col(0);
    CHECK(std::abs(v.step_tangent[0] - direction(half_step.blocks.step.start, 0)) == 0.0);
    const Vector numeric = central_difference([&](double h) {
      HalfStepData moved(model);
      REQUIRE(evaluate_half_step(model, half_step, moved, c.x + h * direction.col(0), nullptr));
      return outputs(moved.values);
    });
    // Row by row, relative to each row's size: far from feasible (a ZMP many sole lengths out) a row's derivative
    // reaches 1e4, and central differences are good to ~1e-7 of that only.
    const Vector scale = numeric.cwiseAbs().cwiseMax(1.0);
    const Vector error = (analytic - numeric).cwiseAbs().cwiseQuotient(scale);
    Eigen::Index worst = 0;
    CAPTURE(error.maxCoeff(&worst));
    CAPTURE(worst);
    CHECK(error.maxCoeff() <= kTolerance);
  });
}

}  // namespace
}  // namespace biped_gaits::testing
