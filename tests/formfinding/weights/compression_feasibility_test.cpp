// compressionFeasibility: the linear program max t s.t. l*_e(w) >= t l_e, and the Ipopt failure it
// explains (a non-regular plan has no compression-only dual apart from degenerate ones).
#include "formfinding/weights/compression_feasibility.h"

#include <gtest/gtest.h>

#include <cmath>

#include "formfinding/weights/compression_ipopt.h"
#include "formfinding/base/error.h"
#include "support/fixtures.h"

namespace {

// The classic non-regular triangulation: an outer and an inner equilateral triangle, the annulus'
// three quads all split by the diagonal that turns the same way (no lifting is locally convex).
ff::TriMesh twistedTriangles() {
  Eigen::MatrixX3d V(6, 3);
  for (int k = 0; k < 3; ++k) {
    const double a = M_PI / 2 + 2 * M_PI * k / 3;
    V.row(k) << 2 * std::cos(a), 2 * std::sin(a), 0;      // outer (supports)
    V.row(3 + k) << std::cos(a), std::sin(a), 0;          // inner (free)
  }
  Eigen::MatrixX3i F(7, 3);
  F.row(0) << 3, 4, 5;
  for (int k = 0; k < 3; ++k) {
    const int A = k, B = (k + 1) % 3, a = 3 + k, b = 3 + (k + 1) % 3;
    F.row(1 + 2 * k) << A, B, b;
    F.row(2 + 2 * k) << A, b, a;
  }
  return ff::buildMesh(V, F);
}

TEST(CompressionFeasibility, DelaunayPlanHasPositiveMargin) {
  const ff::WeightedTriangulation wt(fftest::delaunayDisk(6));
  const auto f = ff::compressionFeasibility(wt, wt.isBoundaryVertex());
  EXPECT_TRUE(f.solved) << ff::toString(f.status);
  // w = 0 is already feasible with every interior l* >= 0, so the optimum is positive, and the
  // reported margin is measured at the returned weights.
  EXPECT_GT(f.t_max, 1e-3);
  const Eigen::VectorXd ls = wt.dualLengths(f.weights);
  for (int e = 0; e < wt.numEdges(); ++e) {
    const int i = wt.edges()(e, 0), j = wt.edges()(e, 1);
    if (!wt.isBoundaryVertex()[i] || !wt.isBoundaryVertex()[j])
      EXPECT_GE(ls[e], f.t_max * wt.edgeLengths()[e] * (1 - 1e-12));
  }
  for (int v = 0; v < wt.numVertices(); ++v)
    if (wt.isBoundaryVertex()[v]) EXPECT_EQ(f.weights[v], 0);
}

TEST(CompressionFeasibility, DegenerateWeightsCollapseEveryDualCell) {
  // Closed form behind the degenerate optimum: on a plan whose supports lie on the unit circle,
  // w_i = |x_i|^2 - 1 (0 at the supports) puts every dual vertex at the origin, so every interior
  // dual length and every interior dual cell is 0: compression-only (l* >= 0), but no load can
  // be carried. (Boundary edges keep the distance of the origin to their line.)
  const ff::WeightedTriangulation wt(fftest::delaunayDisk(4));
  Eigen::VectorXd w(wt.numVertices());
  for (int v = 0; v < wt.numVertices(); ++v) w[v] = wt.positions().row(v).squaredNorm() - 1;
  const Eigen::VectorXd ls = wt.dualLengths(w), areas = wt.dualAreas(w);
  for (int e = 0; e < wt.numEdges(); ++e)
    if (!wt.isBoundaryEdge()[e]) EXPECT_LT(std::abs(ls[e]), 1e-14) << "edge " << e;
  for (int v = 0; v < wt.numVertices(); ++v)
    if (!wt.isBoundaryVertex()[v]) EXPECT_LT(std::abs(areas[v]), 1e-14) << "vertex " << v;
}

TEST(CompressionFeasibility, NonRegularPlanMayStillCarryLoadsWithZeroForceEdges) {
  const ff::WeightedTriangulation wt(twistedTriangles());
  std::vector<bool> fixed(6, false);
  fixed[0] = fixed[1] = fixed[2] = true;
  ASSERT_LT(wt.dualLengths(Eigen::VectorXd::Zero(6)).minCoeff(), 0);
  const auto f = ff::compressionFeasibility(wt, fixed);
  EXPECT_LE(f.t_max, 1e-8) << ff::toString(f.status);
  EXPECT_GE(f.t_max, -1e-8);  // l* = 0 is reachable: zero-force diagonals
  // Ipopt meets the targets with some dual lengths exactly 0: a valid compression-only shell.
  const Eigen::VectorXd targets = wt.dualAreas(Eigen::VectorXd::Zero(6)).cwiseAbs();
  const auto r = ff::solveCompressionIpopt(wt, targets, fixed);
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_GE(r.min_dual_length, -1e-12);
  EXPECT_LT(r.max_rel_area_error, 1e-9);
}

// Concentric rings of 12 k vertices at radius k / rings, consecutive rings zipped by angle: many
// quads are co-circular and the zipping is not a regular triangulation.
ff::TriMesh ringZip(int rings) {
  std::vector<Eigen::Vector3d> V{Eigen::Vector3d::Zero()};
  std::vector<int> start;
  for (int k = 1; k <= rings; ++k) {
    start.push_back(static_cast<int>(V.size()));
    for (int i = 0; i < 12 * k; ++i) {
      const double a = 2 * M_PI * i / (12 * k), r = double(k) / rings;
      V.emplace_back(r * std::cos(a), r * std::sin(a), 0);
    }
  }
  std::vector<Eigen::Vector3i> F;
  for (int i = 0; i < 12; ++i) F.emplace_back(0, start[0] + i, start[0] + (i + 1) % 12);
  for (int k = 0; k + 1 < rings; ++k) {
    const int ma = 12 * (k + 1), mb = 12 * (k + 2), a0 = start[k], b0 = start[k + 1];
    int i = 0, j = 0;
    while (i < ma || j < mb) {  // advance on the ring whose next vertex comes first in angle
      const double ta = i < ma ? double(i + 1) / ma : 1e9, tb = j < mb ? double(j + 1) / mb : 1e9;
      if (tb <= ta) {
        F.emplace_back(a0 + i % ma, b0 + j, b0 + (j + 1) % mb);
        ++j;
      } else {
        F.emplace_back(a0 + i, b0 + j % mb, a0 + (i + 1) % ma);
        ++i;
      }
    }
  }
  Eigen::MatrixX3d Vm(V.size(), 3);
  Eigen::MatrixX3i Fm(F.size(), 3);
  for (size_t v = 0; v < V.size(); ++v) Vm.row(v) = V[v];
  for (size_t f = 0; f < F.size(); ++f) Fm.row(f) = F[f];
  return ff::buildMesh(Vm, Fm);
}

TEST(CompressionFeasibility, RingZipHasOnlyDegenerateCompressionOnlyWeights) {
  const ff::WeightedTriangulation wt(ringZip(4));
  const std::vector<bool> fixed = wt.isBoundaryVertex();
  const auto f = ff::compressionFeasibility(wt, fixed);
  EXPECT_LE(f.t_max, 1e-8) << ff::toString(f.status);
  // Uniform load: Ipopt cannot carry it, and says why and what to do.
  const Eigen::VectorXd targets = wt.dualAreas(Eigen::VectorXd::Zero(wt.numVertices())).cwiseAbs();
  const auto r = ff::solveCompressionIpopt(wt, targets, fixed);
  EXPECT_FALSE(r.success) << ff::toString(r.status) << ", capacity error " << r.max_rel_area_error;
  EXPECT_EQ(r.failure, ff::CompressionIpoptFailure::NotRegular) << r.message;
  EXPECT_NE(r.message.find("not a regular triangulation"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("flips"), std::string::npos);
  EXPECT_LE(r.feasibility, 1e-8);
  EXPECT_EQ(r.weights.size(), wt.numVertices());
}

TEST(CompressionFeasibility, RejectsBadSizes) {
  const ff::WeightedTriangulation wt(fftest::delaunayDisk(2));
  EXPECT_THROW(ff::compressionFeasibility(wt, std::vector<bool>(3, false)), ff::Error);
  EXPECT_THROW(ff::compressionFeasibility(wt, std::vector<bool>(wt.numVertices(), true)), ff::Error);
}

}  // namespace
