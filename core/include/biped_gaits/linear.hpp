// Solves of the small dense systems that the reference solves with numpy.linalg.solve: an exactly singular
// system (a zero pivot, LAPACK's info > 0) raises, as numpy's does, and the Python side sees LinAlgError.
#pragma once

#include <stdexcept>

#include <Eigen/LU>

#include "biped_gaits/derivatives/passes.hpp"
#include "biped_gaits/products.hpp"

namespace biped_gaits {

/// An exactly singular system; the bindings raise numpy.linalg.LinAlgError("Singular matrix").
struct SingularSystem : std::runtime_error {
  SingularSystem() : std::runtime_error("Singular matrix") {}
};

/// Whether an LU factorization has a zero pivot: the system is exactly singular (LAPACK's info > 0).
template <typename Factored>
bool singular(const Eigen::PartialPivLU<Factored> &lu) {
  return (lu.matrixLU().diagonal().array() == 0.0).any();
}

/// matrix^-1 rhs by LU with partial pivoting; throws SingularSystem on a zero pivot.
template <typename Square, typename Rhs>
Matrix solve(const Eigen::MatrixBase<Square> &matrix, const Eigen::MatrixBase<Rhs> &rhs) {
  const Eigen::PartialPivLU<Matrix> lu(matrix);
  if (singular(lu)) throw SingularSystem();
  return lu.solve(rhs);
}

/// out = matrix^-1 rhs for a fixed-size N x N system and n columns (N, n): the inverse by LU with partial
/// pivoting, then a column product (products.hpp; cheaper than n solves for n > N): no heap allocation. Throws
/// SingularSystem on a zero pivot.
template <int N, typename Rhs, typename Out>
void solve_into(const Eigen::Matrix<double, N, N> &matrix, const Eigen::MatrixBase<Rhs> &rhs,
                const Eigen::MatrixBase<Out> &out) {
  const Eigen::PartialPivLU<Eigen::Matrix<double, N, N>> lu(matrix);
  if (singular(lu)) throw SingularSystem();
  const Eigen::Matrix<double, N, N> inverse = lu.inverse();
  multiply(inverse, rhs, out);
}

}  // namespace biped_gaits
