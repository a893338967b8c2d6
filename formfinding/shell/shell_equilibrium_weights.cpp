#include "formfinding/shell/shell_equilibrium_weights.h"

#include <Eigen/Geometry>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "formfinding/base/error.h"
#include "formfinding/weights/free_chains.h"
#include "formfinding/base/error_translation.h"
#include "formfinding/base/stopwatch.h"
#include "formfinding/base/format_number.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/weights/tension_rule.h"

namespace ff {

namespace {

// The plan of a 3D shell: x, y kept, z = 0, same faces (so the same OpenMesh edge order).
TriMesh planOf(const TriMesh& shell) {
  Eigen::MatrixX3d X = vertexMatrix(shell);
  X.col(2).setZero();
  return buildMesh(X, faceMatrix(shell));
}

// min 1/2 |(M x - c) / scale|^2, M = [A, -rho_F] (or A alone with t fixed in c).
class ResidualObjective : public IpoptObjective {
 public:
  ResidualObjective(const Eigen::SparseMatrix<double>& M, const Eigen::VectorXd& c, double scale)
      : M_(M / scale), c_(c / scale) {
    H_ = (M_.transpose() * M_).pruned().triangularView<Eigen::Lower>();
  }
  double value(const Eigen::VectorXd& x) override { return 0.5 * (M_ * x - c_).squaredNorm(); }
  void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) override { g = M_.transpose() * (M_ * x - c_); }
  void hessian(const Eigen::VectorXd&, Eigen::SparseMatrix<double>& H) override { H = H_; }

 private:
  Eigen::SparseMatrix<double> M_;
  Eigen::VectorXd c_;
  Eigen::SparseMatrix<double> H_;
};

}  // namespace

void ShellEquilibriumOptions::validate() const {
  if (!(equilibrium_tolerance > 0)) throw Error("shell equilibrium: equilibrium_tolerance must be positive");
  throwAsError([&] { ipopt.validate(); });
}

ShellEquilibriumSystem::ShellEquilibriumSystem(const TriMesh& shell, const std::vector<bool>& support)
    : nv_(static_cast<int>(shell.n_vertices())), support_(support) {
  if (support.size() != shell.n_vertices())
    throw Error("shell equilibrium: " + std::to_string(support.size()) + " support flags for " +
                std::to_string(shell.n_vertices()) + " vertices");
  free_index_.assign(nv_, -1);
  for (int v = 0; v < nv_; ++v)
    if (!support[v]) {
      free_index_[v] = static_cast<int>(free_.size());
      free_.push_back(v);
    }
  if (free_.empty()) throw Error("shell equilibrium: every vertex is a support; there is no free vertex");
  if (static_cast<int>(free_.size()) == nv_) throw Error("shell equilibrium: no vertex is a support");
  const WeightedTriangulation wt(planOf(shell));
  edges_ = wt.edges();
  lengths_ = wt.edgeLengths();
  z_.resize(nv_);
  for (auto v : shell.vertices()) z_[v.idx()] = shell.point(v)[2];
  const int ne = wt.numEdges();
  l0_ = wt.dualLengths(Eigen::VectorXd::Zero(nv_));
  // G: #V x #E, G(i,e) = (z_i - z_j) / l_e, G(j,e) = (z_j - z_i) / l_e for e = (i, j).
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(2 * ne);
  for (int e = 0; e < ne; ++e) {
    const int i = edges_(e, 0), j = edges_(e, 1);
    const double g = (z_[i] - z_[j]) / lengths_[e];
    t.emplace_back(i, e, g);
    t.emplace_back(j, e, -g);
    if (!support[i] || !support[j]) constrained_.push_back(e);
  }
  G_.resize(nv_, ne);
  G_.setFromTriplets(t.begin(), t.end());
  // Column selection of the free vertices: P (#V x n_F).
  std::vector<Eigen::Triplet<double>> p;
  p.reserve(free_.size());
  for (int r = 0; r < numFree(); ++r) p.emplace_back(free_[r], r, 1.0);
  Eigen::SparseMatrix<double> P(nv_, numFree());
  P.setFromTriplets(p.begin(), p.end());
  const Eigen::SparseMatrix<double> J = wt.dualLengthJacobian();
  J_free_ = J * P;
  const Eigen::SparseMatrix<double> GF = P.transpose() * G_;
  A_ = (GF * J_free_).pruned();
  g0_ = GF * l0_;
}

Eigen::VectorXd ShellEquilibriumSystem::scatter(const Eigen::VectorXd& w_free) const {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(nv_);
  for (int r = 0; r < numFree(); ++r) w[free_[r]] = w_free[r];
  return w;
}

Eigen::VectorXd ShellEquilibriumSystem::gather(const Eigen::VectorXd& w) const {
  Eigen::VectorXd wf(numFree());
  for (int r = 0; r < numFree(); ++r) wf[r] = w[free_[r]];
  return wf;
}

Eigen::VectorXd ShellEquilibriumSystem::dualLengths(const Eigen::VectorXd& w) const {
  return l0_ + J_free_ * gather(w);  // supports' weights are 0 by construction of scatter()
}

double ShellEquilibriumSystem::residual(const Eigen::VectorXd& w, const Eigen::VectorXd& loads, double s) const {
  const Eigen::VectorXd l = dualLengths(w);
  const Eigen::VectorXd vertical = G_ * l;  // sum_j star_ij (z_i - z_j)
  double worst = 0, rho_max = 0;
  for (int v : free_) {
    worst = std::max(worst, std::abs(s * vertical[v] - loads[v]));
    rho_max = std::max(rho_max, std::abs(loads[v]));
  }
  return worst / (rho_max > 0 ? rho_max : 1.0);
}

namespace {

// The exact weights of the square system for every t = 1/s: w_F = w0 + t w1, l*(t) = a + t c.
struct ExactWeights {
  Eigen::VectorXd w0, w1, a, c;
};

ExactWeights exactWeights(const ShellEquilibriumSystem& sys, const Eigen::SparseMatrix<double>& A,
                          const Eigen::VectorXd& rho_f) {
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(A);
  if (lu.info() != Eigen::Success)
    throw Error("shell equilibrium: the weight system is singular (" + lu.lastErrorMessage() +
                "); the shell's heights have no crease pattern that determines the weights");
  // A w = t rho_F - g0: w = w0 + t w1.
  ExactWeights x;
  x.w0 = lu.solve(Eigen::VectorXd(-sys.zeroWeightTerm()));
  x.w1 = lu.solve(rho_f);
  if (!x.w0.allFinite() || !x.w1.allFinite())
    throw Error("shell equilibrium: the weight system is singular (non-finite solution)");
  x.a = sys.dualLengthsAtZero() + sys.dualLengthJacobianFree() * x.w0;
  x.c = sys.dualLengthJacobianFree() * x.w1;
  return x;
}

// min_e (a_e + t c_e) over the edges with a free endpoint, and the slope c_e of the minimising edge.
double minDualLengthAt(const ExactWeights& x, const std::vector<int>& ce, double t, double* slope) {
  double m = std::numeric_limits<double>::infinity(), sl = 0;
  for (int e : ce) {
    const double v = x.a[e] + t * x.c[e];
    if (v < m) {
      m = v;
      sl = x.c[e];
    }
  }
  if (slope) *slope = sl;
  return m;
}

// The t > 0 that maximises the concave piecewise-linear f(t) = min_e (a_e + t c_e): bisection on
// the sign of the active slope, on a log scale around the given t. Only a t that removes every
// tension edge is taken; otherwise the given one is kept (a rescaled shell that still needs
// tension would only change the forces).
double compressionStressScaleInverse(const ExactWeights& x, const std::vector<int>& ce, double t_given, double allowance) {
  double t = t_given;
  double lo = t_given * 1e-8, hi = t_given * 1e8, slope = 0;
  minDualLengthAt(x, ce, lo, &slope);
  if (slope <= 0) {
    t = lo;
  } else {
    minDualLengthAt(x, ce, hi, &slope);
    if (slope >= 0) {
      t = hi;
    } else {
      for (int k = 0; k < 200; ++k) {
        const double mid = std::sqrt(lo * hi);
        minDualLengthAt(x, ce, mid, &slope);
        (slope > 0 ? lo : hi) = mid;
        if (hi / lo - 1 < 1e-15) break;
      }
      t = minDualLengthAt(x, ce, lo, nullptr) > minDualLengthAt(x, ce, hi, nullptr) ? lo : hi;
    }
  }
  if (!(minDualLengthAt(x, ce, t, nullptr) >= -allowance)) t = t_given;
  return t;
}

// The QP: the closest equilibrium (least squares) among compression-only weights, from (wf, t).
// Updates wf and (with a free stress scale) t when Ipopt returns a finite point.
IpoptResult compressionQP(const ShellEquilibriumSystem& sys, const Eigen::SparseMatrix<double>& A,
                          const Eigen::VectorXd& rho_f, double t_given, double allowance,
                          const ShellEquilibriumOptions& options, Eigen::VectorXd& wf, double& t) {
  const int nf = sys.numFree();
  const std::vector<int>& ce = sys.constrainedEdges();
  const double rho_max = std::max(rho_f.cwiseAbs().maxCoeff(), 1e-300);
  const bool free_t = options.free_stress_scale;
  const int n = nf + (free_t ? 1 : 0);
  Eigen::SparseMatrix<double> M(nf, n);
  {
    std::vector<Eigen::Triplet<double>> tr;
    tr.reserve(A.nonZeros() + nf);
    for (int k = 0; k < A.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(A, k); it; ++it) tr.emplace_back(it.row(), it.col(), it.value());
    if (free_t)
      for (int r = 0; r < nf; ++r) tr.emplace_back(r, nf, -rho_f[r]);
    M.setFromTriplets(tr.begin(), tr.end());
  }
  const Eigen::VectorXd rhs = free_t ? Eigen::VectorXd(-sys.zeroWeightTerm()) : Eigen::VectorXd(t * rho_f - sys.zeroWeightTerm());
  ResidualObjective objective(M, rhs, rho_max);
  LinearConstraints lc;
  {
    const Eigen::SparseMatrix<double>& Jf = sys.dualLengthJacobianFree();
    Eigen::SparseMatrix<double, Eigen::RowMajor> Jr = Jf;
    std::vector<Eigen::Triplet<double>> tr;
    for (size_t k = 0; k < ce.size(); ++k)
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(Jr, ce[k]); it; ++it)
        tr.emplace_back(static_cast<int>(k), it.col(), it.value());
    lc.A.resize(static_cast<int>(ce.size()), n);
    lc.A.setFromTriplets(tr.begin(), tr.end());
    lc.lower.resize(static_cast<Eigen::Index>(ce.size()));
    lc.upper = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(ce.size()), std::numeric_limits<double>::infinity());
    // A small positive margin so that Ipopt's constraint tolerance cannot leave an edge just below 0.
    const double margin = 10 * allowance + 1e-12 * sys.planEdgeLengths().mean();
    for (size_t k = 0; k < ce.size(); ++k) lc.lower[static_cast<Eigen::Index>(k)] = margin - sys.dualLengthsAtZero()[ce[k]];
  }
  Eigen::VectorXd x0(n), xl, xu;
  x0.head(nf) = wf;
  if (free_t) {
    x0[nf] = t;
    xl = Eigen::VectorXd::Constant(n, -std::numeric_limits<double>::infinity());
    xu = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
    xl[nf] = 1e-8 * t_given;
  }
  const IpoptResult ir = solveWithIpopt(objective, lc, x0, xl, xu, options.ipopt);
  if (ir.x.size() == n && ir.x.allFinite()) {
    wf = ir.x.head(nf);
    if (free_t) t = ir.x[nf];
  }
  return ir;
}

}  // namespace

ShellEquilibriumWeights solveShellEquilibriumWeights(const TriMesh& shell, const std::vector<bool>& support,
                                                     const Eigen::VectorXd& loads, double stress_scale,
                                                     const ShellEquilibriumOptions& options) {
  options.validate();
  const Stopwatch watch;
  if (loads.size() != static_cast<Eigen::Index>(shell.n_vertices()))
    throw Error("shell equilibrium: " + std::to_string(loads.size()) + " loads for " +
                std::to_string(shell.n_vertices()) + " vertices");
  if (!(stress_scale > 0) || !std::isfinite(stress_scale))
    throw Error("shell equilibrium: the stress scale must be a positive number, not " + formatNumber(stress_scale));
  for (Eigen::Index v = 0; v < loads.size(); ++v)
    if (!std::isfinite(loads[v])) throw Error("shell equilibrium: the load of vertex " + std::to_string(v) + " is not a number");
  const ShellEquilibriumSystem sys(shell, support);
  const int nf = sys.numFree();
  Eigen::VectorXd rho_f(nf);
  for (int r = 0; r < nf; ++r) rho_f[r] = loads[sys.freeVertices()[r]];
  const double mean_edge = sys.planEdgeLengths().mean();
  const double allowance = tensionAllowance(mean_edge);
  const std::vector<int>& ce = sys.constrainedEdges();

  Eigen::SparseMatrix<double> A = sys.matrix();
  A.makeCompressed();
  const ExactWeights x = exactWeights(sys, A, rho_f);
  ShellEquilibriumWeights out;
  const double t_given = 1.0 / stress_scale;
  double t = t_given;
  out.solver = "lu";
  if (options.free_stress_scale && minDualLengthAt(x, ce, t_given, nullptr) < -allowance) {
    t = compressionStressScaleInverse(x, ce, t_given, allowance);
    if (t != t_given) out.solver = "lu+scale";
  }
  Eigen::VectorXd wf = x.w0 + t * x.w1;
  {
    const TensionEdges te = findTensionEdges(sys.edges(), x.a + t * x.c, support, mean_edge);
    out.exact_min_dual_length = te.min_dual_length;
    out.exact_tension_edges = static_cast<int>(te.edges.size());
  }
  if (out.exact_tension_edges > 0 && options.enforce_compression) {
    const IpoptResult ir = compressionQP(sys, A, rho_f, t_given, allowance, options, wf, t);
    out.ipopt_status = ir.status;
    out.ipopt_iterations = ir.iterations;
    out.solver = "ipopt";
    if (!ir.success) out.message = "Ipopt (compression-only weights) ended with " + std::string(toString(ir.status)) + "; ";
  }
  out.weights = sys.scatter(wf);
  out.stress_scale = 1.0 / t;
  out.dual_lengths = sys.dualLengths(out.weights);
  const TensionEdges te = findTensionEdges(sys.edges(), out.dual_lengths, support, mean_edge);
  out.min_dual_length = te.min_dual_length;
  out.tension_edges = static_cast<int>(te.edges.size());
  out.equilibrium_residual = sys.residual(out.weights, loads, out.stress_scale);
  out.exact = out.equilibrium_residual <= options.equilibrium_tolerance;
  out.compression_only = out.tension_edges == 0;
  out.converged = out.exact && out.compression_only;
  char line[400];
  std::snprintf(line, sizeof line,
                "%s: equilibrium residual %.2e, min dual length %.3e, %d tension edge(s), stress scale %.6g "
                "(exact weights: min dual length %.3e, %d tension edge(s))",
                out.solver.c_str(), out.equilibrium_residual, out.min_dual_length, out.tension_edges, out.stress_scale,
                out.exact_min_dual_length, out.exact_tension_edges);
  out.message += line;
  out.seconds = watch.seconds();
  return out;
}

SelfSupportingResult shellResultFromWeights(const TriMesh& shell, const std::vector<bool>& support,
                                            const Eigen::VectorXd& weights, const Eigen::VectorXd& loads,
                                            double s, double H, CompressionMethod method,
                                            const SelfSupportingOptions& options, bool require_compression,
                                            const ChainClosure* closure) {
  const int nv = static_cast<int>(shell.n_vertices());
  if (support.size() != shell.n_vertices() || weights.size() != nv || loads.size() != nv)
    throw Error("shellResultFromWeights: sizes do not match the shell's " + std::to_string(nv) + " vertices");
  const WeightedTriangulation wt(planOf(shell));
  SelfSupportingResult R;
  R.method = method;
  R.shell = shell;
  R.support = support;
  R.weights = weights;
  R.heights.resize(nv);
  for (auto v : shell.vertices()) R.heights[v.idx()] = shell.point(v)[2];
  R.loads = loads;
  R.H = H;
  R.stress_scale = s;
  R.targets = Eigen::VectorXd::Zero(nv);
  for (int v = 0; v < nv; ++v)
    if (!support[v] && H > 0) R.targets[v] = loads[v] / H;
  if (closure && closure->hasChains()) R.closure_lengths = closure->ghost(closure->space.coordinates(weights));
  computeShellFigures(wt, R, closure);
  const bool tension_fails = require_compression && R.tension_edges > 0;
  const bool balanced = R.equilibrium_residual <= options.equilibrium_tolerance;
  R.converged = balanced && !tension_fails;
  if (R.converged) {
    R.message = "in equilibrium (residual " + formatNumber(R.equilibrium_residual, 3) + "), " +
                (R.tension_edges ? std::to_string(R.tension_edges) + " tension edge(s)" : "compression-only");
  } else {
    std::string m;
    if (!balanced)
      m = "equilibrium residual " + formatNumber(R.equilibrium_residual, 3) + " exceeds " +
          formatNumber(options.equilibrium_tolerance, 3);
    if (tension_fails) m += (m.empty() ? "" : "; ") + std::to_string(R.tension_edges) + " edge(s) have negative dual lengths (tension)";
    R.message = m;
  }
  return R;
}

}  // namespace ff
