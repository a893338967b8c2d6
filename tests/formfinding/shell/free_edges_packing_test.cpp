// Sphere packing of shells with free edges (issue 14, item 6): the free edges' vertices move on the
// shell, each edge only as a whole (free_edge_shape.h), so a vault on its four corners and a dome
// with an opening pack exactly, their supports stay where they are, their free edges keep their
// kind of shape, and the packed plan is solved again in exact equilibrium.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "formfinding/mesh/mesh_geometry.h"
#include "formfinding/packing/tangency.h"
#include "formfinding/shell/reequilibrate.h"
#include "formfinding/shell/self_supporting.h"
#include "formfinding/shell/supports.h"
#include "support/arched_plans.h"

namespace {

// The sign of the turn of the plan polygon at every inner vertex of `chain` in `mesh` (+1 left, -1
// right, 0 straight).
std::vector<int> turns(const ff::TriMesh& mesh, const std::vector<int>& chain, bool closed) {
  std::vector<int> out;
  const int n = static_cast<int>(chain.size());
  for (int i = closed ? 0 : 1; i < (closed ? n : n - 1); ++i) {
    const auto a = mesh.point(mesh.vertex_handle(chain[(i + n - 1) % n]));
    const auto b = mesh.point(mesh.vertex_handle(chain[i]));
    const auto c = mesh.point(mesh.vertex_handle(chain[(i + 1) % n]));
    const double cross = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]);
    out.push_back(cross > 0 ? 1 : cross < 0 ? -1 : 0);
  }
  return out;
}

// The packed shell as a plan (z = 0) with the same supports, solved again.
ff::SelfSupportingResult resolvePacked(const ff::PackingResult& packed, const std::vector<bool>& support) {
  ff::TriMesh plan = packed.mesh;
  for (auto v : plan.vertices()) {
    auto p = plan.point(v);
    p[2] = 0;
    plan.set_point(v, p);
  }
  return ff::solveSelfSupporting(fftest::uniformProblemOn(plan, support));
}

void expectPackedWithItsSupportsAndEdges(const ff::SelfSupportingResult& shell, const ff::PackingResult& r) {
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_LE(r.tangency_max, 1e-8);
  EXPECT_LE(ff::measureTangency(r.mesh).max, 1e-8);
  EXPECT_EQ(r.folded_faces, 0);
  EXPECT_GT(r.min_angle_deg, 15.0);
  EXPECT_EQ(r.free_edges, static_cast<int>(shell.free_edges.size()));
  EXPECT_LE(r.free_edge_shape, 1e-8) << "every free edge moved as a whole (to the packing's tolerance)";
  EXPECT_GT(r.free_edge_offset, 0) << "and it did move";
  for (int v : ff::solvedShellPins(shell))
    EXPECT_EQ((ff::toEigen(r.mesh.point(r.mesh.vertex_handle(v))) - ff::toEigen(shell.shell.point(shell.shell.vertex_handle(v)))).norm(), 0.0)
        << "support " << v << " stays where it is";
  for (const ff::FreeEdgeFigures& f : shell.free_edges)
    EXPECT_EQ(turns(r.mesh, f.vertices, f.closed), turns(shell.shell, f.vertices, f.closed))
        << "a free edge turns the same way at every vertex after the packing";
}

TEST(FreeEdgesPacking, AVaultOnItsCornersPacksExactlyAndIsSolvedAgain) {
  const ff::TriMesh plan = fftest::archedSquare(10, 0.1, 0.5);
  std::vector<bool> support(plan.n_vertices(), false);
  for (const auto& [x, y] : {std::pair{0.0, 0.0}, {10.0, 0.0}, {10.0, 10.0}, {0.0, 10.0}}) support[ff::nearestVertex(plan, x, y)] = true;
  const ff::SelfSupportingResult shell = ff::solveSelfSupporting(fftest::uniformProblemOn(plan, support));
  ASSERT_TRUE(shell.converged) << shell.message;
  ASSERT_EQ(shell.free_edges.size(), 4u);
  const double before = ff::measureTangency(shell.shell).max;
  const ff::PackingResult r = ff::packSolvedShell(shell, {});
  std::printf("vault on 4 corners, %zu vertices: tangency %.3e -> %.3e, shape rows %.1e, min angle %.1f deg\n",
              plan.n_vertices(), before, r.tangency_max, r.free_edge_shape, r.min_angle_deg);
  EXPECT_GT(before, 1e-2);
  expectPackedWithItsSupportsAndEdges(shell, r);
  const ff::SelfSupportingResult again = resolvePacked(r, shell.support);
  EXPECT_TRUE(again.converged) << again.message;
  EXPECT_LE(again.equilibrium_residual, 1e-12);
  EXPECT_LE(again.horizontal_residual, 1e-12);
  EXPECT_EQ(again.free_edges.size(), 4u);
}

TEST(FreeEdgesPacking, ADomeWithAnOpeningPacksExactlyAndTheOpeningStaysACircle) {
  const ff::TriMesh plan = fftest::diskWithOculus(5, 1, 0.5);
  std::vector<bool> support(plan.n_vertices(), false);
  for (auto v : plan.vertices())
    if (plan.is_boundary(v) && plan.point(v).norm() > 3) support[v.idx()] = true;
  const ff::SelfSupportingResult shell = ff::solveSelfSupporting(fftest::uniformProblemOn(plan, support));
  ASSERT_TRUE(shell.converged) << shell.message;
  ASSERT_EQ(shell.free_edges.size(), 1u);
  const ff::PackingResult r = ff::packSolvedShell(shell, {});
  expectPackedWithItsSupportsAndEdges(shell, r);
  // The opening moved evenly: its vertices are on one circle (the circle through three of them).
  const std::vector<int>& hole = shell.free_edges[0].vertices;
  const auto plan_at = [&](int v) { return Eigen::Vector2d(ff::toEigen(r.mesh.point(r.mesh.vertex_handle(v))).head<2>()); };
  const Eigen::Vector2d a = plan_at(hole[0]), b = plan_at(hole[hole.size() / 3]), c = plan_at(hole[2 * hole.size() / 3]);
  const Eigen::Vector2d ab = b - a, ac = c - a;
  const double det = 2 * (ab.x() * ac.y() - ab.y() * ac.x());
  const Eigen::Vector2d centre = a + Eigen::Vector2d(ac.y() * ab.squaredNorm() - ab.y() * ac.squaredNorm(),
                                                     ab.x() * ac.squaredNorm() - ac.x() * ab.squaredNorm()) / det;
  const double radius = (a - centre).norm();
  double spread = 0;
  for (int v : hole) spread = std::max(spread, std::abs((plan_at(v) - centre).norm() - radius));
  std::printf("oculus: radius 1 -> %.6f after the packing, off that circle by %.1e\n", radius, spread);
  EXPECT_LT(spread, 1e-6 * radius);
  EXPECT_NEAR(r.free_edge_offset, radius - 1, 1e-3) << "the reported move is the opening's";
  const ff::SelfSupportingResult again = resolvePacked(r, shell.support);
  EXPECT_TRUE(again.converged) << again.message;
  EXPECT_LE(again.equilibrium_residual, 1e-12);
}

}  // namespace
