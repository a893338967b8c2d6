#include "solver/inequality_least_squares.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "solver/sparse_cholesky.h"

namespace ff {

void InequalityLeastSquaresOptions::validate() const {
  if (!(tolerance > 0) || !std::isfinite(tolerance)) throw std::invalid_argument("tolerance must be positive");
  if (!(primal_tolerance > 0) || !std::isfinite(primal_tolerance))
    throw std::invalid_argument("primal_tolerance must be positive");
  if (max_iterations < 0) throw std::invalid_argument("max_iterations must be >= 0");
  if (!(max_seconds > 0)) throw std::invalid_argument("max_seconds must be positive");
  if (!(regularization > 0) || !(regularization < 1e-2))
    throw std::invalid_argument("regularization must be in (0, 1e-2)");
}

const char* toString(InequalityLeastSquaresStatus s) {
  switch (s) {
    case InequalityLeastSquaresStatus::Converged: return "converged";
    case InequalityLeastSquaresStatus::MaximumIterations: return "maximum iterations";
    case InequalityLeastSquaresStatus::MaximumSeconds: return "maximum seconds";
    case InequalityLeastSquaresStatus::Cancelled: return "cancelled";
    case InequalityLeastSquaresStatus::FactorizationFailed: return "factorization failed";
    case InequalityLeastSquaresStatus::Stalled: return "stalled";
  }
  return "unknown";
}

namespace {

using SpMat = Eigen::SparseMatrix<double>;
using RowMat = Eigen::SparseMatrix<double, Eigen::RowMajor>;

// The lower triangle of M^T M + K^T diag(d) K + delta I on a fixed pattern: the constant part's
// values and, per row k of K, the positions and products K_ka K_kb of its pairs (a >= b).
class NewtonMatrix {
 public:
  NewtonMatrix(const SpMat& M, const RowMat& K) {
    const Eigen::Index n = M.cols();
    SpMat I(n, n);
    I.setIdentity();
    const SpMat Q = SpMat(M.transpose() * M);
    const SpMat KtK = SpMat(K.transpose() * K);
    H_ = SpMat(Q + KtK + I).triangularView<Eigen::Lower>();
    H_.makeCompressed();
    constant_.assign(static_cast<size_t>(H_.nonZeros()), 0.0);
    for (Eigen::Index j = 0; j < Q.outerSize(); ++j)
      for (SpMat::InnerIterator it(Q, j); it; ++it)
        if (it.row() >= j) constant_[static_cast<size_t>(position(it.row(), j))] += it.value();
    diagonal_.resize(static_cast<size_t>(n));
    for (Eigen::Index j = 0; j < n; ++j) diagonal_[static_cast<size_t>(j)] = position(j, j);
    row_start_.assign(1, 0);
    for (Eigen::Index k = 0; k < K.outerSize(); ++k) {
      for (RowMat::InnerIterator a(K, k); a; ++a)
        for (RowMat::InnerIterator b(K, k); b && b.col() <= a.col(); ++b) {
          position_.push_back(position(a.col(), b.col()));
          product_.push_back(a.value() * b.value());
        }
      row_start_.push_back(static_cast<int>(position_.size()));
    }
    scale_ = 0;
    for (Eigen::Index j = 0; j < n; ++j) scale_ = std::max(scale_, KtK.coeff(j, j) + Q.coeff(j, j));
    if (!(scale_ > 0)) scale_ = 1;
  }
  double scale() const { return scale_; }  // the largest diagonal of M^T M + K^T K
  const SpMat& assemble(const Eigen::VectorXd& d, double delta) {
    double* v = H_.valuePtr();
    std::copy(constant_.begin(), constant_.end(), v);
    for (Eigen::Index k = 0; k < d.size(); ++k)
      for (int p = row_start_[static_cast<size_t>(k)]; p < row_start_[static_cast<size_t>(k) + 1]; ++p)
        v[position_[static_cast<size_t>(p)]] += d[k] * product_[static_cast<size_t>(p)];
    for (int p : diagonal_) v[p] += delta;
    return H_;
  }

 private:
  int position(Eigen::Index row, Eigen::Index col) const {
    const int* begin = H_.innerIndexPtr() + H_.outerIndexPtr()[col];
    const int* end = H_.innerIndexPtr() + H_.outerIndexPtr()[col + 1];
    const int* at = std::lower_bound(begin, end, static_cast<int>(row));
    if (at == end || *at != row) throw std::logic_error("NewtonMatrix: entry outside the pattern");
    return static_cast<int>(at - H_.innerIndexPtr());
  }
  SpMat H_;
  std::vector<double> constant_, product_;
  std::vector<int> diagonal_, position_, row_start_;
  double scale_ = 1;
};

struct Iterate {
  Eigen::VectorXd x, r, y;
};

struct Residuals {
  Eigen::VectorXd rd, rp;  // dual (n), primal (m)
  double value = 0, mu = 0, gradient = 0;  // gradient: |M^T (M x - c)|_inf
};

Residuals residualsAt(const SpMat& M, const Eigen::VectorXd& c, const RowMat& K, const Eigen::VectorXd& b,
                      const Iterate& it) {
  Residuals R;
  const Eigen::VectorXd e = M * it.x - c;
  R.value = 0.5 * e.squaredNorm();
  const Eigen::VectorXd g = M.transpose() * e;
  R.gradient = g.size() ? g.cwiseAbs().maxCoeff() : 0.0;
  R.rd = g - K.transpose() * it.y;
  R.rp = K * it.x - b - it.r;
  R.mu = it.r.size() ? it.r.dot(it.y) / static_cast<double>(it.r.size()) : 0.0;
  return R;
}

struct Direction {
  Eigen::VectorXd dx, dr, dy;
};

// x with H x = rhs: the factor's solve and up to `steps` steps of iterative refinement against H
// itself (lower triangle stored), which the factor of H + delta I and its round-off leave inexact
// when y / r spans many decades near the end.
Eigen::VectorXd refinedSolve(const SparseCholesky& chol, const SpMat& H, const Eigen::VectorXd& rhs, int steps) {
  Eigen::VectorXd x = chol.solve(rhs);
  const double target = 1e-14 * (1 + rhs.cwiseAbs().maxCoeff());
  double last = INFINITY;
  for (int k = 0; k < steps; ++k) {
    const Eigen::VectorXd res = rhs - H.selfadjointView<Eigen::Lower>() * x;
    const double size = res.cwiseAbs().maxCoeff();
    if (!(size > target) || !(size < 0.5 * last)) break;
    last = size;
    x += chol.solve(res);
  }
  return x;
}

// The Newton direction for the complementarity target r_i y_i + dr_i y_i + r_i dy_i = r_i y_i - rc_i
// (refinement: at most that many steps of iterative refinement).
Direction direction(const SparseCholesky& chol, const SpMat& H, const RowMat& K, const Iterate& it,
                    const Residuals& R, const Eigen::VectorXd& rc, int refinement) {
  Direction d;
  const Eigen::VectorXd w = (rc + it.y.cwiseProduct(R.rp)).cwiseQuotient(it.r);
  d.dx = refinedSolve(chol, H, Eigen::VectorXd(-R.rd - K.transpose() * w), refinement);
  d.dr = K * d.dx + R.rp;
  d.dy = -(rc + it.y.cwiseProduct(d.dr)).cwiseQuotient(it.r);
  return d;
}

// The largest step in [0, 1] keeping r + a dr >= 0 and y + a dy >= 0.
double stepToBoundary(const Iterate& it, const Direction& d) {
  double a = 1;
  for (Eigen::Index i = 0; i < it.r.size(); ++i) {
    if (d.dr[i] < 0) a = std::min(a, -it.r[i] / d.dr[i]);
    if (d.dy[i] < 0) a = std::min(a, -it.y[i] / d.dy[i]);
  }
  return a;
}

// An interior start from x0: slacks floored away from 0, duals at one common complementarity.
Iterate startAt(const RowMat& K, const Eigen::VectorXd& b, const Eigen::VectorXd& x0) {
  Iterate it;
  it.x = x0;
  it.r = K * x0 - b;
  const double floor = 1e-2 * (1 + (it.r.size() ? it.r.cwiseAbs().maxCoeff() : 0.0));
  it.r = it.r.cwiseMax(floor);
  it.y = Eigen::VectorXd::Ones(it.r.size());
  return it;
}

// Gondzio's centrality correctors on the combined direction d (complementarity target rc) with step
// a < 0.9: the target moved towards the box [0.1, 10] sigma mu of the products r_i y_i at a longer
// trial step, kept while that lengthens the step by at least a tenth of the extra (each costs one
// refined solve, no factorisation).
double centralityCorrectors(const SparseCholesky& chol, const SpMat& H, const RowMat& K, const Iterate& it,
                            const Residuals& R, double target_mu, Eigen::VectorXd rc, Direction& d, double a) {
  const double lo = 0.1 * target_mu, hi = 10 * target_mu;
  for (int k = 0; k < 2 && a < 0.9; ++k) {
    const double trial = std::min(1.0, 1.5 * a + 0.1);
    const Eigen::ArrayXd v = (it.r + trial * d.dr).array() * (it.y + trial * d.dy).array();
    const Eigen::VectorXd t = (v.cwiseMax(lo).cwiseMin(hi) - v).cwiseMax(-hi).matrix();
    rc -= t;
    Direction e = direction(chol, H, K, it, R, rc, 2);
    const double a_new = std::min(1.0, 0.995 * stepToBoundary(it, e));
    if (!(a_new >= a + 0.1 * (trial - a))) break;
    d = std::move(e);
    a = a_new;
  }
  return a;
}

void checkArguments(const SpMat& M, const Eigen::VectorXd& c, const SpMat& K, const Eigen::VectorXd& b,
                    const Eigen::VectorXd& x0) {
  const Eigen::Index n = M.cols();
  if (c.size() != M.rows() || K.cols() != n || b.size() != K.rows() || x0.size() != n)
    throw std::invalid_argument("solveInequalityLeastSquares: sizes of M, c, K, b, x0 do not agree");
  if (!c.allFinite() || !b.allFinite() || !x0.allFinite())
    throw std::invalid_argument("solveInequalityLeastSquares: non-finite c, b or x0");
  for (Eigen::Index j = 0; j < M.outerSize(); ++j)
    for (SpMat::InnerIterator it(M, j); it; ++it)
      if (!std::isfinite(it.value())) throw std::invalid_argument("solveInequalityLeastSquares: non-finite M");
  for (Eigen::Index j = 0; j < K.outerSize(); ++j)
    for (SpMat::InnerIterator it(K, j); it; ++it)
      if (!std::isfinite(it.value())) throw std::invalid_argument("solveInequalityLeastSquares: non-finite K");
}

// Factorises the Newton matrix for d = y / r (into H without delta, for the refinement): at delta =
// regularization x the largest diagonal of M^T M + K^T K, then, while CHOLMOD finds a non-positive
// pivot, at 100^k regularization x the largest diagonal of H (y / r grows without bound on active rows).
bool factorNewton(NewtonMatrix& N, SparseCholesky& chol, const Iterate& it, double regularization, SpMat& H,
                  int& factorizations) {
  const Eigen::VectorXd d = it.y.cwiseQuotient(it.r);
  H = N.assemble(d, 0.0);
  ++factorizations;
  if (chol.factorize(N.assemble(d, regularization * N.scale()))) return true;
  const double largest = H.diagonal().cwiseAbs().maxCoeff();
  for (double delta = regularization * largest; delta <= 1e-4 * largest; delta *= 100) {
    ++factorizations;
    if (chol.factorize(N.assemble(d, delta))) return true;
  }
  return false;
}

}  // namespace

InequalityLeastSquaresResult solveInequalityLeastSquares(const SpMat& M, const Eigen::VectorXd& c, const SpMat& Kc,
                                                         const Eigen::VectorXd& b, const Eigen::VectorXd& x0,
                                                         const InequalityLeastSquaresOptions& options,
                                                         const InequalityLeastSquaresProgress& progress) {
  options.validate();
  checkArguments(M, c, Kc, b, x0);
  const auto t0 = std::chrono::steady_clock::now();
  const RowMat K = Kc;
  const double m = static_cast<double>(K.rows());
  const double b_scale = 1 + (b.size() ? b.cwiseAbs().maxCoeff() : 0.0);
  const Eigen::VectorXd Mtc = M.transpose() * c;
  const double q_scale = 1 + (Mtc.size() ? Mtc.cwiseAbs().maxCoeff() : 0.0);
  NewtonMatrix N(M, K);
  SparseCholesky chol;
  InequalityLeastSquaresResult out;
  Iterate it = startAt(K, b, x0);
  SpMat H;  // the Newton matrix of the iteration, without delta
  int stalls = 0;
  for (int k = 0;; ++k) {
    const Residuals R = residualsAt(M, c, K, b, it);
    out.iterations = k;
    out.value = R.value;
    out.primal_infeasibility = R.rp.size() ? R.rp.cwiseAbs().maxCoeff() : 0.0;
    out.dual_infeasibility = R.rd.size() ? R.rd.cwiseAbs().maxCoeff() : 0.0;
    out.complementarity = R.mu;
    if (!std::isfinite(R.value) || !std::isfinite(out.dual_infeasibility) || !std::isfinite(R.mu)) {
      out.status = InequalityLeastSquaresStatus::Stalled;
      break;
    }
    out.x = it.x;
    out.y = it.y;
    out.slack = it.r;
    if (progress && !progress({k, R.value, out.primal_infeasibility, out.dual_infeasibility, R.mu})) {
      out.status = InequalityLeastSquaresStatus::Cancelled;
      break;
    }
    if (out.primal_infeasibility <= std::min(options.tolerance * b_scale, options.primal_tolerance) &&
        out.dual_infeasibility <= options.tolerance * std::max(q_scale, 1 + R.gradient) &&
        R.mu * m <= options.tolerance * (1 + R.value)) {
      out.status = InequalityLeastSquaresStatus::Converged;
      break;
    }
    if (k >= options.max_iterations) {
      out.status = InequalityLeastSquaresStatus::MaximumIterations;
      break;
    }
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > options.max_seconds) {
      out.status = InequalityLeastSquaresStatus::MaximumSeconds;
      break;
    }
    if (!factorNewton(N, chol, it, options.regularization, H, out.factorizations)) {
      out.status = InequalityLeastSquaresStatus::FactorizationFailed;
      break;
    }
    // Predictor (affine scaling), then the corrector at sigma = (mu_aff / mu)^3.
    const Direction aff = direction(chol, H, K, it, R, it.r.cwiseProduct(it.y), 0);  // sets sigma only
    const double a_aff = stepToBoundary(it, aff);
    double sigma = 0;
    if (m > 0 && R.mu > 0) {
      const double mu_aff = (it.r + a_aff * aff.dr).dot(it.y + a_aff * aff.dy) / m;
      sigma = std::clamp(std::pow(mu_aff / R.mu, 3), 0.0, 1.0);
    }
    const Eigen::VectorXd rc =
        ((it.r.cwiseProduct(it.y) + aff.dr.cwiseProduct(aff.dy)).array() - sigma * R.mu).matrix();
    Direction d = direction(chol, H, K, it, R, rc, 2);
    const double a = centralityCorrectors(chol, H, K, it, R, sigma * R.mu, rc, d,
                                          std::min(1.0, 0.995 * stepToBoundary(it, d)));
    it.x += a * d.dx;
    it.r += a * d.dr;
    it.y += a * d.dy;
    stalls = a < 1e-10 ? stalls + 1 : 0;
    if (stalls >= 5) {
      out.status = InequalityLeastSquaresStatus::Stalled;
      out.iterations = k + 1;
      break;
    }
  }
  out.success = out.status == InequalityLeastSquaresStatus::Converged;
  return out;
}

}  // namespace ff
