// Triangle geometry (mesh_geometry.h): closed forms on small triangles, invariants on the fixtures.
#include "formfinding/mesh/mesh_geometry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "formfinding/base/error.h"
#include "formfinding/mesh/mesh.h"
#include "support/fixtures.h"

namespace {

TEST(MeshGeometry, TriangleNormalAreaAndAngleOfARightTriangle) {
  const Eigen::Vector3d a(0, 0, 0), b(2, 0, 0), c(0, 3, 0);
  EXPECT_EQ(ff::triangleNormal(a, b, c), Eigen::Vector3d(0, 0, 6));  // ccw about +z, length 2 * area
  EXPECT_EQ(ff::triangleNormal(a, c, b), Eigen::Vector3d(0, 0, -6));
  EXPECT_EQ(ff::unitTriangleNormal(a, b, c), Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(ff::twiceTriangleArea(a, b, c), 6.0);
  EXPECT_EQ(ff::triangleArea(a, b, c), 3.0);
  EXPECT_NEAR(ff::vectorAngle(b - a, c - a), M_PI / 2, 1e-15);
  EXPECT_EQ(ff::vectorAngle(b - a, b - a), 0.0);
  EXPECT_NEAR(ff::vectorAngle(b - a, a - b), M_PI, 1e-15);
}

TEST(MeshGeometry, DegenerateTrianglesHaveZeroNormalAndArea) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 1, 1), c(2, 2, 2);
  EXPECT_EQ(ff::triangleNormal(a, b, c), Eigen::Vector3d::Zero());
  EXPECT_EQ(ff::unitTriangleNormal(a, b, c), Eigen::Vector3d::Zero());
  EXPECT_EQ(ff::triangleArea(a, b, c), 0.0);
}

TEST(MeshGeometry, EquilateralTriangleHasSixtyDegreeAngles) {
  Eigen::MatrixX3d V(3, 3);
  V << 0, 0, 0, 1, 0, 0, 0.5, std::sqrt(3.0) / 2, 0;
  Eigen::MatrixX3i F(1, 3);
  F << 0, 1, 2;
  EXPECT_NEAR(ff::minimumAngleDegrees(V, F), 60.0, 1e-12);
  EXPECT_NEAR(ff::faceAreas(V, F)[0], std::sqrt(3.0) / 4, 1e-16);
  EXPECT_EQ(ff::minimumAngleDegrees(V, Eigen::MatrixX3i(0, 3)), 180.0);
}

TEST(MeshGeometry, FaceAreasSumToTheMeshAreaOnEveryFixture) {
  for (const auto& [name, mesh] : fftest::fixtureMeshes()) {
    const Eigen::MatrixX3d V = ff::vertexMatrix(mesh);
    const Eigen::MatrixX3i F = ff::faceMatrix(mesh);
    const Eigen::VectorXd areas = ff::faceAreas(V, F);
    EXPECT_GT(areas.minCoeff(), 0.0) << name;
    EXPECT_NEAR(areas.sum(), ff::meshArea(mesh), 1e-13 * ff::meshArea(mesh)) << name;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      EXPECT_EQ(areas[f], 0.5 * ff::faceNormal(V, F, f).norm()) << name << " face " << f;
    EXPECT_GT(ff::minimumAngleDegrees(V, F), 0.0) << name;
    EXPECT_LT(ff::minimumAngleDegrees(V, F), 60.0 + 1e-9) << name;
  }
}

TEST(MeshGeometry, VertexNormalsOfTheSpherePointOutwards) {
  const ff::TriMesh sphere = fftest::closedSphere(3);
  const Eigen::MatrixX3d V = ff::vertexMatrix(sphere);
  const Eigen::MatrixX3d N = ff::vertexNormals(V, ff::faceMatrix(sphere));
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    EXPECT_NEAR(N.row(i).norm(), 1.0, 1e-14);
    EXPECT_GT(N.row(i).dot(V.row(i)), 0.999) << "vertex " << i;  // radius 1: the normal is about the position
  }
}

TEST(MeshGeometry, VertexNormalsOfAPlaneAreItsNormalAndAnUnusedVertexIsAnError) {
  const ff::TriMesh disk = fftest::delaunayDisk(3);
  const Eigen::MatrixX3d N = ff::vertexNormals(ff::vertexMatrix(disk), ff::faceMatrix(disk));
  for (Eigen::Index i = 0; i < N.rows(); ++i) EXPECT_LT((N.row(i) - Eigen::RowVector3d(0, 0, 1)).norm(), 1e-15);

  Eigen::MatrixX3d V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 5;
  Eigen::MatrixX3i F(1, 3);
  F << 0, 1, 2;
  try {
    ff::vertexNormals(V, F);
    FAIL() << "no error for an unused vertex";
  } catch (const ff::Error& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 3 has no normal"), std::string::npos) << e.what();
  }
}

}  // namespace
