#include "formfinding/shell/shell_fit.h"

#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <vector>

#include "formfinding/base/error.h"
#include "formfinding/base/format_number.h"
#include "formfinding/base/stopwatch.h"
#include "formfinding/shell/fit_deviation.h"
#include "formfinding/shell/self_weight.h"
#include "formfinding/shell/fit_first_step.h"
#include "formfinding/shell/fit_refinement.h"
#include "formfinding/shell/height_lift.h"
#include "formfinding/shell/load_map.h"
#include "formfinding/shell/shell_equilibrium_weights.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/weights/free_chains.h"
#include "formfinding/weights/tension_rule.h"
#include "solver/anderson_acceleration.h"
#include "solver/ipopt_limited_memory.h"

namespace ff {

void FitOptions::validate() const {
  if (max_refine_iterations < 1) throw Error("fit: max_refine_iterations must be at least 1");
  if (!(refine_tolerance > 0)) throw Error("fit: refine_tolerance must be positive");
  if (!(equilibrium_tolerance > 0)) throw Error("fit: equilibrium_tolerance must be positive");
  if (!(target_tolerance > 0)) throw Error("fit: target_tolerance must be positive");
  if (!(self_weight_tolerance > 0)) throw Error("fit: self_weight_tolerance must be positive");
  if (max_self_weight_iterations < 1) throw Error("fit: max_self_weight_iterations must be at least 1");
}

const char* toString(FitStage s) { return s == FitStage::FirstStep ? "first step" : "refinement"; }

const char* toString(FitRefineMethod m) {
  return m == FitRefineMethod::GaussNewtonBarrier ? "gauss-newton barrier" : "ipopt limited-memory";
}

double planDiameter(const TriMesh& plan) {
  std::vector<Eigen::Vector2d> b;
  for (auto v : plan.vertices())
    if (plan.is_boundary(v)) b.emplace_back(plan.point(v)[0], plan.point(v)[1]);
  double d2 = 0;
  for (size_t i = 0; i < b.size(); ++i)
    for (size_t j = i + 1; j < b.size(); ++j) d2 = std::max(d2, (b[i] - b[j]).squaredNorm());
  return std::sqrt(d2);
}

namespace {

// With self weight, the fits around the loads of the last fitted surface stop once their RMS deviation
// changes by at most this (relative) from one to the next: the refinement determines the heights only
// to its tolerance (the optimum is flat: ~1e-5 of the heights move at the same RMS to 7 digits), so a
// height test at self_weight_tolerance is met only by an exact (self-supporting) target.
constexpr double kFitSettled = 1e-6;

// One lifted candidate: free weights, t = 1/s, heights and the objective f.
struct Candidate {
  Eigen::VectorXd w_free;
  double t = 1;
  Eigen::VectorXd z;
  double f = std::numeric_limits<double>::infinity();
};

void checkFitProblem(const FitProblem& problem) {
  checkShellProblem(problem.shell);
  const TriMesh& plan = problem.shell.plan;
  const int nv = static_cast<int>(plan.n_vertices());
  if (problem.target.size() != nv)
    throw Error("fit: " + std::to_string(problem.target.size()) + " target heights for " + std::to_string(nv) +
                " plan vertices");
  for (int v = 0; v < nv; ++v)
    if (!std::isfinite(problem.target[v]))
      throw Error("fit: the target height of vertex " + std::to_string(v) + " is not a number; fix the target");
}

// The heights the first step balances: the target at free vertices, the fixed support heights (the
// target's too when they are free: the start of the fitted ones).
Eigen::VectorXd balancedHeights(const FitProblem& problem) {
  Eigen::VectorXd z = problem.target;
  if (problem.free_support_heights) return z;
  for (Eigen::Index v = 0; v < z.size(); ++v)
    if (problem.shell.support[v]) z[v] = problem.shell.support_height[v];
  return z;
}

TriMesh withHeights(const TriMesh& plan, const Eigen::VectorXd& z) {
  TriMesh m = plan;
  for (auto v : m.vertices()) {
    auto p = m.point(v);
    p[2] = z[v.idx()];
    m.set_point(v, p);
  }
  return m;
}

// t of the w = 0 shell with the target's rise (a start and a scale for t): the rise of both over the
// w = 0 lift of the support heights alone (t = 0; 0 for supports at one height), so a linear term
// added to the target and its supports changes nothing.
double startingT(FitDeviation& dev, const Eigen::VectorXd& zbar) {
  const Eigen::VectorXd w0 = Eigen::VectorXd::Zero(dev.numWeights());
  dev.evaluate(w0, 0.0);
  const Eigen::VectorXd z_supports = dev.heights();
  double rise = 0;
  for (int v : dev.freeVertices()) rise = std::max(rise, zbar[v] - z_supports[v]);
  if (!(rise > 0))
    throw Error("fit: the target does not rise above the lowest support (rise " + formatNumber(rise) +
                " over the supports); a compression shell under downward loads must");
  dev.evaluate(w0, 1.0);
  const double unit_rise = (dev.heights() - z_supports).maxCoeff();
  return unit_rise > 0 ? rise / unit_rise : 1.0;
}

// The RMS deviation (length) of a lifted shell with f = 1/2 sum a_i d_i^2 over the area `area` = sum a_i.
double rmsOf(double area, double f) { return std::sqrt(2 * f / area); }
double rmsOf(const FitDeviation& dev, double f) { return rmsOf(dev.vertexAreas().sum(), f); }

// Step 2's progress as FitProgress (Refinement); always true without a callback.
bool reportRefinement(const FitCallback& progress, const FitDeviation& dev, int iteration, double f) {
  return !progress || progress({FitStage::Refinement, iteration, rmsOf(dev, f)});
}

Candidate lifted(FitDeviation& dev, const Eigen::VectorXd& w_free, double t) {
  Candidate c;
  c.w_free = w_free;
  c.t = t;
  c.f = dev.evaluate(w_free, t);
  c.z = dev.heights();
  return c;
}

// min f(w, t) / f_start over x = (w_F / ell^2, t / t_scale, z_B / ell with free support heights), the
// gradient by the adjoint.
class RefineObjective : public IpoptGradientObjective {
 public:
  RefineObjective(FitDeviation& dev, double ell, double t_scale, double f_scale)
      : dev_(dev), ell_(ell), ell2_(ell * ell), t_scale_(t_scale), f_scale_(f_scale) {}
  int numHeights() const { return dev_.freeSupportHeights() ? dev_.numSupports() : 0; }
  int size() const { return dev_.numWeights() + 1 + numHeights(); }
  // x of free weights, t and the deviation's current support heights.
  Eigen::VectorXd pack(const Eigen::VectorXd& w_free, double t) const {
    Eigen::VectorXd x(size());
    x << w_free / ell2_, t / t_scale_, dev_.supportHeightsAtSupports().head(numHeights()) / ell_;
    return x;
  }
  // The lifted shell of x (f = inf when it cannot be lifted).
  Candidate lift(const Eigen::VectorXd& x) {
    ok_ = false;  // lift anew: heights() must be x's
    if (!load(x)) return {};
    const int nw = dev_.numWeights();
    return {x.head(nw) * ell2_, x[nw] * t_scale_, dev_.heights(), f_};
  }
  double value(const Eigen::VectorXd& x) override {
    if (!load(x)) return std::numeric_limits<double>::quiet_NaN();
    return f_ / f_scale_;
  }
  void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) override {
    g.setConstant(x.size(), std::numeric_limits<double>::quiet_NaN());
    if (!load(x)) return;
    Eigen::VectorXd gw, gz;
    double gt = 0;
    dev_.gradient(gw, gt, numHeights() ? &gz : nullptr);
    g.head(gw.size()) = gw * (ell2_ / f_scale_);
    g[gw.size()] = gt * t_scale_ / f_scale_;
    if (numHeights()) g.tail(numHeights()) = gz * (ell_ / f_scale_);
  }

 private:
  bool load(const Eigen::VectorXd& x) {
    if (ok_ && x.size() == x_.size() && x == x_) return true;
    x_ = x;
    const int nw = dev_.numWeights();
    try {
      if (numHeights()) dev_.setSupportHeights(x.tail(numHeights()) * ell_);
      f_ = dev_.evaluate(x.head(nw) * ell2_, x[nw] * t_scale_);
      ok_ = std::isfinite(f_);
    } catch (const Error&) {
      ok_ = false;  // a singular L_FF: Ipopt backs off
    }
    return ok_;
  }
  FitDeviation& dev_;
  double ell_, ell2_, t_scale_, f_scale_;
  Eigen::VectorXd x_;
  double f_ = 0;
  bool ok_ = false;
};

// Step 2 by Ipopt with a limited-memory Hessian on the reduced problem (plans where the barrier has no
// interior start: refineFitApplies false); returns the lifted last iterate (f = inf when it cannot be lifted).
Candidate refineLimitedMemory(FitDeviation& dev, const Candidate& start, const FitOptions& options,
                              const FitCallback& progress, IpoptResult& ir) {
  const int nw = dev.numWeights();
  const double ell = dev.planEdgeLengths().mean();
  RefineObjective objective(dev, ell, start.t, start.f);
  const int nx = objective.size();
  // l*_e / ell = (l0_e + J_F w) / ell >= 0 on every edge with a free endpoint: rows of ell J_F.
  std::vector<int> rows;
  const Eigen::MatrixX2i& E = dev.edges();
  std::vector<bool> is_free(static_cast<size_t>(dev.numVertices()), false);
  for (int v : dev.freeVertices()) is_free[v] = true;
  std::vector<int> row_of(E.rows(), -1);
  for (Eigen::Index e = 0; e < E.rows(); ++e)
    if (is_free[E(e, 0)] || is_free[E(e, 1)]) {
      row_of[e] = static_cast<int>(rows.size());
      rows.push_back(static_cast<int>(e));
    }
  const Eigen::SparseMatrix<double>& J = dev.dualLengthJacobianFree();
  std::vector<Eigen::Triplet<double>> tr;
  for (int k = 0; k < J.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(J, k); it; ++it)
      if (row_of[it.row()] >= 0) tr.emplace_back(row_of[it.row()], it.col(), it.value() * ell);
  LinearConstraints lc;
  lc.A.resize(static_cast<Eigen::Index>(rows.size()), nx);
  lc.A.setFromTriplets(tr.begin(), tr.end());
  lc.lower.resize(static_cast<Eigen::Index>(rows.size()));
  lc.upper = Eigen::VectorXd::Constant(lc.lower.size(), std::numeric_limits<double>::infinity());
  for (size_t k = 0; k < rows.size(); ++k) lc.lower[static_cast<Eigen::Index>(k)] = -dev.dualLengthsAtZero()[rows[k]] / ell;
  const Eigen::VectorXd x0 = objective.pack(start.w_free, start.t);
  Eigen::VectorXd xl = Eigen::VectorXd::Constant(nx, -std::numeric_limits<double>::infinity());
  const Eigen::VectorXd xu = Eigen::VectorXd::Constant(nx, std::numeric_limits<double>::infinity());
  xl[nw] = 1e-8;
  IpoptOptions io;
  io.tolerance = options.refine_tolerance;
  io.dual_infeasibility = 1e-6;
  io.max_iterations = options.max_refine_iterations;
  const double f_start = start.f;
  const IpoptProgress step = [&](const IpoptIterate& it) {
    return reportRefinement(progress, dev, it.iteration, it.value * f_start);
  };
  ir = solveWithIpoptLimitedMemory(objective, lc, x0, xl, xu, io, step);
  if (ir.x.size() != nx || !ir.x.allFinite()) return {};
  return objective.lift(ir.x);
}

// Step 2 by Gauss-Newton steps on a log barrier (fit_refinement.h); returns the lifted last iterate
// (f = inf when it cannot be lifted).
Candidate refineBarrier(FitDeviation& dev, const Candidate& start, const FitOptions& options,
                        const FitCallback& progress, FitRefinement& r) {
  const FitStepCallback step = [&](int k, double f) { return reportRefinement(progress, dev, k, f); };
  r = refineFit(dev, start.w_free, start.t, options.max_refine_iterations, options.refine_tolerance, step);
  try {
    if (dev.freeSupportHeights()) dev.setSupportHeights(r.z_support);
    return lifted(dev, r.w_free, r.t);
  } catch (const Error&) {
    return {};
  }
}

int tensionCount(const FitDeviation& dev, const Candidate& c, const std::vector<bool>& support) {
  return static_cast<int>(
      findTensionEdges(dev.edges(), dev.dualLengths(c.w_free), support, dev.planEdgeLengths().mean()).edges.size());
}

void deviationFigures(const FitDeviation& dev, const Candidate& c, const Eigen::VectorXd& zbar,
                      const std::vector<bool>& support, FitDeviationFigures& fig) {
  const Eigen::VectorXd d = c.z - zbar;
  const Eigen::VectorXd& a = dev.vertexAreas();
  fig.max_abs = d.cwiseAbs().maxCoeff();
  fig.rms = std::sqrt(a.dot(d.cwiseProduct(d)) / a.sum());
  fig.objective = c.f;
  fig.tension_edges = tensionCount(dev, c, support);
}

// A plan with free edges: its chains' closure (free_chains.h) and the weights the fit counts from
// (u = 0, fit_deviation.h): a compression-only solve of the plan (method ipopt, H auto, the given
// loads without self weight), whose chains are closed with every dual length >= 0.
struct FreeEdgeStart {
  ChainClosure closure;
  Eigen::VectorXd weights;
};

std::optional<FreeEdgeStart> freeEdgeStart(const ShellProblem& sp) {
  FreeEdgeStart start{closeFreeChains(sp.plan, sp.support), {}};  // ChainError: straight, crossing, outward
  if (!start.closure.hasChains()) return std::nullopt;
  ShellProblem p = sp;
  p.H.reset();
  p.rise.reset();
  p.method = CompressionMethod::Ipopt;
  p.self_weight = {};
  const SelfSupportingResult r = solveSelfSupporting(p);
  if (!r.converged || r.tension_edges > 0)
    throw Error("fit: the plan with free edges has no compression-only solve to start from (" + r.message +
                "); solve it first and fix what that reports");
  start.weights = r.weights;
  return start;
}

// Free edges: the target's own exact weights, when it is self-supporting (step 1's case 1 in the
// chains' space): the least squares of sum_j (l*_ij(u) / l_ij)(zbar_i - zbar_j) = t rho_i at every
// free vertex over (u, t), l* = l*(0) + J_F u (one sparse LDL^T of the normal equations, #weights + 1
// square). Taken when its residual is <= tolerance x max rho, t > 0 and no member is in tension;
// else nullopt (the refinement starts from the solve).
std::optional<Candidate> exactChainWeights(FitDeviation& dev, const Eigen::VectorXd& zbar, double tolerance) {
  const Eigen::MatrixX2i& E = dev.edges();
  const int nf = dev.numFree(), nw = dev.numWeights();
  std::vector<int> row(static_cast<size_t>(dev.numVertices()), -1);
  for (int r = 0; r < nf; ++r) row[static_cast<size_t>(dev.freeVertices()[r])] = r;
  std::vector<Eigen::Triplet<double>> tr;
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    const double g = (zbar[E(e, 0)] - zbar[E(e, 1)]) / dev.planEdgeLengths()[e];
    if (row[E(e, 0)] >= 0) tr.emplace_back(row[E(e, 0)], static_cast<int>(e), g);
    if (row[E(e, 1)] >= 0) tr.emplace_back(row[E(e, 1)], static_cast<int>(e), -g);
  }
  Eigen::SparseMatrix<double> G(nf, E.rows());
  G.setFromTriplets(tr.begin(), tr.end());
  Eigen::SparseMatrix<double> A = G * dev.dualLengthJacobianFree();  // then the column of t: -rho_F
  A.conservativeResize(nf, nw + 1);
  double rho_max = 0;
  for (int r = 0; r < nf; ++r) {
    const double rho = dev.loads()[dev.freeVertices()[r]];
    if (rho != 0) A.insert(r, nw) = -rho;
    rho_max = std::max(rho_max, std::abs(rho));
  }
  A.makeCompressed();
  const Eigen::VectorXd b = -(G * dev.dualLengthsAtZero());
  Eigen::SparseMatrix<double> N = A.transpose() * A;
  double diag = 0;
  for (int k = 0; k < N.outerSize(); ++k) diag = std::max(diag, N.coeff(k, k));
  for (int k = 0; k < N.outerSize(); ++k) N.coeffRef(k, k) += 1e-14 * diag;
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(N);
  if (ldlt.info() != Eigen::Success) return std::nullopt;
  const Eigen::VectorXd x = ldlt.solve(A.transpose() * b);
  const double t = x[nw];
  if (!x.allFinite() || !(t > 0) || !((A * x - b).cwiseAbs().maxCoeff() <= tolerance * rho_max)) return std::nullopt;
  Candidate c = lifted(dev, x.head(nw), t);
  if (tensionCount(dev, c, dev.support()) > 0) return std::nullopt;
  return c;
}

// Step 1 (fit_first_step.h) and its lifted candidate; fills R's step-1 figures.
Candidate firstStep(const FitProblem& problem, FitDeviation& dev, const Eigen::VectorXd& zbar, const Eigen::VectorXd& loads,
                    double t0, const FitOptions& options, const FitCallback& progress, FitResult& R) {
  const ShellProblem& sp = problem.shell;
  IpoptOptions qp;  // step 1's interior point (fit_first_step.h) reads the tolerance: a start for step 2
  qp.tolerance = 1e-8;
  const IpoptProgress qp_progress = [&](const IpoptIterate& it) {
    return !progress || progress({FitStage::FirstStep, it.iteration, it.value});
  };
  const FitFirstStep step =
      fitFirstStep(withHeights(sp.plan, zbar), sp.support, loads, 1.0 / t0, options.target_tolerance, qp, qp_progress);
  R.cancelled = step.status == IpoptStatus::UserRequestedStop;
  R.target_self_supporting = step.target_self_supporting;
  R.target_residual = step.target_residual;
  R.target_tension_edges = step.exact_tension_edges;
  const Stopwatch lift_watch;
  const Candidate first = lifted(dev, dev.gather(step.weights), 1.0 / step.stress_scale);
  R.first_step.iterations = step.iterations;
  R.first_step.seconds = step.seconds + lift_watch.seconds();
  R.message = step.success ? "" : std::string("first step: its QP ended with ") + toString(*step.status) + "; ";
  return first;
}

// Steps 1 and 2 for fixed loads; fills the figures of `R` that do not need the final shell.
// R.cancelled when progress returned false (the candidate is then the last one lifted). With free
// edges (`edges`) step 1 does not run: its candidate is the start's shell with the target's rise.
// warm (the self weight's later fits): no step 1 either, the refinement starts from these weights
// (the last fit's) under the new loads, so that every fit stays in one local minimum (from scratch,
// fit_dome alternated between two, RMS 0.141906 and 0.141915, fit after fit); R's step-1 figures
// stay those of the first fit.
Candidate fitOnce(const FitProblem& problem, const Eigen::VectorXd& loads, const FitOptions& options,
                  const FitCallback& progress, const FreeEdgeStart* edges, const Candidate* warm, FitResult& R) {
  const ShellProblem& sp = problem.shell;
  const Eigen::VectorXd zbar = balancedHeights(problem);
  FitDeviation dev(sp.plan, sp.support, loads, zbar, problem.target, problem.free_support_heights,
                   edges ? &edges->closure : nullptr, edges ? edges->weights : Eigen::VectorXd());
  const double t0 = startingT(dev, problem.target);
  R.message.clear();
  std::optional<Candidate> exact;
  if (edges && !warm) exact = exactChainWeights(dev, zbar, options.target_tolerance);
  if (warm && dev.freeSupportHeights()) {
    Eigen::VectorXd zb(dev.numSupports());
    for (int k = 0; k < dev.numSupports(); ++k) zb[k] = warm->z[dev.supportVertices()[k]];
    dev.setSupportHeights(zb);
  }
  if (!warm) R.first_step = {};
  const Candidate first = warm    ? lifted(dev, warm->w_free, warm->t)
                          : exact ? *exact
                          : edges ? lifted(dev, Eigen::VectorXd::Zero(dev.numWeights()), t0)
                                  : firstStep(problem, dev, zbar, loads, t0, options, progress, R);
  if (!warm) deviationFigures(dev, first, problem.target, sp.support, R.first_step);
  R.refined = {};
  R.refined_kept = false;
  if (!warm) R.refine_from_zero_weights = false;
  R.refine_converged.reset();
  R.refine_status.reset();
  R.refine_method.reset();
  if (R.cancelled || !options.refine || !(first.f > 0) || exact) return first;  // exact: the target itself

  // The refinement starts from the first step or, when that lifts farther from the target, from the
  // w = 0 shell with the target's rise (when it is compression-only: a Delaunay plan); with free
  // edges from the solve's shell (u = 0) with the target's rise.
  const Stopwatch refine_watch;
  const Candidate zero = edges || warm ? first : lifted(dev, Eigen::VectorXd::Zero(dev.numWeights()), t0);
  if (!warm) R.refine_from_zero_weights = edges || (zero.f < first.f && tensionCount(dev, zero, sp.support) == 0);
  const Candidate& from = R.refine_from_zero_weights || warm ? zero : first;
  Candidate second;
  std::string stopped;
  const bool barrier = options.refine_method ? *options.refine_method == FitRefineMethod::GaussNewtonBarrier
                                             : refineFitApplies(dev);
  if (barrier) {
    FitRefinement fr;
    second = refineBarrier(dev, from, options, progress, fr);
    R.cancelled = fr.cancelled;
    R.refine_method = FitRefineMethod::GaussNewtonBarrier;
    R.refine_converged = fr.converged;
    R.refined.iterations = fr.iterations;
    if (!fr.converged) stopped = "refinement stopped before its tolerance (" + std::to_string(fr.iterations) + " steps); ";
  } else {
    IpoptResult ir;
    second = refineLimitedMemory(dev, from, options, progress, ir);
    R.cancelled = ir.status == IpoptStatus::UserRequestedStop;
    R.refine_method = FitRefineMethod::IpoptLimitedMemory;
    R.refine_status = ir.status;
    R.refine_converged = ir.success;
    R.refined.iterations = ir.iterations;
    if (!ir.success) stopped = std::string("refinement ended with Ipopt ") + toString(ir.status) + "; ";
  }
  R.refined.seconds = refine_watch.seconds();
  if (warm && !(second.f < first.f)) second = first;  // the last fit's weights stay the better: still refined
  if (!std::isfinite(second.f)) {
    R.message += "refinement gave no liftable weights; first step kept; ";
    return first;
  }
  deviationFigures(dev, second, problem.target, sp.support, R.refined);
  R.message += stopped;
  R.refined_kept = warm || (second.f < first.f && R.refined.tension_edges <= R.first_step.tension_edges);
  return R.refined_kept ? second : first;
}

// The result's heights: the exact lift of its weights with the dual lengths its figures are computed
// from (WeightedTriangulation's, shellResultFromWeights). The fit's own lifts use the affine form
// l*(0) + J_F w, equal up to round-off times |w|: with members at 600x the loads (the 1e4-vertex
// bench disk) that left the equilibrium residual at 5e-12 of the largest load. Supports keep z's.
// closure: the free chains (nullptr without), whose closure lengths join l* as in the result's figures.
Eigen::VectorXd finalHeights(const ShellProblem& sp, const Eigen::VectorXd& weights, const ChainClosure* closure,
                             const Eigen::VectorXd& scaled_loads, const Eigen::VectorXd& z) {
  const WeightedTriangulation wt(sp.plan);
  Eigen::VectorXd l, a;
  wt.dualLengthsAndAreas(weights, l, a);
  if (closure) l += closure->ghost(closure->space.coordinates(weights));
  return liftHeights(wt.edges(), l.cwiseQuotient(wt.edgeLengths()), scaled_loads, sp.support, z);
}

// The target's own equilibrium residual under the fitted network (the measure of
// target_residual: max_free |sum_j q_ij (zbar_i - zbar_j) - rho_i| / max_free rho), for plans
// with free edges, where step 1 does not run to measure it.
double targetResidual(const SelfSupportingResult& shell, const Eigen::VectorXd& zbar) {
  Eigen::VectorXd r = -shell.loads;
  for (Eigen::Index e = 0; e < shell.edges.rows(); ++e) {
    const int i = shell.edges(e, 0), j = shell.edges(e, 1);
    const double f = shell.force_densities[e] * (zbar[i] - zbar[j]);
    r[i] += f;
    r[j] -= f;
  }
  double worst = 0, rho = 0;
  for (Eigen::Index v = 0; v < r.size(); ++v)
    if (!shell.support[static_cast<size_t>(v)]) {
      worst = std::max(worst, std::abs(r[v]));
      rho = std::max(rho, std::abs(shell.loads[v]));
    }
  return rho > 0 ? worst / rho : worst;
}

}  // namespace

FitResult fitShell(const FitProblem& problem, const FitOptions& options, const FitCallback& progress) {
  options.validate();
  checkFitProblem(problem);
  const Stopwatch watch;
  const ShellProblem& sp = problem.shell;
  FitResult R;
  R.target = problem.target;
  R.diameter = planDiameter(sp.plan);
  const bool self_weight = sp.self_weight.enabled();
  double lowest_support = std::numeric_limits<double>::infinity();
  for (size_t v = 0; v < sp.support.size(); ++v)
    if (sp.support[v]) lowest_support = std::min(lowest_support, sp.support_height[static_cast<Eigen::Index>(v)]);
  const Eigen::MatrixX3i F = faceMatrix(sp.plan);
  const auto surfaceLoads = [&](const Eigen::VectorXd& z) {  // the given loads + the self weight of heights z
    Eigen::MatrixX3d X = vertexMatrix(sp.plan);
    X.col(2) = z;
    return Eigen::VectorXd(sp.loads + selfWeightLoads(X, F, sp.self_weight));
  };
  const std::optional<FreeEdgeStart> edges = freeEdgeStart(sp);
  const FreeEdgeStart* fe = edges ? &*edges : nullptr;
  const ChainClosure* closure = fe ? &fe->closure : nullptr;
  // The first fit's self weight is the target surface's own, the nearest guess of the fitted one's.
  Eigen::VectorXd loads = self_weight ? surfaceLoads(problem.target) : sp.loads, z_prev;
  Candidate best;
  bool fits_settled = !self_weight;
  const double area = vertexAreaShares(sp.plan).sum();
  const int max_outer = self_weight ? options.max_self_weight_iterations : 1;
  double rms_prev = 0;
  for (int outer = 1; outer <= max_outer; ++outer) {
    const bool warm = outer > 1 && !R.target_self_supporting;
    best = fitOnce(problem, loads, options, progress, fe, warm ? &best : nullptr, R);
    if (R.cancelled) {
      R.converged = false;
      R.message = "fit cancelled by the user";
      R.seconds = watch.seconds();
      return R;
    }
    if (!self_weight) break;
    R.self_weight_iterations = outer;
    const double rms = rmsOf(area, best.f);
    if (z_prev.size() && (heightChange(best.z, z_prev, lowest_support).settled(options.self_weight_tolerance) ||
                          std::abs(rms - rms_prev) <= kFitSettled * rms_prev)) {
      fits_settled = true;
      break;
    }
    z_prev = best.z;
    rms_prev = rms;
    loads = surfaceLoads(best.z);
  }

  FitDeviation dev(sp.plan, sp.support, loads, sp.support_height, problem.target, false, closure,
                   fe ? fe->weights : Eigen::VectorXd());
  Eigen::VectorXd weights = dev.scatter(best.w_free);
  if (closure) weights = closure->consistentWeights(sp.plan, weights, dev.spaceCoordinates(best.w_free));
  best.z = finalHeights(sp, weights, closure, best.t * loads, best.z);
  bool settled = fits_settled;
  if (self_weight) {
    // The loads of this very surface: z = lift(t (given + self weight of z)) with the fitted weights,
    // Anderson-accelerated (at a fixed stress scale its slow mode contracts by only ~0.8 a lift, where
    // the solve's rise rescales it away). The result is the last exact lift, of loads of heights that
    // moved by at most self_weight_tolerance.
    settled = false;
    AndersonAcceleration aa;
    Eigen::VectorXd z = best.z;
    for (int k = 0; k < options.max_self_weight_iterations && !settled; ++k) {
      loads = surfaceLoads(z);
      const Eigen::VectorXd lifted_z = finalHeights(sp, weights, closure, best.t * loads, z);
      settled = heightChange(lifted_z, z, lowest_support).settled(options.self_weight_tolerance);
      best.z = lifted_z;
      z = aa.next(z, lifted_z);
    }
    settled = settled && fits_settled;
  }
  SelfSupportingOptions so;
  so.equilibrium_tolerance = options.equilibrium_tolerance;
  R.shell = shellResultFromWeights(withHeights(sp.plan, best.z), sp.support, weights, loads, 1.0 / best.t, 0.0,
                                   CompressionMethod::Ipopt, so, true, closure);
  if (closure) {
    R.target_residual = targetResidual(R.shell, problem.target);
    R.target_self_supporting = R.target_residual <= options.target_tolerance && R.shell.tension_edges == 0;
    R.target_tension_edges = -1;  // no exact weights of the target were sought (no step 1)
  }
  R.shell.iterations = R.first_step.iterations + R.refined.iterations;
  R.shell.self_weight_iterations = R.self_weight_iterations;
  R.deviation = best.z - problem.target;
  R.max_deviation = R.deviation.cwiseAbs().maxCoeff();
  for (int b : dev.supportVertices()) R.support_max_deviation = std::max(R.support_max_deviation, std::abs(R.deviation[b]));
  const Eigen::VectorXd& a = dev.vertexAreas();
  R.rms_deviation = std::sqrt(a.dot(R.deviation.cwiseProduct(R.deviation)) / a.sum());
  R.converged = R.shell.converged && settled;
  char line[300];
  std::snprintf(line, sizeof line, "deviation max %.3e, RMS %.3e (%.3e of the diameter), %s step kept; %s",
                R.max_deviation, R.rms_deviation, R.rms_deviation / R.diameter, R.refined_kept ? "refined" : "first",
                R.shell.message.c_str());
  R.message += line;
  if (!settled) R.message += "; the self weight did not settle in " + std::to_string(max_outer) + " iterations";
  R.shell.message = R.message;
  R.seconds = watch.seconds();
  R.shell.seconds_total = R.seconds;
  return R;
}

}  // namespace ff
