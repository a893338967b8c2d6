// L-BFGS failures (issue 8): LBFGSpp throws std::runtime_error when its line search fails (no
// step satisfies the Wolfe conditions, or the maximum number of line-search steps is reached);
// minimizeLbfgs must turn that into a status with the best point evaluated, never a throw, so that
// packing can write its best positions marked not converged.
#include "solver/lbfgs_minimizer.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

// f = sum (x_i - 1)^2 with a gradient of the wrong sign: every search direction goes uphill, so
// LBFGSpp's line search cannot succeed.
double wrongGradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
  g = -2.0 * (x.array() - 1.0).matrix();
  return (x.array() - 1.0).square().sum();
}

TEST(LbfgsFailure, LineSearchFailureIsAStatusWithTheBestPoint) {
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(5, 3.0);
  Eigen::VectorXd g0;
  const double f0 = wrongGradient(x0, g0);
  ff::LbfgsResult r;
  ASSERT_NO_THROW(r = ff::minimizeLbfgs(wrongGradient, x0));
  EXPECT_EQ(r.status, ff::LbfgsStatus::LineSearchFailed) << r.message;
  EXPECT_FALSE(r.converged());
  EXPECT_NE(r.message.find("line search"), std::string::npos) << r.message;
  EXPECT_EQ(r.message.find('\n'), std::string::npos) << r.message;
  ASSERT_EQ(r.x.size(), x0.size());
  EXPECT_TRUE(r.x.allFinite());
  Eigen::VectorXd g;
  EXPECT_DOUBLE_EQ(wrongGradient(r.x, g), r.value);  // the reported value is the returned point's
  EXPECT_LE(r.value, f0);                             // and no worse than the start
}

TEST(LbfgsFailure, MaximumLineSearchStepsIsAStatusNotAThrow) {
  // Rosenbrock from the usual start with a single trial step per line search.
  auto rosen = [](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    g.resize(2);
    g[0] = -2 * (1 - x[0]) - 400 * x[0] * (x[1] - x[0] * x[0]);
    g[1] = 200 * (x[1] - x[0] * x[0]);
    return (1 - x[0]) * (1 - x[0]) + 100 * (x[1] - x[0] * x[0]) * (x[1] - x[0] * x[0]);
  };
  ff::LbfgsOptions o;
  o.max_linesearch = 1;
  const Eigen::Vector2d x0(-1.2, 1.0);
  Eigen::VectorXd g0;
  const double f0 = rosen(x0, g0);
  ff::LbfgsResult r;
  ASSERT_NO_THROW(r = ff::minimizeLbfgs(rosen, x0, o));
  EXPECT_TRUE(r.x.allFinite());
  EXPECT_LE(r.value, f0);
  if (!r.converged()) EXPECT_FALSE(r.message.empty());
  // Full line searches reach the minimum (1, 1).
  const ff::LbfgsResult full = ff::minimizeLbfgs(rosen, x0);
  EXPECT_TRUE(full.converged()) << full.message;
  EXPECT_NEAR(full.x[0], 1.0, 1e-6);
}

TEST(LbfgsFailure, IterationCapIsMaxIterationsWithTheBestPoint) {
  auto quad = [](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    g = 2.0 * (x.array() - 1.0).matrix();
    g[0] *= 1000;
    return (x.array() - 1.0).square().sum() + 999 * (x[0] - 1) * (x[0] - 1);
  };
  ff::LbfgsOptions o;
  o.max_iterations = 1;
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(4);
  const ff::LbfgsResult r = ff::minimizeLbfgs(quad, x0, o);
  EXPECT_EQ(r.status, ff::LbfgsStatus::MaxIterations) << r.message;
  EXPECT_LT(r.value, 1003.0);  // f(x0) = 4 + 999
}

}  // namespace
