// The parameters a phase depends on (columns.hpp).
#include "biped_gaits/derivatives/columns.hpp"

namespace biped_gaits {

TangentColumns::TangentColumns(std::initializer_list<const Matrix *> seeds,
                               std::initializer_list<const Vector *> vectors) {
  for (const Matrix *seed : seeds) width_ = std::max(width_, seed->cols());
  for (const Vector *seed : vectors) width_ = std::max(width_, seed->size());
  for (Eigen::Index j = 0; j < width_; ++j) {
    bool used = false;
    for (const Matrix *seed : seeds) used = used || (seed->cols() > j && (seed->col(j).array() != 0.0).any());
    for (const Vector *seed : vectors) used = used || (seed->size() > j && (*seed)[j] != 0.0);
    if (used) used_.push_back(j);
  }
  if (used_.empty() && width_ > 0) used_.push_back(0);  // keep the phases' arrays non-empty
}

Matrix TangentColumns::compress(const Matrix &full) const { return full(Eigen::all, used_); }

Vector TangentColumns::compress(const Vector &full) const { return full(used_); }

Matrix TangentColumns::expand(const Matrix &used) const {
  Matrix out(used.rows(), width_);
  expand_into(used, out);
  return out;
}

void TangentColumns::expand_into(const Matrix &used, Eigen::Ref<Matrix> out) const {
  std::size_t next = 0;  // each column written once: copied where used, zeroed elsewhere
  for (Eigen::Index j = 0; j < width_; ++j) {
    if (next < used_.size() && used_[next] == j)
      out.col(j) = used.col(static_cast<Eigen::Index>(next++));
    else
      out.col(j).setZero();
  }
}

Vector TangentColumns::expand(const Vector &used) const {
  Vector out = Vector::Zero(width_);
  out(used_) = used;
  return out;
}

}  // namespace biped_gaits
