// Central finite differences for the C++ tests: the tangent of a vector function along a direction, and the
// comparison of an analytic tangent with it.
#pragma once

#include <initializer_list>

#include <doctest/doctest.h>

#include "biped_gaits/derivatives/passes.hpp"

namespace biped_gaits::testing {

constexpr double kStep = 1e-6;       ///< the step of the central differences (the inputs are O(1))
constexpr double kTolerance = 1e-6;  ///< largest difference, relative to max(1, the tangent's largest entry)

/// The rows of (N, m) values one after the other: the layout of the tangents' rows (sample-major).
inline Vector flattened(const Matrix &values) {
  Vector out(values.size());
  for (Eigen::Index k = 0; k < values.rows(); ++k) out.segment(k * values.cols(), values.cols()) = values.row(k);
  return out;
}

/// The entries of the parts one after the other, each part a column (a vector, or a tangent along one direction).
inline Vector stacked(std::initializer_list<Eigen::Ref<const Matrix>> parts) {
  Eigen::Index size = 0;
  for (const auto &part : parts) size += part.size();
  Vector out(size);
  Eigen::Index first = 0;
  for (const auto &part : parts) {
    out.segment(first, part.size()) = part.col(0);
    first += part.size();
  }
  return out;
}

/// (f(x + h d) - f(x - h d)) / 2h for f the function of a step along the direction.
template <typename Along>
Vector central_difference(const Along &along) {
  return (along(kStep) - along(-kStep)) / (2.0 * kStep);
}

/// The analytic tangent against the finite difference, to kTolerance of its scale.
inline void check_tangent(const Vector &analytic, const Vector &numeric) {
  REQUIRE(analytic.size() == numeric.size());
  const double scale = std::max(1.0, analytic.cwiseAbs().maxCoeff());
  CHECK((analytic - numeric).cwiseAbs().maxCoeff() <= kTolerance * scale);
}

}  // namespace biped_gaits::testing
