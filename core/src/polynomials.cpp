// Polynomial motions in time and their tangents (polynomials.hpp).
#include "biped_gaits/polynomials.hpp"

namespace biped_gaits {

TimedMotion timed_motion(const Basis &basis, const Matrix &conditions, double duration) {
  return {basis.values * conditions, basis.first * conditions / duration,
          basis.second * conditions / (duration * duration)};
}

Matrix timed_tangents(const Basis &basis, const TimedMotion &motion, const std::vector<Matrix> &d_conditions,
                      double duration, const Vector &d_duration) {
  const Eigen::Index count = basis.values.rows(), m = d_conditions.front().rows(), n = d_duration.size();
  const auto conditions = static_cast<Eigen::Index>(d_conditions.size());
  Matrix out(3 * count * m, n);
  // Column by column, each entry summed once over the conditions in their order: no temporaries.
  for (Eigen::Index j = 0; j < n; ++j) {
    const double ratio = d_duration[j] / duration;
    for (Eigen::Index k = 0; k < count; ++k)
      for (Eigen::Index i = 0; i < m; ++i) {
        double value = 0.0, rate = 0.0, acceleration = 0.0;
        for (Eigen::Index r = 0; r < conditions; ++r) {
          const double seed = d_conditions[static_cast<std::size_t>(r)](i, j);
          value += basis.values(k, r) * seed;
          rate += basis.first(k, r) * seed;
          acceleration += basis.second(k, r) * seed;
        }
        out(k * m + i, j) = value;
        out((count + k) * m + i, j) = rate / duration - motion.rates(k, i) * ratio;
        out((2 * count + k) * m + i, j) =
            acceleration / (duration * duration) - 2.0 * motion.accelerations(k, i) * ratio;
      }
  }
  return out;
}

Matrix times_duration_tangent(const Vector &rate, const Matrix &d_rate, double duration, const Vector &d_duration) {
  return d_rate * duration + rate * d_duration.transpose();
}

}  // namespace biped_gaits
