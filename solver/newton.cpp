#include "solver/newton.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "solver/sparse_cholesky.h"

namespace ff {

void NewtonOptions::validate() const {
  if (max_iterations < 1) throw std::invalid_argument("max_iterations must be at least 1");
  if (!(gradient_tolerance > 0)) throw std::invalid_argument("gradient_tolerance must be positive");
  if (!(armijo > 0 && armijo < 0.5)) throw std::invalid_argument("armijo must lie in (0, 0.5)");
  if (!(backtrack > 0 && backtrack < 1)) throw std::invalid_argument("backtrack must lie in (0, 1)");
  if (!(min_step > 0 && min_step < 1)) throw std::invalid_argument("min_step must lie in (0, 1)");
  if (max_shift_attempts < 0) throw std::invalid_argument("max_shift_attempts must be >= 0");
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
  SparseCholesky cholesky;
  double f = problem.value(x);
  problem.gradient(x, g);
  double gnorm = n ? g.lpNorm<Eigen::Infinity>() : 0.0;

  int it = 0;
  for (; it < options.max_iterations; ++it) {
    if (gnorm <= options.gradient_tolerance) break;
    problem.hessian(x, H);
    if (!cholesky.analyzed()) cholesky.analyze(H);
    bool ok = cholesky.factorize(H);
    if (!ok) {
      // Not positive definite: shift the diagonal, growing from a fraction of its mean.
      const double mean_diag = std::abs(H.diagonal().mean()) + 1e-300;
      double shift = 1e-8 * mean_diag;
      for (int s = 0; s < options.max_shift_attempts && !ok; ++s, shift *= 100) ok = cholesky.factorize(H, shift);
      ++result.shifted_factorizations;
    }
    if (ok) p = -cholesky.solve(g);
    if (!ok || !p.allFinite() || p.dot(g) >= 0) p = -g;  // steepest descent as the last resort

    const double slope = p.dot(g);
    double t = 1.0;
    bool accepted = false;
    double f_trial = f;
    while (t >= options.min_step) {
      x_trial = x + t * p;
      if (problem.inDomain(x_trial)) {
        f_trial = problem.value(x_trial);
        if (std::isfinite(f_trial)) {
          if (f_trial <= f + options.armijo * t * slope) {
            accepted = true;
          } else if (std::abs(f_trial - f) <= 1e-12 * (std::abs(f) + 1e-300) * 16) {
            // Energy differences are at round-off: judge the step by the gradient instead.
            problem.gradient(x_trial, g_trial);
            if (g_trial.lpNorm<Eigen::Infinity>() < gnorm) accepted = true;
          }
        }
      }
      if (accepted) break;
      t *= options.backtrack;
    }
    if (!accepted) {
      result.status = NewtonStatus::LineSearchStalled;
      std::ostringstream msg;
      msg << "Newton line search stalled at iteration " << it + 1 << " with gradient " << gnorm
          << " (no step of length >= " << options.min_step << " stays in the domain and decreases the energy)";
      result.message = msg.str();
      break;
    }
    x.swap(x_trial);
    f = f_trial;
    problem.gradient(x, g);
    gnorm = g.lpNorm<Eigen::Infinity>();
    if (progress && !progress({it + 1, f, gnorm, t})) {
      ++it;
      result.status = NewtonStatus::Cancelled;
      result.message = "cancelled by the user";
      break;
    }
  }
  if (result.message.empty()) {
    if (gnorm <= options.gradient_tolerance) {
      result.status = NewtonStatus::Converged;
      result.message = "converged";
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
