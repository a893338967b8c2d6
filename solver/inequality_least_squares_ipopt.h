#pragma once
// The problem of inequality_least_squares.h, min 1/2 |M x - c|^2 s.t. K x >= b, handed to Ipopt
// (ipopt_problem.h) with its exact, constant Hessian M^T M: the reference that the interior point is
// measured and tested against (bench/fit_first_step_bench.cpp, fit_first_step_test.cpp).
// Sizes: M m x n, c m, K r x n, b r, x0 n (no bounds on x). Failure behaviour: as solveWithIpopt
// (the status says it, never thrown).
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "solver/ipopt_problem.h"

namespace ff {

IpoptResult solveInequalityLeastSquaresByIpopt(const Eigen::SparseMatrix<double>& M, const Eigen::VectorXd& c,
                                               const Eigen::SparseMatrix<double>& K, const Eigen::VectorXd& b,
                                               const Eigen::VectorXd& x0, const IpoptOptions& options = {});

}  // namespace ff
