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
// Threads: MUMPS is not re-entrant, so solveWithIpopt holds one process-wide lock for the whole
// solve: any thread may call it, concurrent calls run one after the other (each as it would
// alone). The objective and the progress callback run under that lock and must not call
// solveWithIpopt themselves.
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
  // "mu_strategy": "adaptive" (default here) or Ipopt's own default "monotone", which runs off on
  // packed, non-Delaunay plans (bench/README.md, "Solve").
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

// Ipopt's ApplicationReturnStatus, without Ipopt's headers (Unknown: a code this build does not know).
enum class IpoptStatus {
  SolveSucceeded,
  SolvedToAcceptableLevel,
  InfeasibleProblemDetected,
  SearchDirectionBecomesTooSmall,
  DivergingIterates,
  UserRequestedStop,  // the progress callback returned false
  FeasiblePointFound,
  MaximumIterationsExceeded,
  RestorationFailed,
  ErrorInStepComputation,
  MaximumCpuTimeExceeded,
  NotEnoughDegreesOfFreedom,
  InvalidProblemDefinition,
  InvalidOption,
  InvalidNumberDetected,
  UnrecoverableException,
  NonIpoptExceptionThrown,
  InsufficientMemory,
  InternalError,
  Unknown
};
// Ipopt's own name of the code, e.g. "Solve_Succeeded" ("Unknown_Ipopt_Status" for Unknown).
const char* toString(IpoptStatus s);
// The inverse of toString; throws std::invalid_argument naming the text otherwise.
IpoptStatus parseIpoptStatus(const std::string& name);

struct IpoptResult {
  Eigen::VectorXd x;                 // n
  Eigen::VectorXd multipliers;       // m constraint multipliers
  bool success = false;              // SolveSucceeded or SolvedToAcceptableLevel
  IpoptStatus status = IpoptStatus::Unknown;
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
