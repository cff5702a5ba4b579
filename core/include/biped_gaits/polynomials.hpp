// Polynomial motions through boundary conditions on a phase's grid (paper eqs. (19), (20), (29);
// `biped_gaits.motion.polynomials`): the values, rates and accelerations in time t = tau T, and their tangents.
#pragma once

#include <vector>

#include "biped_gaits/derivatives/passes.hpp"

namespace biped_gaits {

/// A basis on the grid (`polynomials.Basis`): (N, conditions) each; its derivatives are in tau.
struct Basis {
  Matrix values, first, second;
};

/// The motion (N, m) of `conditions` (r, m; velocities already times T) over a phase of duration T.
struct TimedMotion {
  Matrix values, rates, accelerations;
};
TimedMotion timed_motion(const Basis &basis, const Matrix &conditions, double duration);

/// Tangents (3 N m, n: values, rates, accelerations, sample-major) of `timed_motion` from those of the
/// conditions (r of (m, n)) and of T (n): `polynomials.timed_tangents`.
Matrix timed_tangents(const Basis &basis, const TimedMotion &motion, const std::vector<Matrix> &d_conditions,
                      double duration, const Vector &d_duration);

/// Tangent (m, n) of a condition `rate T` (a velocity in units of the normalized time):
/// `polynomials.times_duration_tangent`.
Matrix times_duration_tangent(const Vector &rate, const Matrix &d_rate, double duration, const Vector &d_duration);

}  // namespace biped_gaits
