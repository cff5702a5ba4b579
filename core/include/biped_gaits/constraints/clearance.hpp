// The swing foot's clearance (paper section 3.4.1, `biped_gaits.motion.constraints.clearance`): each swing point
// (toe, heel) above height sin(pi p), p its progress through the single support's window (in time or in its own
// x), feasible where <= 0 in units of the height; and the tangents.
#pragma once

#include "biped_gaits/derivatives/passes.hpp"

namespace biped_gaits {

/// Where the sinusoid starts and ends per swing point (`constraints.SwingWindow`): times (s) or x (m), with
/// their tangents (2, n) when differentiating.
struct SwingWindow {
  bool in_time;
  Eigen::Vector2d start, end;
  const Matrix *start_tangent = nullptr, *end_tangent = nullptr;
};

/// The rows (N', 2) of the samples from `first` to N - `last` (the samples on the window's ends left out), and
/// with `points_tangent` (N 2 2, n: sample, point, x/z) and `times` (N, n) their tangents (N' 2, n).
struct ClearanceRows {
  Matrix values, tangents;
};
ClearanceRows clearance(const SwingWindow &window, double height, int first, int last, const Vector &t,
                        const Matrix &points, const Matrix *points_tangent, const Matrix *times);

}  // namespace biped_gaits
