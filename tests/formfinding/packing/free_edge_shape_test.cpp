// The free-edge shape rows of the packing (free_edge_shape.h) and the reference's skirt beyond a
// free edge (surface_projector.h): the rows' Jacobian against finite differences, rows that vanish
// exactly when an arched edge changes its sag or an opening its radius, and a vertex beyond the
// boundary that lands on the skirt's plane instead of the edge.
#include "formfinding/packing/free_edge_shape.h"

#include <gtest/gtest.h>

#include <cmath>

#include "formfinding/mesh/mesh.h"
#include "formfinding/packing/surface_projector.h"
#include "formfinding/shell/supports.h"
#include "formfinding/weights/free_chains.h"
#include "support/arched_plans.h"

namespace {

using ff::VertexFreedom;

struct ArchedPlan {
  ff::TriMesh plan;
  Eigen::MatrixX3d X;
  Eigen::MatrixX3i F;
  std::vector<ff::FreeEdgeChain> chains;
  std::vector<VertexFreedom> freedom;
  std::vector<int> coordinate;
};

// archedSquare (side 10, sag 0.1) on its corners: its four chains, corners Fixed, the rest Surface.
ArchedPlan archedPlan(double max_edge) {
  ArchedPlan a;
  a.plan = fftest::archedSquare(10, 0.1, max_edge);
  const int nv = static_cast<int>(a.plan.n_vertices());
  std::vector<bool> support(nv, false);
  for (const auto& [x, y] : {std::pair{0.0, 0.0}, {10.0, 0.0}, {10.0, 10.0}, {0.0, 10.0}}) support[ff::nearestVertex(a.plan, x, y)] = true;
  for (const ff::FreeChain& c : ff::findFreeChains(a.plan, support)) a.chains.push_back({c.vertices, c.closed});
  a.X.resize(nv, 3);
  for (auto v : a.plan.vertices()) a.X.row(v.idx()) = ff::toEigen(a.plan.point(v)).transpose();
  a.F.resize(a.plan.n_faces(), 3);
  for (auto f : a.plan.faces()) {
    int c = 0;
    for (auto v : a.plan.fv_range(f)) a.F(f.idx(), c++) = v.idx();
  }
  a.freedom.assign(nv, VertexFreedom::Surface);
  a.coordinate.assign(nv, 0);
  for (int v = 0; v < nv; ++v) {
    if (support[v]) a.freedom[v] = VertexFreedom::Fixed;
    a.coordinate[v] = 2 * v;
  }
  return a;
}

TEST(FreeEdgeShape, RowJacobiansMatchFiniteDifferences) {
  ArchedPlan a = archedPlan(1.0);
  ASSERT_EQ(a.chains.size(), 4u);
  const double h = 0.8;
  const ff::FreeEdgeShape shape(a.chains, a.X, a.F, a.freedom, h);
  ff::FreeEdgeShape anchored = shape;
  anchored.setAnchorWeight(0.7);
  // Move the chain vertices off the edge (inward and outward, along it too), in plan.
  Eigen::MatrixX3d X = a.X;
  for (int v = 0; v < X.rows(); ++v)
    if (a.plan.is_boundary(a.plan.vertex_handle(v)) && a.freedom[v] != VertexFreedom::Fixed)
      X.row(v) += Eigen::RowVector3d(0.03 * std::sin(1.3 * v), 0.02 * std::cos(0.7 * v), 0);
  const Eigen::MatrixX3d T1 = Eigen::RowVector3d(1, 0, 0).replicate(X.rows(), 1);
  const Eigen::MatrixX3d T2 = Eigen::RowVector3d(0, 1, 0).replicate(X.rows(), 1);
  ASSERT_GT(shape.maxResidual(X), 1e-3);
  int checked = 0;
  for (const ff::FreeEdgeShape* s : {&shape, static_cast<const ff::FreeEdgeShape*>(&anchored)})
    for (int k = 0; k < s->numRows(); ++k) {
      ff::ResidualBlock b;
      s->row(k, X, T1, T2, a.freedom, a.coordinate, b);
      for (int c = 0; c < b.unknowns; ++c) {
        const int v = b.idx[c] / 2;
        const Eigen::RowVector3d t = b.idx[c] % 2 == 0 ? T1.row(v) : T2.row(v);
        const double eps = 1e-6;
        Eigen::MatrixX3d P = X, M = X;
        P.row(v) += eps * h * t;
        M.row(v) -= eps * h * t;
        ff::ResidualBlock bp, bm;
        s->row(k, P, T1, T2, a.freedom, a.coordinate, bp);
        s->row(k, M, T1, T2, a.freedom, a.coordinate, bm);
        EXPECT_NEAR(b.J(0, c), (bp.r[0] - bm.r[0]) / (2 * eps), 1e-6 * (1 + std::abs(b.J(0, c)))) << "row " << k;
        ++checked;
      }
    }
  EXPECT_GT(checked, 100);
}

// Every chain vertex of the arched plan moved outward by delta * 4 t (1 - t) (t: its arc-length
// fraction) along the normal of its arc (the circle through the chain's ends and middle vertex).
Eigen::MatrixX3d sagChanged(const ArchedPlan& a, double delta) {
  Eigen::MatrixX3d X = a.X;
  for (const ff::FreeEdgeChain& c : a.chains) {
    std::vector<double> s(c.vertices.size(), 0.0);
    for (size_t i = 1; i < s.size(); ++i) s[i] = s[i - 1] + (a.X.row(c.vertices[i]) - a.X.row(c.vertices[i - 1])).norm();
    const Eigen::Vector2d p0 = a.X.row(c.vertices.front()).head<2>(), p1 = a.X.row(c.vertices[s.size() / 2]).head<2>(),
                          p2 = a.X.row(c.vertices.back()).head<2>();
    const Eigen::Vector2d ab = p1 - p0, ac = p2 - p0;
    const double det = 2 * (ab.x() * ac.y() - ab.y() * ac.x());
    const Eigen::Vector2d centre = p0 + Eigen::Vector2d(ac.y() * ab.squaredNorm() - ab.y() * ac.squaredNorm(),
                                                        ab.x() * ac.squaredNorm() - ac.x() * ab.squaredNorm()) / det;
    for (size_t i = 0; i < s.size(); ++i) {
      const double t = s[i] / s.back();
      const Eigen::Vector2d p = a.X.row(c.vertices[i]).head<2>();
      X.row(c.vertices[i]).head<2>() = (p + delta * 4 * t * (1 - t) * (centre - p).normalized()).transpose();
    }
  }
  return X;
}

TEST(FreeEdgeShape, VanishesToFirstOrderWhenEveryArchChangesItsSagAndNotForABump) {
  const ArchedPlan a = archedPlan(0.5);
  const ff::FreeEdgeShape shape(a.chains, a.X, a.F, a.freedom, 0.5);
  EXPECT_LT(shape.maxResidual(a.X), 1e-14);
  // The profile is measured at each vertex's foot on the edge as it was, which a move off a
  // polygon's corner shifts by O(delta): the rows vanish to first order in delta (they are O(delta^2)).
  const double r1 = shape.maxResidual(sagChanged(a, 0.02)), r2 = shape.maxResidual(sagChanged(a, 0.04));
  EXPECT_GT(r2 / r1, 3.5);
  EXPECT_LT(r2 / r1, 4.5);
  EXPECT_LT(r2, 1e-4);
  Eigen::MatrixX3d X = sagChanged(a, 0.04);
  EXPECT_NEAR(shape.maxOffset(X), 0.04, 1e-3);  // the largest 4 t (1 - t) on the chain's vertices
  X(a.chains[0].vertices[5], 0) += 0.01;
  EXPECT_GT(shape.maxResidual(X), 1e-3) << "one vertex off the profile";
}

TEST(FreeEdgeShape, VanishesExactlyWhenAnOpeningGrowsEvenly) {
  const ff::TriMesh plan = fftest::diskWithOculus(5, 1, 0.5);
  const int nv = static_cast<int>(plan.n_vertices());
  std::vector<bool> support(nv, false);
  std::vector<VertexFreedom> freedom(nv, VertexFreedom::Surface);
  for (auto v : plan.vertices())
    if (plan.is_boundary(v) && plan.point(v).norm() > 3) {
      support[v.idx()] = true;
      freedom[v.idx()] = VertexFreedom::Fixed;
    }
  std::vector<ff::FreeEdgeChain> chains;
  for (const ff::FreeChain& c : ff::findFreeChains(plan, support)) chains.push_back({c.vertices, c.closed});
  ASSERT_EQ(chains.size(), 1u);
  ASSERT_TRUE(chains[0].closed);
  Eigen::MatrixX3d X(nv, 3);
  for (auto v : plan.vertices()) X.row(v.idx()) = ff::toEigen(plan.point(v)).transpose();
  Eigen::MatrixX3i F(plan.n_faces(), 3);
  for (auto f : plan.faces()) {
    int c = 0;
    for (auto v : plan.fv_range(f)) F(f.idx(), c++) = v.idx();
  }
  const ff::FreeEdgeShape shape(chains, X, F, freedom, 0.5);
  Eigen::MatrixX3d grown = X;
  for (int v : chains[0].vertices) grown.row(v) *= 0.7;  // towards the centre: outward of the shell
  EXPECT_LT(shape.maxResidual(grown), 1e-14);
  EXPECT_NEAR(shape.maxOffset(grown), 0.3, 1e-12);
}

TEST(SurfaceProjector, ASkirtContinuesTheSurfaceBeyondAFreeEdge) {
  // A unit square, tilted: z = 0.5 x, its edge x = 1 free.
  ff::TriMesh m;
  std::vector<ff::TriMesh::VertexHandle> v;
  for (const auto& [x, y] : {std::pair{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}}) v.push_back(m.add_vertex({x, y, 0.5 * x}));
  m.add_face(v[0], v[1], v[2]);
  m.add_face(v[0], v[2], v[3]);
  ff::SurfaceProjector p(m);
  const Eigen::Vector3d beyond(1.2, 0.5, 0.6 + 0.01);  // 0.2 past the edge, just above the plane
  EXPECT_NEAR(p.closestPoint(beyond).distance, (beyond - Eigen::Vector3d(1, 0.5, 0.5)).norm(), 1e-12) << "clamped to the edge";
  p.extendNear({Eigen::Vector3d(1, 0.5, 0.5)}, 0.1, 0.5);
  const ff::SurfaceProjector::SurfaceHit hit = p.closestPoint(beyond);
  EXPECT_EQ(hit.face, -1);
  EXPECT_NEAR(hit.distance, 0.01 / std::sqrt(1.25), 1e-12) << "onto the plane z = 0.5 x";
  EXPECT_NEAR(std::abs(hit.normal.dot(Eigen::Vector3d(-0.5, 0, 1).normalized())), 1.0, 1e-12);
  EXPECT_NEAR(p.closestReferencePoint(beyond).distance, (beyond - Eigen::Vector3d(1, 0.5, 0.5)).norm(), 1e-12);
  const ff::SurfaceProjector::CurveHit edge = p.closestBoundaryPoint(Eigen::Vector3d(1.1, 0.5, 0.55));
  EXPECT_NEAR(edge.outward.dot(Eigen::Vector3d(1, 0, 0.5).normalized()), 1.0, 1e-12) << "outward, in the face's plane";
  p.extendNear({}, 0.1, 0.5);
  EXPECT_GT(p.closestPoint(beyond).distance, 0.2) << "no points, no skirt";
}

}  // namespace
