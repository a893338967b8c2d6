#include "formfinding/shell/fit_first_step.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "formfinding/base/error.h"
#include "formfinding/base/stopwatch.h"
#include "formfinding/shell/shell_equilibrium_weights.h"
#include "formfinding/weights/tension_rule.h"

namespace ff {

namespace {

// 1/2 |M x - c|^2 with its constant Hessian M^T M (lower triangle).
class LeastSquares : public IpoptObjective {
 public:
  LeastSquares(Eigen::SparseMatrix<double> M, Eigen::VectorXd c) : M_(std::move(M)), c_(std::move(c)) {
    H_ = Eigen::SparseMatrix<double>(M_.transpose() * M_).triangularView<Eigen::Lower>();
  }
  double value(const Eigen::VectorXd& x) override { return 0.5 * (M_ * x - c_).squaredNorm(); }
  void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) override { g = M_.transpose() * (M_ * x - c_); }
  void hessian(const Eigen::VectorXd&, Eigen::SparseMatrix<double>& H) override { H = H_; }

 private:
  Eigen::SparseMatrix<double> M_, H_;
  Eigen::VectorXd c_;
};

// Case 2: the QP in x = (u / (s0 ell^2), s / s0); returns (w_F, s) of its last finite iterate.
IpoptResult leastSquaresQP(const ShellEquilibriumSystem& sys, const Eigen::VectorXd& rho_f, double s0,
                           const IpoptOptions& ipopt, const IpoptProgress& progress, Eigen::VectorXd& w_free,
                           double& s) {
  const int nf = sys.numFree();
  const double ell = sys.planEdgeLengths().mean(), ell2 = ell * ell;
  const double rho_max = std::max(rho_f.cwiseAbs().maxCoeff(), 1e-300);
  const Eigen::SparseMatrix<double>& A = sys.matrix();
  const Eigen::VectorXd& g0 = sys.zeroWeightTerm();
  std::vector<Eigen::Triplet<double>> tr;
  tr.reserve(static_cast<size_t>(A.nonZeros() + nf));
  for (int k = 0; k < A.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, k); it; ++it)
      tr.emplace_back(it.row(), it.col(), it.value() * s0 * ell2 / rho_max);
  for (int r = 0; r < nf; ++r) tr.emplace_back(r, nf, g0[r] * s0 / rho_max);
  Eigen::SparseMatrix<double> M(nf, nf + 1);
  M.setFromTriplets(tr.begin(), tr.end());
  LeastSquares objective(std::move(M), rho_f / rho_max);

  const std::vector<int>& ce = sys.constrainedEdges();
  const Eigen::SparseMatrix<double, Eigen::RowMajor> J = sys.dualLengthJacobianFree();
  tr.clear();
  for (size_t k = 0; k < ce.size(); ++k) {
    const int row = static_cast<int>(k);
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(J, ce[k]); it; ++it)
      tr.emplace_back(row, it.col(), it.value() * ell2 / ell);
    tr.emplace_back(row, nf, sys.dualLengthsAtZero()[ce[k]] / ell);
  }
  LinearConstraints lc;
  lc.A.resize(static_cast<Eigen::Index>(ce.size()), nf + 1);
  lc.A.setFromTriplets(tr.begin(), tr.end());
  lc.lower = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(ce.size()));
  lc.upper = Eigen::VectorXd::Constant(lc.lower.size(), std::numeric_limits<double>::infinity());
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(nf + 1);
  x0[nf] = 1;  // w = 0 at s = s0 (feasible on a Delaunay plan)
  Eigen::VectorXd xl = Eigen::VectorXd::Constant(nf + 1, -std::numeric_limits<double>::infinity());
  const Eigen::VectorXd xu = Eigen::VectorXd::Constant(nf + 1, std::numeric_limits<double>::infinity());
  xl[nf] = 1e-8;
  const IpoptResult ir = solveWithIpopt(objective, lc, x0, xl, xu, ipopt, progress);
  if (ir.x.size() == nf + 1 && ir.x.allFinite() && ir.x[nf] > 0) {
    s = ir.x[nf] * s0;
    w_free = ir.x.head(nf) * (ell2 / ir.x[nf]);  // w = u / s
  }
  return ir;
}

}  // namespace

FitFirstStep fitFirstStep(const TriMesh& shell, const std::vector<bool>& support, const Eigen::VectorXd& loads,
                          double s_start, double tolerance, const IpoptOptions& ipopt,
                          const IpoptProgress& progress) {
  if (!(s_start > 0) || !std::isfinite(s_start)) throw Error("fit: the starting stress scale must be positive");
  const Stopwatch watch;
  FitFirstStep out;
  ShellEquilibriumOptions eo;
  eo.enforce_compression = false;
  eo.equilibrium_tolerance = tolerance;
  const ShellEquilibriumSystem sys(shell, support);
  out.weights = Eigen::VectorXd::Zero(sys.numVertices());
  out.stress_scale = s_start;
  out.exact_tension_edges = -1;  // no exact weights: A is singular (a flat part of the target)
  try {
    const ShellEquilibriumWeights exact = solveShellEquilibriumWeights(shell, support, loads, s_start, eo);
    out.exact_tension_edges = exact.tension_edges;
    out.weights = exact.weights;
    out.stress_scale = exact.stress_scale;
    out.target_residual = exact.equilibrium_residual;
    out.target_self_supporting = exact.converged;
  } catch (const Error&) {
    out.target_self_supporting = false;
  }
  if (out.target_self_supporting) {
    out.seconds = watch.seconds();
    return out;
  }
  Eigen::VectorXd rho_f(sys.numFree());
  for (int r = 0; r < sys.numFree(); ++r) rho_f[r] = loads[sys.freeVertices()[r]];
  Eigen::VectorXd w_free = Eigen::VectorXd::Zero(sys.numFree());
  double s = s_start;
  const IpoptResult ir = leastSquaresQP(sys, rho_f, s_start, ipopt, progress, w_free, s);
  out.status = ir.status;
  out.success = ir.success;
  out.iterations = ir.iterations;
  out.weights = sys.scatter(w_free);
  out.stress_scale = s;
  out.target_residual = sys.residual(out.weights, loads, s);
  out.seconds = watch.seconds();
  return out;
}

}  // namespace ff
