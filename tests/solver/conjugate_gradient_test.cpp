// Preconditioned conjugate gradients on SPD systems with known solutions.
#include "solver/conjugate_gradient.h"

#include <gtest/gtest.h>

#include <vector>

#include "solver/sparse_cholesky.h"

namespace {

// Lower triangle of the n x n tridiagonal matrix with `diag` on the diagonal and -1 beside it
// (SPD for diag > 2).
Eigen::SparseMatrix<double> tridiagonalLower(int n, double diag) {
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, diag);
    if (i + 1 < n) t.emplace_back(i + 1, i, -1.0);
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

Eigen::VectorXd residual(const Eigen::SparseMatrix<double>& lower, const Eigen::VectorXd& x, const Eigen::VectorXd& b) {
  return b - lower.selfadjointView<Eigen::Lower>() * x;
}

TEST(ConjugateGradient, SolvesAnSpdSystemPreconditionedByANearbyFactor) {
  const int n = 60;
  const Eigen::SparseMatrix<double> A = tridiagonalLower(n, 4.0);
  ff::SparseCholesky nearby;
  nearby.analyze(tridiagonalLower(n, 4.5));
  ASSERT_TRUE(nearby.factorize(tridiagonalLower(n, 4.5)));
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
  Eigen::VectorXd x;
  const ff::ConjugateGradientResult r = ff::preconditionedConjugateGradient(A, nearby, b, 1e-12, 100, x);
  EXPECT_TRUE(r.converged);
  EXPECT_GT(r.iterations, 1);
  EXPECT_LE(r.iterations, 30);
  EXPECT_LE(residual(A, x, b).norm(), 1e-12 * b.norm());
  // The same solution as a direct solve of A.
  ff::SparseCholesky exact;
  exact.analyze(A);
  ASSERT_TRUE(exact.factorize(A));
  EXPECT_LT((x - exact.solve(b)).lpNorm<Eigen::Infinity>(), 1e-10);
}

TEST(ConjugateGradient, TheExactFactorSolvesInOneIteration) {
  const Eigen::SparseMatrix<double> A = tridiagonalLower(20, 3.0);
  ff::SparseCholesky exact;
  exact.analyze(A);
  ASSERT_TRUE(exact.factorize(A));
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(20);
  Eigen::VectorXd x;
  const ff::ConjugateGradientResult r = ff::preconditionedConjugateGradient(A, exact, b, 1e-12, 5, x);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_LE(residual(A, x, b).norm(), 1e-12 * b.norm());
}

TEST(ConjugateGradient, ZeroRightHandSideGivesZeroAtOnce) {
  const Eigen::SparseMatrix<double> A = tridiagonalLower(5, 3.0);
  ff::SparseCholesky f;
  f.analyze(A);
  ASSERT_TRUE(f.factorize(A));
  Eigen::VectorXd x = Eigen::VectorXd::Ones(2);
  const ff::ConjugateGradientResult r = ff::preconditionedConjugateGradient(A, f, Eigen::VectorXd::Zero(5), 1e-8, 10, x);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(x, Eigen::VectorXd::Zero(5));
}

TEST(ConjugateGradient, IterationLimitAndIndefiniteMatricesAreReportedNotThrown) {
  const int n = 40;
  Eigen::SparseMatrix<double> identity(n, n);
  identity.setIdentity();
  ff::SparseCholesky weak;  // the identity: plain CG
  weak.analyze(identity);
  ASSERT_TRUE(weak.factorize(identity));
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, 1.0, 2.0);
  Eigen::VectorXd x;
  ff::ConjugateGradientResult r = ff::preconditionedConjugateGradient(tridiagonalLower(n, 2.1), weak, b, 1e-14, 2, x);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_EQ(x.size(), n);
  // Negative definite: the first direction has p^T A p < 0.
  r = ff::preconditionedConjugateGradient(-tridiagonalLower(n, 4.0), weak, b, 1e-8, 10, x);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 0);
}

TEST(ConjugateGradient, GivesUpEarlyWhenItsRateCannotReachTheTolerance) {
  const int n = 400;
  const Eigen::SparseMatrix<double> A = tridiagonalLower(n, 2.001);  // condition ~4e3
  Eigen::SparseMatrix<double> identity(n, n);
  identity.setIdentity();
  ff::SparseCholesky weak;  // the identity: plain CG, far too slow for 1e-14 in 40 iterations
  weak.analyze(identity);
  ASSERT_TRUE(weak.factorize(identity));
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, 1.0, 2.0);
  Eigen::VectorXd x;
  ff::ConjugateGradientResult r = ff::preconditionedConjugateGradient(A, weak, b, 1e-14, 40, x, true);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, ff::kSlowCheck);
  r = ff::preconditionedConjugateGradient(A, weak, b, 1e-14, 40, x);  // without: all 40
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 40);
  // A good preconditioner is not given up: the same solution as without the test.
  ff::SparseCholesky nearby;
  nearby.analyze(tridiagonalLower(n, 2.002));
  ASSERT_TRUE(nearby.factorize(tridiagonalLower(n, 2.002)));
  Eigen::VectorXd y;
  r = ff::preconditionedConjugateGradient(A, nearby, b, 1e-14, 40, x, true);
  const ff::ConjugateGradientResult plain = ff::preconditionedConjugateGradient(A, nearby, b, 1e-14, 40, y);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, plain.iterations);
  EXPECT_EQ(x, y);
}

TEST(ConjugateGradient, TakesAPreconditionerGivenAsAFunction) {
  // Jacobi on a matrix with a varying diagonal; the same iterates as the factor-preconditioned CG
  // when the function is that factor's solve.
  const int n = 80;
  Eigen::SparseMatrix<double> A = tridiagonalLower(n, 3.0);
  for (int i = 0; i < n; ++i) A.coeffRef(i, i) += 0.1 * i;
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -2.0, 1.0);
  const Eigen::VectorXd inverse_diagonal = A.diagonal().cwiseInverse();
  const ff::Preconditioner jacobi = [&](const Eigen::VectorXd& r) -> Eigen::VectorXd {
    return inverse_diagonal.cwiseProduct(r);
  };
  Eigen::VectorXd x;
  const ff::ConjugateGradientResult r = ff::preconditionedConjugateGradient(A, jacobi, b, 1e-12, 200, x);
  EXPECT_TRUE(r.converged);
  EXPECT_FALSE(r.indefinite);
  EXPECT_LE(residual(A, x, b).norm(), 1e-12 * b.norm());
  ff::SparseCholesky nearby;
  nearby.analyze(tridiagonalLower(n, 3.5));
  ASSERT_TRUE(nearby.factorize(tridiagonalLower(n, 3.5)));
  const ff::Preconditioner solve = [&nearby](const Eigen::VectorXd& r) -> Eigen::VectorXd { return nearby.solve(r); };
  Eigen::VectorXd y, z;
  const ff::ConjugateGradientResult by_function = ff::preconditionedConjugateGradient(A, solve, b, 1e-12, 50, y);
  const ff::ConjugateGradientResult by_factor = ff::preconditionedConjugateGradient(A, nearby, b, 1e-12, 50, z);
  EXPECT_EQ(by_function.iterations, by_factor.iterations);
  EXPECT_EQ(y, z);
}

TEST(ConjugateGradient, AnIndefiniteMatrixStopsAtItsCurvatureCheck) {
  // diag 1 with -1 beside it: eigenvalues 1 - 2 cos(k pi / (n + 1)), some negative.
  const int n = 50;
  const Eigen::SparseMatrix<double> A = tridiagonalLower(n, 1.0);
  const ff::Preconditioner identity = [](const Eigen::VectorXd& r) -> Eigen::VectorXd { return r; };
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, 1.0, 2.0);
  Eigen::VectorXd x;
  const ff::ConjugateGradientResult r = ff::preconditionedConjugateGradient(A, identity, b, 1e-12, 200, x);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(r.indefinite);
  EXPECT_LT(r.iterations, 200);
  // Not converging within the limit on an SPD matrix is not indefiniteness.
  const ff::ConjugateGradientResult slow =
      ff::preconditionedConjugateGradient(tridiagonalLower(400, 2.001), identity, Eigen::VectorXd::Ones(400), 1e-14, 5, x);
  EXPECT_FALSE(slow.converged);
  EXPECT_FALSE(slow.indefinite);
}

}  // namespace
