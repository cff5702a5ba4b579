// The product of a small fixed-height matrix by a tangent of n columns, (R, K) by (K, n), that every sample's
// tangents are made of: column by column, each column of the result a sum of the left factor's columns, in order
// of k, held in a fixed-size vector. It vectorizes along R, where Eigen's lazyProduct at R = 9 (an odd height: no
// aligned packets down a column) does not, and allocates nothing; core/bench/products.cpp times it against
// lazyProduct and Eigen's blocked GEMM.
#pragma once

#include <Eigen/Core>

namespace biped_gaits {

/// How `multiply` writes its product into `out`.
enum class Into { assign, add };

/// out (R, n) = lhs (R, K) rhs (K, n), or out += it: R fixed at compile time, K and n at run time.
template <typename Lhs, typename Rhs, typename Out>
void multiply(const Eigen::MatrixBase<Lhs> &lhs, const Eigen::MatrixBase<Rhs> &rhs,
              const Eigen::MatrixBase<Out> &out, Into into = Into::assign) {
  constexpr int kRows = Lhs::RowsAtCompileTime;
  static_assert(kRows != Eigen::Dynamic, "multiply: the left factor's height is fixed");
  using Column = Eigen::Matrix<double, kRows, 1>;
  auto &result = const_cast<Eigen::MatrixBase<Out> &>(out);  // Eigen's idiom for writable block arguments
  const Eigen::Index inner = lhs.cols();
  for (Eigen::Index j = 0; j < rhs.cols(); ++j) {
    Column sum = Column::Zero();
    for (Eigen::Index k = 0; k < inner; ++k) sum.noalias() += lhs.col(k) * rhs(k, j);
    if (into == Into::add)
      result.col(j) += sum;
    else
      result.col(j) = sum;
  }
}

}  // namespace biped_gaits
