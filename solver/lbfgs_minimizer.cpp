#include "solver/lbfgs_minimizer.h"

#include <LBFGS.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ff {

void LbfgsOptions::validate() const {
  if (memory < 1) throw std::invalid_argument("L-BFGS memory must be at least 1");
  if (max_iterations < 0) throw std::invalid_argument("L-BFGS max_iterations must be >= 0");
  if (!(gradient_tolerance >= 0)) throw std::invalid_argument("L-BFGS gradient_tolerance must be >= 0");
  if (max_linesearch < 1) throw std::invalid_argument("L-BFGS max_linesearch must be >= 1");
  if (!(armijo > 0 && armijo < 0.5)) throw std::invalid_argument("L-BFGS armijo must be in (0, 0.5)");
  if (!(wolfe > armijo && wolfe < 1)) throw std::invalid_argument("L-BFGS wolfe must be in (armijo, 1)");
}

const char* toString(LbfgsStatus s) {
  switch (s) {
    case LbfgsStatus::Converged: return "converged";
    case LbfgsStatus::MaxIterations: return "max_iterations";
    case LbfgsStatus::LineSearchFailed: return "line_search_failed";
    case LbfgsStatus::Cancelled: return "cancelled";
    case LbfgsStatus::NotFinite: return "not_finite";
  }
  return "unknown";
}

namespace {

struct CancelSignal {};

// Wraps the objective: counts evaluations, keeps the best finite point, reports progress.
struct TrackingObjective {
  const LbfgsObjective& f;
  const LbfgsProgress& progress;
  LbfgsResult& best;
  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& grad) {
    double v = f(x, grad);
    ++best.evaluations;
    if (!std::isfinite(v) || !grad.allFinite()) {
      v = std::numeric_limits<double>::infinity();
      grad.setZero();
    } else if (v < best.value) {
      best.value = v;
      best.x = x;
      best.gradient_norm = grad.norm();
    }
    if (progress && !progress(best.evaluations, best.value)) throw CancelSignal{};
    return v;
  }
};

}  // namespace

LbfgsResult minimizeLbfgs(const LbfgsObjective& objective, const Eigen::VectorXd& x0, const LbfgsOptions& options,
                          const LbfgsProgress& progress) {
  options.validate();
  LbfgsResult best;
  best.value = std::numeric_limits<double>::infinity();
  best.x = x0;
  {
    Eigen::VectorXd g(x0.size());
    const double v = objective(x0, g);
    best.evaluations = 1;
    if (!std::isfinite(v) || !g.allFinite()) {
      best.status = LbfgsStatus::NotFinite;
      best.message = "the objective is not finite at the starting point";
      best.value = v;
      return best;
    }
    best.value = v;
    best.gradient_norm = g.norm();
    if (best.gradient_norm <= options.gradient_tolerance) {
      best.status = LbfgsStatus::Converged;
      best.message = "converged at the starting point";
      return best;
    }
  }
  LBFGSpp::LBFGSParam<double> param;
  param.m = options.memory;
  param.epsilon = options.gradient_tolerance;
  param.epsilon_rel = 0;
  param.past = 0;  // LBFGSpp's relative-decrease test compares against max(|f|, 1): useless near f = 0
  param.delta = 0;
  param.max_iterations = options.max_iterations;
  param.max_linesearch = options.max_linesearch;
  param.linesearch = LBFGSpp::LBFGS_LINESEARCH_BACKTRACKING_STRONG_WOLFE;
  param.ftol = options.armijo;
  param.wolfe = options.wolfe;
  LBFGSpp::LBFGSSolver<double> solver(param);
  TrackingObjective tracked{objective, progress, best};
  Eigen::VectorXd x = x0;
  double fx = 0;
  try {
    best.iterations = solver.minimize(tracked, x, fx);
    if (best.gradient_norm <= options.gradient_tolerance) {
      best.status = LbfgsStatus::Converged;
      best.message = "gradient norm below tolerance";
    } else {
      best.status = LbfgsStatus::MaxIterations;
      best.message = "stopped after the maximum number of iterations";
    }
  } catch (const CancelSignal&) {
    best.status = LbfgsStatus::Cancelled;
    best.message = "cancelled";
  } catch (const std::exception& e) {
    // LBFGSpp gives up when no step decreases f any more (round-off floor) or the direction is bad.
    best.status = best.gradient_norm <= options.gradient_tolerance ? LbfgsStatus::Converged
                                                                   : LbfgsStatus::LineSearchFailed;
    best.message = std::string("line search: ") + e.what();
  }
  return best;
}

}  // namespace ff
