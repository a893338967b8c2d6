// Anderson acceleration (solver/anderson_acceleration.h) on closed-form fixed points: a linear
// contraction x = A x + b with two slow modes (0.95, 0.8) over a fast rest reaches x* = (I - A)^-1 b
// to 1e-12 in under 60 iterations where the plain iteration needs over 400; depth 0 is the plain iteration; sizes that
// change are refused.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <stdexcept>

#include "solver/anderson_acceleration.h"

namespace {

TEST(AndersonAcceleration, SolvesALinearContractionInAFewSteps) {
  const int n = 40;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i + 1 < n; ++i) Q(i, i + 1) = 0.3 * std::sin(1.0 + i);  // a non-normal A
  Eigen::VectorXd eig(n);
  for (int i = 0; i < n; ++i) eig[i] = 0.3 * (1.0 - static_cast<double>(i) / n);
  eig[0] = 0.95;  // two slow modes over a fast rest, as a self-weight loop at a fixed stress scale
  eig[1] = 0.8;
  const Eigen::MatrixXd A = Q * eig.asDiagonal() * Q.inverse();
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) b[i] = std::cos(0.7 * i);
  const Eigen::VectorXd exact = (Eigen::MatrixXd::Identity(n, n) - A).partialPivLu().solve(b);
  auto iterations = [&](int depth) {
    ff::AndersonAcceleration aa(depth);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    for (int k = 1; k <= 2000; ++k) {
      x = aa.next(x, A * x + b);
      if ((x - exact).norm() <= 1e-12 * exact.norm()) return k;
    }
    return -1;
  };
  const int plain = iterations(0), accelerated = iterations(3);
  EXPECT_GT(plain, 400);      // 0.95^k <= 1e-12
  EXPECT_GT(accelerated, 0);
  EXPECT_LT(accelerated, 60);  // 40 here: the fast rest (0.3) sets the rate once the slow modes are gone
  std::printf("plain %d iterations, Anderson(3) %d\n", plain, accelerated);
}

TEST(AndersonAcceleration, DepthZeroIsThePlainIterationAndSizesMustAgree) {
  ff::AndersonAcceleration plain(0);
  const Eigen::VectorXd x = Eigen::VectorXd::Constant(3, 1.0), g = Eigen::VectorXd::Constant(3, 2.0);
  EXPECT_EQ(plain.next(x, g), g);
  EXPECT_EQ(plain.next(g, x), x);
  ff::AndersonAcceleration aa;
  aa.next(x, g);
  EXPECT_THROW(aa.next(Eigen::VectorXd::Zero(4), Eigen::VectorXd::Zero(4)), std::invalid_argument);
  EXPECT_THROW(aa.next(x, Eigen::VectorXd::Zero(2)), std::invalid_argument);
}

}  // namespace
