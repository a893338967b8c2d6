#pragma once
// Safeguarded Newton minimisation of a smooth convex energy with a sparse Hessian.
//
// Each iteration solves H p = -g with CHOLMOD (symbolic analysis once, reused every iteration;
// if H is not positive definite a growing diagonal shift is tried, then steepest descent), then
// backtracks from t = 1 until x + t p lies in the problem's domain (e.g. the dual metric
// polytope, Eq. 8) and the energy decreases (Armijo). Near the optimum, where energy differences
// drown in round-off, a step that reduces |g|_inf is accepted instead.
// Convergence: |g|_inf <= gradient_tolerance, or, with roundoff_gradient set, |g|_inf at or below
// it and no longer falling (round-off: more iterations cannot help). A search that crawls along
// the domain's boundary (every step cut short by the domain, the gradient barely moving) stops at
// once as LineSearchStalled instead of creeping on to the iteration limit; so does one whose
// gradient runs away (an energy unbounded below outside its convex domain). Failure is reported,
// never thrown: the result holds the best iterate, its status and a one-line message.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <functional>
#include <string>

namespace ff {

class NewtonProblem {
 public:
  virtual ~NewtonProblem() = default;
  virtual double value(const Eigen::VectorXd& x) = 0;
  virtual void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) = 0;
  // Must produce the same sparsity pattern at every x (lower triangle is read).
  virtual void hessian(const Eigen::VectorXd& x, Eigen::SparseMatrix<double>& H) = 0;
  virtual bool inDomain(const Eigen::VectorXd& x) { return true; }
};

struct NewtonOptions {
  int max_iterations = 100;         // Newton steps
  double gradient_tolerance = 1e-12;  // on |g|_inf, in the problem's units
  double armijo = 1e-4;             // sufficient decrease constant c1
  double backtrack = 0.5;           // step shrink factor
  double min_step = 1e-12;          // a line search below this step has stalled
  int max_shift_attempts = 8;       // diagonal shifts tried when H is not positive definite
  // Crawl: this many iterations in a row whose step the domain cut below 1 while |g|_inf fell by
  // less than 10% end the solve (LineSearchStalled). 0 turns the test off.
  int max_boundary_crawl = 2;
  // Runaway: |g|_inf above this multiple of the smallest |g|_inf seen ends the solve
  // (LineSearchStalled): the energy is unbounded below where the search went. 0 turns it off.
  double runaway_growth = 1e6;
  // Round-off floor (0 = none; else >= gradient_tolerance): once |g|_inf <= roundoff_gradient,
  // two iterations in a row that do not halve it count as convergence (at_roundoff).
  double roundoff_gradient = 0;
  void validate() const;            // throws std::invalid_argument naming the bad option
};

enum class NewtonStatus { Converged, MaxIterations, LineSearchStalled, Cancelled, NotInDomain };
const char* toString(NewtonStatus s);

struct NewtonIterate {
  int iteration;
  double value;
  double gradient_norm;  // |g|_inf
  double step;           // accepted line-search step t
};
// Called after every iteration; return false to cancel.
using NewtonProgress = std::function<bool(const NewtonIterate&)>;

struct NewtonResult {
  Eigen::VectorXd x;
  NewtonStatus status = NewtonStatus::MaxIterations;
  int iterations = 0;
  double value = 0;
  double gradient_norm = 0;
  int shifted_factorizations = 0;
  bool at_roundoff = false;  // converged by the round-off floor, not by gradient_tolerance
  bool crawled = false;      // stopped because it crawled along the domain's boundary
  std::string message;
  bool converged() const { return status == NewtonStatus::Converged; }
};

NewtonResult minimizeNewton(NewtonProblem& problem, Eigen::VectorXd x0, const NewtonOptions& options,
                            const NewtonProgress& progress = {});

}  // namespace ff
