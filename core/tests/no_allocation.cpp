// No heap allocation in a sample's kernels once their workspaces are built: the tangent of the inverse dynamics
// (derivatives/dynamics_tangent.hpp) and the fixed-size solve of the torques' and forces' tangents (linear.hpp),
// on every sample of a pass, the three robots, the widest gait's 43 parameters.
#include <doctest/doctest.h>

#include "allocations.hpp"
#include "biped_gaits/derivatives/dynamics_tangent.hpp"
#include "biped_gaits/linear.hpp"
#include "fixture.hpp"

namespace biped_gaits::testing {

TEST_CASE("a sample's dynamics tangent and its solve allocate nothing after the first sample") {
  constexpr Eigen::Index kSamples = 20, kParameters = 43;
  for (const auto &name : kRobots) {
    CAPTURE(name);
    const Robot robot = load(name);
    const Model &model = robot.model;
    Data data(model);
    std::srand(3);
    const Matrix q = 0.3 * Matrix::Random(kSamples, model.nq), v = Matrix::Random(kSamples, model.nv),
                 a = Matrix::Random(kSamples, model.nv);
    const auto records = record_motion(model, data, q, v, a, {}, true, nullptr);
    const Matrix dq = Matrix::Random(kNv, kParameters), dv = Matrix::Random(kNv, kParameters),
                 da = Matrix::Random(kNv, kParameters), bending = Matrix::Random(kNv, kNv);
    Matrix9 columns = Matrix9::Random() + 10.0 * Matrix9::Identity();
    DynamicsTangent dynamics(model.nv, kParameters);
    Tangent9 unknowns(kNv, kParameters);
    solve_into(columns, dynamics(records, 0, bending, dq, dv, da), unknowns);
    const long before = allocations();
    for (Eigen::Index k = 1; k < kSamples; ++k) solve_into(columns, dynamics(records, k, bending, dq, dv, da), unknowns);
    CHECK(allocations() == before);
    CHECK(unknowns.allFinite());
  }
}

TEST_CASE("the allocation count sees an allocation") {
  const long before = allocations();
  const Matrix made = Matrix::Zero(kNv, 43);
  CHECK(allocations() > before);
  CHECK(made.sum() == 0.0);
}

}  // namespace biped_gaits::testing
