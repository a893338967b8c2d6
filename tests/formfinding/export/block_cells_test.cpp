// The cells of the block cut: dual (power) cells cut by the plan triangles and incircle kites
// tile every face, their areas are the dual areas a*, and neighbouring pieces share their sides.
#include "formfinding/export/block_cells.h"

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <utility>

#include "formfinding/base/error.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/packing/sphere_packing.h"
#include "formfinding/packing/tangency.h"
#include "formfinding/shell/self_supporting.h"
#include "support/disk_dome.h"
#include "support/fixtures.h"

namespace {

// Every directed side of a piece is matched by the reverse side of another piece, or lies on a
// boundary edge (its ends are mesh vertices or points inside boundary edges).
void expectConforming(const ff::BlockCellSubdivision& cells) {
  std::map<std::pair<int, int>, int> sides;
  for (size_t p = 0; p < cells.pieces.size(); ++p) {
    const auto& loop = cells.pieces[p].loop;
    ASSERT_GE(loop.size(), 3u);
    for (size_t k = 0; k < loop.size(); ++k) {
      const auto side = std::make_pair(loop[k], loop[(k + 1) % loop.size()]);
      EXPECT_EQ(sides.count(side), 0u) << "side used twice";
      sides[side] = static_cast<int>(p);
    }
  }
  int unmatched = 0;
  for (const auto& [side, p] : sides) {
    if (sides.count({side.second, side.first})) continue;
    const ff::CellPoint& a = cells.points[side.first];
    const ff::CellPoint& b = cells.points[side.second];
    const bool a_on = a.boundary_from >= 0 || a.corner >= 0, b_on = b.boundary_from >= 0 || b.corner >= 0;
    EXPECT_TRUE(a_on && b_on) << "an interior side without a neighbour";
    ++unmatched;
  }
  EXPECT_GT(unmatched, 0);
}

ff::SelfSupportingResult solvedDome(double max_edge, ff::CompressionMethod method) {
  const ff::ShellProblem problem = fftest::diskDome(max_edge, method);
  ff::SelfSupportingResult r = ff::solveSelfSupporting(problem);
  EXPECT_TRUE(r.converged) << r.message;
  return r;
}

TEST(BlockCells, DualCellAreasAreTheDualAreas) {
  for (const auto method : {ff::CompressionMethod::Flips, ff::CompressionMethod::Ipopt}) {
    const ff::SelfSupportingResult r = solvedDome(0.7, method);
    const Eigen::MatrixX3d X = ff::vertexMatrix(r.shell);
    const ff::BlockCellSubdivision cells = ff::dualBlockCells(X, r.faces, r.weights);
    const Eigen::VectorXd area = ff::cellAreas(cells, X, r.faces);
    const double total = area.sum();
    for (int i = 0; i < area.size(); ++i) EXPECT_NEAR(area[i], r.dual_areas[i], 1e-9 * total) << "vertex " << i;
    expectConforming(cells);
    // Off-centred dual vertices occur: some cell has a piece outside its vertex's faces.
    int outside = 0;
    for (const auto& piece : cells.pieces)
      if (r.faces(piece.face, 0) != piece.cell && r.faces(piece.face, 1) != piece.cell &&
          r.faces(piece.face, 2) != piece.cell)
        ++outside;
    EXPECT_GT(outside, 0);
  }
}

TEST(BlockCells, LocallyIrregularTriangulationsStillTile) {
  // Zero weights on a non-Delaunay plan: negative dual lengths, but the cells are cut by the power
  // lines of the nearby vertices too, so they are the plan's Voronoi cells and still tile it.
  const ff::TriMesh plan = fftest::obtuseWithHole();
  const Eigen::MatrixX3d X = ff::vertexMatrix(plan);
  const Eigen::MatrixX3i F = ff::faceMatrix(plan);
  const ff::BlockCellSubdivision cells = ff::dualBlockCells(X, F, Eigen::VectorXd::Zero(X.rows()));
  EXPECT_NEAR(ff::cellAreas(cells, X, F).sum(), ff::meshArea(plan), 1e-12);
  expectConforming(cells);
}

TEST(BlockCells, CellsThatDoNotTileAreRefused) {
  // The centre's weight makes its power cell the whole disk: the far cells overlap it.
  const ff::TriMesh plan = fftest::delaunayDisk(8);
  const Eigen::MatrixX3d X = ff::vertexMatrix(plan);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(X.rows());
  w[0] = 1.0;
  ASSERT_LT(X.row(0).norm(), 1e-12);
  try {
    ff::dualBlockCells(X, ff::faceMatrix(plan), w);
    FAIL() << "overlapping cells were accepted";
  } catch (const ff::Error& e) {
    EXPECT_NE(std::string(e.what()).find("instead of 100%"), std::string::npos) << e.what();
  }
}

TEST(BlockCells, DelaunayDiskWithZeroWeightsIsItsVoronoiDiagram) {
  const ff::TriMesh plan = fftest::delaunayDisk(6);
  const Eigen::MatrixX3d X = ff::vertexMatrix(plan);
  const Eigen::MatrixX3i F = ff::faceMatrix(plan);
  const Eigen::VectorXd w = Eigen::VectorXd::Zero(X.rows());
  const ff::BlockCellSubdivision cells = ff::dualBlockCells(X, F, w);
  const Eigen::VectorXd area = ff::cellAreas(cells, X, F);
  const Eigen::VectorXd expected = ff::WeightedTriangulation(plan).dualAreas(w);
  for (int i = 0; i < area.size(); ++i) EXPECT_NEAR(area[i], expected[i], 1e-12) << i;
  EXPECT_NEAR(area.sum(), ff::meshArea(plan), 1e-12);
  expectConforming(cells);
}

TEST(BlockCells, PackingKitesTileTheFacesThroughTheTangencyPoints) {
  const ff::TriMesh cap = fftest::openCap();
  const Eigen::MatrixX3d X = ff::vertexMatrix(cap);
  const Eigen::MatrixX3i F = ff::faceMatrix(cap);
  const ff::TangencyMeasure t = ff::measureTangency(X, F);
  const ff::BlockCellSubdivision cells = ff::packingBlockCells(X, F, t.radius);
  ASSERT_EQ(cells.pieces.size(), 3 * static_cast<size_t>(F.rows()));
  const Eigen::VectorXd area = ff::cellAreas(cells, X, F);
  EXPECT_NEAR(area.sum(), ff::meshArea(cap), 1e-12);
  expectConforming(cells);
  // The point on edge ij splits it as r_i : r_j.
  for (const auto& p : cells.points) {
    if (p.corner >= 0 || p.face < 0) continue;
    int zero = -1;
    for (int c = 0; c < 3; ++c)
      if (p.bary[c] == 0) zero = c;
    if (zero < 0) continue;  // an incentre
    const int a = F(p.face, (zero + 1) % 3), b = F(p.face, (zero + 2) % 3);
    EXPECT_NEAR(p.bary[(zero + 1) % 3] / p.bary[(zero + 2) % 3], t.radius[b] / t.radius[a], 1e-12);
  }
}

}  // namespace
