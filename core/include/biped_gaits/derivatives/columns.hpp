// The parameters a phase depends on: the columns of its seeds' tangents that are not all zero. A phase carries only
// those through its samples, and its tangents are expanded to all n columns after. Forward mode is linear in the
// seed, each column on its own, so a column of zero seeds is a zero column of every tangent: the result is the same
// (in gait 6 the flat foot depends on 28 of the 43 parameters, the toe rotation on 24, the double support on 36).
#pragma once

#include <initializer_list>
#include <vector>

#include "biped_gaits/derivatives/passes.hpp"

namespace biped_gaits {

class TangentColumns {
 public:
  /// The columns (of n) where any of the seeds (rows, n) or (n) is nonzero; at least one.
  TangentColumns(std::initializer_list<const Matrix *> seeds, std::initializer_list<const Vector *> vectors);

  /// The used columns of a seed (rows, n) or (n).
  Matrix compress(const Matrix &full) const;
  Vector compress(const Vector &full) const;
  /// Each of the seeds (Matrix or Vector) replaced by its used columns.
  template <typename... Seeds>
  void compress_in_place(Seeds &...seeds) const {
    ((seeds = compress(seeds)), ...);
  }
  /// A tangent (rows, used) or (used) on all n columns, zero where unused.
  Matrix expand(const Matrix &used) const;
  Vector expand(const Vector &used) const;
  /// `expand` into `out` (rows, n), each entry written once.
  void expand_into(const Matrix &used, Eigen::Ref<Matrix> out) const;
  /// The used columns, in order.
  const std::vector<Eigen::Index> &used() const { return used_; }

 private:
  std::vector<Eigen::Index> used_;
  Eigen::Index width_ = 0;
};

}  // namespace biped_gaits
