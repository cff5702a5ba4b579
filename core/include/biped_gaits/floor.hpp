// Pinocchio's floor: the calls that any evaluation of a half step with derivatives makes at each of its samples,
// and nothing else, timed in C++ on the model of the evaluation (benchmarks/evaluation.py prints it beside the
// evaluation; core/tests/floor.cpp is its stand-alone benchmark).
#pragma once

#include <functional>
#include <vector>

#include "biped_gaits/derivatives/passes.hpp"

namespace biped_gaits {

/// Per state (rows of q, v, a: (N, nv) each): rnea, computeRNEADerivatives, computeJointJacobians, the
/// LOCAL_WORLD_ALIGNED Jacobian of each frame of `feet`, computeCentroidalMomentum.
void floor_pass(const Model &model, Data &data, const std::vector<int> &feet, const Matrix &q, const Matrix &v,
                const Matrix &a);

/// Per state, the Pinocchio calls that the core's flat foot makes at a sample with derivatives (`held_motion` and
/// `record_motion`, passes.hpp): the joint Jacobians, the held frame's and each of `points`' Jacobians, the
/// held frame's drift, the kinematics' derivatives and the held frame's acceleration partials, then
/// computeRNEADerivatives. The evaluation's own share of Pinocchio, against which `floor_pass` is the least.
void flat_foot_calls_pass(const Model &model, Data &data, int contact, const std::vector<int> &points, const Matrix &q,
                          const Matrix &v, const Matrix &a);

/// The median CPU time of `pass()` over `repeats` runs after one warm-up run, s.
double median_seconds(const std::function<void()> &pass, int repeats);

/// The median CPU time of `floor_pass` over `repeats` runs after one warm-up run, s.
double floor_seconds(const Model &model, Data &data, const std::vector<int> &feet, const Matrix &q,
                     const Matrix &v, const Matrix &a, int repeats);

}  // namespace biped_gaits
