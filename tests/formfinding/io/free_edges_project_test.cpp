// Projects with free edges (issue 14): supports that leave boundary vertices free, on outline and
// mesh plans, and "free_edges": {"sag": s}. buildShellProblem must give the plan the solve expects:
// supports where the project says, every free chain arched inward (free_chains.h can close it).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <tuple>

#include "formfinding/base/compensated_sum.h"
#include "formfinding/io/project.h"
#include "formfinding/mesh/mesh_io.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/plan/outline.h"
#include "formfinding/shell/self_supporting.h"
#include "formfinding/weights/free_chains.h"
#include "formfinding/weights/tension_rule.h"
#include "support/test_files.h"

namespace {

using json = nlohmann::json;

std::string squareOutline(const std::string& dir, double side, bool hole = false) {
  json o = {{"outer", {{0, 0}, {side, 0}, {side, side}, {0, side}}}};
  if (hole) o["holes"] = {{{0.4 * side, 0.4 * side}, {0.6 * side, 0.4 * side}, {0.6 * side, 0.6 * side}, {0.4 * side, 0.6 * side}}};
  return fftest::writeTestFile(dir, "outline.json", o.dump());
}

int count(const std::vector<bool>& flags) {
  int n = 0;
  for (bool f : flags) n += f;
  return n;
}

double planDistanceToSegment(const ff::TriMesh& plan, int v, Eigen::Vector2d a, Eigen::Vector2d b) {
  const Eigen::Vector2d p(plan.point(ff::TriMesh::VertexHandle(v))[0], plan.point(ff::TriMesh::VertexHandle(v))[1]);
  const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (a + t * (b - a) - p).norm();
}

TEST(FreeEdgesProject, CornersOfAnArchedOutlineAreTheOnlySupports) {
  const std::string dir = fftest::freshTestDir("free_edges_corners");
  squareOutline(dir, 10);
  const json j = {{"plan", {{"outline", "outline.json"}, {"max_edge", 0.8}}},
                  {"supports", {{"corners", true}}},
                  {"free_edges", {{"sag", 0.1}}}};
  const ff::Project p = ff::parseProject(j, dir);
  EXPECT_EQ(ff::toJson(p, dir)["free_edges"]["sag"], 0.1);
  EXPECT_EQ(ff::parseProject(ff::toJson(p, dir), dir).free_edge_sag, 0.1);
  const ff::ShellProblem problem = ff::buildShellProblem(p);
  EXPECT_EQ(count(problem.support), 4);
  const std::vector<ff::FreeChain> chains = ff::findFreeChains(problem.plan, problem.support);
  ASSERT_EQ(chains.size(), 4u);
  for (const auto& c : chains) EXPECT_EQ(ff::chainShape(problem.plan, c), ff::ChainShape::Inward);
  EXPECT_NO_THROW(ff::closeFreeChains(problem.plan, problem.support));
  // The arcs bite sag * chord = 1 m into the square: the plan's area is the square's less 4 segments.
  const double h = 1, c = 10, r = (c * c / 4 + h * h) / (2 * h), half = std::asin(c / 2 / r);
  const double cap = r * r * (2 * half - std::sin(2 * half)) / 2;
  EXPECT_NEAR(ff::meshArea(problem.plan), 100 - 4 * cap, 0.02 * cap);
}

TEST(FreeEdgesProject, SupportedSegmentsMakeABarrelVaultWithArchedFreeEnds) {
  const std::string dir = fftest::freshTestDir("free_edges_segments");
  fftest::writeTestFile(dir, "outline.json", json({{"outer", {{0, 0}, {12, 0}, {12, 6}, {0, 6}}}}).dump());
  const json j = {{"plan", {{"outline", "outline.json"}, {"max_edge", 0.6}}},
                  {"supports", {{"segments", {0, 2}}}},
                  {"free_edges", {{"sag", 0.15}}}};
  const ff::ShellProblem problem = ff::buildShellProblem(ff::parseProject(j, dir));
  for (auto v : problem.plan.vertices()) {
    const bool on_long_side = planDistanceToSegment(problem.plan, v.idx(), {0, 0}, {12, 0}) < 1e-9 ||
                              planDistanceToSegment(problem.plan, v.idx(), {0, 6}, {12, 6}) < 1e-9;
    EXPECT_EQ(problem.support[v.idx()], on_long_side && problem.plan.is_boundary(v)) << v.idx();
  }
  const std::vector<ff::FreeChain> chains = ff::findFreeChains(problem.plan, problem.support);
  ASSERT_EQ(chains.size(), 2u);  // the two short ends, arched
  for (const auto& c : chains) EXPECT_EQ(ff::chainShape(problem.plan, c), ff::ChainShape::Inward);
}

TEST(FreeEdgesProject, AnOpeningIsAFreeHoleAndPointsOnTheOutlineBecomeSupports) {
  const std::string dir = fftest::freshTestDir("free_edges_hole");
  squareOutline(dir, 10, true);
  // Corner points given by position, on the outline (before: refused as not inside the domain).
  const json j = {{"plan", {{"outline", "outline.json"}, {"max_edge", 0.7}}},
                  {"supports", {{"boundary", "outer"}, {"points", {{5, 0, 0.5}}}}}};
  const ff::ShellProblem problem = ff::buildShellProblem(ff::parseProject(j, dir));
  const std::vector<ff::FreeChain> chains = ff::findFreeChains(problem.plan, problem.support);
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_TRUE(chains[0].closed);
  int at_point = -1;
  for (auto v : problem.plan.vertices())
    if (std::hypot(problem.plan.point(v)[0] - 5, problem.plan.point(v)[1]) < 1e-12) at_point = v.idx();
  ASSERT_GE(at_point, 0) << "the support point on the outline is a vertex";
  EXPECT_TRUE(problem.support[at_point]);
  EXPECT_EQ(problem.support_height[at_point], 0.5);
}

TEST(FreeEdgesProject, MeshPlansArchHarmonicallyAndRefuseOutlineParts) {
  const std::string dir = fftest::freshTestDir("free_edges_mesh");
  squareOutline(dir, 10);
  const ff::ShellProblem meshed = ff::buildShellProblem(
      ff::parseProject(json{{"plan", {{"outline", "outline.json"}, {"max_edge", 0.8}}}}, dir));
  ff::saveMesh(meshed.plan, dir + "/plan.obj");
  const json j = {{"plan", "plan.obj"}, {"supports", {{"corners", true}}}, {"free_edges", {{"sag", 0.1}}}};
  const ff::ShellProblem problem = ff::buildShellProblem(ff::parseProject(j, dir));
  EXPECT_EQ(problem.plan.n_vertices(), meshed.plan.n_vertices());
  EXPECT_EQ(count(problem.support), 4);
  for (const auto& c : ff::findFreeChains(problem.plan, problem.support))
    EXPECT_EQ(ff::chainShape(problem.plan, c), ff::ChainShape::Inward);
  fftest::expectError([&] { ff::buildShellProblem(ff::parseProject(json{{"plan", "plan.obj"}, {"supports", {{"segments", {0}}}}}, dir)); },
                      {"supports.segments names parts of an outline", "the plan is a mesh"});
}

TEST(FreeEdgesProject, BadKeysAreOneLine) {
  const std::string dir = fftest::freshTestDir("free_edges_bad");
  squareOutline(dir, 10);
  const json plan = {{"outline", "outline.json"}, {"max_edge", 0.8}};
  auto build = [&](const json& extra) {
    json j = {{"plan", plan}};
    j.update(extra);
    return ff::buildShellProblem(ff::parseProject(j, dir));
  };
  for (const double sag : {0.0, 0.5, -0.1})
    fftest::expectError([&] { build({{"supports", {{"corners", true}}}, {"free_edges", {{"sag", sag}}}}); },
                        {"free_edges.sag", "must be in (0, 0.5)"});
  fftest::expectError([&] { build({{"free_edges", json::object()}}); }, {"free_edges needs \"sag\""});
  fftest::expectError([&] { build({{"free_edges", {{"sagg", 0.1}}}}); }, {"unknown key", "free_edges.sagg"});
  fftest::expectError([&] { build({{"supports", {{"holes", {0}}}}}); }, {"supports.holes[0] = 0", "the outline has 0 hole(s)"});
  fftest::expectError([&] { build({{"supports", {{"segments", {4}}}}}); }, {"supports.segments[0] = 4", "has 4 segments"});
  fftest::expectError([&] { build({{"supports", {{"boundary", "inner"}}}}); }, {"supports.boundary must be true"});
}

// The bundled free-edge projects with every method: equilibrium <= 1e-12 of the largest load at
// every vertex that is not a support (3D and horizontal, as reported and recomputed here in
// compensated arithmetic from the result's heights and force densities), reactions exactly 0 at
// free vertices, total reaction = total load; ipopt and flips compression-only.
class FreeEdgeProjectSolve : public ::testing::TestWithParam<std::tuple<std::string, ff::CompressionMethod>> {};

TEST_P(FreeEdgeProjectSolve, IsInEquilibriumToOneInATrillionOfTheLargestLoad) {
  const auto& [name, method] = GetParam();
  ff::ShellProblem problem = ff::buildShellProblem(ff::loadProject(std::string(FF_SOURCE_DIR) + "/projects/" + name + "/project.json"));
  problem.method = method;
  const ff::SelfSupportingResult r = ff::solveSelfSupporting(problem);
  ASSERT_TRUE(r.converged) << r.message;
  ASSERT_FALSE(r.free_edges.empty());
  EXPECT_LE(r.equilibrium_residual, 1e-12);
  EXPECT_LE(r.horizontal_residual, 1e-12);
  const int nv = static_cast<int>(r.support.size());
  std::vector<std::array<ff::CompensatedSum, 3>> net(nv);
  for (Eigen::Index e = 0; e < r.edges.rows(); ++e) {
    const int i = r.edges(e, 0), j = r.edges(e, 1);
    for (int k = 0; k < 3; ++k) {
      const double xi = k < 2 ? r.shell.point(ff::TriMesh::VertexHandle(i))[k] : r.heights[i];
      const double xj = k < 2 ? r.shell.point(ff::TriMesh::VertexHandle(j))[k] : r.heights[j];
      net[i][k].addProductOfDifference(r.force_densities[e], xi, xj);
      net[j][k].addProductOfDifference(r.force_densities[e], xj, xi);
    }
  }
  double max_load = 0, worst = 0;
  for (int v = 0; v < nv; ++v)
    if (!r.support[v]) max_load = std::max(max_load, r.loads[v]);
  for (int v = 0; v < nv; ++v) {
    if (r.support[v]) continue;
    net[v][2].add(-r.loads[v]);
    worst = std::max(worst, std::hypot(net[v][0].value(), net[v][1].value(), net[v][2].value()));
    EXPECT_EQ(r.reactions.row(v).cwiseAbs().maxCoeff(), 0.0) << v;
  }
  EXPECT_LE(worst / max_load, 1e-12);
  EXPECT_NEAR(r.total_reaction, r.total_load, 1e-12 * r.total_load);
  if (method != ff::CompressionMethod::Newton) EXPECT_EQ(r.tension_edges, 0);
  std::printf("%s %s: residual %.2e (horizontal %.2e, recomputed %.2e), %d tension edges\n", name.c_str(),
              ff::toString(method), r.equilibrium_residual, r.horizontal_residual, worst / max_load, r.tension_edges);
}

// The cross vault meshed finer, ipopt. At 5254 vertices (max edge 0.15 m) the edges that join the
// two chains' first free vertices at a corner are held at l* = 0 by every compression-only solution
// (zero members): Ipopt ends them at l* ~ -2e-13 (within its tolerance), which is no tension. At 9903
// vertices (0.107 m) chain vertices have open plan cells of negative area although their closed
// cells carry force: not "empty cells". Both once failed; each is a converged, compression-only
// shell. The residual is the double-precision floor of these sizes (bench/README.md: the cross vault).
TEST(FreeEdgesProject, IpoptIsCompressionOnlyOnFinerCrossVaults) {
  for (const double max_edge : {0.15, 0.107}) {
    ff::Project project = ff::loadProject(std::string(FF_SOURCE_DIR) + "/projects/cross_vault/project.json");
    project.plan.max_edge = max_edge;
    ff::ShellProblem problem = ff::buildShellProblem(project);
    problem.method = ff::CompressionMethod::Ipopt;
    const ff::SelfSupportingResult r = ff::solveSelfSupporting(problem);
    SCOPED_TRACE(max_edge);
    EXPECT_TRUE(r.converged) << r.message;
    EXPECT_EQ(r.tension_edges, 0);
    const ff::WeightedTriangulation wt(r.shell);
    EXPECT_GE(r.min_dual_length, -ff::tensionAllowance(wt.edgeLengths().mean()));
    EXPECT_LE(r.equilibrium_residual, 5e-11);
    EXPECT_NEAR(r.total_reaction, r.total_load, 1e-10 * r.total_load);
    std::printf("max edge %.3g: %zu vertices, min dual length %.3g, residual %.2e\n", max_edge, r.support.size(),
                r.min_dual_length, r.equilibrium_residual);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Projects, FreeEdgeProjectSolve,
    ::testing::Combine(::testing::Values("cross_vault", "oculus", "arcade"),
                       ::testing::Values(ff::CompressionMethod::Newton, ff::CompressionMethod::Ipopt,
                                         ff::CompressionMethod::Flips)),
    [](const auto& info) {
      return std::get<0>(info.param) + "_" + ff::toString(std::get<1>(info.param));
    });

}  // namespace
