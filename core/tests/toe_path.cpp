// The toe rotation's path pass against finite differences (phases/toe_rotation.hpp, eq. (21)): the motion per
// unit s-rate and the momenta about the toe, I, I' and G = m g (x_G - x_toe), along a direction of the path
// (foot pitch and joints), its slopes and curvatures, at five samples on the left toe, on the three robots.
#include <doctest/doctest.h>

#include <pinocchio/algorithm/center-of-mass.hpp>

#include "allocations.hpp"
#include "biped_gaits/phases/toe_rotation.hpp"
#include "finite_differences.hpp"
#include "each_robot.hpp"

namespace biped_gaits::testing {
namespace {

/// The y moments (N) of momenta (N, 6) about the toe, with the centre of mass's lever (N, 2): `dynamics.moment_about`.
Vector about_toe(const Matrix &momentum, const Matrix &lever) {
  return momentum.col(4).array() + lever.col(1).array() * momentum.col(0).array() -
         lever.col(0).array() * momentum.col(2).array();
}

constexpr Eigen::Index kPath = 7;  ///< the path's coordinates: the foot's pitch and the six joints

/// A toe rotation's path pass at `samples` random states on the left toe, and a direction of its inputs (the
/// path's foot pitch and joints, its slopes and curvatures).
struct Case {
  const Robot &robot;
  LegGeometry leg;
  ToeFrames frames;
  Matrix selectors, path, slope, curvature, d_path, d_slope, d_curvature, path_tangents;

  Case(const Robot &robot, Eigen::Index samples)
      : robot(robot), leg(robot.leg("left")),
        frames{robot.frame("left_toe"), robot.indices("left_toe_chain"), Eigen::Vector2d(robot.toe_length("left"), 0.0),
               {robot.frame("right_toe"), robot.frame("right_heel")},
               -robot.model.gravity.linear()[2] * pinocchio::computeTotalMass(robot.model)},  // m g, N
        selectors(Matrix::Zero(kPath, kNv)) {
    // `charts.joint_selectors`: the foot's pitch, the joints
    selectors(0, 2) = selectors(0, leg.hip) = selectors(0, leg.knee) = selectors(0, leg.ankle) = 1.0;
    selectors.bottomRows(6).rightCols(6).setIdentity();
    std::srand(13);
    path = 0.3 * Matrix::Random(samples, kPath);
    path.col(0) = 0.2 + 0.1 * path.col(0).array();  // the heel up
    slope = Matrix::Random(samples, kPath);
    curvature = Matrix::Random(samples, kPath);
    d_path = Matrix::Random(samples, kPath);
    d_slope = Matrix::Random(samples, kPath);
    d_curvature = Matrix::Random(samples, kPath);
    path_tangents.resize(3 * samples * kPath, 1);
    path_tangents << flattened(d_path), flattened(d_slope), flattened(d_curvature);
  }

  /// The configurations (samples, nq) a step h along the direction.
  Matrix configurations(double h) const {
    const Matrix moved = path + h * d_path;
    return stance_configuration(leg, robot.model.nq, moved.col(0), moved.rightCols(6), frames.toe_point[0]);
  }

  /// The path pass at the configurations q a step h along the direction, with its tangents at h = 0.
  std::optional<ToePathArrays> pass(Data &data, const Matrix &q, const Matrix &moved_slope,
                                    const Matrix &moved_curvature, double h) const {
    return toe_path(robot.model, data, frames, selectors, q, moved_slope, moved_curvature,
                    h == 0.0 ? &path_tangents : nullptr);
  }

  /// The path pass a step h along the direction, with its tangents at h = 0.
  std::optional<ToePathArrays> at(Data &data, double h) const {
    return pass(data, configurations(h), slope + h * d_slope, curvature + h * d_curvature, h);
  }
};

}  // namespace

TEST_CASE("the toe rotation's path pass has its finite differences as tangents") {
  check_along_direction<Case>(
      5,
      [](const Case &state, const ToePathArrays &moved) {
        return stacked({flattened(moved.v1), flattened(moved.a1), about_toe(moved.momentum, moved.lever),
                        about_toe(moved.momentum_rate, moved.lever), state.frames.weight * moved.lever.col(0)});
      },
      [](const Case &, const ToePathArrays &analytic) {
        return stacked({analytic.dv1, analytic.da1, analytic.dinertia, analytic.dinertia_rate, analytic.dgravity});
      });
}

TEST_CASE("the toe rotation's two passes with tangents allocate as much at 20 samples as at 5: none a sample") {
  on_each_robot([&](const Robot &robot, Data &data) {
    const auto allocations_at = [&](Eigen::Index samples) {
      const Case state(robot, samples);
      const Matrix q = state.configurations(0.0);
      std::optional<ToePathArrays> along;
      long made = allocations_of([&] { along = state.pass(data, q, state.slope, state.curvature, 0.0); });
      REQUIRE(along.has_value());
      // The dynamics pass at the path's motion per unit s-rate, with its tangents as the state's.
      Matrix state_tangents(3 * samples * kNv, along->dq.cols());
      state_tangents << along->dq, along->dv1, along->da1;
      ToeDynamicsArrays dynamics;
      made += allocations_of([&] {
        dynamics = toe_dynamics(robot.model, data, state.frames, q, along->v1, along->a1, along->held_jacobian,
                                &state_tangents, &along->toe_jacobian, &along->toe_chains);
      });
      CHECK(dynamics.dtau.allFinite());
      return made;
    };
    CHECK(allocations_at(20) == allocations_at(5));
  });
}

}  // namespace biped_gaits::testing
