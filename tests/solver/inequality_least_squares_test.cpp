// The interior point for least squares under inequality rows (solver/inequality_least_squares.h):
// closed forms (a projection, an unconstrained least squares), the KKT conditions of a sparse problem
// with a dense column, an infeasible problem, cancellation and bad arguments.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "solver/inequality_least_squares.h"

namespace {

using SpMat = Eigen::SparseMatrix<double>;
using ff::InequalityLeastSquaresResult;
using ff::InequalityLeastSquaresStatus;

SpMat identity(int n) {
  SpMat I(n, n);
  I.setIdentity();
  return I;
}

// Stationarity, feasibility, dual signs and complementarity of (x, y) for the problem itself.
void expectKkt(const SpMat& M, const Eigen::VectorXd& c, const SpMat& K, const Eigen::VectorXd& b,
               const InequalityLeastSquaresResult& r, double tol) {
  const Eigen::VectorXd g = M.transpose() * (M * r.x - c);
  const Eigen::VectorXd stationarity = g - K.transpose() * r.y;
  const Eigen::VectorXd slack = K * r.x - b;
  EXPECT_LE(stationarity.cwiseAbs().maxCoeff(), tol * (1 + g.cwiseAbs().maxCoeff()));
  EXPECT_GE(slack.minCoeff(), -1e-12);
  EXPECT_GE(r.y.minCoeff(), 0.0);
  EXPECT_LE(slack.cwiseMax(0).cwiseProduct(r.y).cwiseAbs().maxCoeff(), tol * (1 + r.value));
}

TEST(InequalityLeastSquares, ProjectsOntoTheNonnegativeOrthant) {
  const int n = 40;
  Eigen::VectorXd c(n);
  for (int i = 0; i < n; ++i) c[i] = (i % 3 ? 1.0 : -1.0) * (0.2 + std::abs(std::sin(1.3 * i)));  // none at 0
  const SpMat I = identity(n);
  const InequalityLeastSquaresResult r =
      ff::solveInequalityLeastSquares(I, c, I, Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n));
  ASSERT_TRUE(r.success) << ff::toString(r.status);
  EXPECT_LE((r.x - c.cwiseMax(0)).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_NEAR(r.value, 0.5 * c.cwiseMin(0).squaredNorm(), 1e-9);
  expectKkt(I, c, I, Eigen::VectorXd::Zero(n), r, 1e-8);
  EXPECT_GT(r.iterations, 1);
}

// A sparse banded M (2n x n+1) with one dense last column (as the fit's stress scale) and random rows of K.
struct Problem {
  SpMat M, K;
  Eigen::VectorXd c, b;
};

Problem banded(int n, int m, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 2 + u(gen));
    if (i + 1 < n) t.emplace_back(i, i + 1, u(gen));
    t.emplace_back(i, n, 0.5 + 0.5 * u(gen));  // dense column
  }
  for (int i = 0; i < n; ++i) {  // more rows than unknowns: a residual that the rows K x >= b raise
    t.emplace_back(n + i, i, 1 + u(gen));
    t.emplace_back(n + i, (7 * i) % n, u(gen));
  }
  Problem p;
  p.M.resize(2 * n, n + 1);
  p.M.setFromTriplets(t.begin(), t.end());
  t.clear();
  std::uniform_int_distribution<int> col(0, n - 1);
  for (int k = 0; k < m; ++k) {
    t.emplace_back(k, col(gen), u(gen));
    t.emplace_back(k, col(gen), u(gen));
    t.emplace_back(k, n, 1.0);
  }
  p.K.resize(m, n + 1);
  p.K.setFromTriplets(t.begin(), t.end());
  p.c = Eigen::VectorXd::NullaryExpr(2 * n, [&] { return 3 * u(gen); });
  p.b = Eigen::VectorXd::NullaryExpr(m, [&] { return 0.5 * u(gen); });
  return p;
}

TEST(InequalityLeastSquares, MeetsTheKktConditionsWithADenseColumn) {
  const int n = 300;
  const Problem p = banded(n, 3 * n, 7);
  const InequalityLeastSquaresResult r =
      ff::solveInequalityLeastSquares(p.M, p.c, p.K, p.b, Eigen::VectorXd::Zero(n + 1));
  ASSERT_TRUE(r.success) << ff::toString(r.status);
  expectKkt(p.M, p.c, p.K, p.b, r, 1e-8);
  const int active = static_cast<int>(((p.K * r.x - p.b).array() < 1e-6).count());
  EXPECT_GT(active, 10);  // the rows matter
  EXPECT_GT(r.value, 1e-3);
  std::printf("banded n %d, m %d: %d iterations, %d active rows, f %.6e\n", n + 1, 3 * n, r.iterations, active,
              r.value);
}

TEST(InequalityLeastSquares, InactiveRowsGiveTheLeastSquaresSolution) {
  const int n = 60;
  Problem p = banded(n, n, 3);
  p.b.setConstant(-1e3);
  const InequalityLeastSquaresResult r =
      ff::solveInequalityLeastSquares(p.M, p.c, p.K, p.b, Eigen::VectorXd::Zero(n + 1));
  ASSERT_TRUE(r.success) << ff::toString(r.status);
  const Eigen::MatrixXd M(p.M);
  const Eigen::VectorXd x = (M.transpose() * M).ldlt().solve(M.transpose() * p.c);
  ASSERT_GT((p.K * x - p.b).minCoeff(), 1.0);  // the rows are inactive at the least squares solution
  EXPECT_LE((r.x - x).cwiseAbs().maxCoeff(), 1e-7 * (1 + x.cwiseAbs().maxCoeff()));
  EXPECT_NEAR(r.value, 0.5 * (M * x - p.c).squaredNorm(), 1e-9 * (1 + r.value));
}

TEST(InequalityLeastSquares, ReportsAnInfeasibleProblem) {
  // x >= 1 and -x >= 0.
  const SpMat M = identity(1);
  SpMat K(2, 1);
  K.insert(0, 0) = 1;
  K.insert(1, 0) = -1;
  Eigen::VectorXd b(2);
  b << 1, 0;
  ff::InequalityLeastSquaresOptions o;
  o.max_iterations = 100;
  const InequalityLeastSquaresResult r =
      ff::solveInequalityLeastSquares(M, Eigen::VectorXd::Zero(1), K, b, Eigen::VectorXd::Zero(1), o);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.status, InequalityLeastSquaresStatus::Converged);
  EXPECT_GT(r.primal_infeasibility, 1e-3);
}

TEST(InequalityLeastSquares, AProgressThatReturnsFalseCancels) {
  const Problem p = banded(50, 150, 11);
  std::vector<double> values;
  const InequalityLeastSquaresResult r = ff::solveInequalityLeastSquares(
      p.M, p.c, p.K, p.b, Eigen::VectorXd::Zero(51), {}, [&](const ff::InequalityLeastSquaresIterate& it) {
        values.push_back(it.value);
        return it.iteration < 2;
      });
  EXPECT_EQ(r.status, InequalityLeastSquaresStatus::Cancelled);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(values.size(), 3u);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_EQ(r.x.size(), 51);
}

TEST(InequalityLeastSquares, RejectsBadSizes) {
  const SpMat I = identity(3);
  EXPECT_THROW(ff::solveInequalityLeastSquares(I, Eigen::VectorXd::Zero(2), I, Eigen::VectorXd::Zero(3),
                                               Eigen::VectorXd::Zero(3)),
               std::invalid_argument);
  ff::InequalityLeastSquaresOptions o;
  o.tolerance = 0;
  EXPECT_THROW(ff::solveInequalityLeastSquares(I, Eigen::VectorXd::Zero(3), I, Eigen::VectorXd::Zero(3),
                                               Eigen::VectorXd::Zero(3), o),
               std::invalid_argument);
}

}  // namespace
