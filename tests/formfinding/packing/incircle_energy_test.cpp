// S_i / S_b (de Goes et al. 2014, Eqs. 27a, 29): exact gradients against central finite
// differences, the optimal-weight Poisson solve (Eq. 28) as a stationary point, and the envelope
// theorem that the packing relies on.
#include "formfinding/packing/incircle_energy.h"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <tuple>

#include "formfinding/base/error.h"
#include "support/fixtures.h"
#include "tests/formfinding/packing/packing_meshes.h"

namespace {

using ff::IncircleEnergy;
using ff::MeshTopology;
using ff::TriangleCenter;
using ff::TriangleWeighting;

std::vector<fftest::FixtureMesh> testMeshes() {
  std::vector<fftest::FixtureMesh> m;
  m.emplace_back("jittered_icosphere", fftest::radialNoise(fftest::slideOnUnitSphere(fftest::icosphere(1), 0.2, 1), 0.1, 2));
  m.emplace_back("jittered_cap", fftest::slideOnUnitSphere(fftest::sphericalCap(3, 0.9), 0.25, 3));
  m.emplace_back("planar_strip", [] {  // a packing with one vertex moved off it
    ff::TriMesh s = fftest::packedStrip({0.3, 0.5, 0.4, 0.7, 0.2, 0.6, 0.5});
    s.set_point(s.vertex_handle(3), s.point(s.vertex_handle(3)) + OpenMesh::Vec3d(0.05, 0.02, 0));
    return s;
  }());
  m.emplace_back("grid_bent", [] {
    ff::TriMesh g = fftest::equilateralGrid(5, 4);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-0.15, 0.15);
    for (auto v : g.vertices()) {
      auto p = g.point(v);
      g.set_point(v, {p[0] + u(rng), p[1] + u(rng), 0.3 * std::sin(p[0]) + u(rng)});
    }
    return g;
  }());
  return m;
}

Eigen::VectorXd randomWeights(int n, double scale, unsigned seed) { return fftest::uniformRandomVector(n, scale, seed); }

Eigen::VectorXd faceAreas(const MeshTopology& t, const Eigen::MatrixX3d& X) {
  Eigen::VectorXd a(t.faces.rows());
  for (Eigen::Index f = 0; f < t.faces.rows(); ++f) {
    const Eigen::Vector3d p = X.row(t.faces(f, 0)), q = X.row(t.faces(f, 1)), r = X.row(t.faces(f, 2));
    a[f] = 0.5 * (q - p).cross(r - p).norm();
  }
  return a;
}

struct Config {
  TriangleCenter center;
  TriangleWeighting weighting;
};

Eigen::VectorXd betaFor(TriangleWeighting wt, const MeshTopology& t, const Eigen::MatrixX3d& X) {
  if (wt == TriangleWeighting::Fixed) return faceAreas(t, X) * 1.7;
  if (wt == TriangleWeighting::Uniform) return Eigen::VectorXd::Constant(1, 0.37);
  return {};
}

// Central differences along one coordinate: of f(X) at X(v, d), and of f(w) at w[v]. The
// result has f's type (double or an Eigen vector, evaluated: no expression of temporaries).
template <class F>
auto centralDifference(const F& f, const Eigen::MatrixX3d& X, Eigen::Index v, int d, double eps) -> decltype(f(X)) {
  Eigen::MatrixX3d Xp = X, Xm = X;
  Xp(v, d) += eps;
  Xm(v, d) -= eps;
  return (f(Xp) - f(Xm)) / (2 * eps);
}
template <class F>
auto centralDifference(const F& f, const Eigen::VectorXd& w, Eigen::Index v, double eps) -> decltype(f(w)) {
  Eigen::VectorXd wp = w, wm = w;
  wp[v] += eps;
  wm[v] -= eps;
  return (f(wp) - f(wm)) / (2 * eps);
}

// One (mesh, triangle centre, triangle weighting) combination: the mesh, its positions X, mean
// edge length h and the energy.
using EnergyCase = std::tuple<fftest::FixtureMesh, TriangleCenter, TriangleWeighting>;

class IncircleEnergyGradient : public ::testing::TestWithParam<EnergyCase> {
 protected:
  IncircleEnergyGradient()
      : name(std::get<0>(GetParam()).first),
        cfg{std::get<1>(GetParam()), std::get<2>(GetParam())},
        topo(MeshTopology::fromMesh(std::get<0>(GetParam()).second)),
        X(ff::vertexMatrix(std::get<0>(GetParam()).second)),
        h(fftest::meanEdgeLength(std::get<0>(GetParam()).second)),
        energy(topo, cfg.center, cfg.weighting, betaFor(cfg.weighting, topo, X)) {}

  const std::string name;
  const Config cfg;
  const MeshTopology topo;
  const Eigen::MatrixX3d X;
  const double h;
  const IncircleEnergy energy;  // refers to topo
};

TEST_P(IncircleEnergyGradient, PositionGradientMatchesFiniteDifferences) {
  const Eigen::VectorXd w = randomWeights(X.rows(), 0.2 * h * h, 11);
  Eigen::MatrixX3d G;
  const double s = energy.valueAndGradient(X, w, G);
  EXPECT_NEAR(s, energy.value(X, w), 1e-14 * std::abs(s));
  ASSERT_GT(s, 0);
  const auto S = [&](const Eigen::MatrixX3d& Y) { return energy.value(Y, w); };
  Eigen::MatrixX3d fd(X.rows(), 3);
  for (Eigen::Index v = 0; v < X.rows(); ++v)
    for (int d = 0; d < 3; ++d) fd(v, d) = centralDifference(S, X, v, d, 1e-6 * h);
  const double rel = (fd - G).norm() / G.norm();
  EXPECT_LT(rel, 1e-6) << name << " " << toString(cfg.center) << " " << toString(cfg.weighting);
}

TEST_P(IncircleEnergyGradient, WeightGradientMatchesFiniteDifferences) {
  const Eigen::VectorXd w = randomWeights(X.rows(), 0.2 * h * h, 12);
  const Eigen::VectorXd g = energy.weightGradient(X, w);
  const auto S = [&](const Eigen::VectorXd& u) { return energy.value(X, u); };
  Eigen::VectorXd fd(X.rows());
  for (Eigen::Index v = 0; v < X.rows(); ++v) fd[v] = centralDifference(S, w, v, 1e-4 * h * h);  // exact: S is quadratic in w
  EXPECT_LT((fd - g).norm(), 1e-7 * g.norm()) << name;
  // The weight gradient of a constant shift is zero (only differences of weights matter).
  EXPECT_NEAR(g.sum(), 0.0, 1e-12 * g.cwiseAbs().sum());
}

TEST_P(IncircleEnergyGradient, OptimalWeightsAreStationaryAndEnvelopeGradientHolds) {
  ff::OptimalWeights solver(energy);
  const Eigen::VectorXd w = solver.solve(X);
  const Eigen::VectorXd g0 = energy.weightGradient(X, randomWeights(X.rows(), 0.2 * h * h, 3));
  EXPECT_LT(energy.weightGradient(X, w).norm(), 1e-9 * g0.norm()) << name;
  const double s = energy.value(X, w);
  for (int trial = 0; trial < 3; ++trial)
    EXPECT_LE(s, energy.value(X, w + randomWeights(X.rows(), 1e-3 * h * h, 20 + trial)));
  // d/dx S(x, w*(x)) = dS/dx at w* (envelope theorem), checked on a few coordinates.
  Eigen::MatrixX3d G;
  energy.valueAndGradient(X, w, G);
  const auto S_optimal = [&](const Eigen::MatrixX3d& Y) { return energy.value(Y, solver.solve(Y)); };
  double err = 0, ref = 0;
  for (Eigen::Index v = 0; v < X.rows(); v += std::max<Eigen::Index>(1, X.rows() / 7))
    for (int d = 0; d < 3; ++d) {
      err = std::max(err, std::abs(centralDifference(S_optimal, X, v, d, 1e-6 * h) - G(v, d)));
      ref = std::max(ref, std::abs(G(v, d)));
    }
  EXPECT_LT(err, 1e-6 * std::max(ref, 1e-300) + 1e-14) << name;
}

TEST_P(IncircleEnergyGradient, ResidualFormAndItsJacobiansMatch) {
  const Eigen::VectorXd w = randomWeights(X.rows(), 0.2 * h * h, 13);
  double sum = 0, err = 0, ref = 0;
  for (int f = 0; f < topo.faces.rows(); ++f) {
    Eigen::Vector3d r;
    Eigen::Matrix<double, 3, 9> Jx;
    Eigen::Matrix3d Jw;
    ASSERT_TRUE(energy.faceResidual(X, w, f, r, Jx, Jw));
    sum += r.squaredNorm();
    // The residual of face f alone, as a function of the positions or of the weights.
    const auto residual = [&](const Eigen::MatrixX3d& Y, const Eigen::VectorXd& u) {
      Eigen::Vector3d rr;
      Eigen::Matrix<double, 3, 9> J;
      Eigen::Matrix3d Jw2;
      energy.faceResidual(Y, u, f, rr, J, Jw2);
      return rr;
    };
    const auto R_of_X = [&](const Eigen::MatrixX3d& Y) { return residual(Y, w); };
    const auto R_of_w = [&](const Eigen::VectorXd& u) { return residual(X, u); };
    for (int c = 0; c < 3; ++c) {
      const int v = topo.faces(f, c);
      for (int d = 0; d < 3; ++d) {
        const Eigen::Vector3d fd = centralDifference(R_of_X, X, v, d, 1e-6 * h);
        err = std::max(err, (fd - Jx.col(3 * c + d)).norm());
        ref = std::max(ref, Jx.col(3 * c + d).norm());
      }
      const Eigen::Vector3d fd = centralDifference(R_of_w, w, v, 1e-4 * h * h);
      err = std::max(err, (fd - Jw.col(c)).norm() * h);  // scaled to length units
    }
  }
  EXPECT_NEAR(sum, energy.value(X, w), 1e-12 * sum) << name;
  EXPECT_LT(err, 1e-6 * ref) << name;
}

// Named after the case, e.g. MeshesCentersWeightings/IncircleEnergyGradient.X/jittered_cap_incenter_fixed.
std::string energyCaseName(const ::testing::TestParamInfo<EnergyCase>& info) {
  return std::get<0>(info.param).first + "_" + toString(std::get<1>(info.param)) + "_" +
         toString(std::get<2>(info.param));
}

INSTANTIATE_TEST_SUITE_P(MeshesCentersWeightings, IncircleEnergyGradient,
                         ::testing::Combine(::testing::ValuesIn(testMeshes()),
                                            ::testing::Values(TriangleCenter::Incenter, TriangleCenter::Barycenter),
                                            ::testing::Values(TriangleWeighting::Fixed, TriangleWeighting::Uniform,
                                                              TriangleWeighting::CurrentArea)),
                         energyCaseName);

TEST(IncircleEnergy, DualVertexIsTheWeightedCircumcenterOfTheDesignNotes) {
  // x_i=(0,0), x_j=(1,0), x_k=(0,1), w=(0,0,w): c = (1/2, (1-w)/2).
  Eigen::MatrixX3d V(3, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  Eigen::MatrixX3i F(1, 3);
  F << 0, 1, 2;
  const ff::TriMesh m = ff::buildMesh(V, F);
  const MeshTopology topo = MeshTopology::fromMesh(m);
  const IncircleEnergy e(topo, TriangleCenter::Incenter, TriangleWeighting::CurrentArea, {});
  Eigen::VectorXd w(3);
  w << 0, 0, 0.3;
  const Eigen::MatrixX3d C = e.dualVertices(V, w);
  EXPECT_NEAR(C(0, 0), 0.5, 1e-15);
  EXPECT_NEAR(C(0, 1), 0.35, 1e-15);
  // Incentre of the right isosceles triangle: r = (2 - sqrt 2) / 2 from both legs.
  const Eigen::MatrixX3d P = e.centers(V);
  EXPECT_NEAR(P(0, 0), (2 - std::sqrt(2.0)) / 2, 1e-15);
  EXPECT_NEAR(P(0, 1), (2 - std::sqrt(2.0)) / 2, 1e-15);
}

TEST(IncircleEnergy, ExactPackingHasZeroEnergyWithSquaredRadiiAsWeights) {
  const std::vector<double> r = {0.3, 0.5, 0.4, 0.7, 0.2, 0.6, 0.5, 0.35};
  const ff::TriMesh m = fftest::packedStrip(r);
  const MeshTopology topo = MeshTopology::fromMesh(m);
  const Eigen::MatrixX3d X = ff::vertexMatrix(m);
  const IncircleEnergy e(topo, TriangleCenter::Incenter, TriangleWeighting::CurrentArea, {});
  ff::OptimalWeights solver(e);
  const Eigen::VectorXd w = solver.solve(X);
  EXPECT_LT(e.value(X, w), 1e-28);
  for (size_t i = 1; i < r.size(); ++i) EXPECT_NEAR(w[i] - w[0], r[i] * r[i] - r[0] * r[0], 1e-13);
}

TEST(IncircleEnergy, RejectsBadTriangleWeights) {
  const ff::TriMesh m = fftest::icosphere(0);
  const MeshTopology topo = MeshTopology::fromMesh(m);
  EXPECT_THROW(IncircleEnergy(topo, TriangleCenter::Incenter, TriangleWeighting::Fixed, Eigen::VectorXd::Ones(3)),
               ff::Error);
  EXPECT_THROW(IncircleEnergy(topo, TriangleCenter::Incenter, TriangleWeighting::Uniform, Eigen::VectorXd::Zero(1)),
               ff::Error);
}

}  // namespace
