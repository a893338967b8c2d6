// The weights that put a given shell in equilibrium (shell_equilibrium_weights.h): closed-form
// recovery of a solved shell's own weights, an independent equilibrium check through
// WeightedTriangulation::laplacian, and the packed shell (compression-only equilibrium or an
// honest failure).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "formfinding/base/error.h"
#include "formfinding/shell/load_map.h"
#include "formfinding/plan/plan_mesher.h"
#include "formfinding/shell/reequilibrate.h"
#include "formfinding/shell/shell_equilibrium_weights.h"
#include "formfinding/shell/supports.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "support/disk_dome.h"

namespace {

// max_free |s (Delta^w z)_i - rho_i| / max rho through the weighted Laplacian of the plan.
double laplacianResidual(const ff::TriMesh& shell, const std::vector<bool>& support, const Eigen::VectorXd& w,
                         const Eigen::VectorXd& loads, double s) {
  ff::TriMesh plan = shell;
  Eigen::VectorXd z(shell.n_vertices());
  for (auto v : plan.vertices()) {
    z[v.idx()] = plan.point(v)[2];
    plan.point(v)[2] = 0;
  }
  const ff::WeightedTriangulation wt(plan);
  const Eigen::VectorXd lz = wt.laplacian(w) * z;
  double worst = 0, rho = 0;
  for (Eigen::Index i = 0; i < z.size(); ++i)
    if (!support[i]) {
      worst = std::max(worst, std::abs(s * lz[i] - loads[i]));
      rho = std::max(rho, loads[i]);
    }
  return worst / rho;
}

TEST(ShellEquilibriumWeights, RecoversASolvedShellsOwnWeights) {
  const ff::ShellProblem p = fftest::diskDome(0.6, ff::CompressionMethod::Newton);
  const ff::SelfSupportingResult solved = ff::solveSelfSupporting(p);
  ASSERT_TRUE(solved.converged) << solved.message;
  ff::ShellEquilibriumOptions o;
  o.free_stress_scale = false;
  const ff::ShellEquilibriumWeights r = ff::solveShellEquilibriumWeights(solved.shell, solved.support, solved.loads, 1.0, o);
  const double wmax = solved.weights.cwiseAbs().maxCoeff();
  ASSERT_GT(wmax, 0);
  EXPECT_LT((r.weights - solved.weights).cwiseAbs().maxCoeff() / wmax, 1e-10);
  EXPECT_LT(r.equilibrium_residual, 1e-10);
  EXPECT_LT(laplacianResidual(solved.shell, solved.support, r.weights, solved.loads, 1.0), 1e-10);
  EXPECT_EQ(r.solver, "lu");
  EXPECT_DOUBLE_EQ(r.stress_scale, 1.0);
  // The system matrix A = G_F J_F is the weighted Laplacian of the shell's creases: symmetric.
  const ff::ShellEquilibriumSystem sys(solved.shell, solved.support);
  const Eigen::SparseMatrix<double> At = sys.matrix().transpose();
  const Eigen::SparseMatrix<double> D = sys.matrix() - At;
  const double asym = D.nonZeros() ? D.coeffs().cwiseAbs().maxCoeff() : 0.0;
  EXPECT_LT(asym, 1e-9 * sys.matrix().coeffs().cwiseAbs().maxCoeff());
  // With the stress scale free the same shell keeps s = 1 (it is already compression-only).
  const ff::ShellEquilibriumWeights rf = ff::solveShellEquilibriumWeights(solved.shell, solved.support, solved.loads, 1.0);
  EXPECT_EQ(rf.tension_edges, 0);
  EXPECT_DOUBLE_EQ(rf.stress_scale, 1.0);
  EXPECT_LT((rf.weights - solved.weights).cwiseAbs().maxCoeff() / wmax, 1e-10);
  // A given stress scale s: s Delta^w z = loads, so loads 2 rho at s = 2 give the same weights.
  const ff::ShellEquilibriumWeights r2 =
      ff::solveShellEquilibriumWeights(solved.shell, solved.support, 2.0 * solved.loads, 2.0, o);
  EXPECT_LT((r2.weights - solved.weights).cwiseAbs().maxCoeff() / wmax, 1e-10);
}

TEST(ShellEquilibriumWeights, ShellResultMatchesTheSolve) {
  const ff::ShellProblem p = fftest::diskDome(0.6, ff::CompressionMethod::Newton);
  const ff::SelfSupportingResult solved = ff::solveSelfSupporting(p);
  const ff::SelfSupportingResult r = ff::shellResultFromWeights(solved.shell, solved.support, solved.weights, solved.loads,
                                                                1.0, solved.H, solved.method, {}, true);
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.equilibrium_residual, solved.equilibrium_residual, 1e-12);
  EXPECT_NEAR(r.min_dual_length, solved.min_dual_length, 1e-12);
  EXPECT_EQ(r.tension_edges, solved.tension_edges);
  EXPECT_NEAR(r.total_reaction, solved.total_reaction, 1e-9 * solved.total_load);
  EXPECT_NEAR(r.capacity_residual, solved.capacity_residual, 1e-9);
  EXPECT_LT((r.axial_forces - solved.axial_forces).cwiseAbs().maxCoeff(), 1e-9 * solved.axial_forces.cwiseAbs().maxCoeff());
  EXPECT_LT((r.reactions - solved.reactions).cwiseAbs().maxCoeff(), 1e-9 * solved.total_load);
}

TEST(ShellEquilibriumWeights, PackedDomeIsInCompressionOnlyEquilibriumOrSaysSo) {
  const ff::ShellProblem p = fftest::diskDome(0.6, ff::CompressionMethod::Newton);
  const ff::SelfSupportingResult solved = ff::solveSelfSupporting(p);
  ASSERT_TRUE(solved.converged) << solved.message;
  const ff::PackingResult packed = ff::packSolvedShell(solved, {});
  ASSERT_TRUE(packed.converged) << packed.message;
  ff::TriMesh plan = packed.mesh;
  for (auto v : plan.vertices()) plan.point(v)[2] = 0;
  const Eigen::VectorXd loads = ff::uniformVertexLoads(plan, 1.0);
  const ff::ShellEquilibriumWeights r = ff::solveShellEquilibriumWeights(packed.mesh, solved.support, loads, 1.0);
  std::printf("packed dome (%zu vertices): %s\n", plan.n_vertices(), r.message.c_str());
  // The reported figures agree with an independent evaluation.
  EXPECT_NEAR(laplacianResidual(packed.mesh, solved.support, r.weights, loads, r.stress_scale), r.equilibrium_residual,
              1e-12 + 1e-9 * r.equilibrium_residual);
  if (r.converged) {
    EXPECT_LT(r.equilibrium_residual, 1e-10);
    EXPECT_GE(r.min_dual_length, -1e-12);
    EXPECT_EQ(r.tension_edges, 0);
  } else {
    // Honest failure: either not in equilibrium (the QP kept compression) or tension left.
    EXPECT_TRUE(r.equilibrium_residual > 1e-10 || r.tension_edges > 0) << r.message;
    EXPECT_FALSE(r.message.empty());
    if (r.solver == "ipopt") EXPECT_GE(r.min_dual_length, -1e-12) << r.message;
  }
}

TEST(ShellEquilibriumWeights, BadInputsThrow) {
  const ff::ShellProblem p = fftest::diskDome(1.2, ff::CompressionMethod::Newton);
  const ff::SelfSupportingResult solved = ff::solveSelfSupporting(p);
  EXPECT_THROW(ff::solveShellEquilibriumWeights(solved.shell, solved.support, Eigen::VectorXd::Ones(3), 1.0), ff::Error);
  EXPECT_THROW(ff::solveShellEquilibriumWeights(solved.shell, solved.support, solved.loads, 0.0), ff::Error);
  std::vector<bool> none(solved.support.size(), false);
  EXPECT_THROW(ff::solveShellEquilibriumWeights(solved.shell, none, solved.loads, 1.0), ff::Error);
  std::vector<bool> all(solved.support.size(), true);
  EXPECT_THROW(ff::solveShellEquilibriumWeights(solved.shell, all, solved.loads, 1.0), ff::Error);
}

}  // namespace
