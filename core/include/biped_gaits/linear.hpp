// Solves of the small dense systems that the reference solves with numpy.linalg.solve: an exactly singular
// system (a zero pivot, LAPACK's info > 0) raises, as numpy's does, and the Python side sees LinAlgError.
#pragma once

#include <stdexcept>

#include <Eigen/LU>

#include "biped_gaits/derivatives/passes.hpp"

namespace biped_gaits {

/// An exactly singular system; the bindings raise numpy.linalg.LinAlgError("Singular matrix").
struct SingularSystem : std::runtime_error {
  SingularSystem() : std::runtime_error("Singular matrix") {}
};

/// Whether an LU factorization has a zero pivot: the system is exactly singular (LAPACK's info > 0).
inline bool singular(const Eigen::PartialPivLU<Matrix> &lu) {
  return (lu.matrixLU().diagonal().array() == 0.0).any();
}

/// matrix^-1 rhs by LU with partial pivoting; throws SingularSystem on a zero pivot.
template <typename Square, typename Rhs>
Matrix solve(const Eigen::MatrixBase<Square> &matrix, const Eigen::MatrixBase<Rhs> &rhs) {
  const Eigen::PartialPivLU<Matrix> lu(matrix);
  if (singular(lu)) throw SingularSystem();
  return lu.solve(rhs);
}

}  // namespace biped_gaits
