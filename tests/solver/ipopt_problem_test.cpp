// The Ipopt adapter: its status names, and its lock: two threads solving at once get what each
// gets alone (MUMPS is not re-entrant; solveWithIpopt serialises the solves itself).
#include "solver/ipopt_problem.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>
#include <vector>

namespace {

TEST(IpoptStatus, NamesRoundTrip) {
  for (int k = 0; k <= static_cast<int>(ff::IpoptStatus::Unknown); ++k) {
    const auto s = static_cast<ff::IpoptStatus>(k);
    EXPECT_EQ(ff::parseIpoptStatus(ff::toString(s)), s) << ff::toString(s);
  }
  EXPECT_STREQ(ff::toString(ff::IpoptStatus::SolveSucceeded), "Solve_Succeeded");
  EXPECT_STREQ(ff::toString(ff::IpoptStatus::MaximumIterationsExceeded), "Maximum_Iterations_Exceeded");
  EXPECT_STREQ(ff::toString(ff::IpoptStatus::UserRequestedStop), "User_Requested_Stop");
  EXPECT_THROW(ff::parseIpoptStatus("Solved"), std::invalid_argument);
}

// A chain: f(x) = sum_i (x_i - c_i)^4 / 4 + (x_i - x_{i+1})^2 / 2 (non-quadratic, so Ipopt takes
// several iterations), under x_i + x_{i+1} <= 1 and x >= 0: large enough for MUMPS to work.
class Chain : public ff::IpoptObjective {
 public:
  explicit Chain(int n, double shift) : c_(n) {
    for (int i = 0; i < n; ++i) c_[i] = std::sin(0.37 * i + shift);
  }
  double value(const Eigen::VectorXd& x) override {
    double f = 0;
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      f += std::pow(x[i] - c_[i], 4) / 4;
      if (i + 1 < x.size()) f += 0.5 * (x[i] - x[i + 1]) * (x[i] - x[i + 1]);
    }
    return f;
  }
  void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) override {
    g.setZero(x.size());
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      g[i] += std::pow(x[i] - c_[i], 3);
      if (i + 1 < x.size()) {
        g[i] += x[i] - x[i + 1];
        g[i + 1] -= x[i] - x[i + 1];
      }
    }
  }
  void hessian(const Eigen::VectorXd& x, Eigen::SparseMatrix<double>& H) override {
    const Eigen::Index n = x.size();
    std::vector<Eigen::Triplet<double>> t;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double coupling = (i > 0 ? 1.0 : 0.0) + (i + 1 < n ? 1.0 : 0.0);
      t.emplace_back(i, i, 3 * (x[i] - c_[i]) * (x[i] - c_[i]) + coupling);
      if (i + 1 < n) t.emplace_back(i + 1, i, -1.0);
    }
    H.resize(n, n);
    H.setFromTriplets(t.begin(), t.end());
  }

 private:
  Eigen::VectorXd c_;
};

ff::IpoptResult solveChain(int n, double shift) {
  Chain f(n, shift);
  ff::LinearConstraints c;
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i + 1 < n; ++i) {
    t.emplace_back(i, i, 1.0);
    t.emplace_back(i, i + 1, 1.0);
  }
  c.A.resize(n - 1, n);
  c.A.setFromTriplets(t.begin(), t.end());
  c.lower = Eigen::VectorXd::Constant(n - 1, -std::numeric_limits<double>::infinity());
  c.upper = Eigen::VectorXd::Ones(n - 1);
  const Eigen::VectorXd lo = Eigen::VectorXd::Zero(n);
  return ff::solveWithIpopt(f, c, Eigen::VectorXd::Constant(n, 0.25), lo, {});
}

TEST(IpoptProblem, TwoThreadsAtOnceGiveWhatEachGivesAlone) {
  const int n = 4000;
  const ff::IpoptResult a = solveChain(n, 0.0), b = solveChain(n, 1.0);
  ASSERT_TRUE(a.success) << ff::toString(a.status);
  ASSERT_TRUE(b.success) << ff::toString(b.status);
  ASSERT_GT(a.iterations, 3);
  for (int round = 0; round < 2; ++round) {
    ff::IpoptResult ta, tb;
    std::thread first([&] { ta = solveChain(n, 0.0); });
    std::thread second([&] { tb = solveChain(n, 1.0); });
    first.join();
    second.join();
    EXPECT_EQ(ta.status, a.status);
    EXPECT_EQ(tb.status, b.status);
    EXPECT_EQ(ta.iterations, a.iterations);
    EXPECT_EQ(tb.iterations, b.iterations);
    EXPECT_TRUE(ta.x == a.x) << "round " << round;  // bit for bit
    EXPECT_TRUE(tb.x == b.x) << "round " << round;
    EXPECT_EQ(ta.value, a.value);
    EXPECT_EQ(tb.value, b.value);
  }
}

}  // namespace
