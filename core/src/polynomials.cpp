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
  const Eigen::RowVectorXd ratio = d_duration.transpose() / duration;
  Matrix out = Matrix::Zero(3 * count * m, n);
  for (Eigen::Index k = 0; k < count; ++k) {
    auto value = out.middleRows(k * m, m);
    auto rate = out.middleRows((count + k) * m, m);
    auto acceleration = out.middleRows((2 * count + k) * m, m);
    for (std::size_t r = 0; r < d_conditions.size(); ++r) {
      const auto column = static_cast<Eigen::Index>(r);
      value += basis.values(k, column) * d_conditions[r];
      rate += basis.first(k, column) * d_conditions[r];
      acceleration += basis.second(k, column) * d_conditions[r];
    }
    rate = rate / duration - motion.rates.row(k).transpose() * ratio;
    acceleration = acceleration / (duration * duration) - 2.0 * motion.accelerations.row(k).transpose() * ratio;
  }
  return out;
}

Matrix times_duration_tangent(const Vector &rate, const Matrix &d_rate, double duration, const Vector &d_duration) {
  return d_rate * duration + rate * d_duration.transpose();
}

}  // namespace biped_gaits
