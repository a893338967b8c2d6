// mesh.h: the edge table lists every edge once, smaller vertex first, in the mesh's edge order.
#include "formfinding/mesh/mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <utility>

#include "support/fixtures.h"

namespace {

class MeshOnFixtures : public ::testing::TestWithParam<fftest::FixtureMesh> {};

TEST_P(MeshOnFixtures, EdgeMatrixListsEveryEdgeOnceSmallerVertexFirst) {
  const ff::TriMesh& mesh = GetParam().second;
  const Eigen::MatrixX2i E = ff::edgeMatrix(mesh);
  ASSERT_EQ(E.rows(), static_cast<Eigen::Index>(mesh.n_edges()));
  std::set<std::pair<int, int>> seen;
  for (auto e : mesh.edges()) {
    const auto h = mesh.halfedge_handle(e, 0);
    const int a = mesh.from_vertex_handle(h).idx(), b = mesh.to_vertex_handle(h).idx();
    EXPECT_LT(E(e.idx(), 0), E(e.idx(), 1));
    EXPECT_EQ(E(e.idx(), 0), std::min(a, b));
    EXPECT_EQ(E(e.idx(), 1), std::max(a, b));
    EXPECT_TRUE(seen.insert({E(e.idx(), 0), E(e.idx(), 1)}).second) << "edge " << e.idx() << " listed twice";
  }
  // Every face side is one of the edges.
  const Eigen::MatrixX3i F = ff::faceMatrix(mesh);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = F(f, c), b = F(f, (c + 1) % 3);
      EXPECT_TRUE(seen.count({std::min(a, b), std::max(a, b)})) << "face " << f;
    }
}

INSTANTIATE_TEST_SUITE_P(Fixtures, MeshOnFixtures, ::testing::ValuesIn(fftest::fixtureMeshes()), fftest::fixtureName);

}  // namespace
