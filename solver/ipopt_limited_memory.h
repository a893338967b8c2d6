#pragma once
// ipopt_problem.h's problem for an objective known only by its value and gradient:
//
//   min_x f(x)   s.t.   x_lower <= x <= x_upper,   c_lower <= A x <= c_upper
//
// solved by Ipopt with its limited-memory (L-BFGS) approximation of the Hessian of the Lagrangian
// ("hessian_approximation" "limited-memory"), for objectives whose Hessian is dense or costly (e.g.
// a deviation through a linear solve, differentiated by an adjoint). Options, progress, threads
// (the same process-wide lock), failure reporting and argument checks as solveWithIpopt.
#include <Eigen/Core>

#include "solver/ipopt_problem.h"

namespace ff {

class IpoptGradientObjective {
 public:
  virtual ~IpoptGradientObjective() = default;
  // A non-finite value (or gradient) tells Ipopt that x cannot be evaluated: it backs off.
  virtual double value(const Eigen::VectorXd& x) = 0;
  virtual void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) = 0;
};

IpoptResult solveWithIpoptLimitedMemory(IpoptGradientObjective& objective, const LinearConstraints& constraints,
                                        const Eigen::VectorXd& x0, const Eigen::VectorXd& x_lower = {},
                                        const Eigen::VectorXd& x_upper = {}, const IpoptOptions& options = {},
                                        const IpoptProgress& progress = {});

}  // namespace ff
