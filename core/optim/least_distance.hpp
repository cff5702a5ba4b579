// The dense strictly convex QP of optim/qp.py by least-distance programming, compiled: the twin of
// optim.qp.least_distance_qp, the readable reference that tests/optim/test_least_distance.py holds it equal to.
#pragma once

#include <Eigen/Dense>

namespace biped_gaits::optim {

/// How a least-distance solve ended.
enum class Outcome {
  solved,        ///< the solution is in `LeastDistanceQP::d`, `y`, `z`
  none,          ///< inconsistent rows, a rank-deficient `A` or `Z'BZ` not positive definite (Python: None)
  unconfirmed,   ///< the NNLS stopped at a point that does not solve the least-distance problem: the caller's
                 ///< reference (optim.qp.least_distance_qp) solves it again with a bounded least squares
};

/// min 0.5 d'Bd + g'd  s.t.  A d = b,  G d <= u, B positive definite on the null space of A (Lawson and Hanson,
/// *Solving Least Squares Problems*, ch. 23; the steps of optim.qp.least_distance_qp, one for one).
struct LeastDistanceQP {
  Eigen::VectorXd d;  ///< the step
  Eigen::VectorXd y;  ///< the multipliers of A d = b
  Eigen::VectorXd z;  ///< the multipliers of G d <= u, non-negative

  Outcome solve(const Eigen::MatrixXd &bmat, const Eigen::VectorXd &g, const Eigen::MatrixXd &a,
                const Eigen::VectorXd &b, const Eigen::MatrixXd &gmat, const Eigen::VectorXd &u);
};

}  // namespace biped_gaits::optim
