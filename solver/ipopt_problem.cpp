#include "solver/ipopt_problem.h"
#include "solver/ipopt_limited_memory.h"

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpTNLP.hpp>

#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace ff {

void IpoptOptions::validate() const {
  if (!(tolerance > 0)) throw std::invalid_argument("ipopt tolerance must be positive");
  if (!(constraint_violation > 0)) throw std::invalid_argument("ipopt constraint_violation must be positive");
  if (!(dual_infeasibility > 0)) throw std::invalid_argument("ipopt dual_infeasibility must be positive");
  if (!(bound_relax_factor >= 0)) throw std::invalid_argument("ipopt bound_relax_factor must be >= 0");
  if (max_iterations < 0) throw std::invalid_argument("ipopt max_iterations must be >= 0");
  if (print_level < 0 || print_level > 12) throw std::invalid_argument("ipopt print_level must lie in 0..12");
  if (!(max_seconds > 0)) throw std::invalid_argument("ipopt max_seconds must be positive");
  if (mu_strategy != "adaptive" && mu_strategy != "monotone")
    throw std::invalid_argument("ipopt mu_strategy must be \"adaptive\" or \"monotone\", not \"" + mu_strategy + "\"");
}

const char* toString(IpoptStatus s) {
  switch (s) {
    case IpoptStatus::SolveSucceeded: return "Solve_Succeeded";
    case IpoptStatus::SolvedToAcceptableLevel: return "Solved_To_Acceptable_Level";
    case IpoptStatus::InfeasibleProblemDetected: return "Infeasible_Problem_Detected";
    case IpoptStatus::SearchDirectionBecomesTooSmall: return "Search_Direction_Becomes_Too_Small";
    case IpoptStatus::DivergingIterates: return "Diverging_Iterates";
    case IpoptStatus::UserRequestedStop: return "User_Requested_Stop";
    case IpoptStatus::FeasiblePointFound: return "Feasible_Point_Found";
    case IpoptStatus::MaximumIterationsExceeded: return "Maximum_Iterations_Exceeded";
    case IpoptStatus::RestorationFailed: return "Restoration_Failed";
    case IpoptStatus::ErrorInStepComputation: return "Error_In_Step_Computation";
    case IpoptStatus::MaximumCpuTimeExceeded: return "Maximum_CpuTime_Exceeded";
    case IpoptStatus::NotEnoughDegreesOfFreedom: return "Not_Enough_Degrees_Of_Freedom";
    case IpoptStatus::InvalidProblemDefinition: return "Invalid_Problem_Definition";
    case IpoptStatus::InvalidOption: return "Invalid_Option";
    case IpoptStatus::InvalidNumberDetected: return "Invalid_Number_Detected";
    case IpoptStatus::UnrecoverableException: return "Unrecoverable_Exception";
    case IpoptStatus::NonIpoptExceptionThrown: return "NonIpopt_Exception_Thrown";
    case IpoptStatus::InsufficientMemory: return "Insufficient_Memory";
    case IpoptStatus::InternalError: return "Internal_Error";
    case IpoptStatus::Unknown: break;
  }
  return "Unknown_Ipopt_Status";
}

IpoptStatus parseIpoptStatus(const std::string& name) {
  for (int k = 0; k <= static_cast<int>(IpoptStatus::Unknown); ++k) {
    const auto s = static_cast<IpoptStatus>(k);
    if (name == toString(s)) return s;
  }
  throw std::invalid_argument("\"" + name + "\" is not an Ipopt return status");
}

namespace {

IpoptStatus statusOf(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return IpoptStatus::SolveSucceeded;
    case Ipopt::Solved_To_Acceptable_Level: return IpoptStatus::SolvedToAcceptableLevel;
    case Ipopt::Infeasible_Problem_Detected: return IpoptStatus::InfeasibleProblemDetected;
    case Ipopt::Search_Direction_Becomes_Too_Small: return IpoptStatus::SearchDirectionBecomesTooSmall;
    case Ipopt::Diverging_Iterates: return IpoptStatus::DivergingIterates;
    case Ipopt::User_Requested_Stop: return IpoptStatus::UserRequestedStop;
    case Ipopt::Feasible_Point_Found: return IpoptStatus::FeasiblePointFound;
    case Ipopt::Maximum_Iterations_Exceeded: return IpoptStatus::MaximumIterationsExceeded;
    case Ipopt::Restoration_Failed: return IpoptStatus::RestorationFailed;
    case Ipopt::Error_In_Step_Computation: return IpoptStatus::ErrorInStepComputation;
    case Ipopt::Maximum_CpuTime_Exceeded: return IpoptStatus::MaximumCpuTimeExceeded;
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return IpoptStatus::NotEnoughDegreesOfFreedom;
    case Ipopt::Invalid_Problem_Definition: return IpoptStatus::InvalidProblemDefinition;
    case Ipopt::Invalid_Option: return IpoptStatus::InvalidOption;
    case Ipopt::Invalid_Number_Detected: return IpoptStatus::InvalidNumberDetected;
    case Ipopt::Unrecoverable_Exception: return IpoptStatus::UnrecoverableException;
    case Ipopt::NonIpopt_Exception_Thrown: return IpoptStatus::NonIpoptExceptionThrown;
    case Ipopt::Insufficient_Memory: return IpoptStatus::InsufficientMemory;
    case Ipopt::Internal_Error: return IpoptStatus::InternalError;
  }
  return IpoptStatus::Unknown;
}

// MUMPS (Ipopt's linear solver) keeps global state: one solve at a time per process.
std::mutex& ipoptMutex() {
  static std::mutex m;
  return m;
}

double ipoptBound(double b) {
  if (b == std::numeric_limits<double>::infinity()) return 2e19;
  if (b == -std::numeric_limits<double>::infinity()) return -2e19;
  return b;
}

class Adapter : public Ipopt::TNLP {
 public:
  Adapter(IpoptObjective& f, const LinearConstraints& c, const Eigen::VectorXd& x0, const Eigen::VectorXd& xl,
          const Eigen::VectorXd& xu, const IpoptProgress& progress, IpoptResult& result, bool exact_hessian)
      : f_(f), c_(c), x0_(x0), xl_(xl), xu_(xu), progress_(progress), result_(result), n_(x0.size()) {
    A_ = c.A;  // compressed column-major copy
    A_.makeCompressed();
    x_.resize(n_);
    g_.resize(n_);
    if (exact_hessian) f_.hessian(x0_, H_);
    H_.makeCompressed();
    pattern_nnz_ = 0;
    for (int k = 0; k < H_.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(H_, k); it; ++it)
        if (it.row() >= it.col()) ++pattern_nnz_;
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = static_cast<Ipopt::Index>(n_);
    m = static_cast<Ipopt::Index>(A_.rows());
    nnz_jac = static_cast<Ipopt::Index>(A_.nonZeros());
    nnz_h = static_cast<Ipopt::Index>(pattern_nnz_);
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override {
    for (Ipopt::Index i = 0; i < n; ++i) {
      x_l[i] = xl_.size() ? ipoptBound(xl_[i]) : -2e19;
      x_u[i] = xu_.size() ? ipoptBound(xu_[i]) : 2e19;
    }
    for (Ipopt::Index r = 0; r < m; ++r) {
      g_l[r] = ipoptBound(c_.lower[r]);
      g_u[r] = ipoptBound(c_.upper[r]);
    }
    return true;
  }
  bool get_constraints_linearity(Ipopt::Index m, LinearityType* types) override {
    for (Ipopt::Index r = 0; r < m; ++r) types[r] = Ipopt::TNLP::LINEAR;
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number*, Ipopt::Number*,
                          Ipopt::Index, bool init_lambda, Ipopt::Number*) override {
    if (init_z || init_lambda) return false;
    if (init_x)
      for (Ipopt::Index i = 0; i < n; ++i) x[i] = x0_[i];
    return true;
  }
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& value) override {
    load(x);
    value = f_.value(x_);
    return std::isfinite(value);
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* grad) override {
    load(x);
    f_.gradient(x_, g_);
    for (Ipopt::Index i = 0; i < n; ++i) grad[i] = g_[i];
    return g_.allFinite();
  }
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* g) override {
    Eigen::Map<const Eigen::VectorXd> xm(x, n);
    Eigen::Map<Eigen::VectorXd> gm(g, m);
    gm = A_ * xm;
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index, Ipopt::Index* rows,
                  Ipopt::Index* cols, Ipopt::Number* values) override {
    Ipopt::Index k = 0;
    for (int c = 0; c < A_.outerSize(); ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(A_, c); it; ++it, ++k) {
        if (values) {
          values[k] = it.value();
        } else {
          rows[k] = static_cast<Ipopt::Index>(it.row());
          cols[k] = static_cast<Ipopt::Index>(it.col());
        }
      }
    return true;
  }
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number obj_factor, Ipopt::Index, const Ipopt::Number*,
              bool, Ipopt::Index, Ipopt::Index* rows, Ipopt::Index* cols, Ipopt::Number* values) override {
    if (!values) {
      Ipopt::Index k = 0;
      for (int c = 0; c < H_.outerSize(); ++c)
        for (Eigen::SparseMatrix<double>::InnerIterator it(H_, c); it; ++it)
          if (it.row() >= it.col()) {
            rows[k] = static_cast<Ipopt::Index>(it.row());
            cols[k] = static_cast<Ipopt::Index>(it.col());
            ++k;
          }
      return true;
    }
    load(x);
    const Eigen::Index nnz_before = H_.nonZeros();
    f_.hessian(x_, H_);
    H_.makeCompressed();
    if (H_.nonZeros() != nnz_before) return false;  // pattern changed: contract broken
    Ipopt::Index k = 0;
    for (int c = 0; c < H_.outerSize(); ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(H_, c); it; ++it)
        if (it.row() >= it.col()) values[k++] = obj_factor * it.value();
    return true;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number obj, Ipopt::Number inf_pr,
                             Ipopt::Number inf_du, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    result_.iterations = static_cast<int>(iter);
    if (progress_) return progress_({static_cast<int>(iter), obj, inf_pr, inf_du});
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index m, const Ipopt::Number*, const Ipopt::Number* lambda,
                         Ipopt::Number obj, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    result_.x = Eigen::Map<const Eigen::VectorXd>(x, n);
    result_.multipliers = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    result_.value = obj;
  }

 private:
  void load(const Ipopt::Number* x) {
    for (Eigen::Index i = 0; i < n_; ++i) x_[i] = x[i];
  }
  IpoptObjective& f_;
  const LinearConstraints& c_;
  const Eigen::VectorXd &x0_, &xl_, &xu_;
  const IpoptProgress& progress_;
  IpoptResult& result_;
  Eigen::Index n_;
  Eigen::SparseMatrix<double> A_, H_;
  Eigen::Index pattern_nnz_ = 0;
  Eigen::VectorXd x_, g_;
};

// A value-and-gradient objective as an IpoptObjective whose Hessian is never asked for.
class GradientOnly : public IpoptObjective {
 public:
  explicit GradientOnly(IpoptGradientObjective& f) : f_(f) {}
  double value(const Eigen::VectorXd& x) override { return f_.value(x); }
  void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) override { f_.gradient(x, g); }
  void hessian(const Eigen::VectorXd&, Eigen::SparseMatrix<double>&) override {}

 private:
  IpoptGradientObjective& f_;
};

IpoptResult solve(IpoptObjective& objective, const LinearConstraints& constraints, const Eigen::VectorXd& x0,
                  const Eigen::VectorXd& x_lower, const Eigen::VectorXd& x_upper, const IpoptOptions& options,
                  const IpoptProgress& progress, bool exact_hessian) {
  options.validate();
  const Eigen::Index n = x0.size();
  if (constraints.A.cols() != n && constraints.A.rows() > 0)
    throw std::invalid_argument("ipopt: constraint matrix has " + std::to_string(constraints.A.cols()) +
                                " columns for " + std::to_string(n) + " variables");
  if (constraints.lower.size() != constraints.A.rows() || constraints.upper.size() != constraints.A.rows())
    throw std::invalid_argument("ipopt: constraint bounds need one entry per constraint row");
  if ((x_lower.size() && x_lower.size() != n) || (x_upper.size() && x_upper.size() != n))
    throw std::invalid_argument("ipopt: variable bounds need one entry per variable");
  if (!x0.allFinite()) throw std::invalid_argument("ipopt: the starting point is not finite");

  const std::lock_guard<std::mutex> lock(ipoptMutex());  // from before the application exists until it is gone
  const auto start = std::chrono::steady_clock::now();
  IpoptResult result;
  result.x = x0;
  Ipopt::SmartPtr<Ipopt::TNLP> nlp = new Adapter(objective, constraints, x0, x_lower, x_upper, progress, result,
                                                 exact_hessian);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  auto& o = *app->Options();
  o.SetNumericValue("tol", options.tolerance);
  o.SetNumericValue("constr_viol_tol", options.constraint_violation);
  o.SetNumericValue("dual_inf_tol", options.dual_infeasibility);
  o.SetNumericValue("bound_relax_factor", options.bound_relax_factor);
  o.SetIntegerValue("max_iter", options.max_iterations);
  o.SetIntegerValue("print_level", options.print_level);
  o.SetNumericValue("max_cpu_time", options.max_seconds);
  o.SetStringValue("linear_solver", options.linear_solver);
  o.SetStringValue("mu_strategy", options.mu_strategy);
  o.SetStringValue("jac_c_constant", "yes");
  o.SetStringValue("jac_d_constant", "yes");
  o.SetStringValue("sb", "yes");  // no banner
  if (!exact_hessian) o.SetStringValue("hessian_approximation", "limited-memory");
  Ipopt::ApplicationReturnStatus status = app->Initialize("");  // "": no ipopt.opt from the working directory changes a run
  if (status == Ipopt::Solve_Succeeded) status = app->OptimizeTNLP(nlp);
  app = nullptr;  // MUMPS' instance is released here, still under the lock
  nlp = nullptr;
  result.status = statusOf(status);
  result.success = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace

IpoptResult solveWithIpopt(IpoptObjective& objective, const LinearConstraints& constraints, const Eigen::VectorXd& x0,
                           const Eigen::VectorXd& x_lower, const Eigen::VectorXd& x_upper, const IpoptOptions& options,
                           const IpoptProgress& progress) {
  return solve(objective, constraints, x0, x_lower, x_upper, options, progress, true);
}

IpoptResult solveWithIpoptLimitedMemory(IpoptGradientObjective& objective, const LinearConstraints& constraints,
                                        const Eigen::VectorXd& x0, const Eigen::VectorXd& x_lower,
                                        const Eigen::VectorXd& x_upper, const IpoptOptions& options,
                                        const IpoptProgress& progress) {
  GradientOnly f(objective);
  return solve(f, constraints, x0, x_lower, x_upper, options, progress, false);
}

}  // namespace ff
