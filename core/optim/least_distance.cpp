// The least-distance QP (least_distance.hpp): each step is the one of optim.qp.least_distance_qp with that name.
#include "least_distance.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "nnls.hpp"

namespace biped_gaits::optim {

namespace {

// The constants of optim/qp.py and optim/rows.py, which tests/optim/test_least_distance.py holds equal.
constexpr double RANK_TOL = 1e-10;
constexpr double INCONSISTENT_TOL = 1e-10;
constexpr double FEASIBILITY_TOL = 1e-8;
constexpr int NNLS_ITER_FACTOR = 10;

/// Whether some row of G d <= u is violated by more than FEASIBILITY_TOL (1 + |u_i| + |G_i| |d|) (rows.violated).
bool any_violated(const Matrix &gmat, const Vector &u, const Vector &d) {
  const Vector slack = gmat * d - u;
  const Vector size = gmat.cwiseAbs() * d.cwiseAbs();
  for (Index i = 0; i < u.size(); ++i) {
    if (slack[i] > FEASIBILITY_TOL * (1.0 + std::abs(u[i]) + size[i])) return true;
  }
  return false;
}

/// min ||w|| s.t. E w >= f by one NNLS (qp._least_distance): the outcome, and w with the multipliers.
Outcome least_distance(const Matrix &e, Vector f, Vector &w, Vector &multipliers) {
  const Index k = e.cols();
  const double size = std::max(1.0, f.cwiseAbs().maxCoeff());
  f /= size;
  Matrix mat(k + 1, e.rows());
  mat.topRows(k) = e.transpose();
  mat.row(k) = f.transpose();
  Vector rhs = Vector::Zero(k + 1);
  rhs[k] = 1.0;
  LawsonHanson solver(mat, rhs);
  try {
    solver.solve(NNLS_ITER_FACTOR * static_cast<int>(std::max(mat.rows(), mat.cols())));
  } catch (const std::runtime_error &) {
    return Outcome::unconfirmed;
  }
  const Vector &y = solver.x();
  const double denom = 1.0 - f.dot(y);
  if (denom <= INCONSISTENT_TOL) return Outcome::none;
  w = e.transpose() * y / denom;
  if (any_violated(-e, -f, w)) return Outcome::unconfirmed;  // qp._solves_least_distance
  w *= size;
  multipliers = y * (size / denom);
  return Outcome::solved;
}

}  // namespace

Outcome LeastDistanceQP::solve(const Matrix &bmat, const Vector &g, const Matrix &a, const Vector &b,
                               const Matrix &gmat, const Vector &u) {
  const Index n = g.size(), me = a.rows(), m = u.size();
  if (bmat.rows() != n || bmat.cols() != n || a.cols() != n || b.size() != me || gmat.cols() != n ||
      gmat.rows() != m) {
    throw std::invalid_argument("least_distance_qp: inconsistent shapes");
  }
  // The equalities' null space (qp._null_space): d = dp + Z v.
  Vector dp = Vector::Zero(n);
  Matrix zb, q1, r;
  if (me == 0) {
    zb = Matrix::Identity(n, n);
  } else {
    if (me > n) return Outcome::none;
    Eigen::HouseholderQR<Matrix> qr(a.transpose());
    const Matrix q = qr.householderQ();
    r = qr.matrixQR().topRows(me).triangularView<Eigen::Upper>();
    const Vector diag = r.diagonal().cwiseAbs();
    if (diag.minCoeff() <= RANK_TOL * std::max(diag.maxCoeff(), 1.0)) return Outcome::none;
    q1 = q.leftCols(me);
    dp = q1 * r.transpose().triangularView<Eigen::Lower>().solve(b);
    zb = q.rightCols(n - me);
  }
  const Index k = zb.cols();
  const Vector slack = u - gmat * dp;
  z = Vector::Zero(m);
  Vector v(k);
  if (k == 0) {
    for (Index i = 0; i < m; ++i) {
      if (slack[i] < -RANK_TOL * (1.0 + std::abs(u[i]))) return Outcome::none;
    }
  } else {
    const Matrix gz = gmat * zb;
    Eigen::LLT<Matrix> chol(zb.transpose() * bmat * zb);
    if (chol.info() != Eigen::Success) return Outcome::none;
    const auto lower = chol.matrixL();
    const Vector lq = lower.solve(zb.transpose() * (g + bmat * dp));
    const Matrix e = -lower.solve(gz.transpose()).transpose();
    const Vector f = e * lq - slack;
    // Rows constant on the null space are dropped (they must hold at dp), the others equilibrated.
    const double largest = m ? gmat.rowwise().norm().maxCoeff() : 0.0;
    const Vector gz_norms = gz.rowwise().norm();
    std::vector<Index> live;
    for (Index i = 0; i < m; ++i) {
      if (gz_norms[i] > RANK_TOL * std::max(1.0, largest)) {
        live.push_back(i);
      } else if (slack[i] < -RANK_TOL * (1.0 + std::abs(u[i]))) {
        return Outcome::none;
      }
    }
    Vector w = Vector::Zero(k);
    if (!live.empty()) {
      const auto rows = static_cast<Index>(live.size());
      Matrix es(rows, k);
      Vector fs(rows), scale(rows);
      for (Index j = 0; j < rows; ++j) {
        const Index i = live[static_cast<size_t>(j)];
        scale[j] = 1.0 / e.row(i).norm();
        es.row(j) = e.row(i) * scale[j];
        fs[j] = f[i] * scale[j];
      }
      Vector multipliers;
      const Outcome outcome = least_distance(es, fs, w, multipliers);
      if (outcome != Outcome::solved) return outcome;
      for (Index j = 0; j < rows; ++j) z[live[static_cast<size_t>(j)]] = multipliers[j] * scale[j];
    }
    v = lower.transpose().solve(w - lq);
  }
  d = dp + zb * v;
  if (any_violated(gmat, u, d)) return Outcome::none;
  y = Vector::Zero(me);
  if (me) y = -r.triangularView<Eigen::Upper>().solve(q1.transpose() * (bmat * d + g + gmat.transpose() * z));
  if (!d.allFinite() || !z.allFinite() || !y.allFinite()) return Outcome::none;
  return Outcome::solved;
}

}  // namespace biped_gaits::optim
