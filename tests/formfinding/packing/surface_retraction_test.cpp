// Keeping vertices on the reference (surface_retraction.h): freedoms from the boundary mode and the
// pins, orthonormal tangent frames, steps that stay in the tangent planes, and a retraction that
// lands on the reference surface (free vertices), on its boundary (sliding ones) or nowhere else
// (pinned ones).
#include "formfinding/packing/surface_retraction.h"

#include <gtest/gtest.h>

#include <string>

#include "formfinding/base/error.h"
#include "formfinding/packing/incircle_energy.h"
#include "tests/formfinding/packing/packing_meshes.h"

namespace {

using ff::VertexFreedom;

TEST(VertexFreedoms, FollowTheBoundaryModeAndThePins) {
  const std::vector<bool> boundary = {true, false, true, false};
  using F = VertexFreedom;
  EXPECT_EQ(ff::vertexFreedoms(boundary, ff::BoundaryMode::Slide, {}), (std::vector<F>{F::Curve, F::Surface, F::Curve, F::Surface}));
  EXPECT_EQ(ff::vertexFreedoms(boundary, ff::BoundaryMode::Fixed, {3}), (std::vector<F>{F::Fixed, F::Surface, F::Fixed, F::Fixed}));
  EXPECT_EQ(ff::vertexFreedoms(boundary, ff::BoundaryMode::Free, {0}), (std::vector<F>{F::Fixed, F::Surface, F::Surface, F::Surface}));
  for (int bad : {-1, 4}) {
    try {
      ff::vertexFreedoms(boundary, ff::BoundaryMode::Slide, {bad});
      ADD_FAILURE() << "pin " << bad << " accepted";
    } catch (const ff::Error& e) {
      EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
    }
  }
  EXPECT_STREQ(ff::toString(ff::BoundaryMode::Slide), "slide");
  EXPECT_STREQ(ff::toString(ff::BoundaryMode::Free), "free");
}

TEST(TangentBasis, IsOrthonormalAndRightHanded) {
  for (const Eigen::Vector3d& n : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.6, 0.8, 0),
                                   Eigen::Vector3d(1, 2, -3).normalized(), Eigen::Vector3d(-0.95, 0.1, 0.3).normalized()}) {
    Eigen::Vector3d t1, t2;
    ff::tangentBasis(n, t1, t2);
    EXPECT_NEAR(t1.norm(), 1, 1e-15);
    EXPECT_NEAR(t2.norm(), 1, 1e-15);
    EXPECT_NEAR(t1.dot(n), 0, 1e-15);
    EXPECT_NEAR(t1.dot(t2), 0, 1e-15);
    EXPECT_LT((n.cross(t1) - t2).norm(), 1e-15);
  }
}

// A coarse cap packed onto a fine one: boundary sliding, vertex 2 pinned.
class Retraction : public ::testing::Test {
 protected:
  Retraction()
      : mesh(fftest::slideOnUnitSphere(fftest::sphericalCap(4, 0.9), 0.2, 5)),
        reference(fftest::sphericalCap(16, 0.9)),
        topo(ff::MeshTopology::fromMesh(mesh)),
        projector(reference),
        retraction(projector, ff::vertexFreedoms(topo.boundary_vertex, ff::BoundaryMode::Slide, {2})),
        h(fftest::meanEdgeLength(mesh)) {
    retraction.start(ff::vertexMatrix(mesh), 1e-2, X, lin);
    retraction.frames(lin, frames);
  }
  double surfaceDistance(const Eigen::Vector3d& p) const { return projector.closestPoint(p).distance; }
  double curveDistance(const Eigen::Vector3d& p) const { return projector.closestBoundaryPoint(p).distance; }

  const ff::TriMesh mesh, reference;
  const ff::MeshTopology topo;
  const ff::SurfaceProjector projector;
  const ff::SurfaceRetraction retraction;
  const double h;
  Eigen::MatrixX3d X;
  ff::ReferenceLinearization lin;
  ff::TangentFrames frames;
};

TEST_F(Retraction, CountsCoordinatesAndStartsOnTheReference) {
  int surface = 0, curve = 0;
  for (int v = 0; v < retraction.numVertices(); ++v) {
    surface += retraction.freedom(v) == VertexFreedom::Surface;
    curve += retraction.freedom(v) == VertexFreedom::Curve;
    if (retraction.freedom(v) == VertexFreedom::Surface) EXPECT_LT(surfaceDistance(X.row(v).transpose()), 1e-12);
    if (retraction.freedom(v) == VertexFreedom::Curve) EXPECT_LT(curveDistance(X.row(v).transpose()), 1e-12);
  }
  EXPECT_EQ(curve, 24);
  EXPECT_EQ(retraction.numFixed(), 1);
  EXPECT_EQ(retraction.numCoordinates(), 2 * surface + curve);
  EXPECT_EQ(X.row(2), ff::vertexMatrix(mesh).row(2));  // pinned: not projected
}

TEST_F(Retraction, FramesAreTangentAndStepsStayInTheTangentPlanes) {
  const Eigen::VectorXd u = fftest::uniformRandomVector(retraction.numCoordinates(), 0.2, 3);
  Eigen::MatrixX3d P;
  retraction.displace(X, frames, u, h, P);
  for (int v = 0; v < retraction.numVertices(); ++v) {
    const Eigen::Vector3d d = (P.row(v) - X.row(v)).transpose();
    switch (retraction.freedom(v)) {
      case VertexFreedom::Surface:
        EXPECT_NEAR(frames.normal.row(v).norm(), 1, 1e-12);
        EXPECT_NEAR(frames.t1.row(v).dot(frames.normal.row(v)), 0, 1e-14);
        EXPECT_NEAR(frames.t2.row(v).dot(frames.normal.row(v)), 0, 1e-14);
        EXPECT_NEAR(d.dot(frames.normal.row(v).transpose()), 0, 1e-14);
        EXPECT_NEAR(d.norm(), h * std::hypot(u[retraction.firstCoordinate(v)], u[retraction.firstCoordinate(v) + 1]), 1e-14);
        break;
      case VertexFreedom::Curve:
        EXPECT_EQ(frames.t2.row(v).norm(), 0);
        EXPECT_NEAR(d.cross(frames.t1.row(v).transpose()).norm(), 0, 1e-14);
        break;
      case VertexFreedom::Fixed: EXPECT_EQ(d.norm(), 0); break;
    }
  }
}

TEST_F(Retraction, RetractedPointsLieOnTheReferenceWithTheirFrames) {
  const Eigen::VectorXd u = fftest::uniformRandomVector(retraction.numCoordinates(), 0.3, 4);
  Eigen::MatrixX3d P;
  ff::TangentFrames at_P;
  retraction.retract(X, frames, u, h, P, at_P);
  for (int v = 0; v < retraction.numVertices(); ++v) {
    const Eigen::Vector3d p = P.row(v).transpose();
    if (retraction.freedom(v) == VertexFreedom::Surface) {
      EXPECT_LT(surfaceDistance(p), 1e-12);
      EXPECT_NEAR(at_P.normal.row(v).norm(), 1, 1e-12);
      EXPECT_NEAR(at_P.t1.row(v).dot(at_P.normal.row(v)), 0, 1e-14);
      EXPECT_GT((P.row(v) - X.row(v)).norm(), 0);
    } else if (retraction.freedom(v) == VertexFreedom::Curve) {
      EXPECT_LT(curveDistance(p), 1e-12);
      EXPECT_NEAR(at_P.t1.row(v).norm(), 1, 1e-12);
    } else {
      EXPECT_EQ(P.row(v), X.row(v));
    }
  }
  // A zero step retracts every vertex onto itself.
  Eigen::MatrixX3d same;
  ff::TangentFrames at_same;
  retraction.retract(P, at_P, Eigen::VectorXd::Zero(retraction.numCoordinates()), h, same, at_same);
  EXPECT_LT((same - P).lpNorm<Eigen::Infinity>(), 1e-14);
  // The projection of the retracted points changes nothing either.
  Eigen::MatrixX3d projected = P;
  retraction.project(projected);
  EXPECT_LT((projected - P).lpNorm<Eigen::Infinity>(), 1e-14);
}

TEST(RetractionErrors, SlidingNeedsAReferenceBoundaryAndTheReferenceMustCoverTheMesh) {
  const ff::TriMesh cap = fftest::sphericalCap(3, 0.9);
  const ff::TriMesh sphere = fftest::icosphere(2);
  const ff::SurfaceProjector closed(sphere);
  const ff::MeshTopology topo = ff::MeshTopology::fromMesh(cap);
  EXPECT_THROW(ff::SurfaceRetraction(closed, ff::vertexFreedoms(topo.boundary_vertex, ff::BoundaryMode::Slide, {})),
               ff::Error);
  const ff::SurfaceRetraction free_boundary(closed, ff::vertexFreedoms(topo.boundary_vertex, ff::BoundaryMode::Free, {}));
  Eigen::MatrixX3d X = ff::vertexMatrix(cap), projected;
  X.row(0) *= 1.5;  // half a radius off the sphere
  ff::ReferenceLinearization lin;
  try {
    free_boundary.start(X, 1e-2, projected, lin);
    ADD_FAILURE() << "a vertex off the reference was accepted";
  } catch (const ff::Error& e) {
    EXPECT_NE(std::string(e.what()).find("does not cover"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("vertex 0"), std::string::npos) << e.what();
  }
}

}  // namespace
