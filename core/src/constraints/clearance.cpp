// The swing foot's clearance and its tangents (clearance.hpp), as `biped_gaits.motion.constraints` has them.
#include "biped_gaits/constraints/clearance.hpp"

#include <algorithm>
#include <cmath>

namespace biped_gaits {

ClearanceRows clearance(const SwingWindow &window, double height, int first, int last, const Vector &t,
                        const Matrix &points, const Matrix *points_tangent, const Matrix *times) {
  const Eigen::Index count = t.size(), rows = count - first - last;
  const bool differentiate = points_tangent != nullptr;
  const Eigen::Index n = differentiate ? points_tangent->cols() : 0;
  ClearanceRows out{Matrix(rows, 2), Matrix(differentiate ? rows * 2 : 0, n)};
  for (Eigen::Index k = first; k < count - last; ++k)
    for (int i = 0; i < 2; ++i) {
      const double span = window.end[i] - window.start[i];
      const double coordinate = window.in_time ? t[k] : points(k * 2 + i, 0);
      // a point whose window is empty or backward has progress 0: only z >= 0 binds it
      const double progress = span > 0.0 ? (coordinate - window.start[i]) / span : 0.0;
      const double clipped = std::clamp(progress, 0.0, 1.0);
      const Eigen::Index row = k - first;
      out.values(row, i) = (height * std::sin(M_PI * clipped) - points(k * 2 + i, 1)) / height;
      if (!differentiate) continue;
      Eigen::RowVectorXd d_floor = Eigen::RowVectorXd::Zero(n);
      if (span > 0.0 && progress > 0.0 && progress < 1.0) {
        const Eigen::RowVectorXd d_coordinate =
            window.in_time ? Eigen::RowVectorXd(times->row(k)) : Eigen::RowVectorXd(points_tangent->row((k * 2 + i) * 2));
        const Eigen::RowVectorXd d_span = window.end_tangent->row(i) - window.start_tangent->row(i);
        const Eigen::RowVectorXd moved = d_coordinate - window.start_tangent->row(i) - progress * d_span;
        d_floor = height * M_PI * std::cos(M_PI * clipped) * (moved / span);
      }
      out.tangents.row(row * 2 + i) = (d_floor - points_tangent->row((k * 2 + i) * 2 + 1)) / height;
    }
  return out;
}

}  // namespace biped_gaits
