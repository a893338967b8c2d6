#include "formfinding/shell/self_supporting.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "formfinding/base/error.h"
#include "formfinding/base/error_translation.h"
#include "formfinding/base/stopwatch.h"
#include "formfinding/base/format_number.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/shell/height_lift.h"
#include "formfinding/shell/rise.h"
#include "formfinding/shell/self_weight.h"
#include "formfinding/shell/solve_verdict.h"
#include "formfinding/shell/weight_failure.h"
#include "formfinding/shell/weight_step.h"
#include "formfinding/weights/tension_rule.h"
#include "formfinding/shell/solve_workspace.h"

namespace ff {

void SelfSupportingOptions::validate() const {
  capacity.validate();
  throwAsError([&] { ipopt.validate(); });
  if (max_flip_rounds < 1) throw Error("max_flip_rounds must be at least 1");
  if (!(equilibrium_tolerance > 0)) throw Error("equilibrium_tolerance must be positive");
  if (!(self_weight_tolerance > 0)) throw Error("self_weight_tolerance must be positive");
  if (max_self_weight_iterations < 1) throw Error("max_self_weight_iterations must be at least 1");
  if (!start_weights.allFinite()) throw Error("start_weights must be finite numbers");
}

namespace {

double freeLoadSum(const Eigen::VectorXd& loads, const std::vector<bool>& support) {
  double s = 0;
  for (Eigen::Index v = 0; v < loads.size(); ++v)
    if (!support[v]) s += loads[v];
  return s;
}

}  // namespace

double automaticH(const TriMesh& plan, const Eigen::VectorXd& loads, const std::vector<bool>& support) {
  const WeightedTriangulation wt(plan);
  const Eigen::VectorXd a0 = wt.dualAreas(Eigen::VectorXd::Zero(wt.numVertices()));
  double area = 0;
  for (int v = 0; v < wt.numVertices(); ++v)
    if (!support[v]) area += a0[v];
  const double rho = freeLoadSum(loads, support);
  if (!(rho > 0)) throw Error("the free vertices carry no load: give a positive load (e.g. \"uniform\": 1)");
  if (!(area > 0)) throw Error("the free vertices' circumcentric dual area is not positive; give H explicitly");
  // Obtuse triangles at the boundary give support cells negative circumcentric area, so the free
  // cells' share can reach or pass the plan area (an infeasible H; met on packed plans): the free
  // cells then get 99% of it.
  return rho / std::min(area, 0.99 * meshArea(plan));
}

namespace {

// FreeEdgeFigures::sag of an open chain between two distinct supports. The plan lies on the right
// of the chain's boundary order.
std::optional<double> chainSag(const TriMesh& plan, const FreeChain& chain) {
  if (chain.closed || chain.vertices.front() == chain.vertices.back()) return std::nullopt;
  auto xy = [&](int v) {
    const auto& p = plan.point(TriMesh::VertexHandle(v));
    return Eigen::Vector2d(p[0], p[1]);
  };
  const Eigen::Vector2d a = xy(chain.vertices.front()), chord = xy(chain.vertices.back()) - a;
  const double length = chord.norm();
  const Eigen::Vector2d inward = Eigen::Vector2d(chord.y(), -chord.x()) / length;
  double sag = 0;
  for (int v : chain.vertices) {
    const double d = (xy(v) - a).dot(inward);
    if (std::abs(d) > std::abs(sag)) sag = d;
  }
  return sag / length;
}

// The free edges' figures: each chain's dual point, sag and the range of its edges' axial forces.
std::vector<FreeEdgeFigures> freeEdgeFigures(const TriMesh& plan, const ChainClosure& closure,
                                             const Eigen::VectorXd& weights, const Eigen::VectorXd& axial_forces) {
  const Eigen::VectorXd u = closure.space.coordinates(weights);
  std::vector<FreeEdgeFigures> out;
  for (size_t c = 0; c < closure.chains.size(); ++c) {
    const FreeChain& chain = closure.chains[c];
    FreeEdgeFigures f;
    f.vertices = chain.vertices;
    f.closed = chain.closed;
    f.dual_point = closure.dualPoint(static_cast<int>(c), u);
    f.sag = chainSag(plan, chain);
    f.min_axial_force = std::numeric_limits<double>::infinity();
    f.max_axial_force = -f.min_axial_force;
    const size_t n = chain.vertices.size(), sides = chain.closed ? n : n - 1;
    for (size_t k = 0; k < sides; ++k) {
      const auto h = plan.find_halfedge(TriMesh::VertexHandle(chain.vertices[k]),
                                        TriMesh::VertexHandle(chain.vertices[(k + 1) % n]));
      const double force = axial_forces[plan.edge_handle(h).idx()];
      f.min_axial_force = std::min(f.min_axial_force, force);
      f.max_axial_force = std::max(f.max_axial_force, force);
    }
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace

void computeShellFigures(const WeightedTriangulation& wt, SelfSupportingResult& R, const ChainClosure* closure) {
  const int nv = wt.numVertices(), ne = wt.numEdges();
  const Eigen::VectorXd& z = R.heights;
  const Eigen::VectorXd& loads = R.loads;
  const std::vector<bool>& support = R.support;
  if (z.size() != nv || loads.size() != nv || R.weights.size() != nv || R.targets.size() != nv ||
      static_cast<int>(support.size()) != nv || (R.closure_lengths.size() != 0 && R.closure_lengths.size() != ne))
    throw Error("shell figures: heights, loads, weights, targets and supports need one entry per vertex (" +
                std::to_string(nv) + "), closure lengths one per edge");
  R.edges = wt.edges();
  R.faces = wt.faces();
  wt.dualLengthsAndAreas(R.weights, R.dual_lengths, R.dual_areas);
  if (R.closure_lengths.size()) R.dual_lengths += R.closure_lengths;
  R.stars = R.dual_lengths.cwiseQuotient(wt.edgeLengths());
  R.force_densities = R.stress_scale * R.stars;
  R.axial_forces.resize(ne);
  const auto& P = wt.positions();
  auto X = [&](int v) { return Eigen::Vector3d(P(v, 0), P(v, 1), z[v]); };
  Eigen::MatrixX3d net = Eigen::MatrixX3d::Zero(nv, 3);  // sum_j q_ij (X_i - X_j)
  R.reactions = Eigen::MatrixX3d::Zero(nv, 3);
  for (int e = 0; e < ne; ++e) {
    const int i = R.edges(e, 0), j = R.edges(e, 1);
    const double q = R.force_densities[e];
    const Eigen::Vector3d d = X(i) - X(j);
    R.axial_forces[e] = q * d.norm();
    net.row(i) += q * d.transpose();
    net.row(j) -= q * d.transpose();
    if (support[i]) R.reactions.row(i) -= q * d.transpose();
    if (support[j]) R.reactions.row(j) += q * d.transpose();
  }
  const TensionEdges tension = findTensionEdges(R.edges, R.dual_lengths, support, wt.edgeLengths().mean());
  R.min_dual_length = tension.min_dual_length;
  R.negative_edges.clear();
  for (int e : tension.edges) R.negative_edges.push_back({R.edges(e, 0), R.edges(e, 1)});
  R.tension_edges = static_cast<int>(R.negative_edges.size());
  std::vector<bool> in_chain(nv, false);
  if (closure)
    for (const FreeChain& c : closure->chains)
      for (int v : c.vertices) in_chain[v] = true;
  double max_rho = 0, residual = 0, horizontal = 0, z_support_min = std::numeric_limits<double>::infinity();
  R.capacity_residual = R.total_load = R.total_reaction = 0;
  for (int v = 0; v < nv; ++v) {
    R.total_load += loads[v];
    if (support[v]) {
      z_support_min = std::min(z_support_min, z[v]);
      R.reactions(v, 2) += loads[v];
      R.total_reaction += R.reactions(v, 2);
      continue;
    }
    max_rho = std::max(max_rho, std::abs(loads[v]));
    const double h = net.row(v).head<2>().norm();
    horizontal = std::max(horizontal, h);
    residual = std::max(residual, std::hypot(h, net(v, 2) - loads[v]));
    if (R.targets[v] != 0 && !in_chain[v])
      R.capacity_residual = std::max(R.capacity_residual, std::abs(R.dual_areas[v] - R.targets[v]) / std::abs(R.targets[v]));
  }
  R.equilibrium_residual = residual / (max_rho > 0 ? max_rho : 1.0);
  R.horizontal_residual = horizontal / (max_rho > 0 ? max_rho : 1.0);
  R.max_height = nv ? z.maxCoeff() - (std::isfinite(z_support_min) ? z_support_min : 0.0) : 0.0;
  R.free_edges.clear();
  if (closure && closure->hasChains()) R.free_edges = freeEdgeFigures(R.shell, *closure, R.weights, R.axial_forces);
}

namespace {

// The H of one pass for its loads: the problem's, or "auto". Throws when the free load is zero or
// the free cells would need more than the plan area.
double passH(const ShellProblem& problem, const Eigen::VectorXd& loads, double plan_area) {
  const double rho_free = freeLoadSum(loads, problem.support);
  if (!(rho_free > 0)) throw Error("the free vertices carry no load: give a positive load (e.g. \"uniform\": 1)");
  const double H_min = rho_free / plan_area;
  const double H = problem.H ? *problem.H : automaticH(problem.plan, loads, problem.support);
  if (!(rho_free / H < plan_area)) {
    throw Error("H = " + formatNumber(H) + " is infeasible: the free cells would need area " + formatNumber(rho_free / H) +
                ", more than the plan area " + formatNumber(plan_area) + "; use H > " + formatNumber(H_min) +
                " (H \"auto\" = " + formatNumber(automaticH(problem.plan, loads, problem.support)) + ")");
  }
  return H;
}

// The first pass's start weights (SelfSupportingOptions::start_weights): zeros, or the given ones with
// w = 0 at supports, in the chains' closing space.
Eigen::VectorXd startWeights(const Eigen::VectorXd& given, const ChainClosure& closure, const std::vector<bool>& support) {
  const Eigen::Index nv = static_cast<Eigen::Index>(support.size());
  if (given.size() == 0) return Eigen::VectorXd::Zero(nv);
  if (given.size() != nv)
    throw Error("start_weights: " + std::to_string(given.size()) + " weights for " + std::to_string(nv) + " plan vertices");
  if (closure.hasChains()) return closure.space.weights(closure.space.coordinates(given));
  Eigen::VectorXd w = given;
  for (Eigen::Index v = 0; v < nv; ++v)
    if (support[v]) w[v] = 0;
  return w;
}

// The text of a failed step's message before its "; the ... iterate is written" part.
std::string failureHead(const std::string& failure) { return failure.substr(0, failure.find("; the ")); }

// The heights of the weights on wt (with the stress scale for the rise when asked). The lifter is
// kept across self-weight iterations while the edges stay the same.
// With a workspace (solve_workspace.h) the lifter is the workspace's, and its last factor
// preconditions the next lift.
class PassLifter {
 public:
  explicit PassLifter(SolveWorkspace* workspace) : workspace_(workspace) {}
  // closure_lengths: #E or empty (WeightStep::closure_lengths).
  // newton_factor: the weight step's last Newton factor (its Hessian has L_FF's pattern on plans
  // without chains), tried as the lift's CG preconditioner; nullptr: none.
  RiseLift lift(const ShellProblem& problem, const WeightedTriangulation& wt, const Eigen::VectorXd& weights,
                const Eigen::VectorXd& closure_lengths, const Eigen::VectorXd& loads, double lowest_support,
                const SparseCholesky* newton_factor) {
    Eigen::VectorXd ls = wt.dualLengths(weights);
    if (closure_lengths.size()) ls += closure_lengths;
    const Eigen::VectorXd stars = ls.cwiseQuotient(wt.edgeLengths());
    bool reuse = false;
    HeightLifter* lifter = nullptr;
    if (workspace_) {
      lifter = &workspace_->lifterFor(wt.edges(), problem.support, reuse);
    } else {
      if (!lifter_ || edges_.rows() != wt.edges().rows() || edges_ != wt.edges()) {
        lifter_ = std::make_unique<HeightLifter>(wt.edges(), problem.support);
        edges_ = wt.edges();
      }
      lifter = lifter_.get();
    }
    lifter->factorize(stars, reuse, newton_factor);
    RiseLift out;
    if (problem.rise)
      out = liftToRise(*lifter, loads, problem.support_height, lowest_support, *problem.rise);
    else
      out.heights = lifter->solve(loads, problem.support_height);
    lifter->releasePreconditioner();
    return out;
  }

 private:
  SolveWorkspace* workspace_;
  std::unique_ptr<HeightLifter> lifter_;
  Eigen::MatrixX2i edges_;
};

// What the self-weight loop leaves for the result and its verdict.
struct LoopOutcome {
  std::optional<TriMesh> flipped;  // the flipped plan (method flips); empty: the problem's plan
  Eigen::VectorXd weights, loads;
  bool settled = false;         // the self weight settled (true without self weight)
  SolveFailure weight_failure = SolveFailure::None;
  std::string weight_failure_message;
  std::string tension_message;  // flips, of the last pass
};

// Passes of H and targets -> weight step -> heights, with the self weight of each pass's lifted
// shell added to the loads of the next, until the heights settle (one pass without self weight).
// A failed weight step ends the loop with its best iterate lifted. Fills R's heights, targets,
// H, stress scale, solver counts and timings.
LoopOutcome selfWeightLoop(const ShellProblem& problem, const ChainClosure& closure, const SelfSupportingOptions& options,
                           const WeightOptions& weight_options, const SolveCallback& progress, SelfSupportingResult& R) {
  const int nv = static_cast<int>(problem.plan.n_vertices());
  const std::vector<bool>& support = problem.support;
  const double plan_area = meshArea(problem.plan);
  double lowest_support = std::numeric_limits<double>::infinity();
  for (int v = 0; v < nv; ++v)
    if (support[v]) lowest_support = std::min(lowest_support, problem.support_height[v]);
  const bool self_weight = problem.self_weight.enabled();
  const int max_outer = self_weight ? options.max_self_weight_iterations : 1;

  LoopOutcome out;
  out.loads = problem.loads;
  out.weights = startWeights(options.start_weights, closure, support);
  out.settled = !self_weight;
  PassLifter lifter(options.workspace);
  Eigen::VectorXd z_prev;
  for (int outer = 1; outer <= max_outer; ++outer) {
    const double H = passH(problem, out.loads, plan_area);
    R.H = H;
    const Eigen::VectorXd targets = capacityTargets(out.loads, support, H);

    const Stopwatch weights_watch;
    WeightStep step = solveWeights(problem.method, problem.plan, targets, support, closure, out.weights, weight_options, progress);
    std::string failure;
    if (step.failed()) {
      const double H_auto = automaticH(problem.plan, out.loads, support);
      failure = describeWeightFailure(step, {problem.plan, out.loads, support, closure, H, H_auto, weight_options});
      if (outer > 1) failure = "self-weight iteration " + std::to_string(outer) + ": " + failure;
    }
    R.seconds_weights += weights_watch.seconds();
    if (step.failed() && !step.weights.allFinite())
      throw Error(failureHead(failure) + "; its iterate is not finite, so no shell can be written; check the plan and loads");
    out.weights = step.weights;
    out.flipped = std::move(step.flipped);  // (TriMesh has no move: a copy, of flipped plans only)

    const Stopwatch heights_watch;
    const WeightedTriangulation wt(out.flipped ? *out.flipped : problem.plan);
    RiseLift lifted;
    try {
      // Ipopt's weights are far from its Newton start's: no preconditioner from there.
      const SparseCholesky* newton_factor =
          problem.method == CompressionMethod::Ipopt ? nullptr : weight_options.capacity.factor;
      lifted = lifter.lift(problem, wt, out.weights, step.closure_lengths, out.loads, lowest_support, newton_factor);
    } catch (const Error& e) {
      if (!step.failed()) throw;
      throw Error(failureHead(failure) + "; its best iterate cannot be lifted (" + e.what() +
                  "), so no shell can be written");
    }
    R.seconds_heights += heights_watch.seconds();
    R.stress_scale = lifted.stress_scale;
    R.iterations += step.iterations;
    R.flips = step.flips;
    R.flip_rounds = step.flip_rounds;
    R.ipopt_status = step.ipopt_status;
    R.newton_iterations += step.newton_iterations;
    R.ipopt_rounds = step.ipopt_rounds;
    R.ipopt_working_set = step.ipopt_working_set;
    R.ipopt_active_constraints = step.ipopt_active_constraints;
    out.tension_message = step.tension_message;
    R.heights = lifted.heights;
    R.targets = targets;
    R.closure_lengths = step.closure_lengths;
    if (step.failed()) {  // the best iterate, lifted exactly; no further self-weight iteration
      out.weight_failure = step.failure.kind;
      out.weight_failure_message = failure;
      if (self_weight) R.self_weight_iterations = outer;
      break;
    }

    if (!self_weight) break;
    // --- self weight: density * thickness * 1/3 of each incident lifted triangle's area ---
    R.self_weight_iterations = outer;
    const Eigen::VectorXd& z = R.heights;
    if (z_prev.size() == nv) {
      const HeightChange change = heightChange(z, z_prev, lowest_support);
      if (change.settled(options.self_weight_tolerance)) {
        out.settled = true;
        break;
      }
      if (progress && !progress({SolveStage::SelfWeight, outer, change.relative()}))
        throw Error("solve cancelled by the user");
    }
    if (outer == max_outer) break;  // keep loads consistent with z
    z_prev = z;
    Eigen::MatrixX3d X = wt.positions();
    X.col(2) = z;
    out.loads = problem.loads + selfWeightLoads(X, wt.faces(), problem.self_weight);
  }
  return out;
}

}  // namespace

SelfSupportingResult solveSelfSupporting(const ShellProblem& problem, const SelfSupportingOptions& options,
                                         const SolveCallback& progress) {
  const Stopwatch total_watch;
  options.validate();
  checkShellProblem(problem);
  // ChainError: a chain that cannot be closed (plain Newton closes an outward one, with tension).
  const ChainClosure closure = closeFreeChains(problem.plan, problem.support, problem.method == CompressionMethod::Newton);
  // The project's "max_iterations" (0: not given) overrides both weight solvers' limits.
  WeightOptions weight_options;
  weight_options.capacity = options.capacity;
  weight_options.ipopt = options.ipopt;
  weight_options.ipopt_dual_metric = problem.ipopt_dual_metric;
  weight_options.max_flip_rounds = options.max_flip_rounds;
  if (problem.max_iterations > 0)
    weight_options.capacity.max_iterations = weight_options.ipopt.max_iterations = problem.max_iterations;
  // Newton's factor, kept across its steps (and, in a workspace, across solves) and offered to the lift.
  SparseCholesky own_factor;
  weight_options.capacity.factor = options.workspace ? options.workspace->newton_factor.get() : &own_factor;

  SelfSupportingResult R;
  R.method = problem.method;
  R.support = problem.support;
  LoopOutcome loop = selfWeightLoop(problem, closure, options, weight_options, progress, R);

  // --- the result and its figures ---
  const TriMesh& mesh = loop.flipped ? *loop.flipped : problem.plan;
  const WeightedTriangulation wt(mesh);
  R.weights = std::move(loop.weights);
  R.loads = std::move(loop.loads);
  R.shell = mesh;
  for (auto v : R.shell.vertices()) {
    auto q = R.shell.point(v);
    q[2] = R.heights[v.idx()];
    R.shell.set_point(v, q);
  }
  computeShellFigures(wt, R, &closure);

  SolveVerdictInput verdict;
  verdict.weight_failure = loop.weight_failure;
  verdict.weight_failure_message = loop.weight_failure_message;
  verdict.tension_message = loop.tension_message;
  verdict.self_weight_settled = loop.settled;
  verdict.max_self_weight_iterations = options.max_self_weight_iterations;
  verdict.equilibrium_tolerance = options.equilibrium_tolerance;
  judgeSelfSupporting(R, verdict);
  R.seconds_total = total_watch.seconds();
  return R;
}

}  // namespace ff
