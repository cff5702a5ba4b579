// Lawson and Hanson's non-negative least squares, the solver under optim's least-distance QPs
// (least_distance.cpp) and its least-squares multipliers (optim/kkt.py, through linalg.cpp's binding).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>

namespace biped_gaits::optim {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;
using Index = Eigen::Index;


/// A column joins the passive set only if its part orthogonal to the passive columns, times this factor, still
/// changes the norm of its part in their span: Lawson and Hanson's test of linear independence (FACTOR = 0.01).
constexpr double INDEPENDENCE_FACTOR = 0.01;
constexpr double EPSILON = std::numeric_limits<double>::epsilon();

/// Lawson and Hanson's NNLS on a copy of the matrix and right-hand side, both kept transformed by the orthogonal
/// Q' of the passive columns' QR (Householder reflections as columns enter, Givens rotations as they leave):
/// the passive columns hold R, the dual values and the residual are read from the rows below it.
class LawsonHanson {
 public:
  LawsonHanson(const Matrix &matrix, const Vector &rhs)
      : a_(matrix), b_(rhs), norms_(matrix.colwise().norm()), x_(Vector::Zero(matrix.cols())), order_(static_cast<size_t>(matrix.cols())) {
    for (Index j = 0; j < matrix.cols(); ++j) order_[static_cast<size_t>(j)] = j;
  }

  /// Solves; throws std::runtime_error after `max_iterations` passes of the inner loop.
  void solve(int max_iterations) {
    const Index m = a_.rows(), n = a_.cols();
    std::set<std::vector<Index>> visited;
    int iterations = 0;
    while (passive_ < std::min(m, n) && enter()) {
      Vector z = back_substitution();
      while (true) {  // the inner loop: towards z until a passive coefficient would turn non-positive
        if (++iterations > max_iterations) throw std::runtime_error("nnls: iteration limit reached");
        Index blocking = -1;
        double step = 2.0;
        for (Index k = 0; k < passive_; ++k) {
          if (z[k] > 0.0) continue;
          const double current = x_[column(k)];
          const double ratio = current - z[k] > 0.0 ? current / (current - z[k]) : 0.0;
          if (ratio < step) {
            step = ratio;
            blocking = k;
          }
        }
        if (blocking < 0) break;
        for (Index k = 0; k < passive_; ++k) x_[column(k)] += step * (z[k] - x_[column(k)]);
        x_[column(blocking)] = 0.0;
        for (Index k = passive_ - 1; k >= 0; --k) {  // every passive coefficient now at or below zero leaves
          if (x_[column(k)] <= 0.0) release(k);
        }
        z = back_substitution();
      }
      for (Index k = 0; k < passive_; ++k) x_[column(k)] = z[k];
      // In exact arithmetic each pass lowers the residual, so no passive set comes twice; in floating point,
      // columns whose dual values are roundoff can enter and leave in turn (seen at 106 passive columns of 107
      // rows): a passive set that comes again ends the solve at its least squares.
      std::vector<Index> key(order_.begin(), order_.begin() + passive_);
      std::sort(key.begin(), key.end());
      if (!visited.insert(std::move(key)).second) break;
    }
  }

  const Vector &x() const { return x_; }

 private:
  Index column(Index position) const { return order_[static_cast<size_t>(position)]; }

  /// Moves into the passive set the column of largest positive dual value that is independent of the passive
  /// columns and enters with a positive coefficient (the others are skipped, w_j = 0 in the book); false if none.
  bool enter() {
    const Index m = a_.rows(), n = a_.cols(), below = m - passive_;
    // A dual value within the rounding error of the transformed column and residual (m ε |a_j| |r|, m rows: the
    // orthogonal transformations keep |a_j|) is no evidence of descent and is zeroed. Entering such a column
    // after convergence (gait 4 of table3, a QP of 107 rows and 343 columns, relative dual 1e-16) led to passive
    // sets of condition 1e16 and a residual three times the least.
    Vector dual = Vector::Zero(n);
    const double noise = static_cast<double>(m) * EPSILON * b_.tail(below).norm();
    for (Index k = passive_; k < n; ++k) {
      const Index j = column(k);
      const double value = a_.col(j).tail(below).dot(b_.tail(below));
      if (value > noise * norms_[j]) dual[k] = value;
    }
    Vector essential(below > 1 ? below - 1 : 0), trial_rhs, workspace(1);  // a reflection applied to one column
    double tau = 0.0, beta = 0.0;
    while (true) {
      Index best = -1;
      for (Index k = passive_; k < n; ++k) {
        if (dual[k] > 0.0 && (best < 0 || dual[k] > dual[best])) best = k;
      }
      if (best < 0) return false;
      const Index j = column(best);
      a_.col(j).tail(below).makeHouseholder(essential, tau, beta);
      const double in_span = a_.col(j).head(passive_).norm();
      if ((in_span + INDEPENDENCE_FACTOR * std::abs(beta)) - in_span > 0.0) {
        trial_rhs = b_;
        trial_rhs.tail(below).applyHouseholderOnTheLeft(essential, tau, workspace.data());
        if (trial_rhs[passive_] / beta > 0.0) {
          b_ = std::move(trial_rhs);
          std::swap(order_[static_cast<size_t>(best)], order_[static_cast<size_t>(passive_)]);
          for (Index k = passive_ + 1; k < n; ++k) {
            a_.col(column(k)).tail(below).applyHouseholderOnTheLeft(essential, tau, workspace.data());
          }
          a_(passive_, j) = beta;
          a_.col(j).tail(below - 1).setZero();
          ++passive_;
          return true;
        }
      }
      dual[best] = 0.0;
    }
  }

  /// Moves the passive column at `position` back to the others; Givens rotations restore R's triangle.
  void release(Index position) {
    const Index leaving = column(position);
    x_[leaving] = 0.0;
    for (Index k = position + 1; k < passive_; ++k) {
      const Index j = column(k);
      order_[static_cast<size_t>(k - 1)] = j;
      Eigen::JacobiRotation<double> rotation;
      rotation.makeGivens(a_(k - 1, j), a_(k, j));
      a_.applyOnTheLeft(k - 1, k, rotation.adjoint());
      b_.applyOnTheLeft(k - 1, k, rotation.adjoint());
      a_(k, j) = 0.0;
    }
    --passive_;
    order_[static_cast<size_t>(passive_)] = leaving;
  }

  /// The passive least squares: R z = (Q' rhs) over the passive rows.
  Vector back_substitution() const {
    Vector z = b_.head(passive_);
    for (Index k = passive_ - 1; k >= 0; --k) {
      z[k] /= a_(k, column(k));
      for (Index i = 0; i < k; ++i) z[i] -= a_(i, column(k)) * z[k];
    }
    return z;
  }

  Matrix a_;
  Vector b_;
  Vector norms_;  ///< the columns' norms, which the transformations keep
  Vector x_;
  std::vector<Index> order_;  ///< the passive columns first, in R's order
  Index passive_ = 0;
};

}  // namespace biped_gaits::optim
