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
//
// Factor reuse (reuse_factor; an inexact Newton): a step is first solved by conjugate gradients
// preconditioned with the factor of an earlier Hessian of the same pattern (this solve's last one,
// or that of `factor`, a caller-owned factor kept across solves, e.g. by a warm re-solve), to the
// relative residual eta_k of Eisenstat and Walker (1996, choice 2: eta_k = 0.9 (|g_k| / |g_k-1|)^2,
// safeguarded by 0.9 eta_k-1^2 when that exceeds 0.1, capped at 0.1 and floored at 1e-12; 0.1 for
// the first step). Only when CG does not get there in max_cg_iterations (or H is not positive
// definite) is H factorised, and that factor is kept for the next steps. The convergence test is
// the exact gradient's, as without reuse, so the result meets the same tolerance; the iterates
// differ from exact Newton's by the inexact steps.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <functional>
#include <string>

namespace ff {

class SparseCholesky;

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
  bool reuse_factor = false;        // see "Factor reuse" above
  int max_cg_iterations = 12;       // CG iterations tried before a factorisation (reuse_factor)
  SparseCholesky* factor = nullptr;  // caller-owned factor kept across solves (nullptr: the solve's own)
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
  int factorizations = 0;    // numeric factorisations of H (shifted attempts included)
  int cg_steps = 0;          // Newton steps solved by CG with an earlier factor (reuse_factor)
  int cg_iterations = 0;     // their CG iterations, in all
  bool at_roundoff = false;  // converged by the round-off floor, not by gradient_tolerance
  bool crawled = false;      // stopped because it crawled along the domain's boundary
  std::string message;
  bool converged() const { return status == NewtonStatus::Converged; }
};

NewtonResult minimizeNewton(NewtonProblem& problem, Eigen::VectorXd x0, const NewtonOptions& options,
                            const NewtonProgress& progress = {});

}  // namespace ff
