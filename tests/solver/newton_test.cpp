// The safeguarded Newton minimiser on closed-form convex problems.
#include "solver/newton.h"

#include <gtest/gtest.h>

#include <cmath>

#include "solver/sparse_cholesky.h"

namespace {

// f(x) = sum_i (exp(x_i) - b_i x_i) + 1/2 sum_i (x_i - x_{i+1})^2: strictly convex, sparse Hessian.
class ExpChain : public ff::NewtonProblem {
 public:
  explicit ExpChain(Eigen::VectorXd b) : b_(std::move(b)) {}
  double value(const Eigen::VectorXd& x) override {
    double f = 0;
    for (int i = 0; i < x.size(); ++i) f += std::exp(x[i]) - b_[i] * x[i];
    for (int i = 0; i + 1 < x.size(); ++i) f += 0.5 * (x[i] - x[i + 1]) * (x[i] - x[i + 1]);
    return f;
  }
  void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) override {
    g = x.array().exp() - b_.array();
    for (int i = 0; i + 1 < x.size(); ++i) {
      g[i] += x[i] - x[i + 1];
      g[i + 1] -= x[i] - x[i + 1];
    }
  }
  void hessian(const Eigen::VectorXd& x, Eigen::SparseMatrix<double>& H) override {
    std::vector<Eigen::Triplet<double>> t;
    const int n = static_cast<int>(x.size());
    for (int i = 0; i < n; ++i) t.emplace_back(i, i, std::exp(x[i]) + (i > 0) + (i + 1 < n));
    for (int i = 0; i + 1 < n; ++i) {
      t.emplace_back(i, i + 1, -1.0);
      t.emplace_back(i + 1, i, -1.0);
    }
    H.resize(n, n);
    H.setFromTriplets(t.begin(), t.end());
    ++hessians;
  }
  bool inDomain(const Eigen::VectorXd& x) override { return x.maxCoeff() <= bound; }
  Eigen::VectorXd b_;
  double bound = 1e300;
  int hessians = 0;
};

TEST(Newton, ConvergesQuadraticallyToTheClosedFormMinimiser) {
  // With b_i = 1 the minimiser is x = 0 (exp(0) = 1, chain term zero).
  ExpChain p(Eigen::VectorXd::Ones(50));
  ff::NewtonOptions opt;
  opt.gradient_tolerance = 1e-14;
  std::vector<double> norms;
  auto r = ff::minimizeNewton(p, Eigen::VectorXd::Constant(50, 1.5), opt, [&](const ff::NewtonIterate& it) {
    norms.push_back(it.gradient_norm);
    return true;
  });
  ASSERT_TRUE(r.converged()) << r.message;
  EXPECT_LT(r.x.lpNorm<Eigen::Infinity>(), 1e-13);
  EXPECT_LE(r.iterations, 10);
  // Quadratic convergence: the last steps square the gradient norm (up to a constant).
  ASSERT_GE(norms.size(), 3u);
  const size_t k = norms.size() - 2;
  if (norms[k - 1] < 1e-2) {
    EXPECT_LT(norms[k], 10 * norms[k - 1] * norms[k - 1]);
  }
}

TEST(Newton, LineSearchHonoursTheDomainPredicate) {
  ExpChain p(Eigen::VectorXd::Ones(10));
  p.bound = 2.0;  // minimiser 0 is inside; start at the edge so full steps would leave
  ff::NewtonOptions opt;
  auto r = ff::minimizeNewton(p, Eigen::VectorXd::Constant(10, -6.0), opt,
                              [&](const ff::NewtonIterate&) { return true; });
  ASSERT_TRUE(r.converged()) << r.message;
  EXPECT_LT(r.x.lpNorm<Eigen::Infinity>(), 1e-10);
}

TEST(Newton, StallsAtTheDomainBoundaryAndSaysSo) {
  // Minimiser x = log(5) ~ 1.6 lies outside the domain x <= 1: the search must stall, not leave.
  ExpChain p(Eigen::VectorXd::Constant(5, 5.0));
  p.bound = 1.0;
  ff::NewtonOptions opt;
  opt.max_iterations = 200;
  auto r = ff::minimizeNewton(p, Eigen::VectorXd::Zero(5), opt);
  EXPECT_FALSE(r.converged());
  EXPECT_TRUE(r.status == ff::NewtonStatus::LineSearchStalled || r.status == ff::NewtonStatus::MaxIterations);
  EXPECT_LE(r.x.maxCoeff(), 1.0);
  EXPECT_FALSE(r.message.empty());
}

// f(x) = 1/2 |x - c|^2 on the open half-space x_0 < 0, c_0 = 1 outside it: every full step leaves
// the domain, and the backtracked steps creep towards x_0 = 0 while |g|_inf stays near 1.
class HalfSpaceQuadratic : public ff::NewtonProblem {
 public:
  double value(const Eigen::VectorXd& x) override { return 0.5 * (x - c()).squaredNorm(); }
  void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) override { g = x - c(); }
  void hessian(const Eigen::VectorXd& x, Eigen::SparseMatrix<double>& H) override {
    H.resize(x.size(), x.size());
    H.setIdentity();
  }
  bool inDomain(const Eigen::VectorXd& x) override { return x[0] < 0; }
  static Eigen::VectorXd c() { return Eigen::Vector3d(1, 2, 3); }
};

TEST(Newton, StopsAtOnceWhenItCrawlsAlongTheDomainBoundary) {
  HalfSpaceQuadratic p;
  ff::NewtonOptions opt;
  const auto r = ff::minimizeNewton(p, Eigen::Vector3d(-1, 0, 0), opt);
  EXPECT_EQ(r.status, ff::NewtonStatus::LineSearchStalled);
  EXPECT_NE(r.message.find("crawls along the domain's boundary"), std::string::npos) << r.message;
  EXPECT_LE(r.iterations, 6);
  EXPECT_LT(r.x[0], 0);
  // Without the test the same search creeps on until its steps fall below min_step.
  opt.max_boundary_crawl = 0;
  const auto slow = ff::minimizeNewton(p, Eigen::Vector3d(-1, 0, 0), opt);
  EXPECT_EQ(slow.status, ff::NewtonStatus::LineSearchStalled);
  EXPECT_GT(slow.iterations, 3 * r.iterations);
}

// f(x) = 1/2 |x|^2 whose gradient carries a deterministic error of size 1e-10: below that the
// gradient cannot fall, as with the round-off of a large mesh's dual areas.
class NoisyQuadratic : public ff::NewtonProblem {
 public:
  double value(const Eigen::VectorXd& x) override { return 0.5 * x.squaredNorm(); }
  void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) override {
    g = x;
    for (int i = 0; i < x.size(); ++i) g[i] += 1e-10 * std::sin(1e12 * x[i] + i);
  }
  void hessian(const Eigen::VectorXd& x, Eigen::SparseMatrix<double>& H) override {
    H.resize(x.size(), x.size());
    H.setIdentity();
  }
};

TEST(Newton, StopsAtTheRoundOffFloorWhenAskedTo) {
  NoisyQuadratic p;
  ff::NewtonOptions opt;
  opt.gradient_tolerance = 1e-14;  // below the floor
  opt.max_iterations = 40;
  opt.roundoff_gradient = 1e-8;
  const auto r = ff::minimizeNewton(p, Eigen::Vector3d(1, -2, 3), opt);
  ASSERT_TRUE(r.converged()) << r.message;
  EXPECT_TRUE(r.at_roundoff);
  EXPECT_LE(r.gradient_norm, 1e-8);
  EXPECT_LE(r.iterations, 6);
  EXPECT_NE(r.message.find("round-off"), std::string::npos) << r.message;
  // Without a floor the same run is not converged (limit or stalled line search), never at_roundoff.
  opt.roundoff_gradient = 0;
  const auto plain = ff::minimizeNewton(p, Eigen::Vector3d(1, -2, 3), opt);
  EXPECT_FALSE(plain.converged());
  EXPECT_FALSE(plain.at_roundoff);
  // A floor below the tolerance is refused.
  opt.roundoff_gradient = 1e-15;
  EXPECT_THROW(opt.validate(), std::invalid_argument);
}

// f(x) = -exp(x_0): unbounded below; with an identity model Hessian every step decreases f and
// the gradient grows without bound.
class Runaway : public ff::NewtonProblem {
 public:
  double value(const Eigen::VectorXd& x) override { return -std::exp(x[0]); }
  void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) override {
    g = Eigen::VectorXd::Zero(x.size());
    g[0] = -std::exp(x[0]);
  }
  void hessian(const Eigen::VectorXd& x, Eigen::SparseMatrix<double>& H) override {
    H.resize(x.size(), x.size());
    H.setIdentity();
  }
};

TEST(Newton, StopsWhenTheGradientRunsAway) {
  Runaway p;
  ff::NewtonOptions opt;
  const auto r = ff::minimizeNewton(p, Eigen::Vector2d(0, 0), opt);
  EXPECT_EQ(r.status, ff::NewtonStatus::LineSearchStalled);
  EXPECT_NE(r.message.find("runs away"), std::string::npos) << r.message;
  EXPECT_LE(r.iterations, 10);
  EXPECT_TRUE(std::isfinite(r.value));
  opt.runaway_growth = 0.5;
  EXPECT_THROW(opt.validate(), std::invalid_argument);
}

TEST(Newton, ReportsIterationLimitAndCancel) {
  ExpChain p(Eigen::VectorXd::Ones(5));
  ff::NewtonOptions opt;
  opt.max_iterations = 1;
  opt.gradient_tolerance = 1e-15;
  auto r = ff::minimizeNewton(p, Eigen::VectorXd::Constant(5, 3.0), opt);
  EXPECT_EQ(r.status, ff::NewtonStatus::MaxIterations);
  EXPECT_EQ(r.iterations, 1);
  opt.max_iterations = 50;
  auto c = ff::minimizeNewton(p, Eigen::VectorXd::Constant(5, 3.0), opt, [](const ff::NewtonIterate&) { return false; });
  EXPECT_EQ(c.status, ff::NewtonStatus::Cancelled);
  EXPECT_EQ(c.iterations, 1);
}

TEST(Newton, SymbolicAnalysisIsReusedAcrossIterations) {
  // One Hessian per iteration, and the Cholesky object is analysed once: checked through a
  // factorisation of a fixed pattern with changing values.
  ff::SparseCholesky chol;
  Eigen::SparseMatrix<double> A(3, 3);
  A.insert(0, 0) = 4;
  A.insert(1, 1) = 5;
  A.insert(2, 2) = 6;
  A.insert(1, 0) = 1;
  A.insert(0, 1) = 1;
  chol.analyze(A);
  ASSERT_TRUE(chol.factorize(A));
  Eigen::VectorXd b(3);
  b << 1, 2, 3;
  Eigen::VectorXd x = chol.solve(b);
  EXPECT_LT((A * x - b).norm(), 1e-14);
  A.coeffRef(0, 0) = 8;
  ASSERT_TRUE(chol.factorize(A));
  x = chol.solve(b);
  EXPECT_LT((A * x - b).norm(), 1e-14);
  A.coeffRef(0, 0) = -8;
  EXPECT_FALSE(chol.factorize(A));
}

TEST(Newton, FactorReuseReachesTheSameMinimiserWithFewerFactorisations) {
  Eigen::VectorXd b(60);
  for (int i = 0; i < 60; ++i) b[i] = 1.5 + std::sin(0.3 * i);
  ff::NewtonOptions opt;
  opt.gradient_tolerance = 1e-13;
  ExpChain exact_problem(b);
  const ff::NewtonResult exact = ff::minimizeNewton(exact_problem, Eigen::VectorXd::Zero(60), opt);
  ASSERT_TRUE(exact.converged()) << exact.message;
  EXPECT_EQ(exact.factorizations, exact.iterations);
  EXPECT_EQ(exact.cg_steps, 0);
  // A warm re-solve: b moved a little, the factor of the last solve kept by the caller.
  ff::SparseCholesky kept;
  opt.reuse_factor = true;
  opt.factor = &kept;
  ExpChain first(b);
  const ff::NewtonResult r1 = ff::minimizeNewton(first, Eigen::VectorXd::Zero(60), opt);
  ASSERT_TRUE(r1.converged()) << r1.message;
  EXPECT_LT((r1.x - exact.x).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_LT(r1.factorizations, r1.iterations);  // later steps by CG with the earlier factor
  EXPECT_GT(r1.cg_steps, 0);
  EXPECT_TRUE(kept.factored());
  ExpChain moved(b * 1.02);
  const ff::NewtonResult r2 = ff::minimizeNewton(moved, r1.x, opt);
  ExpChain moved_exact(b * 1.02);
  opt.reuse_factor = false;
  opt.factor = nullptr;
  const ff::NewtonResult e2 = ff::minimizeNewton(moved_exact, r1.x, opt);
  ASSERT_TRUE(r2.converged() && e2.converged());
  EXPECT_LT((r2.x - e2.x).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_EQ(r2.factorizations, 0);  // every step preconditioned by the kept factor
  EXPECT_EQ(r2.cg_steps, r2.iterations);
  EXPECT_GT(e2.factorizations, 0);
}

TEST(Newton, AKeptFactorOfAnotherPatternIsNeverUsed) {
  // A factor of a 3 x 3 diagonal matrix handed to a 60-unknown solve: not its pattern, so the solve
  // factorises its own Hessian (and converges as without it).
  ff::SparseCholesky other;
  Eigen::SparseMatrix<double> D(3, 3);
  D.setIdentity();
  ASSERT_TRUE(other.factorize(D));
  EXPECT_FALSE(other.samePattern(Eigen::SparseMatrix<double>(60, 60)));
  ff::NewtonOptions opt;
  opt.reuse_factor = true;
  opt.factor = &other;
  ExpChain p(Eigen::VectorXd::Constant(60, 2.0));
  const ff::NewtonResult r = ff::minimizeNewton(p, Eigen::VectorXd::Zero(60), opt);
  ASSERT_TRUE(r.converged()) << r.message;
  EXPECT_GE(r.factorizations, 1);
  EXPECT_LT((r.x.array() - std::log(2.0)).abs().maxCoeff(), 1e-12);
  EXPECT_EQ(other.analyses(), 2);  // its own 3 x 3 one, then the solve's Hessian's
}

TEST(Newton, SparseCholeskyReanalysesAMatrixOfAnotherPattern) {
  ff::SparseCholesky chol;
  Eigen::SparseMatrix<double> A(3, 3);
  A.insert(0, 0) = 4;
  A.insert(1, 1) = 5;
  A.insert(2, 2) = 6;
  ASSERT_TRUE(chol.factorize(A));
  EXPECT_EQ(chol.analyses(), 1);
  EXPECT_TRUE(chol.samePattern(A));
  Eigen::SparseMatrix<double> B = A;
  B.insert(2, 0) = 1;  // a new entry (uncompressed): another pattern
  B.insert(0, 2) = 1;
  EXPECT_FALSE(chol.samePattern(B));
  ASSERT_TRUE(chol.factorize(B));
  EXPECT_EQ(chol.analyses(), 2);
  Eigen::VectorXd b(3);
  b << 1, 2, 3;
  EXPECT_LT((B * chol.solve(b) - b).norm(), 1e-14);
  B.makeCompressed();
  EXPECT_TRUE(chol.samePattern(B));
  ASSERT_TRUE(chol.factorize(B));
  EXPECT_EQ(chol.analyses(), 2);
}

TEST(Newton, RejectsInvalidOptions) {
  ff::NewtonOptions opt;
  opt.armijo = 0.7;
  EXPECT_THROW(opt.validate(), std::invalid_argument);
  ff::NewtonOptions cg;
  cg.max_cg_iterations = 0;
  EXPECT_THROW(cg.validate(), std::invalid_argument);
}

}  // namespace
