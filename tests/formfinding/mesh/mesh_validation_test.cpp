// The manifold checks of a triangle soup (mesh_validation.h): each kind of bad mesh is named.
#include "formfinding/mesh/mesh_validation.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "formfinding/mesh/mesh_io.h"
#include "support/test_files.h"

namespace {

using fftest::expectError;

ff::TriangleSoup soup(const std::vector<std::array<double, 3>>& v, const std::vector<std::array<int, 3>>& f) {
  ff::TriangleSoup s;
  s.V.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i)
    for (int c = 0; c < 3; ++c) s.V(static_cast<Eigen::Index>(i), c) = v[i][static_cast<size_t>(c)];
  s.F.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (size_t i = 0; i < f.size(); ++i)
    for (int c = 0; c < 3; ++c) s.F(static_cast<Eigen::Index>(i), c) = f[i][static_cast<size_t>(c)];
  return s;
}

TEST(MeshValidation, RejectsEveryKindOfBadMesh) {
  const std::vector<std::array<double, 3>> square = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0, 0}};
  const std::string hint = "(repair the mesh, e.g. in MeshLab)";
  auto check = [&](const ff::TriangleSoup& s, std::vector<std::string> words) {
    words.push_back(hint);
    expectError([&] { ff::validateTriangles(s); }, words);
    expectError([&] { ff::meshFromSoup(s); }, words);
  };
  check(soup(square, {}), {"no faces"});
  check(soup(square, {{0, 1, 7}}), {"face 0 (0 1 7)", "refers to vertex 7"});
  check(soup(square, {{0, 1, -1}}), {"refers to vertex -1"});
  check(soup(square, {{0, 1, 1}}), {"face 0", "uses a vertex twice"});
  check(soup(square, {{0, 1, 2}, {0, 1, 4}}), {"face 1 (0 1 4)", "degenerate"});
  check(soup({{0, 0, 0}, {1, 0, 0}, {0, 0, 0}}, {{0, 1, 2}}), {"face 0", "degenerate"});
  check(soup(square, {{0, 1, 2}, {0, 2, 3}, {1, 2, 0}}), {"faces 0 and 2 are duplicates"});
  check(soup(square, {{0, 1, 2}, {0, 2, 3}, {0, 2, 1}}), {"faces 0 and 2 are duplicates"});
  // Three faces on edge 0-1.
  check(soup({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}}, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}),
        {"non-manifold edge between vertices 0 and 1", "3 faces (0, 1, 2)"});
  check(soup(square, {{0, 1, 2}, {0, 3, 2}}), {"inconsistent orientation", "faces 0 and 1", "edge 2->0"});
  // Two open fans meeting at vertex 0 (a bow tie).
  check(soup({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}}, {{0, 1, 2}, {0, 3, 4}}),
        {"vertex 0 is non-manifold", "more than one fan", "faces 0 and 1"});
  // Two closed tetrahedra sharing vertex 0: every edge is manifold, the vertex is not.
  check(soup({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}},
             {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {0, 5, 4}, {0, 4, 6}, {0, 6, 5}, {4, 5, 6}}),
        {"vertex 0 is non-manifold"});
  check(soup(square, {{0, 1, 2}, {0, 2, 3}}), {"vertex 4 is not used by any face"});
  ff::TriangleSoup nan = soup(square, {{0, 1, 2}, {0, 2, 3}, {1, 4, 2}});
  nan.V(2, 1) = std::nan("");
  check(nan, {"vertex 2", "non-finite"});
  EXPECT_NO_THROW(ff::validateTriangles(soup(square, {{0, 1, 2}, {0, 2, 3}, {1, 4, 2}})));
}

TEST(MeshValidation, ChecksComeInTheDocumentedOrder) {
  // A soup with several problems reports the first check that fails.
  const std::vector<std::array<double, 3>> p = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {5, 5, 5}};
  // Duplicate faces and an unused vertex: duplicates first.
  expectError([&] { ff::validateTriangles(soup(p, {{0, 1, 2}, {1, 2, 0}})); }, {"duplicates"});
  // Inconsistent orientation and an unused vertex: the edge first.
  expectError([&] { ff::validateTriangles(soup(p, {{0, 1, 2}, {0, 3, 2}})); }, {"inconsistent orientation"});
  // A degenerate face before the duplicates that follow it.
  expectError([&] { ff::validateTriangles(soup(p, {{0, 1, 2}, {0, 1, 2}, {0, 0, 1}})); }, {"face 2", "twice"});
}

}  // namespace
