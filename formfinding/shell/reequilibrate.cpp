#include "formfinding/shell/reequilibrate.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/error.h"
#include "formfinding/base/stopwatch.h"
#include "formfinding/shell/height_lift.h"
#include "formfinding/shell/load_map.h"
#include "formfinding/shell/self_weight.h"
#include "formfinding/mesh/mesh_io.h"
#include "formfinding/shell/supports.h"
#include "formfinding/packing/tangency.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/weights/free_chains.h"

namespace ff {

namespace {

// An optional Ipopt status as text ("" when Ipopt did not run).
const char* statusText(const std::optional<IpoptStatus>& status) { return status ? toString(*status) : ""; }

// Plan faces that are not counter-clockwise seen from +z (folded in plan).
int foldedPlanFaces(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F) {
  int n = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = X.row(F(f, 0)), b = X.row(F(f, 1)), c = X.row(F(f, 2));
    const double area2 = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    if (!(area2 > 0)) ++n;
  }
  return n;
}

}  // namespace

std::vector<int> solvedShellPins(const SelfSupportingResult& result, double corner_angle_deg) {
  const TriMesh& shell = result.shell;
  std::vector<int> pins;
  const std::vector<bool> boundary = boundaryVertices(shell);
  const auto supported = [&](int v) { return v < static_cast<int>(result.support.size()) && result.support[v]; };
  for (size_t i = 0; i < result.support.size() && i < boundary.size(); ++i)
    if (result.support[i] && !boundary[i]) pins.push_back(static_cast<int>(i));
  const double cos_limit = std::cos(corner_angle_deg * M_PI / 180.0);
  for (auto h : shell.halfedges()) {
    if (!shell.is_boundary(h)) continue;  // h runs along the boundary into b = to_vertex(h)
    const auto next = shell.next_halfedge_handle(h);
    const int ia = shell.from_vertex_handle(h).idx(), ib = shell.to_vertex_handle(h).idx();
    const int ic = shell.to_vertex_handle(next).idx();
    if (!supported(ib)) continue;  // a free-edge vertex moves on the surface (packingFreeEdges)
    const Eigen::Vector3d a = toEigen(shell.point(shell.vertex_handle(ia)));
    const Eigen::Vector3d b = toEigen(shell.point(shell.vertex_handle(ib)));
    const Eigen::Vector3d c = toEigen(shell.point(shell.vertex_handle(ic)));
    const Eigen::Vector3d u = (b - a).normalized(), w = (c - b).normalized();
    const bool corner = u.dot(w) < cos_limit;
    const bool chain_end = !supported(ia) || !supported(ic);  // a support where a free edge begins
    if (corner || chain_end) pins.push_back(ib);
  }
  return pins;
}

std::vector<FreeEdgeChain> packingFreeEdges(const SelfSupportingResult& result) {
  std::vector<FreeEdgeChain> chains;
  for (const FreeChain& c : findFreeChains(result.shell, result.support)) chains.push_back({c.vertices, c.closed});
  return chains;
}

PackingResult packSolvedShell(const SelfSupportingResult& result, PackingOptions options,
                              const PackingProgress& progress) {
  const TriMesh& shell = result.shell;
  if (result.support.size() != shell.n_vertices())
    throw Error("packSolvedShell: support flags (" + std::to_string(result.support.size()) + ") do not match the shell's " +
                std::to_string(shell.n_vertices()) + " vertices");
  const std::vector<int> pins = solvedShellPins(result);
  options.fixed_vertices.insert(options.fixed_vertices.end(), pins.begin(), pins.end());
  const std::vector<FreeEdgeChain> free_edges = packingFreeEdges(result);
  options.free_edges.insert(options.free_edges.end(), free_edges.begin(), free_edges.end());
  options.boundary = BoundaryMode::Slide;
  return packMesh(shell, shell, options, progress);
}

void ReequilibrateOptions::validate() const {
  packing.validate();
  solve.validate();
  equilibrium.validate();
  if (rounds <= 0 || rounds > 1000) throw Error("reequilibrate rounds must be in 1..1000, not " + std::to_string(rounds));
}

const char* toString(ReequilibrateMethod m) {
  return m == ReequilibrateMethod::Capacity ? "capacity" : "equilibrium-weights";
}

ReequilibrateMethod parseReequilibrateMethod(const std::string& name) {
  if (name == "equilibrium-weights") return ReequilibrateMethod::EquilibriumWeights;
  if (name == "capacity") return ReequilibrateMethod::Capacity;
  throw Error("reequilibrate method must be \"equilibrium-weights\" or \"capacity\", not \"" + name + "\"");
}

namespace {

// Records a finished round and reports it (long runs show progress round by round).
void pushRound(ReequilibrateResult& out, const ReequilibrateRound& r, const RoundProgress& progress) {
  out.rounds.push_back(r);
  if (progress) progress(r);
}

// Round k's packing of `shell`, its figures recorded in r.
PackingResult packRound(const SelfSupportingResult& shell, const PackingOptions& options, int k, ReequilibrateRound& r) {
  r.round = k;
  const Stopwatch pack_watch;
  PackingResult packed = packSolvedShell(shell, options);
  r.pack_seconds = pack_watch.seconds();
  r.pack_tangency_max = packed.tangency_max;
  r.pack_tangency_rms = packed.tangency_rms;
  r.pack_hausdorff = packed.hausdorff;
  r.pack_min_angle_deg = packed.min_angle_deg;
  r.pack_folded_faces = packed.folded_faces;
  r.pack_iterations = packed.iterations;
  r.pack_converged = packed.converged;
  return packed;
}

// Why round k ends at its packing: folded or sliver faces.
std::string unusablePacking(int k, const PackingResult& packed) {
  return "round " + std::to_string(k) + ": the packing left " + std::to_string(packed.folded_faces) +
         " folded face(s), minimum angle " + std::to_string(packed.min_angle_deg) + " deg (" + packed.message +
         "); kept the shell of the previous round";
}

// Why round k ends at the packed plan: faces folded over in plan.
std::string foldedPlan(int k, int plan_folds) {
  return "round " + std::to_string(k) + ": the packed shell folds over itself in plan (" + std::to_string(plan_folds) +
         " face(s)); kept the shell of the previous round";
}

// The figures of round k's new shell S_{k+1} (F: its faces), recorded in r.
void recordShell(const SelfSupportingResult& shell, const Eigen::MatrixX3i& F, ReequilibrateRound& r) {
  r.solved = true;
  const TangencyMeasure t = measureTangency(shell.shell);
  r.tangency_max = t.max;
  r.tangency_rms = t.rms;
  const Eigen::MatrixX3d X = vertexMatrix(shell.shell);
  r.min_angle_deg = minimumAngleDeg(X, F);
  r.folded_faces = foldedPlanFaces(X, F);
  r.equilibrium_residual = shell.equilibrium_residual;
  r.min_dual_length = shell.min_dual_length;
  r.capacity_residual = shell.capacity_residual;
  r.max_height = shell.max_height;
  r.tension_edges = shell.tension_edges;
  r.solve_converged = shell.converged;
  r.stress_scale = shell.stress_scale;
}

// Ends a round at its packing: `packed` becomes the result's packing, the round is recorded and
// `failure` says why the loop stops there.
void endRound(ReequilibrateResult& out, const ReequilibrateRound& r, const RoundProgress& progress,
              PackingResult& packed, std::string& failure, std::string why) {
  failure = std::move(why);
  out.packing = std::move(packed);
  pushRound(out, r, progress);
}

// The plan of round k's packing: the packed x, y at the plan's height plan_z, and the packed
// (= current shell's) faces.
struct PackedPlan {
  Eigen::MatrixX3d X;
  Eigen::MatrixX3i F;
};

// Round k's packed plan, or nothing when the packing is unusable (folded or sliver faces) or its
// plan folds over itself: then the round is ended (endRound) saying so.
std::optional<PackedPlan> usablePackedPlan(PackingResult& packed, int k, double plan_z, double sliver_angle_deg,
                                           ReequilibrateResult& out, ReequilibrateRound& r,
                                           const RoundProgress& progress, std::string& failure) {
  if (packed.folded_faces > 0 || packed.min_angle_deg < sliver_angle_deg) {
    endRound(out, r, progress, packed, failure, unusablePacking(k, packed));
    return std::nullopt;
  }
  PackedPlan plan{vertexMatrix(packed.mesh), faceMatrix(packed.mesh)};
  plan.X.col(2).setConstant(plan_z);
  const int plan_folds = foldedPlanFaces(plan.X, plan.F);
  if (plan_folds > 0) {
    r.folded_faces = plan_folds;
    endRound(out, r, progress, packed, failure, foldedPlan(k, plan_folds));
    return std::nullopt;
  }
  return plan;
}

// The loads on `plan` (loads_on_plan), one per vertex; throws ff::Error when the function
// returns another number.
Eigen::VectorXd loadsOn(const LoadsOnPlan& loads_on_plan, const TriMesh& plan) {
  Eigen::VectorXd loads = loads_on_plan(plan);
  if (loads.size() != static_cast<Eigen::Index>(plan.n_vertices()))
    throw Error("packAndReequilibrate: the load function returned " + std::to_string(loads.size()) + " loads for " +
                std::to_string(plan.n_vertices()) + " vertices");
  return loads;
}

// Method capacity: round k packs S_k and re-solves capacity weights + heights on the packed plan.
void capacityLoop(const ShellProblem& problem, const LoadsOnPlan& loads_on_plan, const ReequilibrateOptions& options,
                  const RoundProgress& progress, double plan_z, ReequilibrateResult& out, std::string& failure) {
  for (int k = 1; k <= options.rounds; ++k) {
    ReequilibrateRound r;
    PackingResult packed = packRound(out.shell, options.packing, k, r);
    const std::optional<PackedPlan> plan =
        usablePackedPlan(packed, k, plan_z, options.packing.sliver_angle_deg, out, r, progress, failure);
    if (!plan) break;
    ShellProblem next = problem;
    next.plan = buildMesh(plan->X, plan->F);
    next.loads = loadsOn(loads_on_plan, next.plan);
    const Stopwatch solve_watch;
    SelfSupportingResult solved;
    try {
      solved = solveSelfSupporting(next, options.solve);
    } catch (const Error& e) {
      endRound(out, r, progress, packed, failure,
               "round " + std::to_string(k) + ": the re-solve on the packed plan failed: " + e.what() +
                   "; kept the shell of the previous round");
      break;
    }
    r.solve_seconds = solve_watch.seconds();
    if (!solved.converged) {  // its best iterate is no shell to pack again
      r.solve_converged = false;
      endRound(out, r, progress, packed, failure,
               "round " + std::to_string(k) + ": the re-solve on the packed plan did not converge (" + solved.message +
                   "); kept the shell of the previous round");
      break;
    }
    recordShell(solved, faceMatrix(solved.shell), r);
    pushRound(out, r, progress);
    out.shell = std::move(solved);
    out.packing = std::move(packed);
    if (r.tangency_max <= options.packing.tolerance) break;
  }
}

// Method equilibrium-weights: round k packs S_k and solves the weights that put the packed shell
// itself in equilibrium (shell_equilibrium_weights.h); the packed shell, in those weights, is the
// result (tension edges if they need them; then the compression-only QP residual is recorded).
void equilibriumWeightsLoop(const ShellProblem& problem, const LoadsOnPlan& loads_on_plan,
                            const ReequilibrateOptions& options, const RoundProgress& progress, double plan_z,
                            ReequilibrateResult& out, std::string& failure) {
  double previous_pack_tangency = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= options.rounds; ++k) {
    ReequilibrateRound r;
    PackingResult packed = packRound(out.shell, options.packing, k, r);
    const std::string round_name = "round " + std::to_string(k);
    if (k > 1 && !(packed.tangency_max < 0.5 * previous_pack_tangency)) {
      // Re-packing the same shell did not improve the packing: keep the previous round's shell.
      pushRound(out, r, progress);
      return;
    }
    const std::optional<PackedPlan> packed_plan =
        usablePackedPlan(packed, k, plan_z, options.packing.sliver_angle_deg, out, r, progress, failure);
    if (!packed_plan) return;
    const Eigen::MatrixX3i& F = packed_plan->F;
    const TriMesh plan = buildMesh(packed_plan->X, F);
    const TriMesh shell = buildMesh(vertexMatrix(packed.mesh), F);  // the packed shell with the plan's edge order
    Eigen::VectorXd loads = loadsOn(loads_on_plan, plan);
    loads += selfWeightLoads(vertexMatrix(shell), faceMatrix(shell), problem.self_weight);
    const std::vector<bool> support = out.shell.support;
    const Stopwatch solve_watch;
    ShellEquilibriumWeights eq;
    ShellEquilibriumOptions eo = options.equilibrium;
    eo.enforce_compression = false;  // the exact weights first (the square system)
    try {
      eq = solveShellEquilibriumWeights(shell, support, loads, out.shell.stress_scale, eo);
    } catch (const Error& e) {
      endRound(out, r, progress, packed, failure,
               round_name + ": no weights balance the packed shell: " + e.what() + "; kept the shell of the previous round");
      return;
    }
    r.weights_solver = eq.solver;
    r.weights_residual = eq.equilibrium_residual;
    r.weights_exact_tension_edges = eq.exact_tension_edges;
    r.weights_exact_min_dual_length = eq.exact_min_dual_length;
    if (eq.tension_edges > 0 && options.equilibrium.enforce_compression) {
      // How far from equilibrium the best compression-only weights of this shell are (the QP).
      const ShellEquilibriumWeights qp =
          solveShellEquilibriumWeights(shell, support, loads, out.shell.stress_scale, options.equilibrium);
      r.compression_residual = qp.equilibrium_residual;
      r.compression_status = qp.ipopt_status;
    }
    // The packed shell itself, in the weights that balance it exactly (tension edges if needed).
    // converged = equilibrium here; tension is judged with require_compression in the verdict.
    SelfSupportingResult next = shellResultFromWeights(shell, support, eq.weights, loads, eq.stress_scale, out.shell.H,
                                                       out.shell.method, options.solve, false);
    r.solve_seconds = solve_watch.seconds();
    recordShell(next, F, r);
    pushRound(out, r, progress);
    out.shell = std::move(next);
    out.packing = std::move(packed);
    // The next round would re-pack this same shell: only the packing itself could still improve.
    if (r.tangency_max <= options.packing.tolerance) return;  // packed: met, or tension that no round removes
    // A packing that stopped before its iteration limit (stalled: e.g. pins make it impossible)
    // would stall again on the same shell.
    if (r.pack_iterations < options.packing.max_outer_iterations) return;
    previous_pack_tangency = r.pack_tangency_max;
  }
}

}  // namespace

ReequilibrateResult packAndReequilibrate(const ShellProblem& problem, const SelfSupportingResult& initial,
                                         const LoadsOnPlan& loads_on_plan, const ReequilibrateOptions& options,
                                         const RoundProgress& progress) {
  options.validate();
  if (!loads_on_plan) throw Error("packAndReequilibrate: no load function given (loads must be recomputed on the packed plan)");
  if (!initial.free_edges.empty() && options.method == ReequilibrateMethod::EquilibriumWeights)
    throw Error("re-equilibration method equilibrium-weights does not close free chains (" +
                std::to_string(initial.free_edges.size()) + " free chain(s)): use method capacity (the default), "
                "which re-solves them on the packed plan, or support every boundary vertex");
  const Stopwatch watch;
  ReequilibrateResult out;
  out.shell = initial;
  const double plan_z = problem.plan.n_vertices() ? problem.plan.point(*problem.plan.vertices_begin())[2] : 0.0;
  {
    const TangencyMeasure t = measureTangency(initial.shell);
    out.initial_tangency_max = t.max;
    out.initial_tension_edges = initial.tension_edges;
  }
  std::string failure;
  if (options.method == ReequilibrateMethod::Capacity)
    capacityLoop(problem, loads_on_plan, options, progress, plan_z, out, failure);
  else
    equilibriumWeightsLoop(problem, loads_on_plan, options, progress, plan_z, out, failure);
  const TangencyMeasure t = measureTangency(out.shell.shell);
  out.tangency_max = t.max;
  out.tangency_rms = t.rms;
  out.radii = t.radius;
  const Eigen::MatrixX3d SX = vertexMatrix(out.shell.shell);
  const Eigen::MatrixX3i SF = faceMatrix(out.shell.shell);
  out.min_angle_deg = minimumAngleDeg(SX, SF);
  out.folded_faces = foldedPlanFaces(SX, SF);
  const bool tangent = out.tangency_max <= options.packing.tolerance;
  const bool tension_appeared =
      options.require_compression && out.shell.tension_edges > 0 && out.initial_tension_edges == 0;
  out.converged = failure.empty() && tangent && out.shell.converged && out.folded_faces == 0 && !tension_appeared;
  char line[600];
  const bool ew = options.method == ReequilibrateMethod::EquilibriumWeights;
  const char* what = ew ? "packed shell (in the weights that balance it)" : "re-solved shell";
  if (!failure.empty()) {
    out.message = failure;
  } else if (!out.shell.converged) {
    out.message = std::string("the final ") + what + " is not self-supporting: " + out.shell.message;
  } else if (!tangent) {
    std::snprintf(line, sizeof line,
                  "packing and equilibrium cannot both be met after %d round(s): the %s is in "
                  "equilibrium (residual %.2e) but its tangency_max %.3e is above the tolerance %.1e "
                  "(initial shell %.3e, last packing %.3e)",
                  static_cast<int>(out.rounds.size()), what, out.shell.equilibrium_residual, out.tangency_max,
                  options.packing.tolerance, out.initial_tangency_max,
                  out.rounds.empty() ? 0.0 : out.rounds.back().pack_tangency_max);
    out.message = line;
    if (tension_appeared)
      out.message += "; it also needs " + std::to_string(out.shell.tension_edges) + " tension edge(s) (min dual length " +
                     std::to_string(out.shell.min_dual_length) + ")";
  } else if (tension_appeared) {
    std::snprintf(line, sizeof line,
                  "packing and compression-only equilibrium cannot both be met after %d round(s): the %s "
                  "is packed (tangency_max %.3e) and in equilibrium (residual %.2e) but needs %d tension "
                  "edge(s) (min dual length %.3e); the initial shell had none",
                  static_cast<int>(out.rounds.size()), what, out.tangency_max, out.shell.equilibrium_residual,
                  out.shell.tension_edges, out.shell.min_dual_length);
    out.message = line;
    if (out.shell.method == CompressionMethod::Newton)
      out.message += " (method newton does not control dual lengths: method ipopt keeps every l* >= 0 in the re-solves)";
    if (ew && !out.rounds.empty() && out.rounds.back().compression_residual >= 0) {
      std::snprintf(line, sizeof line,
                    "; the closest compression-only weights of that shell leave an equilibrium residual of %.3e "
                    "(of the largest load; Ipopt %s)",
                    out.rounds.back().compression_residual, statusText(out.rounds.back().compression_status));
      out.message += line;
    }
  } else {
    std::snprintf(line, sizeof line,
                  "packed and self-supporting after %d round(s): tangency_max %.3e, equilibrium residual %.2e",
                  static_cast<int>(out.rounds.size()), out.tangency_max, out.shell.equilibrium_residual);
    out.message = line;
  }
  if (out.shell.tension_edges > 0 && !tension_appeared)
    out.message += "; the final shell has " + std::to_string(out.shell.tension_edges) +
                   " tension edge(s) (negative dual length; method " + toString(out.shell.method) + ")";
  out.seconds = watch.seconds();
  return out;
}

}  // namespace ff
