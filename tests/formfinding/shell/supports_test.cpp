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
  spec.boundary = true;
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

  spec.boundary = false;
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
  spec.boundary = false;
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
  spec.boundary = false;
  for (int i = 0; i < n; ++i) spec.vertices.push_back(i);
  EXPECT_NE(errorOf(mesh, spec).find("every vertex of the plan is a support"), std::string::npos);
}

}  // namespace
