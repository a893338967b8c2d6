#include "formfinding/shell/fit_first_step.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "formfinding/base/error.h"
#include "formfinding/base/stopwatch.h"
#include "formfinding/shell/shell_equilibrium_weights.h"
#include "formfinding/weights/tension_rule.h"
#include "solver/inequality_least_squares.h"

namespace ff {

namespace {

// Ipopt's status word for the interior point's (FitFirstStep::status keeps Ipopt's vocabulary).
IpoptStatus asIpoptStatus(InequalityLeastSquaresStatus s) {
  switch (s) {
    case InequalityLeastSquaresStatus::Converged: return IpoptStatus::SolveSucceeded;
    case InequalityLeastSquaresStatus::MaximumIterations: return IpoptStatus::MaximumIterationsExceeded;
    case InequalityLeastSquaresStatus::MaximumSeconds: return IpoptStatus::MaximumCpuTimeExceeded;
    case InequalityLeastSquaresStatus::Cancelled: return IpoptStatus::UserRequestedStop;
    case InequalityLeastSquaresStatus::FactorizationFailed: return IpoptStatus::ErrorInStepComputation;
    case InequalityLeastSquaresStatus::Stalled: return IpoptStatus::SearchDirectionBecomesTooSmall;
  }
  return IpoptStatus::Unknown;
}

}  // namespace

FitFirstStepQP fitFirstStepQP(const ShellEquilibriumSystem& sys, const Eigen::VectorXd& rho_f, double s0) {
  const int nf = sys.numFree();
  const double ell = sys.planEdgeLengths().mean(), ell2 = ell * ell;
  const double rho_max = std::max(rho_f.cwiseAbs().maxCoeff(), 1e-300);
  const Eigen::SparseMatrix<double>& A = sys.matrix();
  const Eigen::VectorXd& g0 = sys.zeroWeightTerm();
  FitFirstStepQP qp;
  std::vector<Eigen::Triplet<double>> tr;
  tr.reserve(static_cast<size_t>(A.nonZeros() + nf));
  for (int k = 0; k < A.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, k); it; ++it)
      tr.emplace_back(it.row(), it.col(), it.value() * s0 * ell2 / rho_max);
  for (int r = 0; r < nf; ++r) tr.emplace_back(r, nf, g0[r] * s0 / rho_max);
  qp.M.resize(nf, nf + 1);
  qp.M.setFromTriplets(tr.begin(), tr.end());
  qp.c = rho_f / rho_max;

  const std::vector<int>& ce = sys.constrainedEdges();
  const Eigen::SparseMatrix<double, Eigen::RowMajor> J = sys.dualLengthJacobianFree();
  const int m = static_cast<int>(ce.size());
  tr.clear();
  for (int k = 0; k < m; ++k) {
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(J, ce[static_cast<size_t>(k)]); it; ++it)
      tr.emplace_back(k, it.col(), it.value() * ell2 / ell);
    tr.emplace_back(k, nf, sys.dualLengthsAtZero()[ce[static_cast<size_t>(k)]] / ell);
  }
  tr.emplace_back(m, nf, 1.0);  // s / s0 >= 1e-8
  qp.K.resize(m + 1, nf + 1);
  qp.K.setFromTriplets(tr.begin(), tr.end());
  qp.b = Eigen::VectorXd::Zero(m + 1);
  qp.b[m] = 1e-8;
  qp.x0 = Eigen::VectorXd::Zero(nf + 1);
  qp.x0[nf] = 1;  // w = 0 at s = s0 (feasible on a Delaunay plan)
  qp.weight_scale = ell2;
  return qp;
}

namespace {

// Case 2: the QP by the interior point; (w_F, s) of its last finite iterate with s > 0.
InequalityLeastSquaresResult leastSquaresQP(const ShellEquilibriumSystem& sys, const Eigen::VectorXd& rho_f, double s0,
                                            const IpoptOptions& ipopt, const IpoptProgress& progress,
                                            Eigen::VectorXd& w_free, double& s) {
  const FitFirstStepQP qp = fitFirstStepQP(sys, rho_f, s0);
  InequalityLeastSquaresOptions o;
  o.tolerance = ipopt.tolerance;
  o.primal_tolerance = ipopt.constraint_violation;
  o.max_iterations = ipopt.max_iterations;
  o.max_seconds = ipopt.max_seconds;
  InequalityLeastSquaresProgress p;
  if (progress)
    p = [&](const InequalityLeastSquaresIterate& it) {
      return progress({it.iteration, it.value, it.primal_infeasibility, it.dual_infeasibility});
    };
  const InequalityLeastSquaresResult r = solveInequalityLeastSquares(qp.M, qp.c, qp.K, qp.b, qp.x0, o, p);
  const int nf = sys.numFree();
  if (r.x.size() == nf + 1 && r.x.allFinite() && r.x[nf] > 0) {
    s = r.x[nf] * s0;
    w_free = r.x.head(nf) * (qp.weight_scale / r.x[nf]);  // w = u / s
  }
  return r;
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
  const InequalityLeastSquaresResult qp = leastSquaresQP(sys, rho_f, s_start, ipopt, progress, w_free, s);
  out.status = asIpoptStatus(qp.status);
  out.success = qp.success;
  out.iterations = qp.iterations;
  out.weights = sys.scatter(w_free);
  out.stress_scale = s;
  out.target_residual = sys.residual(out.weights, loads, s);
  out.seconds = watch.seconds();
  return out;
}

}  // namespace ff
