// biped_gaits.optim._linalg: the dense kernels of optim's QPs (optim/qp.py, optim/kkt.py), compiled so that
// optim imports no SciPy: Lawson and Hanson's non-negative least squares (nnls.hpp), triangular solves, and the
// whole least-distance QP (least_distance.cpp).
// It links Eigen, boost::python and eigenpy only (no Pinocchio): optim knows nothing of the rest of biped_gaits.
#include <stdexcept>

#include <Eigen/Dense>
#include <boost/python.hpp>
#include <eigenpy/eigenpy.hpp>

#include "least_distance.hpp"
#include "nnls.hpp"

namespace bp = boost::python;
using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;
using Index = Eigen::Index;

namespace {

using biped_gaits::optim::LawsonHanson;

/// argmin ||matrix x - rhs|| subject to x >= 0 (Lawson & Hanson, *Solving Least Squares Problems*, ch. 23,
/// algorithm NNLS). Returns (x, ||matrix x - rhs||); throws std::runtime_error (Python: RuntimeError) after
/// `max_iterations` passes of the inner loop, std::invalid_argument (ValueError) on non-finite input.
bp::tuple nnls(const Matrix &matrix, const Vector &rhs, int max_iterations) {
  if (rhs.size() != matrix.rows()) throw std::invalid_argument("nnls: rhs must have one entry per row of the matrix");
  if (!matrix.allFinite() || !rhs.allFinite()) throw std::invalid_argument("nnls: the arrays must be finite");
  LawsonHanson solver(matrix, rhs);
  solver.solve(max_iterations);
  return bp::make_tuple(solver.x(), (matrix * solver.x() - rhs).norm());
}

/// matrix^-1 rhs (or matrix^-T rhs with `transpose`) for a lower (`lower`) or upper triangular square `matrix`,
/// rhs (k, m).
Matrix solve_triangular(const Matrix &matrix, const Matrix &rhs, bool lower, bool transpose) {
  if (matrix.rows() != matrix.cols() || rhs.rows() != matrix.rows())
    throw std::invalid_argument("solve_triangular: the matrix must be square with one row per row of rhs");
  if (lower != transpose) {
    return transpose ? Matrix(matrix.transpose().triangularView<Eigen::Lower>().solve(rhs))
                     : Matrix(matrix.triangularView<Eigen::Lower>().solve(rhs));
  }
  return transpose ? Matrix(matrix.transpose().triangularView<Eigen::Upper>().solve(rhs))
                   : Matrix(matrix.triangularView<Eigen::Upper>().solve(rhs));
}

/// The least-distance QP (least_distance.hpp): (outcome, d, y, z), outcome 0 solved, 1 none, 2 unconfirmed.
bp::tuple least_distance_qp(const Matrix &bmat, const Vector &g, const Matrix &a, const Vector &b,
                            const Matrix &gmat, const Vector &u) {
  biped_gaits::optim::LeastDistanceQP qp;
  const auto outcome = qp.solve(bmat, g, a, b, gmat, u);
  return bp::make_tuple(static_cast<int>(outcome), qp.d, qp.y, qp.z);
}

}  // namespace

BOOST_PYTHON_MODULE(_linalg) {
  eigenpy::enableEigenPy();
  bp::def("nnls", &nnls, (bp::arg("matrix"), bp::arg("rhs"), bp::arg("max_iterations")),
          "argmin ||matrix x - rhs|| subject to x >= 0 (Lawson and Hanson's NNLS): (x, ||matrix x - rhs||).\n"
          "Raises RuntimeError after max_iterations passes of its inner loop, ValueError on non-finite input.");
  bp::def("solve_triangular", &solve_triangular,
          (bp::arg("matrix"), bp::arg("rhs"), bp::arg("lower"), bp::arg("transpose")),
          "matrix^-1 rhs, or matrix^-T rhs with transpose, for a triangular matrix (k, k) and rhs (k, m).");
  bp::def("least_distance_qp", &least_distance_qp,
          (bp::arg("bmat"), bp::arg("g"), bp::arg("a"), bp::arg("b"), bp::arg("gmat"), bp::arg("u")),
          "min 0.5 d'Bd + g'd s.t. A d = b, G d <= u (optim.qp.least_distance_qp, compiled): (outcome, d, y, z),\n"
          "outcome 0 solved, 1 no solution (inconsistent, or Z'BZ not positive definite), 2 the NNLS solution\n"
          "did not check: solve it again with the reference. Raises ValueError on inconsistent shapes.");
}
