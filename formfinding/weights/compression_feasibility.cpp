#include "formfinding/weights/compression_feasibility.h"

#include <algorithm>
#include <limits>

#include "formfinding/base/error.h"
#include "solver/ipopt_problem.h"

namespace ff {
namespace {

// f(w, t) = -t: linear, so the Hessian is the empty n x n matrix.
class MaximiseLast : public IpoptObjective {
 public:
  explicit MaximiseLast(int n) : n_(n) {}
  double value(const Eigen::VectorXd& x) override { return -x[n_ - 1]; }
  void gradient(const Eigen::VectorXd&, Eigen::VectorXd& g) override {
    g = Eigen::VectorXd::Zero(n_);
    g[n_ - 1] = -1;
  }
  void hessian(const Eigen::VectorXd&, Eigen::SparseMatrix<double>& H) override { H.resize(n_, n_); }

 private:
  int n_;
};

}  // namespace

CompressionFeasibility compressionFeasibility(const WeightedTriangulation& wt, const std::vector<bool>& fixed,
                                              const Eigen::VectorXd& fixed_weights, double max_seconds) {
  const int nv = wt.numVertices();
  if (static_cast<int>(fixed.size()) != nv || (fixed_weights.size() && fixed_weights.size() != nv))
    throw Error("compression feasibility: fixed flags and weights need one entry per vertex (" + std::to_string(nv) + ")");
  Eigen::VectorXd base = fixed_weights.size() ? fixed_weights : Eigen::VectorXd::Zero(nv);
  for (int v = 0; v < nv; ++v)
    if (!fixed[v]) base[v] = 0;  // base carries only the fixed weights
  return compressionFeasibilityInSpace(wt, WeightSpace::allBut(fixed, base), {}, max_seconds);
}

CompressionFeasibility compressionFeasibilityInSpace(const WeightedTriangulation& wt, const WeightSpace& space,
                                                     const ExtraDualLengths& extra, double max_seconds) {
  const int nv = wt.numVertices(), n = space.numUnknowns();
  if (space.numVertices() != nv)
    throw Error("compression feasibility: the weight space needs one entry per vertex (" + std::to_string(nv) + ")");
  if (n == 0) throw Error("compression feasibility: every vertex is fixed");
  checkExtraDualLengths(wt, space, extra, "compression feasibility");
  std::vector<bool> has_row, own;
  space.vertexRoles(has_row, own);
  const auto& E = wt.edges();
  std::vector<int> constrained;  // the edges with a vertex whose weight the space moves
  for (int e = 0; e < wt.numEdges(); ++e)
    if (has_row[E(e, 0)] || has_row[E(e, 1)]) constrained.push_back(e);

  // Unknowns x = (u / L^2, t): every row reads l*_e / L - t l_e / L >= -l*_e(offset) / L, with l*
  // the closed dual lengths.
  const double L = wt.edgeLengths().mean();
  const Eigen::SparseMatrix<double, Eigen::RowMajor> D = closedDualLengthJacobian(wt, space, extra);
  Eigen::VectorXd l0 = wt.dualLengths(space.offset);
  if (!extra.empty()) l0 += extra.offset;
  std::vector<Eigen::Triplet<double>> trip;
  std::vector<double> lower;
  int rows = 0;
  for (int e : constrained) {
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(D, e); it; ++it)
      trip.emplace_back(rows, static_cast<int>(it.col()), it.value() * L);
    trip.emplace_back(rows, n, -wt.edgeLengths()[e] / L);
    lower.push_back(-l0[e] / L);
    ++rows;
  }
  const double inf = std::numeric_limits<double>::infinity();
  LinearConstraints lc;
  lc.A.resize(rows, n + 1);
  lc.A.setFromTriplets(trip.begin(), trip.end());
  lc.lower = Eigen::Map<const Eigen::VectorXd>(lower.data(), rows);
  lc.upper = Eigen::VectorXd::Constant(rows, inf);
  Eigen::VectorXd x_lower = Eigen::VectorXd::Constant(n + 1, -inf), x_upper = Eigen::VectorXd::Constant(n + 1, inf);
  x_upper[n] = 1;
  // Start at u = 0 with t = the u = 0 margin (feasible, so Ipopt starts on the constraint set).
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(n + 1);
  x0[n] = 1;
  for (int e : constrained) x0[n] = std::min(x0[n], l0[e] / wt.edgeLengths()[e]);
  MaximiseLast objective(n + 1);
  IpoptOptions o;
  o.tolerance = 1e-9;
  o.constraint_violation = 1e-12;
  o.max_seconds = max_seconds;
  const IpoptResult ir = solveWithIpopt(objective, lc, x0, x_lower, x_upper, o);

  CompressionFeasibility result;
  result.solved = ir.success;
  result.status = ir.status;
  const Eigen::VectorXd& x = ir.x.size() == n + 1 ? ir.x : x0;
  const Eigen::VectorXd u = L * L * x.head(n);
  result.weights = space.weights(u);
  // Measured, not Ipopt's t: the minimum over the constrained edges at the returned weights.
  Eigen::VectorXd ls = wt.dualLengths(result.weights);
  if (!extra.empty()) ls += extra.offset + extra.jacobian * u;
  result.t_max = 1;
  for (int e : constrained) result.t_max = std::min(result.t_max, ls[e] / wt.edgeLengths()[e]);
  return result;
}

}  // namespace ff
