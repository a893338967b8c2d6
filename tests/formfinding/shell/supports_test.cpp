// Resolving support specifications (supports.h).
#include "formfinding/shell/supports.h"

#include <gtest/gtest.h>

#include "formfinding/base/error.h"
#include "support/fixtures.h"

namespace {

std::string errorOf(const ff::TriMesh& mesh, const ff::SupportSpec& spec) {
  try {
    ff::resolveSupports(mesh, spec);
  } catch (const ff::Error& e) {
    return e.what();
  }
  return "";
}

TEST(Supports, BoundaryIncludesHoles) {
  const ff::TriMesh mesh = fftest::obtuseWithHole();
  const ff::ResolvedSupports s = ff::resolveSupports(mesh, {});
  int outer = 0, hole = 0;
  for (const auto& v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    const double r = std::max(std::abs(p[0]), std::abs(p[1]));
    const bool on_outer = std::abs(r - 1.0) < 1e-12, on_hole = std::abs(r - 0.25) < 1e-12;
    EXPECT_EQ(s.support[v.idx()], mesh.is_boundary(v));
    if (on_outer) {
      EXPECT_TRUE(s.support[v.idx()]);
      ++outer;
    }
    if (on_hole) {
      EXPECT_TRUE(s.support[v.idx()]) << "hole vertex " << v.idx();
      ++hole;
    }
  }
  EXPECT_GT(hole, 0);
  EXPECT_EQ(s.count, outer + hole);
  EXPECT_EQ(s.heights.size(), static_cast<Eigen::Index>(mesh.n_vertices()));
  EXPECT_EQ(s.heights.cwiseAbs().maxCoeff(), 0.0);
}

TEST(Supports, PillarsAndHeights) {
  const ff::TriMesh mesh = fftest::delaunayDisk(4);
  ff::SupportSpec spec;
  spec.boundary = ff::BoundarySupports::All;
  spec.vertices = {0, 3};
  spec.heights = {{0, 1.5}, {3, -0.25}};
  const ff::ResolvedSupports s = ff::resolveSupports(mesh, spec);
  EXPECT_TRUE(s.support[0]);
  EXPECT_TRUE(s.support[3]);
  EXPECT_EQ(s.heights[0], 1.5);
  EXPECT_EQ(s.heights[3], -0.25);
  int boundary = 0;
  for (const auto& v : mesh.vertices()) boundary += mesh.is_boundary(v);
  EXPECT_EQ(s.count, boundary + 2);

  spec.boundary = ff::BoundarySupports::None;
  const ff::ResolvedSupports only = ff::resolveSupports(mesh, spec);
  EXPECT_EQ(only.count, 2);
  for (const auto& v : mesh.vertices())
    if (v.idx() != 0 && v.idx() != 3) EXPECT_FALSE(only.support[v.idx()]);
}

TEST(Supports, PointsSnapToTheNearestVertex) {
  const ff::TriMesh mesh = fftest::delaunayDisk(4);
  const auto& p7 = mesh.point(mesh.vertex_handle(7));
  ff::SupportSpec spec;
  spec.points = {{p7[0] + 1e-3, p7[1] - 1e-3, 2.0}, {0.0, 0.0, std::nullopt}};
  const ff::ResolvedSupports s = ff::resolveSupports(mesh, spec);
  EXPECT_TRUE(s.support[7]);
  EXPECT_EQ(s.heights[7], 2.0);
  EXPECT_EQ(ff::nearestVertex(mesh, 0.0, 0.0), 0);  // the disk's centre vertex
  EXPECT_TRUE(s.support[0]);
  EXPECT_EQ(s.heights[0], 0.0);
  spec.vertices = {7};
  EXPECT_NE(errorOf(mesh, spec).find("supports.points[0] snaps to vertex 7, which is already listed"),
            std::string::npos)
      << errorOf(mesh, spec);
}

TEST(Supports, ErrorsAreClear) {
  const ff::TriMesh mesh = fftest::delaunayDisk(2);
  const int n = static_cast<int>(mesh.n_vertices());
  ff::SupportSpec spec;
  spec.boundary = ff::BoundarySupports::None;
  EXPECT_NE(errorOf(mesh, spec).find("no supports: a shell needs at least one support"), std::string::npos);
  spec.vertices = {1, n};
  EXPECT_NE(errorOf(mesh, spec).find("supports.vertices[1] = " + std::to_string(n) + " is not a vertex"),
            std::string::npos)
      << errorOf(mesh, spec);
  spec.vertices = {2, 2};
  EXPECT_NE(errorOf(mesh, spec).find("lists vertex 2 twice"), std::string::npos);
  spec.vertices = {2};
  spec.heights = {{5, 1.0}};
  EXPECT_NE(errorOf(mesh, spec).find("vertex 5, which is not a support"), std::string::npos);
  spec.heights = {{2, std::nan("")}};
  EXPECT_NE(errorOf(mesh, spec).find("not a finite"), std::string::npos);
  spec = {};
  spec.boundary = ff::BoundarySupports::None;
  for (int i = 0; i < n; ++i) spec.vertices.push_back(i);
  EXPECT_NE(errorOf(mesh, spec).find("every vertex of the plan is a support"), std::string::npos);
}

}  // namespace

// Boundary forms for free edges (issue 14): the outer loop only (holes become openings), and the
// plan's corners (a vault on its corners); every other boundary vertex stays free.
TEST(Supports, OuterLoopAndCornersLeaveTheRestOfTheBoundaryFree) {
  const ff::TriMesh plan = fftest::obtuseWithHole();  // [-1,1]^2 with a hole (-0.25,0.25)^2
  ff::SupportSpec outer;
  outer.boundary = ff::BoundarySupports::Outer;
  const ff::ResolvedSupports o = ff::resolveSupports(plan, outer);
  ff::SupportSpec corners;
  corners.boundary = ff::BoundarySupports::None;
  corners.corners = true;
  const ff::ResolvedSupports c = ff::resolveSupports(plan, corners);
  int outer_count = 0, corner_count = 0;
  for (auto v : plan.vertices()) {
    const auto& p = plan.point(v);
    const bool on_outer = std::max(std::abs(p[0]), std::abs(p[1])) > 0.99;
    const bool on_hole = plan.is_boundary(v) && !on_outer;
    const bool corner = std::abs(std::abs(p[0]) - (on_outer ? 1 : 0.25)) < 1e-12 &&
                        std::abs(std::abs(p[1]) - (on_outer ? 1 : 0.25)) < 1e-12 && plan.is_boundary(v);
    EXPECT_EQ(o.support[v.idx()], plan.is_boundary(v) && on_outer) << v.idx();
    EXPECT_FALSE(on_hole && o.support[v.idx()]);
    EXPECT_EQ(c.support[v.idx()], corner) << v.idx() << " at " << p[0] << ", " << p[1];
    outer_count += o.support[v.idx()];
    corner_count += c.support[v.idx()];
  }
  EXPECT_EQ(corner_count, 8);  // the outer square's 4 corners and the hole's 4
  EXPECT_EQ(o.count, outer_count);
  EXPECT_EQ(ff::planCorners(plan).size(), 8u);
}
