#include "formfinding/weights/compression_ipopt.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "formfinding/base/error.h"
#include "formfinding/base/error_translation.h"
#include "formfinding/base/format_number.h"
#include "formfinding/base/free_vertex_index.h"
#include "formfinding/weights/space_capacity.h"
#include "formfinding/weights/tension_rule.h"
#include "formfinding/weights/weight_space.h"

namespace ff {

void CompressionIpoptOptions::validate() const {
  if (!(min_dual_length >= 0) || !std::isfinite(min_dual_length))
    throw Error("ipopt: the minimum dual length must be a finite number >= 0");
  if (!(working_set_star > 0 && working_set_star < 1)) throw Error("ipopt: working_set_star must lie in (0, 1)");
  throwAsError([&] { ipopt.validate(); });
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The constraints of a compression solve in the scaled coordinates x = u / L^2 of the weight space
// (w = offset + L^2 B x; L the mean edge length): l*_e / L >= min_dual_length on edges with a free
// endpoint (a vertex with a row in B), where l* is the plan's dual length plus the extra term
// (affine in u), and Eq. 8 (optional). For WeightSpace::allBut and no extra term, the rows are those
// of the free weights (J B has J's entries at the free vertices).
class CompressionConstraints {
 public:
  CompressionConstraints(const WeightedTriangulation& wt, const WeightSpace& space, const ExtraDualLengths& extra,
                         const std::vector<bool>& has_row, const CompressionIpoptOptions& options)
      : wt_(wt), space_(space), extra_(extra), options_(options), L_(wt.edgeLengths().mean()), L2_(L_ * L_) {
    D_ = closedDualLengthJacobian(wt, space, extra);
    rows_of_basis_ = space.basis;
    l0_ = wt.dualLengths(space.offset);  // includes the held weights' contribution
    if (!extra.empty()) l0_ += extra.offset;
    for (int e = 0; e < wt.numEdges(); ++e)
      if (has_row[wt.edges()(e, 0)] || has_row[wt.edges()(e, 1)]) constrained_.push_back(e);
    // Round-off allowance of the constraints (the final check uses the same).
    tolerance_ = std::max(1e-12, 1e3 * options.ipopt.constraint_violation) * L_;
  }

  double meanEdgeLength() const { return L_; }
  double scale() const { return L2_; }
  double tolerance() const { return tolerance_; }
  const Eigen::VectorXd& dualLengthsAtOffset() const { return l0_; }
  const std::vector<int>& constrained() const { return constrained_; }  // edges with a free endpoint

  // The constrained dual lengths (#E) at weights w = the space's at scaled coordinates x.
  Eigen::VectorXd dualLengths(const Eigen::VectorXd& w, const Eigen::VectorXd& x) const {
    Eigen::VectorXd ls = wt_.dualLengths(w);
    addExtra(x, ls);
    return ls;
  }
  // Adds the extra term at scaled coordinates x to the plan's dual lengths ls (#E).
  void addExtra(const Eigen::VectorXd& x, Eigen::VectorXd& ls) const {
    if (!extra_.empty()) ls += extra_.offset + extra_.jacobian * (L2_ * x);
  }

  // The rows of the edges in `set`: first their l* bounds, then (with Eq. 8) their |w_i - w_j| bounds.
  LinearConstraints build(const std::vector<int>& set) const {
    const auto& E = wt_.edges();
    const auto& len = wt_.edgeLengths();
    const int m_l = static_cast<int>(set.size());
    const int m = m_l * (options_.dual_metric ? 2 : 1);
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(6 * m_l + 2 * m_l);
    LinearConstraints lc;
    lc.lower.resize(m);
    lc.upper.resize(m);
    using RowIterator = Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator;
    for (int r = 0; r < m_l; ++r) {
      const int e = set[r];
      // l*_e / L = l0_e / L + sum_k D_ek L x_k  (l0 holds the space's offset and the extra offset)
      for (RowIterator it(D_, e); it; ++it) trip.emplace_back(r, it.col(), it.value() * L_);
      lc.lower[r] = options_.min_dual_length - l0_[e] / L_;
      lc.upper[r] = kInf;
    }
    if (options_.dual_metric)
      for (int r = 0; r < m_l; ++r) {
        const int e = set[r], i = E(e, 0), j = E(e, 1);
        // -l^2 <= w_i - w_j <= l^2 in units of L^2
        double offset = 0;
        for (RowIterator it(rows_of_basis_, i); it; ++it) trip.emplace_back(m_l + r, it.col(), it.value());
        offset += space_.offset[i] / L2_;
        for (RowIterator it(rows_of_basis_, j); it; ++it) trip.emplace_back(m_l + r, it.col(), -it.value());
        offset -= space_.offset[j] / L2_;
        const double bound = len[e] * len[e] / L2_;
        lc.lower[m_l + r] = -bound - offset;
        lc.upper[m_l + r] = bound - offset;
      }
    lc.A.resize(m, space_.numUnknowns());
    lc.A.setFromTriplets(trip.begin(), trip.end());
    return lc;
  }

  // An edge is "near" when its constraint could be active: l*/l below the working-set threshold,
  // or (with Eq. 8) |w_i - w_j| above (1 - threshold) l^2.
  bool near(int e, const Eigen::VectorXd& w, const Eigen::VectorXd& ls) const {
    const double tau = options_.working_set ? options_.working_set_star : kInf;
    const auto& len = wt_.edgeLengths();
    if (ls[e] / len[e] < tau) return true;
    return options_.dual_metric && std::abs(w[wt_.edges()(e, 0)] - w[wt_.edges()(e, 1)]) > (1 - tau) * len[e] * len[e];
  }
  bool violated(int e, const Eigen::VectorXd& w, const Eigen::VectorXd& ls) const {
    const auto& len = wt_.edgeLengths();
    if (ls[e] < options_.min_dual_length * L_ - tolerance_) return true;
    return options_.dual_metric && std::abs(w[wt_.edges()(e, 0)] - w[wt_.edges()(e, 1)]) > len[e] * len[e] + tolerance_ * L_;
  }

 private:
  const WeightedTriangulation& wt_;
  const WeightSpace& space_;
  const ExtraDualLengths& extra_;
  const CompressionIpoptOptions& options_;
  double L_, L2_, tolerance_ = 0;
  Eigen::SparseMatrix<double, Eigen::RowMajor> D_;              // d l* / d u (#E x #U)
  Eigen::SparseMatrix<double, Eigen::RowMajor> rows_of_basis_;  // B by rows
  Eigen::VectorXd l0_;
  std::vector<int> constrained_;
};

// The edges whose constraints Ipopt sees.
class WorkingSet {
 public:
  explicit WorkingSet(int num_edges) : in_(static_cast<size_t>(num_edges), 0) {}
  bool contains(int e) const { return in_[e] != 0; }
  void add(int e) {
    if (in_[e]) return;
    in_[e] = 1;
    edges_.push_back(e);
  }
  const std::vector<int>& edges() const { return edges_; }
  int size() const { return static_cast<int>(edges_.size()); }

 private:
  std::vector<char> in_;
  std::vector<int> edges_;
};

// A relaxed round has run away when C fell below its start by this many |C(start)|.
constexpr double kRunaway = 4;

struct Rounds {
  IpoptResult last;  // the last round's Ipopt result
  int iterations = 0, rounds = 0;
  double seconds = 0;
};

// Ipopt on the working set, grown until the solution satisfies every left-out constraint.
Rounds solveInRounds(SpaceCapacity& objective, const CompressionConstraints& cons,
                     WorkingSet& set, Eigen::VectorXd x, const CompressionIpoptOptions& options,
                     const IpoptProgress& progress) {
  const std::vector<int>& constrained = cons.constrained();
  Rounds out;
  for (;;) {
    ++out.rounds;
    const LinearConstraints lc = cons.build(set.edges());
    const bool relaxed = set.size() < static_cast<int>(constrained.size());
    // Without the left-out constraints C (a cubic) can be unbounded below: Ipopt then runs off to
    // |w| ~ 1e15 and C ~ -1e44 over a thousand iterations (random-point plans). A relaxed round
    // whose C falls below its start by more than kRunaway times |C(start)| is stopped at once:
    // a real optimum lies near the start on C's own scale (mesh area x edge length^2).
    bool ran_away = false;
    double f_start = 0;
    IpoptProgress watched = progress;
    if (relaxed)
      watched = [&](const IpoptIterate& it) {
        if (it.iteration == 0) f_start = it.value;
        if (it.value < f_start - kRunaway * std::abs(f_start)) ran_away = true;
        return !ran_away && (!progress || progress(it));
      };
    out.last = solveWithIpopt(objective, lc, x, {}, {}, options.ipopt, watched);
    const IpoptResult& ir = out.last;
    out.iterations += ir.iterations;
    out.seconds += ir.seconds;
    if (relaxed && !ir.success && (ran_away || ir.status != IpoptStatus::UserRequestedStop)) {
      // Solve again with every constraint, from the last good point (x is only updated on success).
      for (int e : constrained) set.add(e);
      continue;
    }
    if (!ir.success) break;
    x = ir.x;
    const Eigen::VectorXd& w = objective.expand(x);
    const Eigen::VectorXd ls = cons.dualLengths(w, x);
    // x minimises C over a superset of the feasible set; if it satisfies every left-out
    // constraint it is the full problem's minimiser and no further round is needed. Otherwise
    // add every near edge (not only the violated ones) so that few rounds follow.
    bool any_violated = false;
    for (int e : constrained)
      if (!set.contains(e) && cons.violated(e, w, ls)) {
        any_violated = true;
        break;
      }
    if (!any_violated || out.rounds >= 50) break;
    for (int e : constrained)
      if (!set.contains(e) && cons.near(e, w, ls)) set.add(e);
  }
  return out;
}

// The figures of the returned weights: min dual length, active constraints, capacity error (over the
// vertices with a column of their own), empty cells (over the vertices with a row).
void measure(const WeightedTriangulation& wt, const Eigen::VectorXd& targets, const std::vector<bool>& has_row,
             const std::vector<bool>& own_column, const CompressionConstraints& cons, const Eigen::VectorXd& x,
             const CompressionIpoptOptions& options, CompressionIpoptResult& result) {
  Eigen::VectorXd ls, areas;
  wt.dualLengthsAndAreas(result.weights, ls, areas);
  cons.addExtra(x, ls);
  result.min_dual_length = kInf;
  for (int e : cons.constrained()) {
    result.min_dual_length = std::min(result.min_dual_length, ls[e]);
    if (ls[e] <= (options.min_dual_length + 1e-9) * cons.meanEdgeLength()) ++result.active_constraints;
  }
  if (cons.constrained().empty()) result.min_dual_length = 0;
  double target_scale = 0;
  const int nv = wt.numVertices();
  for (int v = 0; v < nv; ++v)
    if (has_row[v]) target_scale = std::max(target_scale, std::abs(targets[v]));
  // A vertex's diamonds: the sum over its edges of 1/4 l_e max(l*_e, 0), half of each edge's
  // diamond (the quadrilateral of the edge and its dual). It is the dual cell's area at w = 0 and,
  // unlike the plan's a* (open at a free chain's vertices), it is 0 only when q = 0 on every edge.
  Eigen::VectorXd diamonds = Eigen::VectorXd::Zero(nv);
  const auto& E = wt.edges();
  const auto& len = wt.edgeLengths();
  for (int e = 0; e < wt.numEdges(); ++e) {
    const double d = 0.25 * len[e] * std::max(ls[e], 0.0);
    diamonds[E(e, 0)] += d;
    diamonds[E(e, 1)] += d;
  }
  for (int v = 0; v < nv; ++v) {
    if (!has_row[v]) continue;
    if (own_column[v])
      result.max_rel_area_error =
          std::max(result.max_rel_area_error, std::abs(areas[v] - targets[v]) / std::max(std::abs(targets[v]), 1e-300));
    // An empty dual cell cannot carry its load: q = 0 on all its edges, the heights blow up.
    if (targets[v] > kEmptyCell * target_scale && diamonds[v] <= kEmptyCell * targets[v]) ++result.empty_cells;
  }
}

// Why a solve that did not succeed failed: the failure and its one-line message. If no weights
// make every dual length positive, nothing Ipopt can do helps: say so. The LP has every edge's
// constraint (no working set), so on a large plan it could cost more than the failed solve: its
// CPU time is capped at that of the failed solve (at least 10 s), and an LP that did not finish
// explains nothing.
// The LP runs only on a space of free weights without an extra term (lp_fixed non-empty: the held vertices).
void explainFailure(const WeightedTriangulation& wt, const WeightSpace& space, const ExtraDualLengths& extra,
                    const IpoptResult& ir, double seconds, CompressionIpoptResult& result) {
  const CompressionFeasibility feasible = compressionFeasibilityInSpace(wt, space, extra, std::max(10.0, seconds));
  if (feasible.solved) result.feasibility = feasible.t_max;
  const std::string status = toString(ir.status);
  const std::string capacity_error = formatNumber(result.max_rel_area_error);
  const std::string min_dual_length = formatNumber(result.min_dual_length);
  if (feasible.solved && feasible.t_max <= kEmptyCell) {
    result.failure = CompressionIpoptFailure::NotRegular;
    result.message = "the plan is not a regular triangulation for these supports (no weights make every dual length "
                     "positive: the best min dual length / edge length is " +
                     formatNumber(feasible.t_max) + ") and Ipopt found no compression-only weights that carry every load (" +
                     status + ", " + std::to_string(result.empty_cells) + " empty dual cells, min dual length " +
                     min_dual_length +
                     "); use method \"flips\" (it flips edges until every dual length is positive) or re-mesh the plan "
                     "(formfind mesh-plan)";
  } else if (!ir.success) {
    result.failure = CompressionIpoptFailure::IpoptFailed;
    result.message = "Ipopt failed with status " + status + " after " + std::to_string(ir.iterations) +
                     " iterations (capacity error " + capacity_error + ", min dual length " + min_dual_length;
    if (feasible.solved)
      result.message += ", although weights with every dual length >= " + formatNumber(feasible.t_max) +
                        " x its edge length exist";
    result.message += ")";
  } else if (result.empty_cells > 0) {
    result.failure = CompressionIpoptFailure::EmptyCells;
    result.message = "Ipopt's optimum (" + status + ") leaves " + std::to_string(result.empty_cells) +
                     " loaded vertices with an empty dual cell, which cannot carry their load (capacity error " +
                     capacity_error + ")";
  } else {
    result.failure = CompressionIpoptFailure::Tension;
    result.message = "Ipopt reported " + status + " but a dual length is " + min_dual_length +
                     " < 0: the shell would have a tension member";
  }
}

}  // namespace

CompressionIpoptResult solveCompressionIpoptInSpace(const WeightedTriangulation& wt, const Eigen::VectorXd& targets,
                                                    const WeightSpace& space, const ExtraDualLengths& extra,
                                                    const Eigen::VectorXd& u0, const CompressionIpoptOptions& options,
                                                    const IpoptProgress& progress) {
  options.validate();
  const int nv = wt.numVertices(), n = space.numUnknowns();
  if (targets.size() != nv || space.numVertices() != nv)
    throw Error("ipopt: targets and the weight space need one entry per vertex (" + std::to_string(nv) + ")");
  if (u0.size() != n)
    throw Error("ipopt: " + std::to_string(u0.size()) + " start coordinates for a space of " + std::to_string(n));
  checkExtraDualLengths(wt, space, extra, "ipopt");
  if (n == 0) throw Error("ipopt: every vertex is fixed, there is nothing to solve");
  std::vector<bool> has_row, own_column;
  space.vertexRoles(has_row, own_column);
  for (int v = 0; v < nv; ++v)
    if (has_row[v] && !std::isfinite(targets[v]))
      throw Error("ipopt: the target area of vertex " + std::to_string(v) + " is not a number");

  const CompressionConstraints cons(wt, space, extra, has_row, options);
  const double L2 = cons.scale();
  const Eigen::VectorXd w_start = space.weights(u0);
  const Eigen::VectorXd x = u0 / L2;
  SpaceCapacity objective(wt, targets, space, L2);
  WorkingSet set(wt.numEdges());
  {
    const Eigen::VectorXd ls_start = cons.dualLengths(w_start, x);
    for (int e : cons.constrained())
      if (cons.near(e, w_start, ls_start) || cons.near(e, space.offset, cons.dualLengthsAtOffset())) set.add(e);
  }
  const Rounds rounds = solveInRounds(objective, cons, set, x, options, progress);
  const IpoptResult& ir = rounds.last;

  CompressionIpoptResult result;
  result.status = ir.status;
  result.iterations = rounds.iterations;
  result.seconds = rounds.seconds;
  result.rounds = rounds.rounds;
  result.working_set = set.size();
  result.weights = objective.expand(ir.x);
  result.coordinates = L2 * ir.x;
  measure(wt, targets, has_row, own_column, cons, ir.x, options, result);
  if (ir.success && !isNegativeDualLength(result.min_dual_length, tensionAllowance(cons.meanEdgeLength())) &&
      result.empty_cells == 0) {
    result.success = true;
    return result;
  }
  if (ir.status == IpoptStatus::UserRequestedStop) {
    result.failure = CompressionIpoptFailure::Cancelled;
    result.message = "Ipopt stopped by the user";
    return result;
  }
  explainFailure(wt, space, extra, ir, rounds.seconds, result);
  return result;
}

CompressionIpoptResult solveCompressionIpopt(const WeightedTriangulation& wt, const Eigen::VectorXd& targets,
                                             const std::vector<bool>& fixed, const Eigen::VectorXd& fixed_weights,
                                             const Eigen::VectorXd& initial, const CompressionIpoptOptions& options,
                                             const IpoptProgress& progress) {
  options.validate();
  const int nv = wt.numVertices();
  if (targets.size() != nv || static_cast<int>(fixed.size()) != nv)
    throw Error("ipopt: targets and fixed flags need one entry per vertex (" + std::to_string(nv) + ")");
  if ((fixed_weights.size() && fixed_weights.size() != nv) || (initial.size() && initial.size() != nv))
    throw Error("ipopt: weights need one entry per vertex (" + std::to_string(nv) + ")");
  Eigen::VectorXd base = fixed_weights.size() ? fixed_weights : Eigen::VectorXd::Zero(nv);
  const FreeVertexIndex index(fixed);
  for (int v : index.vertex_of) base[v] = 0;  // base carries only the fixed weights
  const WeightSpace space = WeightSpace::allBut(fixed, base);  // unknowns in the order of index
  Eigen::VectorXd u0(index.size());
  for (int r = 0; r < index.size(); ++r) u0[r] = initial.size() ? initial[index.vertex_of[r]] : 0.0;
  return solveCompressionIpoptInSpace(wt, targets, space, {}, u0, options, progress);
}

}  // namespace ff
