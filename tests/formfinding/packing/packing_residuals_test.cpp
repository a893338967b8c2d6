// The packing energies in residual form (packing_residuals.h): the Jacobians of the residual
// blocks in the Gauss-Newton unknowns (tangential coordinates and weights) against central finite
// differences, sum |r|^2 = scale * energy, Schiftner's gradient and quad Jacobian against finite
// differences, and the normal equations assembled from the blocks against a dense J^T J.
#include "formfinding/packing/packing_residuals.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "formfinding/packing/normal_equations_assembly.h"
#include "formfinding/packing/surface_projector.h"
#include "formfinding/packing/surface_retraction.h"
#include "tests/formfinding/packing/packing_meshes.h"
#include "tests/support/fixtures.h"

namespace {

using ff::MeshTopology;
using ff::ResidualBlock;

std::vector<std::pair<std::string, ff::TriMesh>> residualMeshes() {
  std::vector<std::pair<std::string, ff::TriMesh>> m = fftest::fixtureMeshes();
  m.emplace_back("jittered_cap", fftest::slideOnUnitSphere(fftest::sphericalCap(3, 0.9), 0.25, 3));
  m.emplace_back("jittered_icosphere", fftest::slideOnUnitSphere(fftest::icosphere(1), 0.2, 1));
  m.emplace_back("torus", fftest::torus(8, 5, 1.0, 0.4, 0.15, 4));
  return m;
}

std::vector<int> meshIndices() {
  std::vector<int> i(residualMeshes().size());
  for (size_t k = 0; k < i.size(); ++k) i[k] = static_cast<int>(k);
  return i;
}

enum class Energy { Incircle, WellCentred, Schiftner };
const char* name(Energy e) {
  return e == Energy::Incircle ? "incircle" : e == Energy::WellCentred ? "well-centred" : "schiftner";
}

// One mesh (index into residualMeshes()) on itself as reference, boundary vertices sliding, vertex 1 pinned; frames at the mesh.
class Residuals : public ::testing::TestWithParam<std::tuple<int, Energy>> {
 protected:
  Residuals()
      : label(residualMeshes()[std::get<0>(GetParam())].first),
        mesh(residualMeshes()[std::get<0>(GetParam())].second),
        kind(std::get<1>(GetParam())),
        topo(MeshTopology::fromMesh(mesh)),
        X(ff::vertexMatrix(mesh)),
        h(fftest::meanEdgeLength(mesh)),
        projector(mesh),
        retraction(projector, ff::vertexFreedoms(topo.boundary_vertex, ff::BoundaryMode::Slide, {1})),
        energy(topo, kind == Energy::WellCentred ? ff::TriangleCenter::Barycenter : ff::TriangleCenter::Incenter,
               kind == Energy::WellCentred ? ff::TriangleWeighting::Uniform : ff::TriangleWeighting::Fixed,
               kind == Energy::WellCentred ? Eigen::VectorXd::Constant(1, 0.3) : faceAreas()),
        unknowns(ff::packingUnknowns(retraction, topo, kind != Energy::Schiftner)),
        scale(2.5 / (h * h)),
        residuals(topo, kind == Energy::Schiftner ? nullptr : &energy, unknowns, h, scale) {
    Eigen::MatrixX3d projected;
    retraction.start(X, 1e-2, projected, lin);
    retraction.frames(lin, frames);
    // A point away from the optimum: moved in the frames, weights perturbed.
    z0 = fftest::uniformRandomVector(unknowns.size, 0.05, 7);
    retraction.displace(X, frames, z0, h, Q);
    w0 = fftest::uniformRandomVector(X.rows(), 0.1 * h * h, 8);
    for (Eigen::Index v = 0; v < X.rows(); ++v)
      if (unknowns.weight[v] < 0) w0[v] = 0;
  }

  Eigen::VectorXd faceAreas() const {
    Eigen::VectorXd a(topo.faces.rows());
    for (Eigen::Index f = 0; f < topo.faces.rows(); ++f) {
      const Eigen::Vector3d p = X.row(topo.faces(f, 0)), q = X.row(topo.faces(f, 1)), r = X.row(topo.faces(f, 2));
      a[f] = 0.5 * (q - p).cross(r - p).norm();
    }
    return a;
  }
  // Block e at the unknowns z0 + dz (positions moved linearly in the frames, weights shifted).
  Eigen::Vector3d residualAt(int e, const Eigen::VectorXd& dz) const {
    Eigen::MatrixX3d P;
    retraction.displace(X, frames, z0 + dz, h, P);
    Eigen::VectorXd w = w0;
    for (Eigen::Index v = 0; v < X.rows(); ++v)
      if (unknowns.weight[v] >= 0) w[v] += dz[unknowns.weight[v]];
    ResidualBlock b;
    EXPECT_TRUE(residuals.block(e, P, frames.t1, frames.t2, w, b));
    return b.r;
  }

  const std::string label;
  const ff::TriMesh mesh;
  const Energy kind;
  const MeshTopology topo;
  const Eigen::MatrixX3d X;
  const double h;
  const ff::SurfaceProjector projector;
  const ff::SurfaceRetraction retraction;
  const ff::IncircleEnergy energy;
  const ff::PackingUnknowns unknowns;
  const double scale;
  const ff::PackingResiduals residuals;
  ff::ReferenceLinearization lin;
  ff::TangentFrames frames;
  Eigen::VectorXd z0, w0;
  Eigen::MatrixX3d Q;
};

TEST_P(Residuals, BlockJacobiansMatchFiniteDifferencesInTheUnknowns) {
  const std::string what = label + " " + name(kind);
  ASSERT_GT(residuals.numBlocks(), 0) << what;
  double err = 0, ref = 0;
  const int step = std::max(1, residuals.numBlocks() / 40);
  for (int e = 0; e < residuals.numBlocks(); e += step) {
    ResidualBlock b;
    ASSERT_TRUE(residuals.block(e, Q, frames.t1, frames.t2, w0, b)) << what;
    int idx[ResidualBlock::kMaxUnknowns];
    ASSERT_EQ(residuals.blockUnknowns(e, idx), b.unknowns);
    for (int k = 0; k < b.unknowns; ++k) {
      ASSERT_EQ(idx[k], b.idx[k]) << what << " block " << e;
      const double eps = b.idx[k] >= unknowns.coordinates ? 1e-4 * h * h  // a weight (the residual is linear in it)
                                                          : 1e-6;         // a tangential coordinate (dimensionless)
      Eigen::VectorXd dz = Eigen::VectorXd::Zero(unknowns.size);
      dz[b.idx[k]] = eps;
      const Eigen::Vector3d fd = (residualAt(e, dz) - residualAt(e, -dz)) / (2 * eps);
      err = std::max(err, (fd.head(b.rows) - b.J.col(k).head(b.rows)).norm());
      ref = std::max(ref, b.J.col(k).head(b.rows).norm());
    }
  }
  EXPECT_GT(ref, 0) << what;
  EXPECT_LT(err, 1e-6 * ref) << what;
}

TEST_P(Residuals, SquaredResidualsSumToTheScaledEnergy) {
  double sum = 0;
  for (int e = 0; e < residuals.numBlocks(); ++e) {
    ResidualBlock b;
    ASSERT_TRUE(residuals.block(e, Q, frames.t1, frames.t2, w0, b));
    EXPECT_DOUBLE_EQ(b.value, b.r.head(b.rows).squaredNorm());
    sum += b.value;
  }
  const double energy_value = kind == Energy::Schiftner ? ff::schiftnerEnergy(topo, Q, nullptr) : energy.value(Q, w0);
  EXPECT_NEAR(sum, scale * energy_value, 1e-12 * sum);
}

TEST_P(Residuals, AssembledNormalEquationsEqualTheDenseOnes) {
  const ff::NormalEquationsAssembly assembly(unknowns.size, residuals.numBlocks(),
                                             [&](int e, int* idx) { return residuals.blockUnknowns(e, idx); });
  std::vector<Eigen::VectorXd> rows;
  std::vector<double> r;
  Eigen::VectorXd g = Eigen::VectorXd::Zero(unknowns.size), hv = Eigen::VectorXd::Zero(assembly.pattern().nonZeros());
  for (int e = 0; e < residuals.numBlocks(); ++e) {
    ResidualBlock b;
    ASSERT_TRUE(residuals.block(e, Q, frames.t1, frames.t2, w0, b));
    assembly.add(e, b, g, hv);
    for (int i = 0; i < b.rows; ++i) {
      Eigen::VectorXd row = Eigen::VectorXd::Zero(unknowns.size);
      for (int k = 0; k < b.unknowns; ++k) row[b.idx[k]] += b.J(i, k);
      rows.push_back(row);
      r.push_back(b.r[i]);
    }
  }
  Eigen::MatrixXd J(rows.size(), unknowns.size);
  for (size_t i = 0; i < rows.size(); ++i) J.row(i) = rows[i].transpose();
  const Eigen::VectorXd rv = Eigen::Map<const Eigen::VectorXd>(r.data(), r.size());
  const Eigen::MatrixXd JtJ = J.transpose() * J;
  EXPECT_LT((g - J.transpose() * rv).norm(), 1e-12 * (1 + g.norm()));
  Eigen::SparseMatrix<double> H = assembly.pattern();
  std::copy(hv.data(), hv.data() + hv.size(), H.valuePtr());
  const Eigen::MatrixXd stored = Eigen::MatrixXd(H);
  // Only the lower triangle is stored, and it is J^T J's.
  EXPECT_EQ(stored.triangularView<Eigen::StrictlyUpper>().toDenseMatrix().cwiseAbs().maxCoeff(), 0.0);
  const Eigen::MatrixXd difference = (stored - JtJ).triangularView<Eigen::Lower>().toDenseMatrix();
  EXPECT_LT(difference.cwiseAbs().maxCoeff(), 1e-12 * (1 + JtJ.cwiseAbs().maxCoeff()));
}

INSTANTIATE_TEST_SUITE_P(MeshesAndEnergies, Residuals,
                         ::testing::Combine(::testing::ValuesIn(meshIndices()),
                                            ::testing::Values(Energy::Incircle, Energy::WellCentred, Energy::Schiftner)),
                         [](const auto& info) {
                           return residualMeshes()[std::get<0>(info.param)].first + "_" +
                                  (std::get<1>(info.param) == Energy::Incircle      ? "incircle"
                                   : std::get<1>(info.param) == Energy::WellCentred ? "wellcentred"
                                                                                    : "schiftner");
                         });

TEST(SchiftnerEnergy, GradientAndQuadJacobianMatchFiniteDifferences) {
  for (const auto& [label, mesh] : residualMeshes()) {
    const MeshTopology topo = MeshTopology::fromMesh(mesh);
    const Eigen::MatrixX3d X = ff::vertexMatrix(mesh);
    const double h = fftest::meanEdgeLength(mesh);
    Eigen::MatrixX3d G;
    const double e = ff::schiftnerEnergy(topo, X, &G);
    EXPECT_NEAR(e, ff::schiftnerEnergy(topo, X, nullptr), 1e-15 * e) << label;
    Eigen::MatrixX3d D = Eigen::MatrixX3d::Zero(X.rows(), 3);
    D.col(0) = fftest::uniformRandomVector(X.rows(), 1, 1);
    D.col(1) = fftest::uniformRandomVector(X.rows(), 1, 2);
    D.col(2) = fftest::uniformRandomVector(X.rows(), 1, 3);
    const double eps = 1e-6 * h;
    const double fd = (ff::schiftnerEnergy(topo, X + eps * D, nullptr) - ff::schiftnerEnergy(topo, X - eps * D, nullptr)) / (2 * eps);
    const double exact = (G.array() * D.array()).sum();
    EXPECT_NEAR(fd, exact, 1e-6 * (std::abs(exact) + G.norm() * D.norm() * 1e-3)) << label;
    for (size_t q = 0; q < topo.interior_quads.size(); q += 5) {
      double r = 0;
      std::array<Eigen::Vector3d, 4> dr;
      ASSERT_TRUE(ff::schiftnerResidual(X, topo.interior_quads[q], r, dr));
      for (int c = 0; c < 4; ++c)
        for (int d = 0; d < 3; ++d) {
          Eigen::MatrixX3d Xp = X, Xm = X;
          Xp(topo.interior_quads[q][c], d) += eps;
          Xm(topo.interior_quads[q][c], d) -= eps;
          double rp = 0, rm = 0;
          std::array<Eigen::Vector3d, 4> unused;
          ff::schiftnerResidual(Xp, topo.interior_quads[q], rp, unused);
          ff::schiftnerResidual(Xm, topo.interior_quads[q], rm, unused);
          EXPECT_NEAR((rp - rm) / (2 * eps), dr[c][d], 1e-7) << label << " quad " << q;
        }
    }
  }
}

TEST(SchiftnerResidual, ZeroOnAnEquilateralGridAndFalseForACollapsedEdge) {
  const ff::TriMesh grid = fftest::equilateralGrid(4, 4);
  const MeshTopology topo = MeshTopology::fromMesh(grid);
  Eigen::MatrixX3d X = ff::vertexMatrix(grid);
  EXPECT_NEAR(ff::schiftnerEnergy(topo, X, nullptr), 0.0, 1e-28);
  const auto& q = topo.interior_quads.front();
  X.row(q[3]) = X.row(q[0]);
  double r = 0;
  std::array<Eigen::Vector3d, 4> dr;
  EXPECT_FALSE(ff::schiftnerResidual(X, q, r, dr));
}

}  // namespace
