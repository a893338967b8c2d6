// Self-supporting shells (§6.1): closed form, equilibrium of all three methods, compression-only
// results of ipopt and flips on a non-Delaunay plan, reactions balancing loads, exact rise,
// self weight, and the refusals (infeasible H, free chains that cannot close, bad loads).
#include "formfinding/shell/self_supporting.h"

#include <gtest/gtest.h>

#include "bench/bench_support.h"
#include "formfinding/base/error.h"
#include "formfinding/io/project.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "support/fixtures.h"

namespace {

// Loads = q * (1/3 of the incident triangle areas), supports on the whole boundary at height 0.
ff::ShellProblem uniformProblem(const ff::TriMesh& plan, double q, ff::CompressionMethod method) {
  ff::ShellProblem p;
  p.plan = plan;
  const ff::WeightedTriangulation wt(plan);
  const int nv = wt.numVertices();
  p.loads = Eigen::VectorXd::Zero(nv);
  for (int f = 0; f < wt.numFaces(); ++f)
    for (int c = 0; c < 3; ++c) p.loads[wt.faces()(f, c)] += q * wt.faceAreas()[f] / 3;
  p.support = wt.isBoundaryVertex();
  p.support_height = Eigen::VectorXd::Zero(nv);
  p.method = method;
  return p;
}

const ff::CompressionMethod kMethods[] = {ff::CompressionMethod::Newton, ff::CompressionMethod::Ipopt,
                                          ff::CompressionMethod::Flips};

// Independent check of the reported residual: recompute sum_j q_ij (z_i - z_j) - rho_i.
double recomputedResidual(const ff::SelfSupportingResult& r) {
  const int nv = static_cast<int>(r.heights.size());
  Eigen::VectorXd v = Eigen::VectorXd::Zero(nv);
  for (int e = 0; e < r.edges.rows(); ++e) {
    const int i = r.edges(e, 0), j = r.edges(e, 1);
    v[i] += r.force_densities[e] * (r.heights[i] - r.heights[j]);
    v[j] -= r.force_densities[e] * (r.heights[i] - r.heights[j]);
  }
  double res = 0, mx = 0;
  for (int i = 0; i < nv; ++i)
    if (!r.support[i]) {
      res = std::max(res, std::abs(v[i] - r.loads[i]));
      mx = std::max(mx, r.loads[i]);
    }
  return res / mx;
}

TEST(SelfSupporting, ParaboloidClosedFormWithZeroWeights) {
  // Loads proportional to the circumcentric dual areas: H auto makes the targets a*(0), so w = 0
  // and z = c (1 - |x|^2) with c = rho / (4 a*) (cotan star: sum_j star_ij |e_ij|^2 = 4 a*_i).
  ff::ShellProblem p = uniformProblem(fftest::delaunayDisk(10), 1.0, ff::CompressionMethod::Newton);
  const ff::WeightedTriangulation wt(p.plan);
  const double c = 0.35;
  p.loads = 4 * c * wt.dualAreas(Eigen::VectorXd::Zero(wt.numVertices()));
  const ff::SelfSupportingResult r = ff::solveSelfSupporting(p);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.H, 4 * c, 1e-12);
  EXPECT_LT(r.weights.cwiseAbs().maxCoeff(), 1e-14);
  double err = 0;
  for (int v = 0; v < wt.numVertices(); ++v)
    err = std::max(err, std::abs(r.heights[v] - c * (1 - wt.positions().row(v).squaredNorm())));
  EXPECT_LT(err, 1e-10);
  EXPECT_LT(r.equilibrium_residual, 1e-12);
}

TEST(SelfSupporting, AllMethodsAreInEquilibriumAndReactionsBalanceLoads) {
  for (const auto& [name, plan] : {std::pair<std::string, ff::TriMesh>{"disk", fftest::delaunayDisk(8)},
                                   {"obtuse_with_hole", fftest::obtuseWithHole()}})
    for (auto method : kMethods) {
      const std::string what = name + "/" + ff::toString(method);
      ff::ShellProblem p = uniformProblem(plan, 2.0, method);
      const ff::SelfSupportingResult r = ff::solveSelfSupporting(p);
      EXPECT_LT(r.equilibrium_residual, 1e-10) << what;
      EXPECT_LT(recomputedResidual(r), 1e-10) << what;
      EXPECT_NEAR(r.total_reaction, r.total_load, 1e-12 * r.total_load) << what;
      EXPECT_NEAR(r.total_load, p.loads.sum(), 1e-12 * r.total_load) << what;
      // Horizontal reactions of a closed network sum to zero.
      EXPECT_LT(std::abs(r.reactions.col(0).sum()) + std::abs(r.reactions.col(1).sum()), 1e-10 * r.total_load) << what;
      EXPECT_GT(r.max_height, 0) << what;
      if (method == ff::CompressionMethod::Newton)
        EXPECT_TRUE(r.converged) << what << ": " << r.message;
      if (method == ff::CompressionMethod::Ipopt) EXPECT_TRUE(r.ipopt_status.has_value()) << what;
    }
}

TEST(SelfSupporting, IpoptAndFlipsAreCompressionOnlyOnANonDelaunayPlan) {
  const ff::TriMesh plan = fftest::obtuseWithHole();
  {
    const ff::WeightedTriangulation wt(plan);
    const Eigen::VectorXd l0 = wt.dualLengths(Eigen::VectorXd::Zero(wt.numVertices()));
    ASSERT_LT(l0.minCoeff(), -1e-3) << "the fixture must have negative w = 0 dual lengths";
  }
  const ff::SelfSupportingResult newton = ff::solveSelfSupporting(uniformProblem(plan, 1.0, ff::CompressionMethod::Newton));
  EXPECT_GT(newton.tension_edges, 0) << "plain Newton should leave tension on this plan";
  for (auto method : {ff::CompressionMethod::Ipopt, ff::CompressionMethod::Flips}) {
    const ff::SelfSupportingResult r = ff::solveSelfSupporting(uniformProblem(plan, 1.0, method));
    EXPECT_TRUE(r.converged) << ff::toString(method) << ": " << r.message;
    EXPECT_GE(r.min_dual_length, -1e-12) << ff::toString(method);
    EXPECT_EQ(r.tension_edges, 0) << ff::toString(method);
    EXPECT_LT(r.equilibrium_residual, 1e-10) << ff::toString(method);
    for (int e = 0; e < r.axial_forces.size(); ++e)
      if (!r.support[r.edges(e, 0)] || !r.support[r.edges(e, 1)]) EXPECT_GE(r.axial_forces[e], -1e-12);
    if (method == ff::CompressionMethod::Flips) EXPECT_GT(r.flips, 0);
    if (method == ff::CompressionMethod::Ipopt) EXPECT_EQ(r.ipopt_status, ff::IpoptStatus::SolveSucceeded);
  }
}

TEST(SelfSupporting, IpoptMatchesNewtonWhenNoConstraintIsActive) {
  ff::ShellProblem p = uniformProblem(fftest::delaunayDisk(8), 1.0, ff::CompressionMethod::Newton);
  const auto rn = ff::solveSelfSupporting(p);
  ASSERT_GT(rn.min_dual_length, 0);
  p.method = ff::CompressionMethod::Ipopt;
  const auto ri = ff::solveSelfSupporting(p);
  EXPECT_LT((ri.weights - rn.weights).cwiseAbs().maxCoeff(), 1e-8 * rn.weights.cwiseAbs().maxCoeff() + 1e-14);
  EXPECT_LT(ri.capacity_residual, 1e-7);
}

TEST(SelfSupporting, InfeasibleHIsRefusedWithTheSmallestAdmissibleH) {
  ff::ShellProblem p = uniformProblem(fftest::delaunayDisk(6), 1.0, ff::CompressionMethod::Newton);
  double free_load = 0;
  for (int v = 0; v < p.loads.size(); ++v)
    if (!p.support[v]) free_load += p.loads[v];
  const double area = ff::meshArea(p.plan);
  p.H = 0.9 * free_load / area;
  try {
    ff::solveSelfSupporting(p);
    FAIL() << "an infeasible H was accepted";
  } catch (const ff::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("infeasible"), std::string::npos) << m;
    EXPECT_NE(m.find("H >"), std::string::npos) << m;
  }
}

// One free vertex whose three triangles are obtuse at it: its circumcentric cell is 1.067x the
// plan area, so the plain definition of H "auto" (rho / free circumcentric area) is infeasible.
// "auto" stays feasible (the free cell gets 99% of the plan) and every method solves.
TEST(SelfSupporting, AutoHIsFeasibleWhenTheFreeCircumcentricAreaExceedsThePlan) {
  Eigen::MatrixX3d V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 2 * std::cos(2 * M_PI / 3), 2 * std::sin(2 * M_PI / 3), 0, std::cos(4 * M_PI / 3),
      std::sin(4 * M_PI / 3), 0;
  Eigen::MatrixX3i F(3, 3);
  F << 0, 1, 2, 0, 2, 3, 0, 3, 1;
  const ff::TriMesh plan = ff::buildMesh(V, F);
  const ff::WeightedTriangulation wt(plan);
  const double free_cell = wt.dualAreas(Eigen::VectorXd::Zero(4))[0];
  ASSERT_GT(free_cell, 1.05 * ff::meshArea(plan));
  for (auto method : kMethods) {
    const ff::ShellProblem p = uniformProblem(plan, 1.0, method);
    const double H = ff::automaticH(p.plan, p.loads, p.support);
    EXPECT_NEAR(H, p.loads[0] / (0.99 * ff::meshArea(plan)), 1e-12 * H);
    const ff::SelfSupportingResult r = ff::solveSelfSupporting(p);
    EXPECT_TRUE(r.converged) << ff::toString(method) << ": " << r.message;
    EXPECT_LT(recomputedResidual(r), 1e-10) << ff::toString(method);
    EXPECT_NEAR(r.dual_areas[0], 0.99 * ff::meshArea(plan), 1e-9) << ff::toString(method);
  }
}

TEST(SelfSupporting, GivenHSlightlyAboveAutoConvergesForAllMethods) {
  for (auto method : kMethods) {
    ff::ShellProblem p = uniformProblem(fftest::delaunayDisk(8), 1.0, method);
    const double H_auto = ff::automaticH(p.plan, p.loads, p.support);
    p.H = 1.02 * H_auto;
    const auto r = ff::solveSelfSupporting(p);
    EXPECT_DOUBLE_EQ(r.H, 1.02 * H_auto);
    EXPECT_TRUE(r.converged) << r.message;
    if (method != ff::CompressionMethod::Ipopt) EXPECT_LT(r.capacity_residual, 1e-10);
  }
}

TEST(SelfSupporting, RandomPointPlansConvergeInFewNewtonStepsAndExactly) {
  // The plan users bring: Delaunay of random points (short edges, obtuse triangles). The search
  // held inside Eq. 8 crawls along its boundary there; it must be cut off at once and continued
  // outside Eq. 8, not after tens of iterations (issue 16).
  const ff::TriMesh plan = ffbench::randomPointDisk(3000, 1);
  for (auto method : {ff::CompressionMethod::Newton, ff::CompressionMethod::Flips}) {
    const auto r = ff::solveSelfSupporting(uniformProblem(plan, 1.0, method));
    ASSERT_TRUE(r.converged) << r.message;
    EXPECT_LE(r.iterations, method == ff::CompressionMethod::Newton ? 9 : 16) << ff::toString(method);
    EXPECT_LE(r.equilibrium_residual, 1e-12);
    EXPECT_LE(recomputedResidual(r), 1e-12);
    EXPECT_LT(r.capacity_residual, 1e-10);
    if (method == ff::CompressionMethod::Flips) EXPECT_EQ(r.tension_edges, 0);
  }
}

TEST(SelfSupporting, RiseIsReachedExactlyAndScalesTheStress) {
  ff::ShellProblem p = uniformProblem(fftest::delaunayDisk(8), 1.0, ff::CompressionMethod::Newton);
  const auto base = ff::solveSelfSupporting(p);
  p.rise = 0.4;
  const auto r = ff::solveSelfSupporting(p);
  EXPECT_NEAR(r.max_height, 0.4, 1e-14);
  EXPECT_NEAR(r.stress_scale, base.max_height / 0.4, 1e-12 * base.max_height / 0.4);
  EXPECT_LT(r.equilibrium_residual, 1e-10);
  EXPECT_LT(recomputedResidual(r), 1e-10);
  // Uneven support heights: z = z0 + z1 / s with the rise measured from the lowest support.
  for (int v = 0; v < p.plan.n_vertices(); ++v)
    if (p.support[v]) p.support_height[v] = 0.1 * p.plan.point(ff::TriMesh::VertexHandle(v))[0];
  const auto u = ff::solveSelfSupporting(p);
  EXPECT_NEAR(u.max_height, 0.4, 1e-14);
  EXPECT_LT(u.equilibrium_residual, 1e-10);
}

TEST(SelfSupporting, SelfWeightSettlesAndAddsTheLiftedArea) {
  ff::ShellProblem p = uniformProblem(fftest::delaunayDisk(8), 1.0, ff::CompressionMethod::Newton);
  p.rise = 0.5;
  p.self_weight = {24.0, 0.1};
  const auto r = ff::solveSelfSupporting(p);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_GT(r.self_weight_iterations, 1);
  // loads - base = density * thickness * lifted area (summed over vertices).
  double lifted = 0;
  for (int f = 0; f < r.faces.rows(); ++f) {
    Eigen::Vector3d X[3];
    for (int c = 0; c < 3; ++c) X[c] = ff::toEigen(r.shell.point(ff::TriMesh::VertexHandle(r.faces(f, c))));
    lifted += 0.5 * (X[1] - X[0]).cross(X[2] - X[0]).norm();
  }
  EXPECT_NEAR((r.loads - p.loads).sum(), 2.4 * lifted, 1e-8 * 2.4 * lifted);
  EXPECT_GT(lifted, ff::meshArea(p.plan));
  EXPECT_LT(r.equilibrium_residual, 1e-10);
  EXPECT_NEAR(r.max_height, 0.5, 1e-12);
}

TEST(SelfSupporting, AFreeVertexOnAConvexRimIsRefusedAsAnOutwardChainByIpopt) {
  ff::ShellProblem p = uniformProblem(fftest::delaunayDisk(4), 1.0, ff::CompressionMethod::Ipopt);
  for (int v = 0; v < p.loads.size(); ++v)
    if (p.support[v]) {
      p.support[v] = false;
      break;
    }
  try {
    ff::solveSelfSupporting(p);
    FAIL() << "a free vertex on a convex rim was accepted";
  } catch (const ff::ChainError& e) {
    const std::string m = e.what();
    EXPECT_EQ(e.shape, ff::ChainShape::Outward);
    EXPECT_NE(m.find("bulges outward"), std::string::npos) << m;
    EXPECT_NE(m.find("(1 free vertices)"), std::string::npos) << m;
  }
}

TEST(SelfSupporting, BadInputsAreRefused) {
  ff::ShellProblem p = uniformProblem(fftest::delaunayDisk(4), 1.0, ff::CompressionMethod::Newton);
  ff::ShellProblem nan = p;
  nan.loads[3] = std::nan("");
  EXPECT_THROW(ff::solveSelfSupporting(nan), ff::Error);
  ff::ShellProblem bent = p;
  auto q = bent.plan.point(ff::TriMesh::VertexHandle(0));
  q[2] = 0.3;
  bent.plan.set_point(ff::TriMesh::VertexHandle(0), q);
  EXPECT_THROW(ff::solveSelfSupporting(bent), ff::Error);
  ff::ShellProblem none = p;
  none.support.assign(none.support.size(), false);
  EXPECT_THROW(ff::solveSelfSupporting(none), ff::Error);
}

TEST(SelfSupporting, InteriorPillarSupports) {
  ff::ShellProblem p = uniformProblem(fftest::obtuseWithHole(), 1.0, ff::CompressionMethod::Flips);
  // Two interior pillars at height 0.05.
  int pillars = 0;
  for (int v = 0; v < p.loads.size() && pillars < 2; v += 13)
    if (!p.support[v]) {
      p.support[v] = true;
      p.support_height[v] = 0.05;
      ++pillars;
    }
  const auto r = ff::solveSelfSupporting(p);
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_LT(r.equilibrium_residual, 1e-10);
  EXPECT_NEAR(r.total_reaction, r.total_load, 1e-12 * r.total_load);
}

}  // namespace

namespace {

TEST(SelfSupporting, UnreachableTargetsComeBackNotConvergedPointingAtH) {
  // The bundled courtyard plan (non-Delaunay near its corners): Newton fails at 3 x H auto. The
  // best iterate comes back lifted exactly, marked not converged, with H named as the likely cause.
  ff::ShellProblem p = ff::buildShellProblem(ff::loadProject(FF_SOURCE_DIR "/projects/courtyard/project.json"));
  p.method = ff::CompressionMethod::Newton;
  const double H_auto = ff::automaticH(p.plan, p.loads, p.support);
  p.H = 3 * H_auto;
  const ff::SelfSupportingResult r = ff::solveSelfSupporting(p);
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("Newton on C did not converge"), std::string::npos) << r.message;
  // Within the default 100 iterations Newton crawls (inside Eq. 8, then outside); with more it
  // stalls (measured: after 286). Either way the message points at H.
  if (r.failure == ff::SolveFailure::LineSearch)
    EXPECT_NE(r.message.find("worked is"), std::string::npos) << r.message;
  else
    EXPECT_NE(r.message.find("move H towards \"auto\""), std::string::npos) << r.message;
  EXPECT_TRUE(r.failure == ff::SolveFailure::LineSearch || r.failure == ff::SolveFailure::IterationLimit)
      << ff::toString(r.failure);
  EXPECT_EQ(r.message.find('\n'), std::string::npos) << r.message;
  EXPECT_GT(r.capacity_residual, 1e-6);
  ASSERT_TRUE(r.heights.allFinite());
  EXPECT_LT(r.equilibrium_residual, 1e-9);
  EXPECT_LT(recomputedResidual(r), 1e-9);
}

}  // namespace
