// No heap allocation in a sample's kernels once their workspaces are built: the tangents of a constrained state
// (derivatives/point_motion.hpp), the tangent of the inverse dynamics (derivatives/dynamics_tangent.hpp) and the
// fixed-size solve of the torques' and forces' tangents (linear.hpp), on every sample of a pass, the three robots,
// the widest gait's 43 parameters.
#include <doctest/doctest.h>

#include "allocations.hpp"
#include "biped_gaits/derivatives/dynamics_tangent.hpp"
#include "biped_gaits/derivatives/point_motion.hpp"
#include "biped_gaits/linear.hpp"
#include "biped_gaits/phases/flat_foot.hpp"
#include "each_robot.hpp"

namespace biped_gaits::testing {

namespace {

constexpr Eigen::Index kSamples = 20, kParameters = 43, kJoints = 6;

/// The records of a pass over kSamples random states (rows of q, v, a) of `model`, along `frames`.
struct RandomPass {
  Matrix q, v, a;
  MotionRecordArrays records;
};

RandomPass random_pass(const Model &model, Data &data, unsigned seed, const std::vector<int> &frames,
                       bool dynamics) {
  std::srand(seed);
  RandomPass out{0.3 * Matrix::Random(kSamples, model.nq), Matrix::Random(kSamples, model.nv),
                 Matrix::Random(kSamples, model.nv), {}};
  out.records = record_motion(model, data, out.q, out.v, out.a, frames, dynamics, nullptr);
  return out;
}

/// Whether sample(k) for k = 1 .. kSamples - 1 makes no heap allocation once sample(0) has run.
template <typename Sample>
bool allocates_nothing_after_the_first(const Sample &sample) {
  sample(0);
  return allocations_of([&] {
           for (Eigen::Index k = 1; k < kSamples; ++k) sample(k);
         }) == 0;
}

}  // namespace

TEST_CASE("a sample's dynamics tangent and its solve allocate nothing after the first sample") {
  on_each_robot([&](const Robot &robot, Data &data) {
    const auto pass = random_pass(robot.model, data, 3, {}, true);
    const Matrix dq = Matrix::Random(kNv, kParameters), dv = Matrix::Random(kNv, kParameters),
                 da = Matrix::Random(kNv, kParameters);
    const Matrix9 bending = Matrix9::Random(), columns = Matrix9::Random() + 10.0 * Matrix9::Identity();
    DynamicsTangent dynamics(robot.model.nv, kParameters);
    Tangent9 unknowns(kNv, kParameters);
    CHECK(allocates_nothing_after_the_first(
        [&](Eigen::Index k) { solve_into(columns, dynamics(pass.records, k, bending, dq, dv, da), unknowns); }));
    CHECK(unknowns.allFinite());
  });
}

TEST_CASE("a constrained state's tangents allocate nothing after the first sample") {
  on_each_robot([&](const Robot &robot, Data &data) {
    const auto pass = random_pass(robot.model, data, 4, {robot.frame("left_toe")}, false);
    const Matrix selectors = Matrix::Identity(kNv, kNv).bottomRows(kJoints);
    const Matrix coordinates = Matrix::Random(kJoints, kParameters), rates = Matrix::Random(kJoints, kParameters),
                 accelerations = Matrix::Random(kJoints, kParameters);
    HeldSystem system(kParameters);
    StateTangents state(kParameters);
    CHECK(allocates_nothing_after_the_first([&](Eigen::Index k) {
      const Vector9 vk = pass.v.row(k).transpose(), ak = pass.a.row(k).transpose();
      HeldRowsMotion held;  // a flat foot: the toe frame's x, z and pitch held
      held.add(PointMotion(FrameRecord::of(pass.records, 0, k, kSamples, vk, ak)), 3);
      constrained_tangents(system, held.jacobian, held.velocity_q, held.acceleration_q, held.acceleration_v,
                           selectors, coordinates, rates, accelerations, state);
    }));
    CHECK(state.da.allFinite());
  });
}

TEST_CASE("a flat foot's dynamics with tangents allocate as much at 20 samples as at 5: none a sample") {
  on_each_robot([&](const Robot &robot, Data &data) {
    const Model &model = robot.model;
    const FlatFootFrames frames{robot.frame("left_toe"), robot.indices("left_toe_chain"), robot.toe_length("left"),
                                {robot.frame("right_toe"), robot.frame("right_heel")}};
    const auto allocations_at = [&](Eigen::Index samples) {
      std::srand(5);
      const Matrix joints = 0.3 * Matrix::Random(samples, kJoints), rates = Matrix::Random(samples, kJoints),
                   accelerations = Matrix::Random(samples, kJoints),
                   tangents = Matrix::Random(3 * samples * kJoints, kParameters);
      const Matrix q = stance_configuration(robot.leg("left"), model.nq, Vector::Zero(samples), joints,
                                            frames.toe_x);
      std::optional<FlatFootArrays> out;
      const long made = allocations_of([&] { out = flat_foot(model, data, frames, q, rates, accelerations, &tangents); });
      REQUIRE(out.has_value());
      return made;
    };
    CHECK(allocations_at(20) == allocations_at(5));
  });
}

TEST_CASE("the allocation count sees an allocation") {
  const long before = allocations();
  const Matrix made = Matrix::Zero(kNv, 43);
  CHECK(allocations() > before);
  CHECK(made.sum() == 0.0);
}

}  // namespace biped_gaits::testing
