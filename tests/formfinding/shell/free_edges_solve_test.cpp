// Self-supporting solves with free edges (issue 14): vaults on their corners, an oculus. Every free
// vertex must be in exact equilibrium (3D) with no reaction, every free chain's vertices at one
// power distance from its dual point, and the chains that cannot close refused by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/shell/load_map.h"
#include "formfinding/shell/self_supporting.h"
#include "formfinding/shell/supports.h"
#include "support/arched_plans.h"
#include "support/test_files.h"

namespace {

using fftest::uniformProblemOn;

// The four corners of an archedSquare of the given side.
std::vector<bool> corners(const ff::TriMesh& plan, double side) {
  std::vector<bool> s(plan.n_vertices(), false);
  for (const auto& [x, y] : {std::pair{0.0, 0.0}, {side, 0.0}, {side, side}, {0.0, side}}) s[ff::nearestVertex(plan, x, y)] = true;
  return s;
}

// The checks every solved shell with free edges must pass.
void expectClosedEquilibrium(const ff::ShellProblem& p, const ff::SelfSupportingResult& r, size_t chains) {
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_LE(r.equilibrium_residual, 1e-12);
  EXPECT_LE(r.horizontal_residual, 1e-12);
  EXPECT_NEAR(r.total_reaction, r.total_load, 1e-10 * r.total_load);
  ASSERT_EQ(r.free_edges.size(), chains);
  const ff::WeightedTriangulation wt(p.plan);
  const auto& P = wt.positions();
  for (const ff::FreeEdgeFigures& f : r.free_edges) {
    // One power distance |x_i - p_c|^2 - w_i along the chain, its end supports included.
    const Eigen::Vector2d x0 = P.row(f.vertices.front()).head<2>().transpose();
    const double power0 = (x0 - f.dual_point).squaredNorm() - r.weights[f.vertices.front()];
    for (int v : f.vertices) {
      const Eigen::Vector2d x = P.row(v).head<2>().transpose();
      EXPECT_NEAR((x - f.dual_point).squaredNorm() - r.weights[v], power0, 1e-9 * (1 + std::abs(power0))) << v;
      if (!p.support[v]) {
        EXPECT_EQ(r.reactions.row(v).norm(), 0.0) << v;
      }
    }
    EXPECT_GT(f.min_axial_force, 0) << "a free edge arch is in compression";
    EXPECT_EQ(f.sag.has_value(), !f.closed && f.vertices.front() != f.vertices.back());
    if (f.sag) EXPECT_GT(*f.sag, 0) << "an inward arch";
    EXPECT_GE(f.max_axial_force, f.min_axial_force);
  }
}

TEST(FreeEdgesSolve, AnArchedSquareOnItsCornersStandsInExactEquilibrium) {
  const ff::TriMesh plan = fftest::archedSquare(10, 0.1, 0.5);
  const ff::ShellProblem p = uniformProblemOn(plan, corners(plan, 10));
  const ff::SelfSupportingResult r = ff::solveSelfSupporting(p);
  expectClosedEquilibrium(p, r, 4);
  EXPECT_EQ(r.closure_lengths.size(), r.edges.rows());
  EXPECT_GT(r.max_height, 0);
  EXPECT_LT(r.capacity_residual, 1e-10) << "the interior vertices meet their targets";
}

TEST(FreeEdgesSolve, ARiseAndSelfWeightKeepTheChainsClosed) {
  const ff::TriMesh plan = fftest::archedSquare(8, 0.12, 0.5);
  ff::ShellProblem p = uniformProblemOn(plan, corners(plan, 8));
  p.rise = 2.5;
  p.self_weight = {24, 0.1};
  const ff::SelfSupportingResult r = ff::solveSelfSupporting(p);
  expectClosedEquilibrium(p, r, 4);
  EXPECT_NEAR(r.max_height, 2.5, 1e-9);
  EXPECT_GT(r.self_weight_iterations, 1);
}

TEST(FreeEdgesSolve, AnOculusIsOneClosedChainInCompression) {
  const ff::TriMesh plan = fftest::diskWithOculus(5, 1, 0.5);
  std::vector<bool> support(plan.n_vertices(), false);
  for (auto v : plan.vertices())
    if (plan.is_boundary(v) && plan.point(v).norm() > 3) support[v.idx()] = true;
  const ff::ShellProblem p = uniformProblemOn(plan, support);
  const ff::SelfSupportingResult r = ff::solveSelfSupporting(p);
  expectClosedEquilibrium(p, r, 1);
  EXPECT_TRUE(r.free_edges[0].closed);
  // The mesh is only nearly symmetric about the centre, and so is the ring's dual point.
  EXPECT_LT(r.free_edges[0].dual_point.norm(), 0.02);
}

TEST(FreeEdgesSolve, StraightChainsAreRefusedForEveryMethodAndOutwardOnesForIpoptAndFlips) {
  const ff::TriMesh straight = fftest::archedSquare(10, 0, 0.8);
  fftest::expectError([&] { ff::solveSelfSupporting(uniformProblemOn(straight, corners(straight, 10))); },
                      {"is straight in plan", "\"free_edges\": {\"sag\": 0.1}"});
  const ff::TriMesh outward = fftest::archedSquare(10, -0.1, 0.8);
  for (const auto method : {ff::CompressionMethod::Ipopt, ff::CompressionMethod::Flips}) {
    ff::ShellProblem p = uniformProblemOn(outward, corners(outward, 10));
    p.method = method;
    fftest::expectError([&] { ff::solveSelfSupporting(p); }, {"bulges outward", "between supports", "or support it"});
    p = uniformProblemOn(straight, corners(straight, 10));
    p.method = method;
    fftest::expectError([&] { ff::solveSelfSupporting(p); }, {"is straight in plan", "between supports"});
  }
}

// Plain Newton closes a chain that bulges outward: the same exact equilibrium with no reaction at
// its free vertices, every edge of the chain in tension (negative closed dual length, counted among
// the tension edges), its sag reported < 0.
TEST(FreeEdgesSolve, NewtonClosesAnOutwardChainWithItsEdgesInTension) {
  const ff::TriMesh plan = fftest::archedSquare(10, -0.1, 0.8);
  const ff::ShellProblem p = uniformProblemOn(plan, corners(plan, 10));
  const ff::SelfSupportingResult r = ff::solveSelfSupporting(p);
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_LE(r.equilibrium_residual, 1e-12);
  EXPECT_LE(r.horizontal_residual, 1e-12);
  EXPECT_NEAR(r.total_reaction, r.total_load, 1e-10 * r.total_load);
  ASSERT_EQ(r.free_edges.size(), 4u);
  int chain_edges = 0;
  for (const ff::FreeEdgeFigures& f : r.free_edges) {
    ASSERT_TRUE(f.sag.has_value());
    EXPECT_NEAR(*f.sag, -0.1, 1e-3);
    EXPECT_LT(f.max_axial_force, 0) << "an outward free edge is in tension";
    for (size_t k = 0; k + 1 < f.vertices.size(); ++k) {
      if (k > 0) EXPECT_EQ(r.reactions.row(f.vertices[k]).norm(), 0.0);
      const std::array<int, 2> edge = {std::min(f.vertices[k], f.vertices[k + 1]), std::max(f.vertices[k], f.vertices[k + 1])};
      EXPECT_NE(std::find(r.negative_edges.begin(), r.negative_edges.end(), edge), r.negative_edges.end());
      ++chain_edges;
    }
  }
  EXPECT_GE(r.tension_edges, chain_edges);
  std::printf("outward chains, newton: %d tension edges (%d on the chains), residual %.2e\n", r.tension_edges,
              chain_edges, r.equilibrium_residual);
}

// Ipopt and flips deliver compression-only shells with the chains closed: every closed dual length
// of an edge with a free end >= 0 (the chain edges' with the ghost term), the same exact equilibrium
// as Newton's, zero reactions at free vertices.
void expectCompressionOnly(const ff::ShellProblem& p, const ff::SelfSupportingResult& r, size_t chains) {
  expectClosedEquilibrium(p, r, chains);
  EXPECT_EQ(r.tension_edges, 0);
  const ff::WeightedTriangulation wt(r.shell);
  const double allowance = 1e-13 * wt.edgeLengths().mean();
  for (int e = 0; e < wt.numEdges(); ++e)
    if (!p.support[wt.edges()(e, 0)] || !p.support[wt.edges()(e, 1)]) {
      EXPECT_GE(r.dual_lengths[e], -allowance) << e;
    }
  ASSERT_EQ(r.closure_lengths.size(), wt.numEdges());
}

TEST(FreeEdgesSolve, IpoptAndFlipsAreCompressionOnlyOnAnArchedSquare) {
  const ff::TriMesh plan = fftest::archedSquare(10, 0.1, 0.5);
  ff::ShellProblem p = uniformProblemOn(plan, corners(plan, 10));
  p.rise = 3;
  const ff::SelfSupportingResult newton = ff::solveSelfSupporting(p);
  for (const auto method : {ff::CompressionMethod::Ipopt, ff::CompressionMethod::Flips}) {
    p.method = method;
    const ff::SelfSupportingResult r = ff::solveSelfSupporting(p);
    SCOPED_TRACE(ff::toString(method));
    expectCompressionOnly(p, r, 4);
    EXPECT_NEAR(r.max_height, 3, 1e-9);
    std::printf("%s: %d iterations, %d flips, residual %.2e, min dual length %.3g (newton: %d tension edges)\n",
                ff::toString(method), r.iterations, r.flips, r.equilibrium_residual, r.min_dual_length,
                newton.tension_edges);
  }
}

TEST(FreeEdgesSolve, IpoptAndFlipsCloseAnOculusInCompression) {
  const ff::TriMesh plan = fftest::diskWithOculus(5, 1, 0.5);
  std::vector<bool> support(plan.n_vertices(), false);
  for (auto v : plan.vertices())
    if (plan.is_boundary(v) && plan.point(v).norm() > 3) support[v.idx()] = true;
  for (const auto method : {ff::CompressionMethod::Ipopt, ff::CompressionMethod::Flips}) {
    ff::ShellProblem p = uniformProblemOn(plan, support);
    p.method = method;
    const ff::SelfSupportingResult r = ff::solveSelfSupporting(p);
    SCOPED_TRACE(ff::toString(method));
    expectCompressionOnly(p, r, 1);
    EXPECT_TRUE(r.free_edges[0].closed);
  }
}

TEST(FreeEdgesSolve, APartOfThePlanWithoutSupportIsRefused) {
  const ff::TriMesh plan = fftest::archedSquare(10, 0.1, 0.8);
  std::vector<bool> support = corners(plan, 10);
  ff::ShellProblem p = uniformProblemOn(plan, support);
  // A second copy of the square, shifted, with no support: its heights are undetermined.
  Eigen::MatrixX3d V = ff::vertexMatrix(plan);
  Eigen::MatrixX3i F = ff::faceMatrix(plan);
  const int nv = static_cast<int>(V.rows());
  Eigen::MatrixX3d V2(2 * nv, 3);
  V2 << V, V.rowwise() + Eigen::RowVector3d(20, 0, 0);
  Eigen::MatrixX3i F2(2 * F.rows(), 3);
  F2 << F, F.array() + nv;
  support.resize(2 * nv, false);
  p = uniformProblemOn(ff::buildMesh(V2, F2), support);
  fftest::expectError([&] { ff::solveSelfSupporting(p); }, {"has no support", "every separate part"});
}

}  // namespace
