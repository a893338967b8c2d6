#pragma once
// Unconstrained minimisation of a smooth function of a flat vector with L-BFGS (LBFGSpp, backtracking
// line search with the strong Wolfe conditions). A thin layer that adds what LBFGSpp lacks:
//   - the best point seen is always returned (LBFGSpp throws when the line search fails near the
//     round-off floor; that is reported as a status, never thrown);
//   - a progress/cancel callback after every evaluation;
//   - an objective may return +inf (or NaN) outside its domain (e.g. a folded triangle): the line
//     search then backtracks.
// Convergence: |g|_2 <= gradient_tolerance (absolute, in the objective's units).
#include <Eigen/Core>
#include <functional>
#include <string>

namespace ff {

struct LbfgsOptions {
  int memory = 6;                  // number of correction pairs (the paper used 5)
  int max_iterations = 500;        // L-BFGS iterations (0: unlimited)
  double gradient_tolerance = 1e-10;  // on |g|_2
  int max_linesearch = 40;         // trial steps per line search
  double wolfe = 0.9;              // curvature constant c2
  double armijo = 1e-4;            // sufficient-decrease constant c1
  void validate() const;           // throws std::invalid_argument naming the bad option
};

enum class LbfgsStatus { Converged, MaxIterations, LineSearchFailed, Cancelled, NotFinite };
const char* toString(LbfgsStatus s);

// value(x, grad) returns f(x) and writes grad (same size as x).
using LbfgsObjective = std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd& grad)>;
// Called after every evaluation with the evaluation count and the best value so far; false cancels.
using LbfgsProgress = std::function<bool(int evaluations, double best_value)>;

struct LbfgsResult {
  Eigen::VectorXd x;          // best point evaluated
  double value = 0;           // f(x)
  double gradient_norm = 0;   // |grad f(x)|_2
  int iterations = 0;         // L-BFGS iterations (line searches) completed
  int evaluations = 0;        // objective evaluations
  LbfgsStatus status = LbfgsStatus::MaxIterations;
  std::string message;
  bool converged() const { return status == LbfgsStatus::Converged; }
};

// Throws ff-independent std::invalid_argument only for invalid options or a non-finite f(x0).
LbfgsResult minimizeLbfgs(const LbfgsObjective& objective, const Eigen::VectorXd& x0,
                          const LbfgsOptions& options = {}, const LbfgsProgress& progress = {});

}  // namespace ff
