// The fit's first step (fit_first_step.h): its QP solved by the interior point meets the KKT
// conditions of the QP, and its objective is Ipopt's (the previous solver, kept here as the
// reference) to 1e-6, on the cocircular disk (rim vertices cocircular with their neighbours: l*(0)
// = 0 on some rows at the start) with hemisphere and paraboloid targets.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "formfinding/shell/fit_first_step.h"
#include "formfinding/shell/shell_equilibrium_weights.h"
#include "solver/inequality_least_squares.h"
#include "solver/inequality_least_squares_ipopt.h"
#include "solver/ipopt_problem.h"
#include "support/disk_dome.h"
#include "support/target_heights.h"

namespace {

ff::TriMesh withHeights(const ff::TriMesh& plan, const Eigen::VectorXd& z) {
  ff::TriMesh m = plan;
  for (auto v : m.vertices()) {
    auto p = m.point(v);
    p[2] = z[v.idx()];
    m.set_point(v, p);
  }
  return m;
}

// The same QP by Ipopt at its default (tight) tolerances.
double ipoptValue(const ff::FitFirstStepQP& qp) {
  const ff::IpoptResult r = ff::solveInequalityLeastSquaresByIpopt(qp.M, qp.c, qp.K, qp.b, qp.x0);
  EXPECT_TRUE(r.success) << ff::toString(r.status);
  return 0.5 * (qp.M * r.x - qp.c).squaredNorm();
}

struct Case {
  const char* name;
  bool hemisphere;
};

class FitFirstStepQp : public testing::TestWithParam<Case> {};

TEST_P(FitFirstStepQp, MeetsTheKktConditionsAndIpoptsOptimum) {
  const ff::ShellProblem p = fftest::diskDome(0.8, ff::CompressionMethod::Newton, false);
  Eigen::VectorXd z = GetParam().hemisphere ? fftest::hemisphere(p.plan, 5) : fftest::paraboloid(p.plan, 5, 3);
  for (Eigen::Index v = 0; v < z.size(); ++v)
    if (p.support[v]) z[v] = 0;
  const ff::TriMesh shell = withHeights(p.plan, z);
  const double s0 = 2.0;
  ff::IpoptOptions o;
  o.tolerance = 1e-10;
  const ff::FitFirstStep step = ff::fitFirstStep(shell, p.support, p.loads, s0, 1e-12, o);
  ASSERT_FALSE(step.target_self_supporting);
  ASSERT_TRUE(step.success);
  ASSERT_EQ(step.status, ff::IpoptStatus::SolveSucceeded);

  // The step's (w, s) as the QP's x, and the KKT conditions there with the interior point's duals.
  const ff::ShellEquilibriumSystem sys(shell, p.support);
  Eigen::VectorXd rho(sys.numFree());
  for (int r = 0; r < sys.numFree(); ++r) rho[r] = p.loads[sys.freeVertices()[r]];
  const ff::FitFirstStepQP qp = ff::fitFirstStepQP(sys, rho, s0);
  const int nf = sys.numFree();
  Eigen::VectorXd x(nf + 1);
  x << sys.gather(step.weights) * (step.stress_scale / (s0 * qp.weight_scale)), step.stress_scale / s0;
  ff::InequalityLeastSquaresOptions io;
  io.tolerance = 1e-10;
  const ff::InequalityLeastSquaresResult r = ff::solveInequalityLeastSquares(qp.M, qp.c, qp.K, qp.b, qp.x0, io);
  ASSERT_TRUE(r.success);
  EXPECT_EQ(r.iterations, step.iterations);
  EXPECT_LE((r.x - x).cwiseAbs().maxCoeff(), 1e-10 * (1 + x.cwiseAbs().maxCoeff()));  // the step's own x
  const Eigen::VectorXd g = qp.M.transpose() * (qp.M * x - qp.c);
  const Eigen::VectorXd slack = qp.K * x - qp.b;
  const double f = 0.5 * (qp.M * x - qp.c).squaredNorm();
  EXPECT_LE((g - qp.K.transpose() * r.y).cwiseAbs().maxCoeff(), 1e-8 * (1 + g.cwiseAbs().maxCoeff()));
  EXPECT_GE(slack.minCoeff(), -1e-12);
  EXPECT_GE(r.y.minCoeff(), 0.0);
  EXPECT_LE(slack.cwiseMax(0).cwiseProduct(r.y).maxCoeff(), 1e-8 * (1 + f));
  const int active = static_cast<int>((slack.array() < 1e-8).count());
  EXPECT_GT(active, 0);  // the rows bind: not an unconstrained least squares
  EXPECT_GT(f, 1e-6);

  const double f_ipopt = ipoptValue(qp);
  EXPECT_NEAR(f, f_ipopt, 1e-6 * f_ipopt);
  std::printf("%s: %d free, %d rows (%d active), %d iterations, f %.12e, Ipopt's f %.12e\n", GetParam().name, nf,
              static_cast<int>(qp.b.size()), active, step.iterations, f, f_ipopt);
}

INSTANTIATE_TEST_SUITE_P(FitFirstStep, FitFirstStepQp,
                         testing::Values(Case{"hemisphere", true}, Case{"paraboloid", false}),
                         [](const testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

TEST(FitFirstStep, AProgressThatReturnsFalseStopsTheQp) {
  const ff::ShellProblem p = fftest::diskDome(0.8, ff::CompressionMethod::Newton, false);
  const ff::TriMesh shell = withHeights(p.plan, fftest::hemisphere(p.plan, 5));
  int calls = 0;
  const ff::FitFirstStep step = ff::fitFirstStep(shell, p.support, p.loads, 1.0, 1e-12, {}, [&](const ff::IpoptIterate& it) {
    ++calls;
    EXPECT_TRUE(std::isfinite(it.value));
    return it.iteration < 3;
  });
  EXPECT_FALSE(step.success);
  EXPECT_EQ(step.status, ff::IpoptStatus::UserRequestedStop);
  EXPECT_EQ(calls, 4);
  EXPECT_EQ(step.iterations, 3);
}

}  // namespace
