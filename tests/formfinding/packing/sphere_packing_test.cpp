// Incircle packing from bad initial meshes lying on smooth surfaces (paper Fig. 7): vertices slid
// along a spherical cap and along a closed sphere, connectivity kept, reference = a fine mesh of
// the same surface. Success means tangency_max < 1e-8, hausdorff < 1e-3, no folds, angles > 5 deg;
// failures must be reported as such (never folded triangles with converged = true).
#include "formfinding/packing/sphere_packing.h"

#include <gtest/gtest.h>

#include <iostream>
#include <limits>

#include "formfinding/base/error.h"
#include "formfinding/packing/tangency.h"
#include "tests/formfinding/packing/packing_meshes.h"

namespace {

using ff::PackingMethod;
using ff::PackingOptions;
using ff::TriangleWeighting;

void expectHonest(const ff::PackingResult& r, const PackingOptions& o) {
  // Whatever the outcome, the reported figures are those of the returned mesh.
  const ff::TangencyMeasure t = ff::measureTangency(r.mesh);
  EXPECT_NEAR(t.max, r.tangency_max, 1e-15 + 1e-12 * t.max);
  EXPECT_EQ(r.converged, r.tangency_max <= o.tolerance && r.folded_faces == 0 && r.min_angle_deg >= o.sliver_angle_deg)
      << r.message;
  EXPECT_FALSE(r.message.empty());
}

void expectPacked(const ff::PackingResult& r, const ff::TriMesh& input) {
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_LT(r.tangency_max, 1e-8) << r.message;
  EXPECT_LT(r.hausdorff, 1e-3);
  EXPECT_EQ(r.folded_faces, 0);
  EXPECT_GT(r.min_angle_deg, 5.0);
  ASSERT_EQ(r.mesh.n_vertices(), input.n_vertices());
  ASSERT_EQ(ff::faceMatrix(r.mesh), ff::faceMatrix(input));  // connectivity and order kept
  EXPECT_EQ(r.radii.size(), static_cast<Eigen::Index>(input.n_vertices()));
  EXPECT_GT(r.radii.minCoeff(), 0);
}

struct Case {
  const char* name;
  PackingMethod method;
  TriangleWeighting weighting;
  ff::InnerSolver solver;
};

class PackingFromBadStarts : public ::testing::TestWithParam<Case> {};

TEST_P(PackingFromBadStarts, SphericalCapWithSlidingBoundary) {
  const ff::TriMesh reference = fftest::sphericalCap(24, 1.0);
  const ff::TriMesh start = fftest::slideOnUnitSphere(fftest::sphericalCap(6, 1.0), 0.25, 17);
  ASSERT_GT(ff::measureTangency(start).max, 0.05);
  PackingOptions o;
  o.method = GetParam().method;
  o.weighting = GetParam().weighting;
  o.inner_solver = GetParam().solver;
  const ff::PackingResult r = ff::packMesh(start, reference, o);
  expectHonest(r, o);
  expectPacked(r, start);
  // Boundary vertices stayed on the boundary circle (z = cos 1, within the fine polygon's sagitta).
  for (auto v : r.mesh.vertices())
    if (r.mesh.is_boundary(v)) EXPECT_NEAR(r.mesh.point(v)[2], std::cos(1.0), 1e-3);
}

TEST_P(PackingFromBadStarts, ClosedSphere) {
  const ff::TriMesh reference = fftest::icosphere(5);
  const ff::TriMesh start = fftest::slideOnUnitSphere(fftest::icosphere(3), 0.25, 23);
  PackingOptions o;
  o.method = GetParam().method;
  o.weighting = GetParam().weighting;
  o.inner_solver = GetParam().solver;
  const ff::PackingResult r = ff::packMesh(start, reference, o);
  expectHonest(r, o);
  expectPacked(r, start);
}

INSTANTIATE_TEST_SUITE_P(Methods, PackingFromBadStarts,
                         ::testing::Values(Case{"degoes_fixed_gn", PackingMethod::DeGoes, TriangleWeighting::Fixed,
                                                ff::InnerSolver::GaussNewton},
                                           Case{"degoes_uniform_gn", PackingMethod::DeGoes, TriangleWeighting::Uniform,
                                                ff::InnerSolver::GaussNewton},
                                           Case{"schiftner_gn", PackingMethod::Schiftner, TriangleWeighting::Fixed,
                                                ff::InnerSolver::GaussNewton},
                                           Case{"degoes_fixed_lbfgs", PackingMethod::DeGoes, TriangleWeighting::Fixed,
                                                ff::InnerSolver::Lbfgs},
                                           Case{"degoes_uniform_lbfgs", PackingMethod::DeGoes,
                                                TriangleWeighting::Uniform, ff::InnerSolver::Lbfgs}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(Packing, PapersCurrentAreaWeightingAndSchiftnerReportHonestly) {
  // Measured, not assumed: whatever these variants reach, the result must describe itself.
  const ff::TriMesh reference = fftest::sphericalCap(24, 1.0);
  const ff::TriMesh start = fftest::slideOnUnitSphere(fftest::sphericalCap(6, 1.0), 0.25, 17);
  for (auto [method, weighting] : {std::pair{PackingMethod::DeGoes, TriangleWeighting::CurrentArea},
                                   std::pair{PackingMethod::Schiftner, TriangleWeighting::Fixed}})
   for (auto solver : {ff::InnerSolver::GaussNewton, ff::InnerSolver::Lbfgs}) {
    PackingOptions o;
    o.method = method;
    o.weighting = weighting;
    o.inner_solver = solver;
    o.max_outer_iterations = 10;
    const ff::PackingResult r = ff::packMesh(start, reference, o);
    expectHonest(r, o);
    if (!r.converged) EXPECT_NE(r.message.find("tangency"), std::string::npos) << r.message;
  }
  // The paper's alternation (weights fixed during each L-BFGS round) also describes itself.
  PackingOptions o;
  o.weight_update = ff::WeightUpdate::Alternate;
  o.inner_solver = ff::InnerSolver::Lbfgs;
  o.max_outer_iterations = 6;
  expectHonest(ff::packMesh(start, reference, o), o);
  o.inner_solver = ff::InnerSolver::GaussNewton;
  EXPECT_THROW(ff::packMesh(start, reference, o), ff::Error);
}

TEST(Packing, TorusEitherPacksOrSaysSo) {
  // Genus 1: a given connectivity may have no embedded packing; the result must say which it is.
  const ff::TriMesh reference = fftest::torus(96, 48);
  const ff::TriMesh start = fftest::torus(24, 12, 1.0, 0.4, 0.2, 3);
  PackingOptions o;
  o.max_outer_iterations = 12;
  const ff::PackingResult r = ff::packMesh(start, reference, o);
  expectHonest(r, o);
  std::cout << "torus: " << r.message << "\n";
  if (r.converged) {
    EXPECT_LT(r.hausdorff, 1e-3);
  } else {
    EXPECT_TRUE(r.message.find("genus-1") != std::string::npos || r.folded_faces > 0) << r.message;
  }
}

TEST(Packing, WithoutReferenceStaysOnTheInputMesh) {
  const ff::TriMesh cap = fftest::sphericalCap(5, 0.8);
  PackingOptions o;
  const ff::PackingResult r = ff::packMesh(cap, cap, o);
  expectHonest(r, o);
  EXPECT_LT(r.hausdorff, 1e-12);
}

TEST(Packing, ManyPinnedVerticesAreReportedNotHidden) {
  const ff::TriMesh reference = fftest::sphericalCap(24, 1.0);
  const ff::TriMesh start = fftest::slideOnUnitSphere(fftest::sphericalCap(6, 1.0), 0.25, 5);
  PackingOptions o;
  for (int v = 0; v < static_cast<int>(start.n_vertices()); v += 3) o.fixed_vertices.push_back(v);
  o.max_outer_iterations = 6;
  const ff::PackingResult r = ff::packMesh(start, reference, o);
  expectHonest(r, o);
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("pin"), std::string::npos) << r.message;
  for (int v : o.fixed_vertices) EXPECT_EQ(r.mesh.point(r.mesh.vertex_handle(v)), start.point(start.vertex_handle(v)));
}

TEST(Packing, BadInputGivesClearErrors) {
  const ff::TriMesh cap = fftest::sphericalCap(4, 0.8);
  ff::TriMesh nan = cap;
  nan.set_point(nan.vertex_handle(3), {std::numeric_limits<double>::quiet_NaN(), 0, 0});
  EXPECT_THROW(ff::packMesh(nan, cap), ff::Error);
  // A reference covering only a small part of the surface.
  const ff::TriMesh small = fftest::sphericalCap(8, 0.3);
  try {
    ff::packMesh(cap, small);
    ADD_FAILURE() << "expected an error";
  } catch (const ff::Error& e) {
    EXPECT_NE(std::string(e.what()).find("does not cover"), std::string::npos) << e.what();
  }
  // An open mesh with boundary sliding on a closed reference.
  EXPECT_THROW(ff::packMesh(cap, fftest::icosphere(3)), ff::Error);
  PackingOptions o;
  o.fixed_vertices = {100000};
  EXPECT_THROW(ff::packMesh(cap, cap, o), ff::Error);
  o = {};
  o.tolerance = -1;
  EXPECT_THROW(ff::packMesh(cap, cap, o), ff::Error);
}

}  // namespace
