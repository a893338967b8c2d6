#pragma once
// A smooth objective under sparse linear constraints, solved by Ipopt (interior point, MUMPS):
//
//   min_x f(x)   s.t.   x_lower <= x <= x_upper,   c_lower <= A x <= c_upper
//
// with the exact gradient and the exact sparse Hessian of f (the Hessian of the Lagrangian is
// obj_factor * Hess f, the constraints being linear). A non-convex f is fine: Ipopt's inertia
// correction regularises the KKT system. Ipopt itself is included only in ipopt_problem.cpp.
// Infinite bounds are +-infinity (std::numeric_limits<double>::infinity()).
// Failure is reported (success = false, status says Ipopt's return code), never thrown; bad
// arguments (sizes, NaN) throw std::invalid_argument.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <functional>
#include <string>

namespace ff {

class IpoptObjective {
 public:
  virtual ~IpoptObjective() = default;
  virtual double value(const Eigen::VectorXd& x) = 0;
  virtual void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) = 0;
  // Hessian of f at x, n x n; must keep the same sparsity pattern at every x (entries may be 0).
  // Both triangles or the lower one may be stored: only entries with row >= col are read.
  virtual void hessian(const Eigen::VectorXd& x, Eigen::SparseMatrix<double>& H) = 0;
};

struct LinearConstraints {
  Eigen::SparseMatrix<double> A;  // m x n
  Eigen::VectorXd lower, upper;   // m each
};

struct IpoptOptions {
  double tolerance = 1e-10;              // Ipopt "tol" (scaled NLP error)
  double constraint_violation = 1e-12;   // "constr_viol_tol" (absolute, unscaled)
  double dual_infeasibility = 1e-8;      // "dual_inf_tol" (absolute, unscaled)
  double bound_relax_factor = 0;         // 0: bounds and constraint bounds are never relaxed
  int max_iterations = 1000;
  int print_level = 0;                   // 0 silent .. 12
  double max_seconds = 1e6;              // "max_cpu_time"
  std::string linear_solver = "mumps";
  // "mu_strategy": "adaptive" (default here) or Ipopt's own default "monotone". Measured on a
  // packed (non-Delaunay) 412-vertex dome plan: monotone ran off to |w| ~ 1e12 in 1000 iterations
  // at H = 1.01, 1.05, 1.5 and 3 (only 1.2 solved); adaptive solved all four. On the disk plans of
  // bench/ (1e3 .. 1e6 vertices) adaptive took 9 / 12 / 15 / 34 iterations, monotone 12 / 15 / 18 /
  // 18; time per reference solve 23 / 25 / 47 / 37x against 11 / 46 / 52 / 40x (bench/README.md).
  std::string mu_strategy = "adaptive";
  void validate() const;                 // throws std::invalid_argument naming the bad option
};

struct IpoptIterate {
  int iteration;
  double value;
  double primal_infeasibility;
  double dual_infeasibility;
};
using IpoptProgress = std::function<bool(const IpoptIterate&)>;  // false: stop

struct IpoptResult {
  Eigen::VectorXd x;                 // n
  Eigen::VectorXd multipliers;       // m constraint multipliers
  bool success = false;              // Solve_Succeeded or Solved_To_Acceptable_Level
  std::string status;                // Ipopt's return code, e.g. "Solve_Succeeded"
  int iterations = 0;
  double value = 0;
  double seconds = 0;
};

// x0, x_lower, x_upper: size n (empty bounds: unbounded).
IpoptResult solveWithIpopt(IpoptObjective& objective, const LinearConstraints& constraints,
                           const Eigen::VectorXd& x0, const Eigen::VectorXd& x_lower = {},
                           const Eigen::VectorXd& x_upper = {}, const IpoptOptions& options = {},
                           const IpoptProgress& progress = {});

}  // namespace ff
