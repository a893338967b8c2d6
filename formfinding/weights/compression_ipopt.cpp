#include "formfinding/weights/compression_ipopt.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "formfinding/weights/capacity_energy.h"
#include "formfinding/base/error.h"
#include "formfinding/base/free_vertex_index.h"
#include "formfinding/mesh/laplacian.h"

namespace ff {

void CompressionIpoptOptions::validate() const {
  if (!(min_dual_length >= 0) || !std::isfinite(min_dual_length))
    throw Error("ipopt: the minimum dual length must be a finite number >= 0");
  if (!(working_set_star > 0 && working_set_star < 1)) throw Error("ipopt: working_set_star must lie in (0, 1)");
  try {
    ipopt.validate();
  } catch (const std::invalid_argument& e) {
    throw Error(e.what());
  }
}

namespace {

// f(x) = C(w) / L^4 with w_F = L^2 x: gradient (a* - target) / L^2, Hessian 1/2 Delta^w_FF.
class ScaledCapacity : public IpoptObjective {
 public:
  ScaledCapacity(const WeightedTriangulation& wt, const Eigen::VectorXd& targets, const std::vector<int>& unknown,
                 const std::vector<int>& vertex_of, Eigen::VectorXd base, double L2)
      : energy_(wt, targets), wt_(wt), targets_(targets), vertex_of_(vertex_of), w_(std::move(base)), L2_(L2),
        assembler_(wt.edges(), unknown) {}

  const Eigen::VectorXd& expand(const Eigen::VectorXd& x) {
    for (size_t r = 0; r < vertex_of_.size(); ++r) w_[vertex_of_[r]] = L2_ * x[r];
    return w_;
  }
  double value(const Eigen::VectorXd& x) override { return energy_.value(expand(x)) / (L2_ * L2_); }
  void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) override {
    wt_.dualLengthsAndAreas(expand(x), ls_, areas_);
    g.resize(vertex_of_.size());
    for (size_t r = 0; r < vertex_of_.size(); ++r) g[r] = (areas_[vertex_of_[r]] - targets_[vertex_of_[r]]) / L2_;
  }
  void hessian(const Eigen::VectorXd& x, Eigen::SparseMatrix<double>& H) override {
    wt_.dualLengthsAndAreas(expand(x), ls_, areas_);
    assembler_.assemble(ls_.cwiseQuotient(wt_.edgeLengths()), H, 0.5);
  }

 private:
  CapacityEnergy energy_;
  const WeightedTriangulation& wt_;
  const Eigen::VectorXd& targets_;
  const std::vector<int>& vertex_of_;
  Eigen::VectorXd w_;
  double L2_;
  LaplacianAssembler assembler_;
  Eigen::VectorXd ls_, areas_;
};

}  // namespace

CompressionIpoptResult solveCompressionIpopt(const WeightedTriangulation& wt, const Eigen::VectorXd& targets,
                                             const std::vector<bool>& fixed, const Eigen::VectorXd& fixed_weights,
                                             const Eigen::VectorXd& initial, const CompressionIpoptOptions& options,
                                             const IpoptProgress& progress) {
  options.validate();
  const int nv = wt.numVertices(), ne = wt.numEdges();
  if (targets.size() != nv || static_cast<int>(fixed.size()) != nv)
    throw Error("ipopt: targets and fixed flags need one entry per vertex (" + std::to_string(nv) + ")");
  if ((fixed_weights.size() && fixed_weights.size() != nv) || (initial.size() && initial.size() != nv))
    throw Error("ipopt: weights need one entry per vertex (" + std::to_string(nv) + ")");
  Eigen::VectorXd base = fixed_weights.size() ? fixed_weights : Eigen::VectorXd::Zero(nv);
  const FreeVertexIndex index(fixed);
  const std::vector<int>& unknown = index.unknown;
  const std::vector<int>& vertex_of = index.vertex_of;
  for (int v : vertex_of) {
    if (!std::isfinite(targets[v])) throw Error("ipopt: the target area of vertex " + std::to_string(v) + " is not a number");
    base[v] = 0;  // base carries only the fixed weights
  }
  const int n = index.size();
  if (n == 0) throw Error("ipopt: every vertex is fixed, there is nothing to solve");

  const double L = wt.edgeLengths().mean(), L2 = L * L;
  // l*(w) = l*(0) + J w: rows for edges with a free endpoint, columns of the free vertices.
  const Eigen::SparseMatrix<double, Eigen::RowMajor> J = wt.dualLengthJacobian();
  const Eigen::VectorXd l0 = wt.dualLengths(base);  // includes the fixed weights' contribution
  const auto& E = wt.edges();
  const auto& len = wt.edgeLengths();
  std::vector<int> constrained;
  for (int e = 0; e < ne; ++e)
    if (!fixed[E(e, 0)] || !fixed[E(e, 1)]) constrained.push_back(e);
  const double inf = std::numeric_limits<double>::infinity();

  // Constraints of the edges in `set`: l*_e / L >= min_dual_length, then Eq. 8 (optional).
  auto buildConstraints = [&](const std::vector<int>& set) {
    const int m_l = static_cast<int>(set.size());
    const int m = m_l * (options.dual_metric ? 2 : 1);
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(6 * m_l + 2 * m_l);
    LinearConstraints lc;
    lc.lower.resize(m);
    lc.upper.resize(m);
    for (int r = 0; r < m_l; ++r) {
      const int e = set[r];
      // l*_e(w) / L = l0_e / L + sum_F J_ev L x_v  (base holds the fixed weights, zero at free ones)
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(J, e); it; ++it)
        if (unknown[it.col()] >= 0) trip.emplace_back(r, unknown[it.col()], it.value() * L);
      lc.lower[r] = options.min_dual_length - l0[e] / L;
      lc.upper[r] = inf;
    }
    if (options.dual_metric)
      for (int r = 0; r < m_l; ++r) {
        const int e = set[r], i = E(e, 0), j = E(e, 1);
        // -l^2 <= w_i - w_j <= l^2 in units of L^2
        double offset = 0;
        if (unknown[i] >= 0) trip.emplace_back(m_l + r, unknown[i], 1.0); else offset += base[i] / L2;
        if (unknown[j] >= 0) trip.emplace_back(m_l + r, unknown[j], -1.0); else offset -= base[j] / L2;
        const double bound = len[e] * len[e] / L2;
        lc.lower[m_l + r] = -bound - offset;
        lc.upper[m_l + r] = bound - offset;
      }
    lc.A.resize(m, n);
    lc.A.setFromTriplets(trip.begin(), trip.end());
    return lc;
  };
  // An edge is "near" when its constraint could be active: l*/l below the working-set threshold,
  // or (with Eq. 8) |w_i - w_j| above (1 - threshold) l^2.
  const double tau = options.working_set ? options.working_set_star : inf;
  auto near = [&](int e, const Eigen::VectorXd& w, const Eigen::VectorXd& ls) {
    if (ls[e] / len[e] < tau) return true;
    return options.dual_metric && std::abs(w[E(e, 0)] - w[E(e, 1)]) > (1 - tau) * len[e] * len[e];
  };

  // Round-off allowance of the constraints (the final check uses the same).
  const double tolerance = std::max(1e-12, 1e3 * options.ipopt.constraint_violation) * L;
  auto violated = [&](int e, const Eigen::VectorXd& w, const Eigen::VectorXd& ls) {
    if (ls[e] < options.min_dual_length * L - tolerance) return true;
    return options.dual_metric && std::abs(w[E(e, 0)] - w[E(e, 1)]) > len[e] * len[e] + tolerance * L;
  };

  Eigen::VectorXd w_start = initial.size() ? initial : base;
  for (int v = 0; v < nv; ++v)
    if (fixed[v]) w_start[v] = base[v];  // fixed weights always win
  Eigen::VectorXd x(n);
  for (int r = 0; r < n; ++r) x[r] = w_start[vertex_of[r]] / L2;
  ScaledCapacity objective(wt, targets, unknown, vertex_of, base, L2);
  std::vector<char> in_set(ne, 0);
  std::vector<int> set;
  {
    const Eigen::VectorXd ls_start = wt.dualLengths(w_start);
    for (int e : constrained)
      if (near(e, w_start, ls_start) || near(e, base, l0)) {
        in_set[e] = 1;
        set.push_back(e);
      }
  }
  IpoptResult ir;
  int total_iterations = 0, rounds = 0;
  double seconds = 0;
  for (;;) {
    ++rounds;
    const LinearConstraints lc = buildConstraints(set);
    ir = solveWithIpopt(objective, lc, x, {}, {}, options.ipopt, progress);
    total_iterations += ir.iterations;
    seconds += ir.seconds;
    if (!ir.success && set.size() < constrained.size() && ir.status != "User_Requested_Stop") {
      // Without the left-out constraints C (a cubic) can be unbounded below: Ipopt then runs off
      // to |w| ~ 1e15 (measured with working_set_star 0.05 on the obtuse plan with a hole). Solve
      // again with every constraint, from the last good point (x is only updated on success).
      for (int e : constrained)
        if (!in_set[e]) {
          in_set[e] = 1;
          set.push_back(e);
        }
      continue;
    }
    if (!ir.success) break;
    x = ir.x;
    const Eigen::VectorXd& w = objective.expand(x);
    const Eigen::VectorXd ls = wt.dualLengths(w);
    // x minimises C over a superset of the feasible set; if it satisfies every left-out
    // constraint it is the full problem's minimiser and no further round is needed. Otherwise
    // add every near edge (not only the violated ones) so that few rounds follow.
    bool any_violated = false;
    for (int e : constrained)
      if (!in_set[e] && violated(e, w, ls)) {
        any_violated = true;
        break;
      }
    if (!any_violated || rounds >= 50) break;
    for (int e : constrained)
      if (!in_set[e] && near(e, w, ls)) {
        in_set[e] = 1;
        set.push_back(e);
      }
  }

  CompressionIpoptResult result;
  result.status = ir.status;
  result.iterations = total_iterations;
  result.seconds = seconds;
  result.rounds = rounds;
  result.working_set = static_cast<int>(set.size());
  result.weights = objective.expand(ir.x);
  Eigen::VectorXd ls, areas;
  wt.dualLengthsAndAreas(result.weights, ls, areas);
  result.min_dual_length = inf;
  for (int e : constrained) {
    result.min_dual_length = std::min(result.min_dual_length, ls[e]);
    if (ls[e] <= (options.min_dual_length + 1e-9) * L) ++result.active_constraints;
  }
  if (constrained.empty()) result.min_dual_length = 0;
  double target_scale = 0;
  for (int v : vertex_of) target_scale = std::max(target_scale, std::abs(targets[v]));
  for (int v : vertex_of) {
    result.max_rel_area_error =
        std::max(result.max_rel_area_error, std::abs(areas[v] - targets[v]) / std::max(std::abs(targets[v]), 1e-300));
    // An empty dual cell cannot carry its load: q = 0 on all its edges, the heights blow up.
    if (targets[v] > kEmptyCell * target_scale && areas[v] <= kEmptyCell * targets[v]) ++result.empty_cells;
  }
  if (ir.success && result.min_dual_length >= -tolerance && result.empty_cells == 0) {
    result.success = true;
    return result;
  }
  if (ir.status == "User_Requested_Stop") {
    result.message = "Ipopt stopped by the user";
    return result;
  }
  std::ostringstream msg;
  // Why? If no weights make every dual length positive, nothing Ipopt can do helps: say so. The
  // LP has every edge's constraint (no working set), so on a large plan it could cost more than
  // the failed solve: its CPU time is capped at that of the failed solve (at least 10 s), and an
  // LP that did not finish explains nothing.
  const CompressionFeasibility feasible = compressionFeasibility(wt, fixed, base, std::max(10.0, seconds));
  if (feasible.solved) result.feasibility = feasible.t_max;
  if (feasible.solved && feasible.t_max <= kEmptyCell) {
    msg << "the plan is not a regular triangulation for these supports (no weights make every dual length "
           "positive: the best min dual length / edge length is "
        << feasible.t_max << ") and Ipopt found no compression-only weights that carry every load (" << ir.status
        << ", " << result.empty_cells << " empty dual cells, min dual length " << result.min_dual_length
        << "); use method \"flips\" (it flips edges until every dual length is positive) or re-mesh the plan "
           "(formfind mesh-plan)";
  } else if (!ir.success) {
    msg << "Ipopt failed with status " << ir.status << " after " << ir.iterations << " iterations (capacity error "
        << result.max_rel_area_error << ", min dual length " << result.min_dual_length;
    if (feasible.solved)
      msg << ", although weights with every dual length >= " << feasible.t_max << " x its edge length exist";
    msg << ")";
  } else if (result.empty_cells > 0) {
    msg << "Ipopt's optimum (" << ir.status << ") leaves " << result.empty_cells
        << " loaded vertices with an empty dual cell, which cannot carry their load (capacity error "
        << result.max_rel_area_error << ")";
  } else {
    msg << "Ipopt reported " << ir.status << " but a dual length is " << result.min_dual_length
        << " < 0: the shell would have a tension member";
  }
  result.message = msg.str();
  return result;
}

}  // namespace ff
