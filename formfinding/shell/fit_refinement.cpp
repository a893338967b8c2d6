#include "formfinding/shell/fit_refinement.h"

#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>

#include "formfinding/base/error.h"

namespace ff {

namespace {

using RowIterator = Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator;

}  // namespace

FitReducedProblem::FitReducedProblem(FitDeviation& dev, double s0, double f0) : dev_(dev), s0_(s0), f0_(f0) {
  if (!(s0 > 0) || !(f0 > 0)) throw Error("fit: the refinement needs a positive stress scale and deviation to start");
  ell_ = dev.planEdgeLengths().mean();
  ell2_ = ell_ * ell_;
  const int nf = dev.numFree();
  free_index_.assign(dev.support().size(), -1);
  for (int r = 0; r < nf; ++r) free_index_[static_cast<size_t>(dev.freeVertices()[r])] = r;
  Jl_ = dev.dualLengthJacobianFree();
  const Eigen::MatrixX2i& E = dev.edges();
  std::vector<Eigen::Triplet<double>> tr;
  int row = 0;
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    if (free_index_[E(e, 0)] < 0 && free_index_[E(e, 1)] < 0) continue;
    for (RowIterator it(Jl_, e); it; ++it) tr.emplace_back(row, it.col(), it.value() * ell_);
    tr.emplace_back(row, nf, dev.dualLengthsAtZero()[e] / ell_);
    ++row;
  }
  K_.resize(row, nf + 1);
  K_.setFromTriplets(tr.begin(), tr.end());
}

Eigen::VectorXd FitReducedProblem::pack(const Eigen::VectorXd& w_free, double s) const {
  Eigen::VectorXd x(numVariables());
  x.head(dev_.numFree()) = w_free * (s / (s0_ * ell2_));
  x[dev_.numFree()] = s / s0_;
  return x;
}

Eigen::VectorXd FitReducedProblem::weights(const Eigen::VectorXd& x) const {
  return x.head(dev_.numFree()) * (ell2_ / x[dev_.numFree()]);
}

bool FitReducedProblem::evaluate(const Eigen::VectorXd& x) {
  if (!x.allFinite() || !(x[dev_.numFree()] > 0)) return false;
  try {
    f_ = dev_.evaluate(weights(x), inverseStressScale(x)) / f0_;
  } catch (const Error&) {
    return false;
  }
  x_ = x;
  const int nf = dev_.numFree();
  q_ = (s0_ * (ell2_ * (Jl_ * x.head(nf)) + x[nf] * dev_.dualLengthsAtZero())).cwiseQuotient(dev_.planEdgeLengths());
  return std::isfinite(f_);
}

Eigen::VectorXd FitReducedProblem::deviationGradient() const {
  // Chain rule from (w, t) = (x_u ell^2 / x_s, 1 / (s0 x_s)).
  Eigen::VectorXd gw;
  double gt = 0;
  dev_.gradient(gw, gt);
  const int nf = dev_.numFree();
  const double xs = x_[nf];
  Eigen::VectorXd g(nf + 1);
  g.head(nf) = gw * (ell2_ / xs / f0_);
  g[nf] = (-gw.dot(x_.head(nf)) * ell2_ / (xs * xs) - gt / (s0_ * xs * xs)) / f0_;
  return g;
}

Eigen::SparseMatrix<double> FitReducedProblem::equilibriumJacobian() const {
  const Eigen::MatrixX2i& E = dev_.edges();
  const Eigen::VectorXd& l = dev_.planEdgeLengths();
  const Eigen::VectorXd& z = dev_.heights();
  const int nf = dev_.numFree();
  std::vector<Eigen::Triplet<double>> tr;
  tr.reserve(static_cast<size_t>(2 * Jl_.nonZeros() + 2 * E.rows()));
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    const int fa = free_index_[E(e, 0)], fb = free_index_[E(e, 1)];
    if (fa < 0 && fb < 0) continue;
    const double d = (z[E(e, 0)] - z[E(e, 1)]) * s0_ / l[e];
    for (int f : {fa, fb}) {
      if (f < 0) continue;
      const double sign = f == fa ? 1.0 : -1.0;
      for (RowIterator it(Jl_, e); it; ++it) tr.emplace_back(f, it.col(), sign * d * ell2_ * it.value());
      tr.emplace_back(f, nf, sign * d * dev_.dualLengthsAtZero()[e]);
    }
  }
  Eigen::SparseMatrix<double> G(nf, nf + 1);
  G.setFromTriplets(tr.begin(), tr.end());
  return G;
}

Eigen::SparseMatrix<double> FitReducedProblem::laplacian() const {
  const Eigen::MatrixX2i& E = dev_.edges();
  const int nf = dev_.numFree();
  std::vector<Eigen::Triplet<double>> tr;
  tr.reserve(static_cast<size_t>(4 * E.rows()));
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    const int fa = free_index_[E(e, 0)], fb = free_index_[E(e, 1)];
    if (fa >= 0) tr.emplace_back(fa, fa, q_[e]);
    if (fb >= 0) tr.emplace_back(fb, fb, q_[e]);
    if (fa >= 0 && fb >= 0) {
      tr.emplace_back(fa, fb, -q_[e]);
      tr.emplace_back(fb, fa, -q_[e]);
    }
  }
  Eigen::SparseMatrix<double> L(nf, nf);
  L.setFromTriplets(tr.begin(), tr.end());
  return L;
}

Eigen::VectorXd FitReducedProblem::residualWeights() const {
  Eigen::VectorXd a(dev_.numFree());
  for (int r = 0; r < dev_.numFree(); ++r) a[r] = dev_.vertexAreas()[dev_.freeVertices()[r]] / f0_;
  return a;
}

namespace {

// The step's quasi-definite system (fit_refinement.h), both triangles.
Eigen::SparseMatrix<double> stepSystem(const FitReducedProblem& P, const Eigen::VectorXd& rows, double mu,
                                       const Eigen::SparseMatrix<double>& G, const Eigen::SparseMatrix<double>& L) {
  const Eigen::SparseMatrix<double>& K = P.barrierJacobian();
  const Eigen::VectorXd d = mu * rows.cwiseInverse().cwiseAbs2();
  const Eigen::SparseMatrix<double> B = K.transpose() * (d.asDiagonal() * K);
  const Eigen::SparseMatrix<double> S = L * (P.residualWeights().cwiseInverse().asDiagonal() * L);
  const int n1 = P.numVariables(), n2 = static_cast<int>(G.rows());
  double diag = 0;
  for (int k = 0; k < B.outerSize(); ++k) diag = std::max(diag, B.coeff(k, k));
  const double delta = 1e-10 * std::max(diag, 1e-300);
  std::vector<Eigen::Triplet<double>> tr;
  tr.reserve(static_cast<size_t>(B.nonZeros() + S.nonZeros() + 2 * G.nonZeros() + n1));
  for (int k = 0; k < B.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(B, k); it; ++it) tr.emplace_back(it.row(), it.col(), it.value());
  for (int k = 0; k < n1; ++k) tr.emplace_back(k, k, delta);
  for (int k = 0; k < S.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(S, k); it; ++it)
      tr.emplace_back(n1 + it.row(), n1 + it.col(), -it.value());
  for (int k = 0; k < G.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(G, k); it; ++it) {
      tr.emplace_back(n1 + it.row(), it.col(), it.value());
      tr.emplace_back(it.col(), n1 + it.row(), it.value());
    }
  Eigen::SparseMatrix<double> M(n1 + n2, n1 + n2);
  M.setFromTriplets(tr.begin(), tr.end());
  return M;
}

double barrierValue(const FitReducedProblem& P, const Eigen::VectorXd& rows, double mu) {
  return P.deviation() - mu * rows.array().log().sum();
}

// The largest step in (0, 1] keeping every barrier row above (1 - tau) of its value.
double fractionToBoundary(const Eigen::VectorXd& rows, const Eigen::VectorXd& drows, double tau) {
  double alpha = 1;
  for (Eigen::Index k = 0; k < rows.size(); ++k)
    if (drows[k] < 0) alpha = std::min(alpha, -tau * rows[k] / drows[k]);
  return alpha;
}

// x moved towards (0, x_s), the w = 0 weights at the same s, until every barrier row is at least
// 1% of its value there (a start on the boundary, e.g. step 1's, would stall the barrier); throws
// when the w = 0 rows are not all positive.
Eigen::VectorXd interiorStart(const FitReducedProblem& P, Eigen::VectorXd x) {
  const Eigen::Index nf = x.size() - 1;
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(x.size());
  x0[nf] = x[nf];
  const Eigen::VectorXd r = P.barrierRows(x), r0 = P.barrierRows(x0);
  if (!(r0.minCoeff() > 0))
    throw Error("fit: the w = 0 weights of the plan have a non-positive dual length; the refinement needs a Delaunay plan");
  constexpr double kappa = 0.01;
  double theta = 1;
  for (Eigen::Index k = 0; k < r.size(); ++k)
    if (r[k] < kappa * r0[k]) theta = std::min(theta, (1 - kappa) * r0[k] / (r0[k] - r[k]));
  return x0 + theta * (x - x0);
}

}  // namespace

bool refineFitApplies(const FitDeviation& dev) {
  const double floor = 1e-6 * dev.planEdgeLengths().mean();
  const Eigen::MatrixX2i& E = dev.edges();
  for (Eigen::Index e = 0; e < E.rows(); ++e)
    if ((!dev.support()[E(e, 0)] || !dev.support()[E(e, 1)]) && dev.dualLengthsAtZero()[e] < floor) return false;
  return true;
}

FitRefinement refineFit(FitDeviation& dev, const Eigen::VectorXd& w_start, double t_start, int max_iterations,
                        double tolerance) {
  const double f_start = dev.evaluate(w_start, t_start);
  FitReducedProblem P(dev, 1.0 / t_start, f_start);
  Eigen::VectorXd x = interiorStart(P, P.pack(w_start, 1.0 / t_start));
  FitRefinement out;
  if (!P.evaluate(x)) throw Error("fit: the refinement's start cannot be lifted");
  ++out.lifts;
  const int m = P.numBarrierRows(), n1 = P.numVariables();
  double mu = 1e-2 / m;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
  bool analyzed = false;
  while (out.iterations < max_iterations) {
    const Eigen::VectorXd rows = P.barrierRows(x);
    const Eigen::SparseMatrix<double> G = P.equilibriumJacobian(), L = P.laplacian();
    const Eigen::VectorXd g_barrier = -mu * (P.barrierJacobian().transpose() * rows.cwiseInverse());
    const Eigen::VectorXd grad = P.deviationGradient() + g_barrier;
    Eigen::VectorXd d_free(L.rows());  // z - zbar at the free vertices
    for (int r = 0; r < dev.numFree(); ++r) {
      const int v = dev.freeVertices()[r];
      d_free[r] = P.heights()[v] - dev.target()[v];
    }
    Eigen::VectorXd rhs(n1 + L.rows());
    rhs << -g_barrier, L * d_free;
    const Eigen::SparseMatrix<double> M = stepSystem(P, rows, mu, G, L);
    if (!analyzed) {
      ldlt.analyzePattern(M);
      analyzed = true;
    }
    ldlt.factorize(M);
    ++out.iterations;
    if (ldlt.info() != Eigen::Success) break;
    const Eigen::VectorXd dx = ldlt.solve(rhs).head(n1);
    const double decrement = -grad.dot(dx);
    if (!(decrement > 0) || !dx.allFinite()) break;
    if (decrement <= 0.1 * mu * m) {
      if (mu * m <= tolerance) {
        out.converged = true;
        break;
      }
      mu *= 0.1;
      continue;
    }
    const double phi = barrierValue(P, rows, mu);
    double alpha = fractionToBoundary(rows, P.barrierJacobian() * dx, 0.995);
    bool accepted = false;
    for (int back = 0; back < 40 && !accepted; ++back, alpha *= 0.5) {
      const Eigen::VectorXd xt = x + alpha * dx;
      ++out.lifts;
      if (!P.evaluate(xt)) continue;
      if (barrierValue(P, P.barrierRows(xt), mu) <= phi - 1e-4 * alpha * decrement) {
        x = xt;
        accepted = true;
      }
    }
    if (!accepted) {
      P.evaluate(x);
      break;
    }
  }
  out.w_free = P.weights(x);
  out.t = P.inverseStressScale(x);
  return out;
}

}  // namespace ff
