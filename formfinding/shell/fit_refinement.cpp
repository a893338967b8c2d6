#include "formfinding/shell/fit_refinement.h"

#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <optional>

#include "formfinding/base/error.h"

namespace ff {

namespace {

using RowIterator = Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator;

}  // namespace

FitReducedProblem::FitReducedProblem(FitDeviation& dev, double s0, double f0) : dev_(dev), s0_(s0), f0_(f0) {
  if (!(s0 > 0) || !(f0 > 0)) throw Error("fit: the refinement needs a positive stress scale and deviation to start");
  ell_ = dev.planEdgeLengths().mean();
  ell2_ = ell_ * ell_;
  const int nw = dev.numWeights();
  free_index_.assign(dev.support().size(), -1);
  for (int r = 0; r < dev.numFree(); ++r) free_index_[static_cast<size_t>(dev.freeVertices()[r])] = r;
  support_index_.assign(dev.support().size(), -1);
  for (int k = 0; k < dev.numSupports(); ++k) support_index_[static_cast<size_t>(dev.supportVertices()[k])] = k;
  Jl_ = dev.dualLengthJacobianFree();
  const Eigen::MatrixX2i& E = dev.edges();
  std::vector<Eigen::Triplet<double>> tr;
  int row = 0;
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    if (free_index_[E(e, 0)] < 0 && free_index_[E(e, 1)] < 0) continue;
    for (RowIterator it(Jl_, e); it; ++it) tr.emplace_back(row, it.col(), it.value() * ell_);
    tr.emplace_back(row, nw, dev.dualLengthsAtZero()[e] / ell_);
    ++row;
  }
  K_.resize(row, numVariables());
  K_.setFromTriplets(tr.begin(), tr.end());
}

Eigen::VectorXd FitReducedProblem::pack(const Eigen::VectorXd& w_free, double s) const {
  Eigen::VectorXd x(numVariables());
  x.head(dev_.numWeights()) = w_free * (s / (s0_ * ell2_));
  x[dev_.numWeights()] = s / s0_;
  if (numHeightVariables()) x.tail(numHeightVariables()) = dev_.supportHeightsAtSupports() / ell_;
  return x;
}

Eigen::VectorXd FitReducedProblem::packAtScale(const Eigen::VectorXd& w_free, double xs) const {
  Eigen::VectorXd x(numVariables());
  x.head(dev_.numWeights()) = w_free * (xs / ell2_);
  x[dev_.numWeights()] = xs;
  if (numHeightVariables()) x.tail(numHeightVariables()) = dev_.supportHeightsAtSupports() / ell_;
  return x;
}

Eigen::VectorXd FitReducedProblem::weights(const Eigen::VectorXd& x) const {
  return x.head(dev_.numWeights()) * (ell2_ / x[dev_.numWeights()]);
}

Eigen::VectorXd FitReducedProblem::supportHeights(const Eigen::VectorXd& x) const {
  return x.tail(numHeightVariables()) * ell_;
}

bool FitReducedProblem::evaluate(const Eigen::VectorXd& x) {
  if (!x.allFinite() || !(x[dev_.numWeights()] > 0)) return false;
  try {
    if (numHeightVariables()) dev_.setSupportHeights(supportHeights(x));
    f_ = dev_.evaluate(weights(x), inverseStressScale(x)) / f0_;
  } catch (const Error&) {
    return false;
  }
  x_ = x;
  const int nw = dev_.numWeights();
  q_ = (s0_ * (ell2_ * (Jl_ * x.head(nw)) + x[nw] * dev_.dualLengthsAtZero())).cwiseQuotient(dev_.planEdgeLengths());
  return std::isfinite(f_);
}

Eigen::VectorXd FitReducedProblem::deviationGradient() const {
  // Chain rule from (w, t) = (x_u ell^2 / x_s, 1 / (s0 x_s)).
  Eigen::VectorXd gw, gz;
  double gt = 0;
  const int nw = dev_.numWeights(), nz = numHeightVariables();
  dev_.gradient(gw, gt, nz ? &gz : nullptr);
  const double xs = x_[nw];
  Eigen::VectorXd g(numVariables());
  g.head(nw) = gw * (ell2_ / xs / f0_);
  g[nw] = (-gw.dot(x_.head(nw)) * ell2_ / (xs * xs) - gt / (s0_ * xs * xs)) / f0_;
  if (nz) g.tail(nz) = gz * (ell_ / f0_);
  return g;
}

Eigen::SparseMatrix<double> FitReducedProblem::equilibriumJacobian() const {
  const Eigen::MatrixX2i& E = dev_.edges();
  const Eigen::VectorXd& l = dev_.planEdgeLengths();
  const Eigen::VectorXd& z = dev_.heights();
  const int nf = dev_.numFree(), nw = dev_.numWeights();
  const bool heights = numHeightVariables() > 0;
  std::vector<Eigen::Triplet<double>> tr;
  tr.reserve(static_cast<size_t>(2 * Jl_.nonZeros() + 3 * E.rows()));
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    const int fa = free_index_[E(e, 0)], fb = free_index_[E(e, 1)];
    if (fa < 0 && fb < 0) continue;
    const double d = (z[E(e, 0)] - z[E(e, 1)]) * s0_ / l[e];
    for (int f : {fa, fb}) {
      if (f < 0) continue;
      const double sign = f == fa ? 1.0 : -1.0;
      for (RowIterator it(Jl_, e); it; ++it) tr.emplace_back(f, it.col(), sign * d * ell2_ * it.value());
      tr.emplace_back(f, nw, sign * d * dev_.dualLengthsAtZero()[e]);
    }
    if (heights && (fa < 0 || fb < 0)) {  // d(sum_j q_ij (z_i - z_j)) / dz_b = -q_ib at the free end
      const int b = support_index_[E(e, fa < 0 ? 0 : 1)];
      tr.emplace_back(fa < 0 ? fb : fa, nw + 1 + b, -q_[e] * ell_);
    }
  }
  Eigen::SparseMatrix<double> G(nf, numVariables());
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

Eigen::VectorXd FitReducedProblem::directHessianDiagonal() const {
  Eigen::VectorXd h = Eigen::VectorXd::Zero(numVariables());
  const int nz = numHeightVariables(), first = dev_.numWeights() + 1;
  for (int k = 0; k < nz; ++k) h[first + k] = dev_.vertexAreas()[dev_.supportVertices()[k]] * ell2_ / f0_;
  return h;
}

Eigen::VectorXd FitReducedProblem::directGradient() const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(numVariables());
  const int nz = numHeightVariables(), first = dev_.numWeights() + 1;
  for (int k = 0; k < nz; ++k) {
    const int b = dev_.supportVertices()[k];
    g[first + k] = dev_.vertexAreas()[b] * (heights()[b] - dev_.target()[b]) * ell_ / f0_;
  }
  return g;
}

Eigen::VectorXd FitReducedProblem::residualWeights() const {
  Eigen::VectorXd a(dev_.numFree());
  for (int r = 0; r < dev_.numFree(); ++r) a[r] = dev_.vertexAreas()[dev_.freeVertices()[r]] / f0_;
  return a;
}

namespace {

// The step's quasi-definite system (fit_refinement.h), both triangles.
Eigen::SparseMatrix<double> stepSystem(const FitReducedProblem& P, const Eigen::VectorXd& d,
                                       const Eigen::SparseMatrix<double>& G, const Eigen::SparseMatrix<double>& L) {
  const Eigen::SparseMatrix<double>& K = P.barrierJacobian();
  const Eigen::SparseMatrix<double> B = K.transpose() * (d.asDiagonal() * K);
  const Eigen::VectorXd h = P.directHessianDiagonal();  // the supports' own term (free support heights)
  const Eigen::SparseMatrix<double> S = L * (P.residualWeights().cwiseInverse().asDiagonal() * L);
  const int n1 = P.numVariables(), n2 = static_cast<int>(G.rows());
  double diag = 0;
  for (int k = 0; k < B.outerSize(); ++k) diag = std::max(diag, B.coeff(k, k));
  const double delta = 1e-10 * std::max(diag, 1e-300);
  std::vector<Eigen::Triplet<double>> tr;
  tr.reserve(static_cast<size_t>(B.nonZeros() + S.nonZeros() + 2 * G.nonZeros() + n1));
  for (int k = 0; k < B.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(B, k); it; ++it) tr.emplace_back(it.row(), it.col(), it.value());
  for (int k = 0; k < n1; ++k) tr.emplace_back(k, k, delta + h[k]);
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

// x moved towards (w_open at x_s), the opening weights at the same s (openingWeights), until every
// barrier row is at least 1% of its value there (a start on the boundary, e.g. step 1's, would stall
// the barrier).
Eigen::VectorXd interiorStart(const FitReducedProblem& P, Eigen::VectorXd x, const Eigen::VectorXd& w_open) {
  const Eigen::Index nw = x.size() - 1 - P.numHeightVariables();
  Eigen::VectorXd x0 = P.packAtScale(w_open, x[nw]);
  x0.tail(P.numHeightVariables()) = x.tail(P.numHeightVariables());  // no barrier row: kept
  const Eigen::VectorXd r = P.barrierRows(x), r0 = P.barrierRows(x0);
  constexpr double kappa = 0.01;
  double theta = 1;
  for (Eigen::Index k = 0; k < r.size(); ++k)
    if (r[k] < kappa * r0[k]) theta = std::min(theta, (1 - kappa) * r0[k] / (r0[k] - r[k]));
  return x0 + theta * (x - x0);
}

}  // namespace

std::optional<Eigen::VectorXd> openingWeights(const FitDeviation& dev) {
  const double ell = dev.planEdgeLengths().mean(), floor = 1e-6 * ell;
  const Eigen::MatrixX2i& E = dev.edges();
  const Eigen::VectorXd& l0 = dev.dualLengthsAtZero();
  std::vector<int> rows, closed;  // the edges with a free endpoint; those below the floor
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    if (dev.support()[E(e, 0)] && dev.support()[E(e, 1)]) continue;
    rows.push_back(static_cast<int>(e));
    if (l0[e] < floor) closed.push_back(static_cast<int>(e));
  }
  const int nw = dev.numWeights();
  if (closed.empty()) return Eigen::VectorXd::Zero(nw);
  // The least-norm d with l*_e(d) = kOpen l_e on the closed edges: d = J_C^T y, (J_C J_C^T) y = b.
  constexpr double kOpen = 0.01;
  const Eigen::SparseMatrix<double>& J = dev.dualLengthJacobianFree();
  const Eigen::SparseMatrix<double, Eigen::RowMajor> Jr = J;
  std::vector<Eigen::Triplet<double>> tr;
  Eigen::VectorXd b(static_cast<Eigen::Index>(closed.size()));
  for (size_t k = 0; k < closed.size(); ++k) {
    for (RowIterator it(Jr, closed[k]); it; ++it) tr.emplace_back(static_cast<int>(k), it.col(), it.value());
    b[static_cast<Eigen::Index>(k)] = kOpen * dev.planEdgeLengths()[closed[k]] - l0[closed[k]];
  }
  Eigen::SparseMatrix<double> JC(static_cast<Eigen::Index>(closed.size()), nw);
  JC.setFromTriplets(tr.begin(), tr.end());
  Eigen::SparseMatrix<double> N = JC * JC.transpose();
  double diag = 0;
  for (int k = 0; k < N.outerSize(); ++k) diag = std::max(diag, N.coeff(k, k));
  if (!(diag > 0)) return std::nullopt;  // a closed edge whose dual length no free weight moves
  for (int k = 0; k < N.outerSize(); ++k) N.coeffRef(k, k) += 1e-12 * diag;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(N);
  if (ldlt.info() != Eigen::Success) return std::nullopt;
  const Eigen::VectorXd d = JC.transpose() * ldlt.solve(b);
  // The largest step in (0, 1] that keeps every open row above half its w = 0 value.
  const Eigen::VectorXd Jd = J * d;
  double alpha = 1;
  for (int e : rows)
    if (l0[e] >= floor && Jd[e] < 0) alpha = std::min(alpha, -0.5 * l0[e] / Jd[e]);
  const Eigen::VectorXd w = alpha * d;
  const Eigen::VectorXd l = dev.dualLengths(w);
  for (int e : rows)
    if (!(l[e] >= floor)) return std::nullopt;
  return w;
}

bool refineFitApplies(const FitDeviation& dev) { return openingWeights(dev).has_value(); }

namespace {

// The duals after a step along dx (the full direction) from rows r (duals z, sigma = z / r): the linearised
// complementarity r z = mu gives dz = mu / r - z - sigma (K dx), taken with its own fraction to the
// boundary, then kept within [1e-10, 1e10] x mu / r at the new rows (as Ipopt's kappa_Sigma).
void updateDuals(const FitReducedProblem& P, const Eigen::VectorXd& r, const Eigen::VectorXd& sigma,
                 const Eigen::VectorXd& dx, const Eigen::VectorXd& r_new, double mu, Eigen::VectorXd& z) {
  const Eigen::VectorXd dz = mu * r.cwiseInverse() - z - sigma.cwiseProduct(P.barrierJacobian() * dx);
  z += fractionToBoundary(z, dz, 0.995) * dz;
  for (Eigen::Index k = 0; k < z.size(); ++k) z[k] = std::min(std::max(z[k], 1e-10 * mu / r_new[k]), 1e10 * mu / r_new[k]);
}

// The right-hand side of the step's system at P's last evaluation.
Eigen::VectorXd stepRhs(const FitReducedProblem& P, const FitDeviation& dev, const Eigen::VectorXd& g_barrier,
                        const Eigen::SparseMatrix<double>& L) {
  Eigen::VectorXd d_free(L.rows());  // z - zbar at the free vertices
  for (int r = 0; r < dev.numFree(); ++r) {
    const int v = dev.freeVertices()[r];
    d_free[r] = P.heights()[v] - dev.target()[v];
  }
  Eigen::VectorXd rhs(P.numVariables() + L.rows());
  rhs << -g_barrier - P.directGradient(), L * d_free;
  return rhs;
}

}  // namespace

FitRefinement refineFit(FitDeviation& dev, const Eigen::VectorXd& w_start, double t_start, int max_iterations,
                        double tolerance, const FitStepCallback& progress) {
  const double f_start = dev.evaluate(w_start, t_start);
  FitReducedProblem P(dev, 1.0 / t_start, f_start);
  const std::optional<Eigen::VectorXd> w_open = openingWeights(dev);
  if (!w_open)
    throw Error("fit: the plan has an edge whose dual length no weights open; the refinement needs a regular plan");
  Eigen::VectorXd x = interiorStart(P, P.pack(w_start, 1.0 / t_start), *w_open);
  FitRefinement out;
  if (!P.evaluate(x)) throw Error("fit: the refinement's start cannot be lifted");
  ++out.lifts;
  const int m = P.numBarrierRows(), n1 = P.numVariables();
  double mu = 1e-2 / m;
  Eigen::VectorXd duals = mu * P.barrierRows(x).cwiseInverse();
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
  bool analyzed = false;
  while (out.iterations < max_iterations) {
    const Eigen::VectorXd rows = P.barrierRows(x), sigma = duals.cwiseQuotient(rows);
    const Eigen::SparseMatrix<double> G = P.equilibriumJacobian(), L = P.laplacian();
    const Eigen::VectorXd g_barrier = -mu * (P.barrierJacobian().transpose() * rows.cwiseInverse());
    const Eigen::VectorXd grad = P.deviationGradient() + g_barrier;
    const Eigen::SparseMatrix<double> M = stepSystem(P, sigma, G, L);
    if (!analyzed) {
      ldlt.analyzePattern(M);
      analyzed = true;
    }
    ldlt.factorize(M);
    ++out.iterations;
    if (ldlt.info() != Eigen::Success) break;
    const Eigen::VectorXd dx = ldlt.solve(stepRhs(P, dev, g_barrier, L)).head(n1);
    const double decrement = -grad.dot(dx);
    if (!(decrement > 0) || !dx.allFinite()) break;
    if (decrement <= 0.1 * mu * m) {
      if (mu * m <= tolerance) {
        out.converged = true;
        break;
      }
      mu *= 0.1;
      duals = mu * rows.cwiseInverse();  // kept from the last mu, the hemisphere test took 242 steps, not 112
      continue;
    }
    const double phi = barrierValue(P, rows, mu);
    double alpha = fractionToBoundary(rows, P.barrierJacobian() * dx, 0.995);
    bool accepted = false;
    for (int back = 0; back < 40 && !accepted; ++back, alpha *= 0.5) {
      const Eigen::VectorXd xt = x + alpha * dx;
      ++out.lifts;
      if (!P.evaluate(xt)) continue;
      const Eigen::VectorXd rows_t = P.barrierRows(xt);
      if (barrierValue(P, rows_t, mu) <= phi - 1e-4 * alpha * decrement) {
        x = xt;
        accepted = true;
        updateDuals(P, rows, sigma, dx, rows_t, mu, duals);
      }
    }
    if (!accepted) {
      P.evaluate(x);
      break;
    }
    if (progress && !progress(out.iterations, P.deviation() * f_start)) {
      out.cancelled = true;
      break;
    }
  }
  out.w_free = P.weights(x);
  out.t = P.inverseStressScale(x);
  out.z_support = P.supportHeights(x);
  return out;
}

}  // namespace ff
