#include "solver/newton.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "solver/conjugate_gradient.h"
#include "solver/sparse_cholesky.h"

namespace ff {

void NewtonOptions::validate() const {
  if (max_iterations < 1) throw std::invalid_argument("max_iterations must be at least 1");
  if (!(gradient_tolerance > 0)) throw std::invalid_argument("gradient_tolerance must be positive");
  if (!(armijo > 0 && armijo < 0.5)) throw std::invalid_argument("armijo must lie in (0, 0.5)");
  if (!(backtrack > 0 && backtrack < 1)) throw std::invalid_argument("backtrack must lie in (0, 1)");
  if (!(min_step > 0 && min_step < 1)) throw std::invalid_argument("min_step must lie in (0, 1)");
  if (max_shift_attempts < 0) throw std::invalid_argument("max_shift_attempts must be >= 0");
  if (max_boundary_crawl < 0) throw std::invalid_argument("max_boundary_crawl must be >= 0");
  if (!(runaway_growth == 0 || runaway_growth > 1)) throw std::invalid_argument("runaway_growth must be 0 or above 1");
  if (max_cg_iterations < 1) throw std::invalid_argument("max_cg_iterations must be at least 1");
  if (!(roundoff_gradient == 0 || roundoff_gradient >= gradient_tolerance))
    throw std::invalid_argument("roundoff_gradient must be 0 or at least gradient_tolerance");
}

const char* toString(NewtonStatus s) {
  switch (s) {
    case NewtonStatus::Converged: return "converged";
    case NewtonStatus::MaxIterations: return "iteration limit reached";
    case NewtonStatus::LineSearchStalled: return "line search stalled";
    case NewtonStatus::Cancelled: return "cancelled";
    case NewtonStatus::NotInDomain: return "start point outside the domain";
  }
  return "unknown";
}

namespace {

struct LineSearch {
  bool accepted = false;
  bool domain_cut = false;  // some trial step left the domain
  double t = 1.0;
  double f = 0;
};

// Backtracking from t = 1 along p (slope = p.g < 0): the first x + t p inside the domain with
// Armijo decrease, or, where energy differences are at round-off, with a smaller |g|_inf.
// x_trial, g_trial: scratch of x's size.
LineSearch searchLine(NewtonProblem& problem, const Eigen::VectorXd& x, const Eigen::VectorXd& p, double slope,
                      double f, double gnorm, const NewtonOptions& options, Eigen::VectorXd& x_trial,
                      Eigen::VectorXd& g_trial) {
  LineSearch ls;
  for (; ls.t >= options.min_step; ls.t *= options.backtrack) {
    x_trial = x + ls.t * p;
    if (!problem.inDomain(x_trial)) {
      ls.domain_cut = true;
      continue;
    }
    ls.f = problem.value(x_trial);
    if (!std::isfinite(ls.f)) continue;
    if (ls.f <= f + options.armijo * ls.t * slope) {
      ls.accepted = true;
    } else if (std::abs(ls.f - f) <= 1e-12 * (std::abs(f) + 1e-300) * 16) {
      // Energy differences are at round-off: judge the step by the gradient instead.
      problem.gradient(x_trial, g_trial);
      if (g_trial.lpNorm<Eigen::Infinity>() < gnorm) ls.accepted = true;
    }
    if (ls.accepted) return ls;
  }
  return ls;
}

// The Newton direction -H^-1 g (H shifted along its diagonal if it is not positive definite),
// or -g where that fails or is not a descent direction. With reuse_factor and a factor of H's
// pattern at hand, CG preconditioned by it first, to the relative residual eta.
void newtonDirection(NewtonProblem& problem, const Eigen::VectorXd& x, const Eigen::VectorXd& g,
                     const NewtonOptions& options, double eta, Eigen::SparseMatrix<double>& H, SparseCholesky& cholesky,
                     Eigen::VectorXd& p, NewtonResult& counts) {
  problem.hessian(x, H);
  if (options.reuse_factor && cholesky.factored() && cholesky.samePattern(H)) {
    const Eigen::VectorXd b = -g;
    const ConjugateGradientResult cg = preconditionedConjugateGradient(H, cholesky, b, eta, options.max_cg_iterations, p);
    counts.cg_iterations += cg.iterations;
    if (cg.converged && p.allFinite() && p.dot(g) < 0) {
      ++counts.cg_steps;
      return;
    }
  }
  ++counts.factorizations;
  bool ok = cholesky.factorize(H);
  if (!ok) {
    // Not positive definite: shift the diagonal, growing from a fraction of its mean.
    const double mean_diag = std::abs(H.diagonal().mean()) + 1e-300;
    double shift = 1e-8 * mean_diag;
    for (int s = 0; s < options.max_shift_attempts && !ok; ++s, shift *= 100) {
      ok = cholesky.factorize(H, shift);
      ++counts.factorizations;
    }
    ++counts.shifted_factorizations;
  }
  if (ok) p = -cholesky.solve(g);
  if (!ok || !p.allFinite() || p.dot(g) >= 0) p = -g;  // steepest descent as the last resort
}

// Eisenstat-Walker choice 2 (see newton.h) for the step after one from |g| = previous to |g| = now.
double forcingTerm(double now, double previous, double eta_before) {
  double eta = previous > 0 ? 0.9 * (now / previous) * (now / previous) : 0.1;
  const double safeguard = 0.9 * eta_before * eta_before;
  if (safeguard > 0.1) eta = std::max(eta, safeguard);
  return std::clamp(eta, 1e-12, 0.1);
}

}  // namespace

NewtonResult minimizeNewton(NewtonProblem& problem, Eigen::VectorXd x, const NewtonOptions& options,
                            const NewtonProgress& progress) {
  options.validate();
  NewtonResult result;
  const Eigen::Index n = x.size();
  if (!problem.inDomain(x)) {
    result.x = std::move(x);
    result.status = NewtonStatus::NotInDomain;
    result.message = "the starting point lies outside the energy's domain";
    return result;
  }
  Eigen::VectorXd g(n), g_trial(n), p(n), x_trial(n);
  Eigen::SparseMatrix<double> H;
  SparseCholesky own_factor;
  SparseCholesky& cholesky = options.factor ? *options.factor : own_factor;
  double eta = 0.1;
  double f = problem.value(x);
  problem.gradient(x, g);
  double gnorm = n ? g.lpNorm<Eigen::Infinity>() : 0.0;
  int crawl = 0, stagnant = 0;  // iterations in a row: crawling along the domain; not halving |g|
  double smallest = gnorm;      // the smallest |g|_inf so far

  int it = 0;
  for (; it < options.max_iterations; ++it) {
    if (gnorm <= options.gradient_tolerance) break;
    if (options.roundoff_gradient > 0 && gnorm <= options.roundoff_gradient && stagnant >= 2) {
      result.at_roundoff = true;
      break;
    }
    newtonDirection(problem, x, g, options, eta, H, cholesky, p, result);
    const LineSearch ls = searchLine(problem, x, p, p.dot(g), f, gnorm, options, x_trial, g_trial);
    if (!ls.accepted) {
      result.status = NewtonStatus::LineSearchStalled;
      std::ostringstream msg;
      msg << "Newton line search stalled at iteration " << it + 1 << " with gradient " << gnorm
          << " (no step of length >= " << options.min_step << " stays in the domain and decreases the energy)";
      result.message = msg.str();
      break;
    }
    x.swap(x_trial);
    f = ls.f;
    problem.gradient(x, g);
    const double previous = gnorm;
    gnorm = g.lpNorm<Eigen::Infinity>();
    eta = forcingTerm(gnorm, previous, eta);
    stagnant = gnorm > 0.5 * previous ? stagnant + 1 : 0;
    crawl = ls.domain_cut && gnorm > 0.9 * previous ? crawl + 1 : 0;
    if (progress && !progress({it + 1, f, gnorm, ls.t})) {
      ++it;
      result.status = NewtonStatus::Cancelled;
      result.message = "cancelled by the user";
      break;
    }
    smallest = std::min(smallest, gnorm);
    if (options.runaway_growth > 0 && gnorm > options.runaway_growth * smallest) {
      ++it;
      result.status = NewtonStatus::LineSearchStalled;
      std::ostringstream msg;
      msg << "Newton runs away: the gradient grew from " << smallest << " to " << gnorm
          << " (the energy falls without bound along the search)";
      result.message = msg.str();
      break;
    }
    if (options.max_boundary_crawl > 0 && crawl >= options.max_boundary_crawl) {
      ++it;
      result.status = NewtonStatus::LineSearchStalled;
      result.crawled = true;
      std::ostringstream msg;
      msg << "Newton crawls along the domain's boundary: " << crawl << " steps in a row cut short by the domain "
          << "(the last to " << ls.t << ") left the gradient at " << gnorm;
      result.message = msg.str();
      break;
    }
  }
  if (result.message.empty()) {
    if (gnorm <= options.gradient_tolerance || result.at_roundoff) {
      result.status = NewtonStatus::Converged;
      std::ostringstream msg;
      msg << "converged";
      if (result.at_roundoff && gnorm > options.gradient_tolerance) msg << " at round-off (gradient " << gnorm << ")";
      result.message = msg.str();
      if (gnorm <= options.gradient_tolerance) result.at_roundoff = false;
    } else {
      result.status = NewtonStatus::MaxIterations;
      std::ostringstream msg;
      msg << "Newton reached its limit of " << options.max_iterations << " iterations with gradient " << gnorm;
      result.message = msg.str();
    }
  }
  result.x = std::move(x);
  result.iterations = it;
  result.value = f;
  result.gradient_norm = gnorm;
  return result;
}

}  // namespace ff
