#include "formfinding/weights/compression_feasibility.h"

#include <algorithm>
#include <limits>

#include "formfinding/base/error.h"
#include "formfinding/base/free_vertex_index.h"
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
  const FreeVertexIndex index(fixed);
  const std::vector<int>& unknown = index.unknown;
  const std::vector<int>& vertex_of = index.vertex_of;
  for (int v : vertex_of) base[v] = 0;  // base carries only the fixed weights
  const int n = index.size();
  if (n == 0) throw Error("compression feasibility: every vertex is fixed");

  // Unknowns x = (w_F / L^2, t): every row reads l*_e / L - t l_e / L >= -l*_e(base) / L.
  const double L = wt.edgeLengths().mean();
  const Eigen::SparseMatrix<double, Eigen::RowMajor> J = wt.dualLengthJacobian();
  const Eigen::VectorXd l0 = wt.dualLengths(base);
  const auto& E = wt.edges();
  std::vector<Eigen::Triplet<double>> trip;
  std::vector<double> lower;
  int rows = 0;
  for (int e = 0; e < wt.numEdges(); ++e) {
    if (fixed[E(e, 0)] && fixed[E(e, 1)]) continue;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(J, e); it; ++it)
      if (unknown[it.col()] >= 0) trip.emplace_back(rows, unknown[it.col()], it.value() * L);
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
  // Start at w = 0 with t = the w = 0 margin (feasible, so Ipopt starts on the constraint set).
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(n + 1);
  x0[n] = 1;
  for (int e = 0; e < wt.numEdges(); ++e)
    if (!(fixed[E(e, 0)] && fixed[E(e, 1)])) x0[n] = std::min(x0[n], l0[e] / wt.edgeLengths()[e]);
  MaximiseLast objective(n + 1);
  IpoptOptions o;
  o.tolerance = 1e-9;
  o.constraint_violation = 1e-12;
  o.max_seconds = max_seconds;
  const IpoptResult ir = solveWithIpopt(objective, lc, x0, x_lower, x_upper, o);

  CompressionFeasibility result;
  result.solved = ir.success;
  result.status = ir.status;
  result.weights = base;
  const Eigen::VectorXd& x = ir.x.size() == n + 1 ? ir.x : x0;
  for (int r = 0; r < n; ++r) result.weights[vertex_of[r]] = L * L * x[r];
  // Measured, not Ipopt's t: the minimum over the constrained edges at the returned weights.
  const Eigen::VectorXd ls = wt.dualLengths(result.weights);
  result.t_max = 1;
  for (int e = 0; e < wt.numEdges(); ++e)
    if (!(fixed[E(e, 0)] && fixed[E(e, 1)])) result.t_max = std::min(result.t_max, ls[e] / wt.edgeLengths()[e]);
  return result;
}

}  // namespace ff
