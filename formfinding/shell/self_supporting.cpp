#include "formfinding/shell/self_supporting.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "formfinding/weights/compression_ipopt.h"
#include "formfinding/weights/edge_flips.h"
#include "formfinding/base/error.h"
#include "formfinding/shell/height_lift.h"
#include "formfinding/mesh/weighted_triangulation.h"

namespace ff {

void SelfSupportingOptions::validate() const {
  capacity.validate();
  try {
    ipopt.validate();
  } catch (const std::invalid_argument& e) {
    throw Error(e.what());
  }
  if (max_flip_rounds < 1) throw Error("max_flip_rounds must be at least 1");
  if (!(negative_tolerance >= 0)) throw Error("negative_tolerance must be >= 0");
  if (!(equilibrium_tolerance > 0)) throw Error("equilibrium_tolerance must be positive");
  if (!(self_weight_tolerance > 0)) throw Error("self_weight_tolerance must be positive");
  if (max_self_weight_iterations < 1) throw Error("max_self_weight_iterations must be at least 1");
}

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string num(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

double freeLoadSum(const Eigen::VectorXd& loads, const std::vector<bool>& support) {
  double s = 0;
  for (Eigen::Index v = 0; v < loads.size(); ++v)
    if (!support[v]) s += loads[v];
  return s;
}

void checkProblem(const ShellProblem& p) {
  const int nv = static_cast<int>(p.plan.n_vertices());
  if (nv == 0 || p.plan.n_faces() == 0) throw Error("the plan has no triangles");
  if (p.loads.size() != nv) throw Error("expected one load per plan vertex (" + std::to_string(nv) + "), got " + std::to_string(p.loads.size()));
  if (static_cast<int>(p.support.size()) != nv) throw Error("expected one support flag per plan vertex");
  if (p.support_height.size() != nv) throw Error("expected one support height per plan vertex");
  int n_support = 0;
  for (int v = 0; v < nv; ++v) {
    if (!std::isfinite(p.loads[v])) throw Error("the load of vertex " + std::to_string(v) + " is not a number");
    if (p.loads[v] < 0) throw Error("the load of vertex " + std::to_string(v) + " is negative (" + num(p.loads[v]) + "): loads act downwards and must be >= 0");
    if (p.support[v]) {
      ++n_support;
      if (!std::isfinite(p.support_height[v])) throw Error("the height of support " + std::to_string(v) + " is not a number");
    }
  }
  if (n_support == 0) throw Error("no vertex is a support: use \"supports\": \"boundary\" or list support vertices");
  if (n_support == nv) throw Error("every vertex is a support: there is no free vertex to lift");
  if (p.H && !(std::isfinite(*p.H) && *p.H > 0)) throw Error("H must be a positive number or \"auto\"");
  if (p.rise && !(std::isfinite(*p.rise) && *p.rise > 0)) throw Error("rise must be a positive number");
  if (p.self_weight.density < 0 || p.self_weight.thickness < 0 || !std::isfinite(p.self_weight.density) ||
      !std::isfinite(p.self_weight.thickness))
    throw Error("self weight density and thickness must be finite and >= 0");
  // Planarity: all z equal (relative to the plan size).
  double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin, extent = 0;
  for (auto v : p.plan.vertices()) {
    const auto& q = p.plan.point(v);
    zmin = std::min(zmin, q[2]);
    zmax = std::max(zmax, q[2]);
    extent = std::max({extent, std::abs(q[0]), std::abs(q[1])});
  }
  if (zmax - zmin > 1e-9 * std::max(extent, 1e-300))
    throw Error("the plan is not planar (z ranges over " + num(zmax - zmin) + "): give a flat plan mesh (all z equal)");
  for (auto v : p.plan.vertices())
    if (p.plan.is_boundary(v) && !p.support[v.idx()]) {
      const auto& q = p.plan.point(v);
      throw Error("vertex " + std::to_string(v.idx()) + " at (" + num(q[0]) + ", " + num(q[1]) +
                  ") is on the plan's boundary but not a support: its dual cell is open, so it cannot be in "
                  "horizontal equilibrium; make it a support (e.g. \"supports\": \"boundary\")");
    }
}

// Weights for one set of targets. Throws when the targets cannot be met (newton/flips) or Ipopt fails.
struct WeightStep {
  TriMesh mesh;
  Eigen::VectorXd weights;
  int iterations = 0, flips = 0, rounds = 0, newton_iterations = 0, ipopt_rounds = 0, working_set = 0, active = 0;
  std::string ipopt_status;
  bool compression_only = true;
  std::string message;
  // The weight solver failed (iteration cap, line-search stall, Ipopt status): `weights` are
  // its best iterate, `failure` says why in one line with a fix, `failure_kind` classifies it.
  bool failed = false;
  std::string failure, failure_kind;
};

CapacityResult capacityNewton(const WeightedTriangulation& wt, const Eigen::VectorXd& targets,
                              const std::vector<bool>& support, const Eigen::VectorXd& w0,
                              const SelfSupportingOptions& options, const SolveCallback& progress) {
  NewtonProgress np;
  if (progress) np = [&](const NewtonIterate& it) { return progress({"weights", it.iteration, it.gradient_norm}); };
  CapacityOptions copt = options.capacity;
  if (copt.enforce_dual_metric && !wt.satisfiesDualMetric(w0)) copt.enforce_dual_metric = false;
  CapacityResult r = solveCapacityWeights(wt, targets, support, w0, copt, np);
  if (r.status == NewtonStatus::Cancelled) throw Error("solve cancelled by the user");
  if (!r.converged && copt.enforce_dual_metric) {
    // The search held inside Eq. 8 stalled or crawled along it up to the limit (DESIGN.md): C is
    // smooth beyond it, continue there (with the same limit).
    copt.enforce_dual_metric = false;
    CapacityResult first = r;
    r = solveCapacityWeights(wt, targets, support, first.weights, copt, np);
    if (r.status == NewtonStatus::Cancelled) throw Error("solve cancelled by the user");
    r.iterations += first.iterations;
    if (!r.converged) {
      r.message = first.message + "; outside Eq. 8: " + r.message;
      if (first.max_rel_area_error < r.max_rel_area_error) {  // keep the best iterate
        r.weights = std::move(first.weights);
        r.dual_areas = std::move(first.dual_areas);
        r.max_abs_area_error = first.max_abs_area_error;
        r.max_rel_area_error = first.max_rel_area_error;
      }
    }
  }
  return r;
}

// "raise the limit" fix naming the project key and the CLI option.
std::string raiseLimitHint(int limit) {
  return "raise the limit: project key \"max_iterations\" (now " + std::to_string(limit) +
         ") or formfind solve --max-iterations N";
}

// One line for a failed Newton on C (plain or inside a flip round) and its fix: an iteration cap
// asks for a higher limit; a stalled line search (H too far from auto, or C non-convex outside
// Eq. 8) gets the H that worked (workingHHint, computed only then: up to 7 extra solves).
void describeNewtonFailure(WeightStep& step, const std::string& what, const CapacityResult& cr,
                           const WeightedTriangulation& wt, double H, double H_auto, int limit,
                           const std::function<std::string()>& h_hint) {
  std::ostringstream m;
  const bool two_stages = cr.message.find("outside Eq. 8") != std::string::npos;
  m << what << " did not converge: ";
  if (cr.status == NewtonStatus::MaxIterations)
    m << "it reached its limit of " << limit << " iteration(s)" << (two_stages ? " inside Eq. 8 and again outside it" : "");
  else
    m << toString(cr.status) << " after " << cr.iterations << " iteration(s)"
      << (two_stages ? " (held inside Eq. 8, then outside it)" : "");
  m << " (capacity error " << num(cr.max_rel_area_error) << ", H = " << num(H);
  if (!wt.satisfiesDualMetric(cr.weights)) m << ", Eq. 8 lost: the weights left the dual metric polytope";
  m << "); the best iterate is written; ";
  if (cr.status == NewtonStatus::MaxIterations) {
    m << raiseLimitHint(limit);
    // H far from auto is the other likely cause; say so cheaply (no extra solves).
    if (!(H <= 2 * H_auto && H >= 0.5 * H_auto))
      m << "; if that does not help, move H towards \"auto\" (" << num(H_auto) << "; H is " << num(H / H_auto)
        << " x auto)";
    step.failure_kind = "iteration_limit";
  } else {
    m << h_hint();
    step.failure_kind = "line_search";
  }
  step.failed = true;
  step.failure = m.str();
}


// After a failed Newton at H_bad: bisect between H_auto and H_bad (6 solves at most, each from
// w = 0) for the H nearest to H_bad at which plain Newton still meets the targets.
std::string workingHHint(const WeightedTriangulation& wt, const Eigen::VectorXd& loads, const std::vector<bool>& support,
                         double H_auto, double H_bad, const SelfSupportingOptions& options) {
  const int nv = wt.numVertices();
  auto works = [&](double H) {
    Eigen::VectorXd t = Eigen::VectorXd::Zero(nv);
    for (int v = 0; v < nv; ++v)
      if (!support[v]) t[v] = loads[v] / H;
    return capacityNewton(wt, t, support, Eigen::VectorXd::Zero(nv), options, {}).converged;
  };
  if (!works(H_auto)) return "Newton fails even at H \"auto\" = " + num(H_auto) + "; refine the plan or move supports";
  double good = H_auto, bad = H_bad;
  for (int k = 0; k < 6; ++k) {
    const double mid = 0.5 * (good + bad);
    (works(mid) ? good : bad) = mid;
  }
  return "the H nearest to " + num(H_bad) + " that worked is " + num(good) + " (H \"auto\" = " + num(H_auto) +
         "); H is a fine adjustment around auto";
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

Eigen::VectorXd selfWeightLoads(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F, const SelfWeight& sw) {
  Eigen::VectorXd loads = Eigen::VectorXd::Zero(X.rows());
  if (!sw.enabled()) return loads;
  const double wpa = sw.density * sw.thickness;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = X.row(F(f, 0)), b = X.row(F(f, 1)), c = X.row(F(f, 2));
    const double area = 0.5 * (b - a).cross(c - a).norm();
    for (int k = 0; k < 3; ++k) loads[F(f, k)] += wpa * area / 3;
  }
  return loads;
}

void computeShellFigures(const WeightedTriangulation& wt, double negative_tolerance, SelfSupportingResult& R) {
  const int nv = wt.numVertices(), ne = wt.numEdges();
  const Eigen::VectorXd& z = R.heights;
  const Eigen::VectorXd& loads = R.loads;
  const std::vector<bool>& support = R.support;
  if (z.size() != nv || loads.size() != nv || R.weights.size() != nv || R.targets.size() != nv ||
      static_cast<int>(support.size()) != nv)
    throw Error("shell figures: heights, loads, weights, targets and supports need one entry per vertex (" +
                std::to_string(nv) + ")");
  R.edges = wt.edges();
  R.faces = wt.faces();
  wt.dualLengthsAndAreas(R.weights, R.dual_lengths, R.dual_areas);
  R.stars = R.dual_lengths.cwiseQuotient(wt.edgeLengths());
  R.force_densities = R.stress_scale * R.stars;
  R.axial_forces.resize(ne);
  const auto& P = wt.positions();
  auto X = [&](int v) { return Eigen::Vector3d(P(v, 0), P(v, 1), z[v]); };
  Eigen::VectorXd vertical = Eigen::VectorXd::Zero(nv);  // sum_j q_ij (z_i - z_j)
  R.reactions = Eigen::MatrixX3d::Zero(nv, 3);
  const double tol_len = negative_tolerance * wt.edgeLengths().mean();
  R.min_dual_length = std::numeric_limits<double>::infinity();
  R.negative_edges.clear();
  for (int e = 0; e < ne; ++e) {
    const int i = R.edges(e, 0), j = R.edges(e, 1);
    const double q = R.force_densities[e];
    const Eigen::Vector3d d = X(i) - X(j);
    R.axial_forces[e] = q * d.norm();
    vertical[i] += q * d[2];
    vertical[j] -= q * d[2];
    if (support[i]) R.reactions.row(i) -= q * d.transpose();
    if (support[j]) R.reactions.row(j) += q * d.transpose();
    if (!support[i] || !support[j]) {
      R.min_dual_length = std::min(R.min_dual_length, R.dual_lengths[e]);
      if (R.dual_lengths[e] < -tol_len) R.negative_edges.push_back({i, j});
    }
  }
  if (!std::isfinite(R.min_dual_length)) R.min_dual_length = 0;
  R.tension_edges = static_cast<int>(R.negative_edges.size());
  double max_rho = 0, residual = 0, z_support_min = std::numeric_limits<double>::infinity();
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
    residual = std::max(residual, std::abs(vertical[v] - loads[v]));
    if (R.targets[v] != 0)
      R.capacity_residual = std::max(R.capacity_residual, std::abs(R.dual_areas[v] - R.targets[v]) / std::abs(R.targets[v]));
  }
  R.equilibrium_residual = residual / (max_rho > 0 ? max_rho : 1.0);
  R.max_height = nv ? z.maxCoeff() - (std::isfinite(z_support_min) ? z_support_min : 0.0) : 0.0;
}

SelfSupportingResult solveSelfSupporting(const ShellProblem& problem, const SelfSupportingOptions& options,
                                         const SolveCallback& progress) {
  const auto t_start = Clock::now();
  options.validate();
  checkProblem(problem);
  // The project's "max_iterations" (0: not given) overrides both weight solvers' limits.
  SelfSupportingOptions limits = options;
  if (problem.max_iterations < 0) throw Error("max_iterations must be a positive integer (0 = the solver defaults)");
  if (problem.max_iterations > 0) limits.capacity.max_iterations = limits.ipopt.max_iterations = problem.max_iterations;
  const int nv = static_cast<int>(problem.plan.n_vertices());
  const std::vector<bool>& support = problem.support;
  const double plan_area = meshArea(problem.plan);

  SelfSupportingResult R;
  R.method = problem.method;
  R.support = support;
  Eigen::VectorXd loads = problem.loads;
  Eigen::VectorXd weights = Eigen::VectorXd::Zero(nv);
  Eigen::VectorXd z_prev;
  TriMesh mesh = problem.plan;
  std::unique_ptr<HeightLifter> lifter;
  Eigen::MatrixX2i lifter_edges;
  double z_support_min = std::numeric_limits<double>::infinity();
  for (int v = 0; v < nv; ++v)
    if (support[v]) z_support_min = std::min(z_support_min, problem.support_height[v]);
  bool settled = !problem.self_weight.enabled();
  const int max_outer = problem.self_weight.enabled() ? options.max_self_weight_iterations : 1;

  std::string weight_failure;  // non-empty: the weight solver failed (the best iterate is lifted)
  for (int outer = 1; outer <= max_outer; ++outer) {
    // --- H and targets ---
    const double rho_free = freeLoadSum(loads, support);
    if (!(rho_free > 0)) throw Error("the free vertices carry no load: give a positive load (e.g. \"uniform\": 1)");
    const double H_min = rho_free / plan_area;
    const double H = problem.H ? *problem.H : automaticH(problem.plan, loads, support);
    if (!(rho_free / H < plan_area)) {
      throw Error("H = " + num(H) + " is infeasible: the free cells would need area " + num(rho_free / H) +
                  ", more than the plan area " + num(plan_area) + "; use H > " + num(H_min) +
                  " (H \"auto\" = " + num(automaticH(problem.plan, loads, support)) + ")");
    }
    R.H = H;
    Eigen::VectorXd targets = Eigen::VectorXd::Zero(nv);
    for (int v = 0; v < nv; ++v)
      if (!support[v]) targets[v] = loads[v] / H;

    // --- weights ---
    const auto t_w = Clock::now();
    WeightStep step;
    step.mesh = problem.plan;
    if (problem.method == CompressionMethod::Flips) {
      EdgeFlipOptions fo;
      fo.capacity = limits.capacity;
      fo.max_rounds = options.max_flip_rounds;
      fo.negative_tolerance = options.negative_tolerance;
      EdgeFlipCallback cb;
      if (progress)
        cb = [&](const EdgeFlipProgress& p) { return progress({"flips", p.round, p.capacity_error}); };
      // Each self-weight iteration restarts from the plan's own triangulation with the last weights.
      EdgeFlipResult fr = solveWithEdgeFlips(problem.plan, targets, support, weights, fo, cb);
      if (fr.cancelled) throw Error("solve cancelled by the user");
      if (!fr.newton_converged)
        describeNewtonFailure(step, "flips: Newton on C (flip round " + std::to_string(fr.rounds) + ")", fr.capacity,
                              WeightedTriangulation(fr.mesh), H, automaticH(problem.plan, loads, support),
                              limits.capacity.max_iterations, [&] {
                                return workingHHint(WeightedTriangulation(problem.plan), loads, support,
                                                    automaticH(problem.plan, loads, support), H, limits);
                              });
      step.mesh = std::move(fr.mesh);
      step.weights = fr.weights;
      step.iterations = fr.newton_iterations;
      step.flips = fr.flips;
      step.rounds = fr.rounds;
      step.compression_only = fr.compression_only;
      if (!fr.compression_only) step.message = fr.message;
    } else {
      const WeightedTriangulation wt(problem.plan);
      if (problem.method == CompressionMethod::Newton) {
        CapacityResult cr = capacityNewton(wt, targets, support, weights, limits, progress);
        if (!cr.converged)
          describeNewtonFailure(step, "Newton on C", cr, wt, H, automaticH(problem.plan, loads, support),
                                limits.capacity.max_iterations, [&] {
            return workingHHint(wt, loads, support, automaticH(problem.plan, loads, support), H, limits);
          });
        step.weights = cr.weights;
        step.iterations = cr.iterations;
      } else {
        CompressionIpoptOptions io;
        io.dual_metric = problem.ipopt_dual_metric;
        io.ipopt = limits.ipopt;
        IpoptProgress ip;
        if (progress) ip = [&](const IpoptIterate& it) { return progress({"ipopt", it.iteration, it.dual_infeasibility}); };
        // Plain Newton first (cheap): its weights start Ipopt and predict the active constraints.
        Eigen::VectorXd start = weights;
        int newton_iterations = 0;
        {
          CapacityResult cr = capacityNewton(wt, targets, support, weights, limits, progress);
          newton_iterations = cr.iterations;
          if (cr.converged) start = cr.weights;
        }
        const CompressionIpoptResult ir = solveCompressionIpopt(wt, targets, support, {}, start, io, ip);
        if (ir.status == "User_Requested_Stop") throw Error("solve cancelled by the user");
        if (!ir.success) {
          // The last iterate is written (compression_ipopt.h); the fix depends on the status.
          step.failed = true;
          // A limit is the cause only when the message is Ipopt's plain failure (compression_ipopt.h
          // says so otherwise, e.g. when no compression-only weights exist, with its own fix).
          const bool plain = ir.message.rfind("Ipopt failed with status", 0) == 0;
          const bool own_fix = ir.message.rfind("no compression-only shell exists", 0) == 0;
          const bool capped = plain && ir.status == "Maximum_Iterations_Exceeded";
          const bool timed_out =
              plain && (ir.status == "Maximum_CpuTime_Exceeded" || ir.status == "Maximum_WallTime_Exceeded");
          step.failure_kind = capped || timed_out ? "iteration_limit" : "ipopt";
          step.failure = "ipopt: " + ir.message + " (" +
                         (plain ? "" : "Ipopt " + ir.status + " after " + std::to_string(ir.iterations) + " iterations, ") +
                         "H = " + num(H) + "; the last iterate is written)";
          if (capped)
            step.failure += "; " + raiseLimitHint(limits.ipopt.max_iterations);
          else if (timed_out)
            step.failure += "; give Ipopt more time (IpoptOptions::max_seconds, now " + num(limits.ipopt.max_seconds) + " s)";
          else if (!own_fix)
            step.failure += "; try method \"flips\", or " +
                            workingHHint(wt, loads, support, automaticH(problem.plan, loads, support), H, limits);
        }
        step.weights = ir.weights;
        step.iterations = ir.iterations;
        step.newton_iterations = newton_iterations;
        step.ipopt_status = ir.status;
        step.ipopt_rounds = ir.rounds;
        step.working_set = ir.working_set;
        step.active = ir.active_constraints;
      }
    }
    R.seconds_weights += since(t_w);
    if (step.failed) {
      if (outer > 1) step.failure = "self-weight iteration " + std::to_string(outer) + ": " + step.failure;
      if (!step.weights.allFinite())
        throw Error(step.failure.substr(0, step.failure.find("; the ")) +
                    "; its iterate is not finite, so no shell can be written; check the plan and loads");
    }
    weights = step.weights;
    mesh = std::move(step.mesh);

    // --- heights ---
    const auto t_h = Clock::now();
    const WeightedTriangulation wt(mesh);
    const Eigen::VectorXd ls = wt.dualLengths(weights);
    const Eigen::VectorXd stars = ls.cwiseQuotient(wt.edgeLengths());
    if (!lifter || lifter_edges.rows() != wt.edges().rows() || lifter_edges != wt.edges()) {
      lifter = std::make_unique<HeightLifter>(wt.edges(), support);
      lifter_edges = wt.edges();
    }
    Eigen::VectorXd z;
    double s = 1;
    try {
      lifter->factorize(stars);
      if (!problem.rise) {
        z = lifter->solve(loads, problem.support_height);
      } else {
        // z = z0 + t z1 with t = 1/s: z0 carries the support heights, z1 the loads.
        const Eigen::VectorXd z0 = lifter->solve(Eigen::VectorXd::Zero(nv), problem.support_height);
        const Eigen::VectorXd z1 = lifter->solve(loads, Eigen::VectorXd::Zero(nv));
        const double target = z_support_min + *problem.rise;
        if (z0.maxCoeff() > target)
          throw Error("rise " + num(*problem.rise) + " is below the highest support (" +
                      num(z0.maxCoeff() - z_support_min) + " above the lowest): give a larger rise");
        double t = 1;
        for (int k = 0; k < 200; ++k) {  // Newton on the convex piecewise-linear max_i (z0_i + t z1_i)
          Eigen::Index i;
          (z0 + t * z1).maxCoeff(&i);
          if (!(z1[i] > 0)) throw Error("the loads do not lift the shell above its supports: a rise cannot be reached");
          const double t_new = (target - z0[i]) / z1[i];
          if (t_new == t) break;
          t = t_new;
        }
        if (!(t > 0)) throw Error("the rise cannot be reached with a positive stress scale");
        z = z0 + t * z1;
        s = 1 / t;
      }
    } catch (const Error& e) {
      if (!step.failed) throw;
      throw Error(step.failure.substr(0, step.failure.find("; the ")) + "; its best iterate cannot be lifted (" +
                  e.what() + "), so no shell can be written");
    }
    R.seconds_heights += since(t_h);
    R.stress_scale = s;
    R.iterations += step.iterations;
    R.flips = step.flips;
    R.flip_rounds = step.rounds;
    R.ipopt_status = step.ipopt_status;
    R.newton_iterations += step.newton_iterations;
    R.ipopt_rounds = step.ipopt_rounds;
    R.ipopt_working_set = step.working_set;
    R.ipopt_active_constraints = step.active;
    R.message = step.message;
    R.heights = z;
    R.targets = targets;
    if (step.failed) {  // the best iterate, lifted exactly; no further self-weight iteration
      weight_failure = step.failure;
      R.failure = step.failure_kind;
      if (problem.self_weight.enabled()) R.self_weight_iterations = outer;
      break;
    }

    if (!problem.self_weight.enabled()) break;
    // --- self weight: density * thickness * 1/3 of each incident lifted triangle's area ---
    R.self_weight_iterations = outer;
    double zrange = 0;
    for (int v = 0; v < nv; ++v) zrange = std::max(zrange, std::abs(z[v] - z_support_min));
    if (z_prev.size() == nv && (z - z_prev).cwiseAbs().maxCoeff() <= options.self_weight_tolerance * std::max(zrange, 1e-300)) {
      settled = true;
      break;
    }
    if (progress && z_prev.size() == nv &&
        !progress({"self weight", outer, (z - z_prev).cwiseAbs().maxCoeff() / std::max(zrange, 1e-300)}))
      throw Error("solve cancelled by the user");
    if (outer == max_outer) break;  // keep loads consistent with z
    z_prev = z;
    Eigen::MatrixX3d X = wt.positions();
    X.col(2) = z;
    loads = problem.loads + selfWeightLoads(X, wt.faces(), problem.self_weight);
  }
  bool compression_only = R.message.empty();
  const std::string flips_message = R.message;

  // --- the result and its checks ---
  const WeightedTriangulation wt(mesh);
  R.weights = weights;
  R.loads = loads;
  R.shell = mesh;
  for (auto v : R.shell.vertices()) {
    auto q = R.shell.point(v);
    q[2] = R.heights[v.idx()];
    R.shell.set_point(v, q);
  }
  computeShellFigures(wt, options.negative_tolerance, R);

  // --- verdict ---
  // A failed weight solve is the one reason given (tension edges or an unsettled self weight are
  // its consequences); otherwise every check that failed, the first one classifying the failure.
  std::vector<std::string> problems;
  auto fail = [&](const char* kind, const std::string& why) {
    if (problems.empty() && R.failure.empty()) R.failure = kind;
    problems.push_back(why);
  };
  if (!weight_failure.empty()) problems.push_back(weight_failure);
  if (!(R.equilibrium_residual <= options.equilibrium_tolerance))
    fail("equilibrium", "equilibrium residual " + num(R.equilibrium_residual) + " exceeds " + num(options.equilibrium_tolerance));
  if (weight_failure.empty()) {
    if (problem.method != CompressionMethod::Newton && R.tension_edges > 0) {
      if (compression_only)
        fail("tension", std::to_string(R.tension_edges) + " edge(s) have negative dual lengths (tension)");
      compression_only = false;
    }
    if (!flips_message.empty()) fail("tension", flips_message);
    if (!settled)
      fail("self_weight", "self weight did not settle in " + std::to_string(options.max_self_weight_iterations) +
                              " iterations");
  }
  R.converged = problems.empty();
  if (R.converged) {
    std::ostringstream m;
    m << "in equilibrium (residual " << R.equilibrium_residual << ")";
    if (problem.method == CompressionMethod::Newton)
      m << ", " << R.tension_edges << " tension edge(s)";
    else
      m << ", compression-only";
    R.message = m.str();
  } else {
    std::string m;
    for (size_t k = 0; k < problems.size(); ++k) m += (k ? "; " : "") + problems[k];
    R.message = m;
  }
  R.seconds_total = since(t_start);
  return R;
}

}  // namespace ff
