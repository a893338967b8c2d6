// Packing of a solved dome shell and the packing / re-equilibrium alternation (issue 4), and the
// project file's "packing" section.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "formfinding/base/error.h"
#include "formfinding/shell/load_map.h"
#include "formfinding/io/packing_spec.h"
#include "formfinding/plan/plan_mesher.h"
#include "formfinding/io/project.h"
#include "formfinding/io/packing_files.h"
#include "formfinding/shell/reequilibrate.h"
#include "formfinding/shell/supports.h"
#include "formfinding/packing/tangency.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "support/arched_plans.h"
#include "support/disk_dome.h"

namespace {

TEST(PackSolvedShell, DomeShellPacksOnItself) {
  const ff::ShellProblem p = fftest::diskDome(0.6);
  ASSERT_GT(p.plan.n_vertices(), 100u);
  ASSERT_LT(p.plan.n_vertices(), 800u);
  const ff::SelfSupportingResult shell = ff::solveSelfSupporting(p);
  ASSERT_TRUE(shell.converged) << shell.message;
  const double before = ff::measureTangency(shell.shell).max;
  const ff::PackingResult r = ff::packSolvedShell(shell, {});
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_LT(r.tangency_max, 1e-8);
  EXPECT_LT(r.hausdorff, 1e-3);
  EXPECT_EQ(r.folded_faces, 0);
  EXPECT_GT(r.min_angle_deg, 5.0);
  EXPECT_GT(before, 1e-3);  // the solved shell was not a packing to begin with
  // Supports stay supports: boundary vertices stay on the rim (radius 5 polygon, z = 0).
  for (auto v : r.mesh.vertices())
    if (shell.support[v.idx()]) EXPECT_NEAR(r.mesh.point(v)[2], 0.0, 1e-9);
  // The tangency measure of the returned mesh agrees with the reported one.
  EXPECT_NEAR(ff::measureTangency(r.mesh).max, r.tangency_max, 1e-12);
}

TEST(PackAndReequilibrate, CapacityDomeEndsSelfSupportingWithFiguresReported) {
  const ff::ShellProblem p = fftest::diskDome(0.6);
  const ff::SelfSupportingResult initial = ff::solveSelfSupporting(p);
  ff::ReequilibrateOptions o;  // up to 12 rounds, tangency tolerance 1e-8
  o.method = ff::ReequilibrateMethod::Capacity;
  const ff::ReequilibrateResult r =
      ff::packAndReequilibrate(p, initial, [](const ff::TriMesh& plan) { return ff::uniformVertexLoads(plan, 1.0); }, o);
  ASSERT_FALSE(r.rounds.empty());
  EXPECT_TRUE(r.shell.converged) << r.shell.message;
  EXPECT_LT(r.shell.equilibrium_residual, 1e-10);
  EXPECT_EQ(r.folded_faces, 0);
  EXPECT_GT(r.min_angle_deg, 5.0);
  // Equilibrium of the final shell recomputed here: sum_j q_ij (z_i - z_j) = rho_i at free vertices.
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(r.shell.heights.size());
  for (Eigen::Index e = 0; e < r.shell.edges.rows(); ++e) {
    const int i = r.shell.edges(e, 0), j = r.shell.edges(e, 1);
    const double f = r.shell.force_densities[e] * (r.shell.heights[i] - r.shell.heights[j]);
    sum[i] += f;
    sum[j] -= f;
  }
  for (Eigen::Index i = 0; i < sum.size(); ++i)
    if (!r.shell.support[i]) EXPECT_NEAR(sum[i], r.shell.loads[i], 1e-9 * r.shell.loads.maxCoeff());
  // Loads were recomputed on the packed plan: the total still equals the plan area (uniform 1).
  EXPECT_NEAR(r.shell.loads.sum(), ff::meshArea([&] {
    ff::TriMesh plan = r.shell.shell;
    for (auto v : plan.vertices()) plan.point(v)[2] = 0;
    return plan;
  }()), 1e-9);
  // Packing figures are reported per round; tangency improved on the initial shell.
  for (const auto& k : r.rounds) {
    EXPECT_EQ(k.pack_folded_faces, 0);
    EXPECT_GE(k.pack_tangency_max, 0);
    EXPECT_GE(k.pack_hausdorff, 0);
  }
  EXPECT_LT(r.tangency_max, r.initial_tangency_max);
  // The alternation contracts (measured ~7.5x per round with method newton) and meets both.
  for (size_t k = 1; k < r.rounds.size(); ++k) EXPECT_LT(r.rounds[k].tangency_max, r.rounds[k - 1].tangency_max) << k;
  EXPECT_LT(r.tangency_max, 1e-8) << r.message;
  // Measured: the packed plan needs tension edges (l* < 0) with method newton, the initial shell
  // none; that is reported as not met, and accepted when compression is not required.
  EXPECT_EQ(initial.tension_edges, 0);
  EXPECT_EQ(r.converged, r.shell.tension_edges == 0) << r.message;
  if (!r.converged) EXPECT_NE(r.message.find("tension"), std::string::npos) << r.message;
  EXPECT_NEAR(ff::measureTangency(r.shell.shell).max, r.tangency_max, 1e-14);
  ff::ReequilibrateOptions lax = o;
  lax.require_compression = false;
  const ff::ReequilibrateResult rl =
      ff::packAndReequilibrate(p, initial, [](const ff::TriMesh& plan) { return ff::uniformVertexLoads(plan, 1.0); }, lax);
  EXPECT_TRUE(rl.converged) << rl.message;
  EXPECT_LT(rl.tangency_max, 1e-8);
  const nlohmann::json report = ff::reequilibrateReport(r, o);
  EXPECT_EQ(report["rounds"].size(), r.rounds.size());
  EXPECT_EQ(report["converged"].get<bool>(), r.converged);
  EXPECT_DOUBLE_EQ(report["equilibrium_residual"].get<double>(), r.shell.equilibrium_residual);
  for (const char* key : {"tangency_max", "tangency_rms", "hausdorff", "min_angle_deg", "folded_faces",
                          "equilibrium_residual", "min_dual_length", "tension_edges", "capacity_residual", "max_height"})
    EXPECT_TRUE(report["final"].contains(key)) << key;
  std::printf("reequilibrate: %zu vertices, %zu rounds, initial tangency %.3e, final %.3e, residual %.2e: %s\n",
              p.plan.n_vertices(), r.rounds.size(), r.initial_tangency_max, r.tangency_max,
              r.shell.equilibrium_residual, r.message.c_str());
}

// The default alternation on a dome of rise / span 0.3 (rise 3 on the 10 m disk) with each of the
// three methods: packed to 1e-8 AND compression-only (every dual length >= 0), in exact
// equilibrium under the loads recomputed on the packed plan. Measured: 6 rounds for all three,
// tangency contracting ~10x per round, min dual length 0.024.
TEST(PackAndReequilibrate, ModerateRiseDomeEndsPackedAndCompressionOnly) {
  for (const auto method : {ff::CompressionMethod::Newton, ff::CompressionMethod::Ipopt, ff::CompressionMethod::Flips}) {
    ff::ShellProblem p = fftest::diskDome(0.6, method);
    p.rise = 3.0;
    const ff::SelfSupportingResult initial = ff::solveSelfSupporting(p);
    ASSERT_TRUE(initial.converged) << initial.message;
    const ff::ReequilibrateOptions o;  // defaults: capacity alternation, tangency 1e-8, 20 rounds
    const ff::ReequilibrateResult r =
        ff::packAndReequilibrate(p, initial, [](const ff::TriMesh& plan) { return ff::uniformVertexLoads(plan, 1.0); }, o);
    const char* name = ff::toString(method);
    EXPECT_TRUE(r.converged) << name << ": " << r.message;
    EXPECT_GT(r.rounds.size(), 1u) << name;  // a real alternation: one packing is not enough
    EXPECT_LT(r.tangency_max, 1e-8) << name;
    EXPECT_NEAR(ff::measureTangency(r.shell.shell).max, r.tangency_max, 1e-14) << name;
    EXPECT_EQ(r.shell.tension_edges, 0) << name;
    EXPECT_GE(r.shell.min_dual_length, -1e-12) << name;
    EXPECT_LT(r.shell.equilibrium_residual, 1e-10) << name;
    EXPECT_NEAR(r.shell.max_height, 3.0, 1e-9) << name;  // the rise is kept in every re-solve
    EXPECT_EQ(r.folded_faces, 0) << name;
    EXPECT_GT(r.min_angle_deg, 5.0) << name;
    EXPECT_NE(r.message.find("packed and self-supporting"), std::string::npos) << r.message;
    std::printf("reequilibrate %s, rise 3: %zu rounds, tangency %.3e -> %.3e, min dual length %.3e, residual %.2e\n",
                name, r.rounds.size(), r.initial_tangency_max, r.tangency_max, r.shell.min_dual_length,
                r.shell.equilibrium_residual);
  }
}

// Rise / span 0.4: with method newton the re-solved packed shells need tension edges (measured: 33,
// min dual length -0.055), which is reported as not met with the hint; method ipopt keeps every
// dual length >= 0 in each re-solve and meets both (measured: 7 rounds, min dual length 4e-11).
TEST(PackAndReequilibrate, SteeperDomeNeedsIpoptToStayCompressionOnly) {
  const auto run = [](ff::CompressionMethod method) {
    ff::ShellProblem p = fftest::diskDome(0.6, method);
    p.rise = 4.0;
    const ff::SelfSupportingResult initial = ff::solveSelfSupporting(p);
    EXPECT_TRUE(initial.converged) << initial.message;
    EXPECT_EQ(initial.tension_edges, 0);
    return ff::packAndReequilibrate(p, initial, [](const ff::TriMesh& plan) { return ff::uniformVertexLoads(plan, 1.0); },
                                    ff::ReequilibrateOptions());
  };
  const ff::ReequilibrateResult newton = run(ff::CompressionMethod::Newton);
  EXPECT_FALSE(newton.converged);
  EXPECT_LT(newton.tangency_max, 1e-8);
  EXPECT_GT(newton.shell.tension_edges, 0);
  EXPECT_NE(newton.message.find("cannot both be met"), std::string::npos) << newton.message;
  EXPECT_NE(newton.message.find("method ipopt keeps every l* >= 0"), std::string::npos) << newton.message;
  const ff::ReequilibrateResult ipopt = run(ff::CompressionMethod::Ipopt);
  EXPECT_TRUE(ipopt.converged) << ipopt.message;
  EXPECT_LT(ipopt.tangency_max, 1e-8);
  EXPECT_EQ(ipopt.shell.tension_edges, 0);
  EXPECT_GE(ipopt.shell.min_dual_length, -1e-12);
  EXPECT_LT(ipopt.shell.equilibrium_residual, 1e-10);
  EXPECT_NEAR(ipopt.shell.max_height, 4.0, 1e-9);
}

// The re-solve of a steep (H auto) dome's packed plan: the packing leaves it far from Delaunay, and
// Ipopt with its default monotone barrier update ran off to |w| ~ 1e12 there (1000 iterations at
// H = 1.01, 1.05, 1.5 and 3). With mu_strategy adaptive (IpoptOptions default) it solves, and the
// result is compression-only and in equilibrium.
TEST(PackAndReequilibrate, IpoptSolvesThePackedPlanOfASteepDome) {
  // The bundled dome outline meshed at 0.6 (412 vertices), as `formfind pack --project` meshes it.
  const ff::ShellProblem p = ff::buildShellProblem(ff::parseProject(
      {{"plan", {{"outline", "outline.json"}, {"max_edge", 0.6}}}, {"method", "ipopt"}}, FF_SOURCE_DIR "/projects/dome"));
  ASSERT_EQ(p.plan.n_vertices(), 412u);
  const ff::SelfSupportingResult initial = ff::solveSelfSupporting(p);
  ASSERT_TRUE(initial.converged) << initial.message;
  const ff::PackingResult packed = ff::packSolvedShell(initial, ff::PackingOptions());
  ASSERT_TRUE(packed.converged) << packed.message;
  Eigen::MatrixX3d X = ff::vertexMatrix(packed.mesh);
  X.col(2).setZero();
  ff::ShellProblem q = p;
  q.plan = ff::buildMesh(X, ff::faceMatrix(packed.mesh));
  q.loads = ff::uniformVertexLoads(q.plan, 1.0);
  const ff::WeightedTriangulation wt(q.plan);
  int negative_at_zero = 0;  // the packed plan is not Delaunay: w = 0 has negative dual lengths
  const Eigen::VectorXd l0 = wt.dualLengths(Eigen::VectorXd::Zero(wt.numVertices()));
  for (int e = 0; e < wt.numEdges(); ++e) negative_at_zero += l0[e] < -1e-9;
  EXPECT_GT(negative_at_zero, 10);
  for (const double H : {0.0, 1.05, 1.5, 3.0}) {  // 0: auto
    if (H > 0) q.H = H;
    const ff::SelfSupportingResult r = ff::solveSelfSupporting(q);
    EXPECT_TRUE(r.converged) << "H " << H << ": " << r.message;
    EXPECT_EQ(r.tension_edges, 0) << "H " << H;
    EXPECT_GE(r.min_dual_length, -1e-12) << "H " << H;
    EXPECT_LT(r.equilibrium_residual, 1e-10) << "H " << H;
  }
}

// A re-solve that does not converge ends the alternation: its best iterate is not packed again,
// the previous shell is kept and the message names the round.
TEST(PackAndReequilibrate, UnconvergedResolveEndsTheLoop) {
  ff::ShellProblem p = fftest::diskDome(0.6, ff::CompressionMethod::Ipopt);
  p.rise = 3.0;
  const ff::SelfSupportingResult initial = ff::solveSelfSupporting(p);
  ASSERT_TRUE(initial.converged) << initial.message;
  ff::ShellProblem capped = p;
  capped.max_iterations = 2;  // the re-solves only (the initial solve is given)
  const ff::ReequilibrateOptions o;
  const ff::ReequilibrateResult r =
      ff::packAndReequilibrate(capped, initial, [](const ff::TriMesh& plan) { return ff::uniformVertexLoads(plan, 1.0); }, o);
  ASSERT_EQ(r.rounds.size(), 1u);
  EXPECT_FALSE(r.rounds[0].solved);
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("round 1: the re-solve on the packed plan did not converge"), std::string::npos) << r.message;
  EXPECT_EQ(ff::vertexMatrix(r.shell.shell), ff::vertexMatrix(initial.shell));  // the initial shell kept
}

// Fewer rounds than needed: the result says honestly that both cannot be met.
TEST(PackAndReequilibrate, TooFewRoundsIsReportedNotHidden) {
  const ff::ShellProblem p = fftest::diskDome(0.6);
  const ff::SelfSupportingResult initial = ff::solveSelfSupporting(p);
  ff::ReequilibrateOptions o;
  o.method = ff::ReequilibrateMethod::Capacity;
  o.rounds = 2;
  const ff::ReequilibrateResult r =
      ff::packAndReequilibrate(p, initial, [](const ff::TriMesh& plan) { return ff::uniformVertexLoads(plan, 1.0); }, o);
  ASSERT_EQ(r.rounds.size(), 2u);
  EXPECT_GT(r.tangency_max, o.packing.tolerance);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(r.shell.converged);  // in equilibrium, but not a packing
  EXPECT_NE(r.message.find("cannot both be met"), std::string::npos) << r.message;
}

// Method equilibrium-weights: the packed shell itself, in the weights that balance it exactly
// (shell_equilibrium_weights.h). Packed and in equilibrium; compression-only or reported.
TEST(PackAndReequilibrate, EquilibriumWeightsKeepThePackedShell) {
  const ff::ShellProblem p = fftest::diskDome(0.6);
  const ff::SelfSupportingResult initial = ff::solveSelfSupporting(p);
  ASSERT_TRUE(initial.converged) << initial.message;
  ff::ReequilibrateOptions o;
  o.method = ff::ReequilibrateMethod::EquilibriumWeights;
  const auto loads = [](const ff::TriMesh& plan) { return ff::uniformVertexLoads(plan, 1.0); };
  const ff::ReequilibrateResult r = ff::packAndReequilibrate(p, initial, loads, o);
  ASSERT_EQ(r.rounds.size(), 1u);  // the packing met the tolerance: nothing left to alternate
  const ff::ReequilibrateRound& k = r.rounds[0];
  EXPECT_TRUE(k.solved);
  EXPECT_LT(r.tangency_max, 1e-8);
  EXPECT_NEAR(r.tangency_max, k.pack_tangency_max, 1e-12);  // the final shell is the packed shell
  for (auto v : r.shell.shell.vertices()) {
    const auto a = r.shell.shell.point(v), b = r.packing.mesh.point(v);
    EXPECT_NEAR((a - b).norm(), 0.0, 1e-12) << v.idx();
  }
  // Exact equilibrium of the packed shell, recomputed here from q and z.
  EXPECT_LT(r.shell.equilibrium_residual, 1e-10);
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(r.shell.heights.size());
  for (Eigen::Index e = 0; e < r.shell.edges.rows(); ++e) {
    const int i = r.shell.edges(e, 0), j = r.shell.edges(e, 1);
    const double f = r.shell.force_densities[e] * (r.shell.heights[i] - r.shell.heights[j]);
    sum[i] += f;
    sum[j] -= f;
  }
  for (Eigen::Index i = 0; i < sum.size(); ++i)
    if (!r.shell.support[i]) EXPECT_NEAR(sum[i], r.shell.loads[i], 1e-10 * r.shell.loads.maxCoeff());
  EXPECT_EQ(r.shell.stress_scale, k.stress_scale);
  if (r.shell.tension_edges == 0) {
    EXPECT_TRUE(r.converged) << r.message;
    EXPECT_GE(r.shell.min_dual_length, -1e-12);
  } else {
    // Measured on this dome: the packed shell needs tension edges; said so with both figures.
    EXPECT_FALSE(r.converged);
    EXPECT_NE(r.message.find("cannot both be met"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("tension"), std::string::npos) << r.message;
    ASSERT_GE(k.compression_residual, 0);  // the QP ran: compression-only weights leave a residual
    EXPECT_GT(k.compression_residual, 1e-10);
  }
  const nlohmann::json report = ff::reequilibrateReport(r, o);
  EXPECT_EQ(report["reequilibrate_method"], "equilibrium-weights");
  EXPECT_TRUE(report["rounds"][0].contains("weights"));
  EXPECT_EQ(report["final"]["tension_edges"].get<int>(), r.shell.tension_edges);
  std::printf("equilibrium-weights: %zu vertices, tangency %.3e, residual %.2e, %d tension edges, min l* %.3e, "
              "compression-only residual %.3e, s %.4g: %s\n",
              p.plan.n_vertices(), r.tangency_max, r.shell.equilibrium_residual, r.shell.tension_edges,
              r.shell.min_dual_length, k.compression_residual, r.shell.stress_scale, r.message.c_str());
  // Compression not required: packed and in equilibrium is met.
  ff::ReequilibrateOptions lax = o;
  lax.require_compression = false;
  EXPECT_TRUE(ff::packAndReequilibrate(p, initial, loads, lax).converged);
}

TEST(PackAndReequilibrate, MethodNames) {
  EXPECT_EQ(ff::parseReequilibrateMethod("capacity"), ff::ReequilibrateMethod::Capacity);
  EXPECT_EQ(ff::parseReequilibrateMethod("equilibrium-weights"), ff::ReequilibrateMethod::EquilibriumWeights);
  EXPECT_STREQ(ff::toString(ff::ReequilibrateMethod::Capacity), "capacity");
  EXPECT_THROW(ff::parseReequilibrateMethod("newton"), ff::Error);
  EXPECT_EQ(ff::parsePackingSection(R"({"reequilibrate_method": "capacity"})"_json).reequilibrate_method,
            ff::ReequilibrateMethod::Capacity);
  EXPECT_EQ(ff::parsePackingSection(R"({"reequilibrate_method": "equilibrium-weights"})"_json).reequilibrate_method,
            ff::ReequilibrateMethod::EquilibriumWeights);
  EXPECT_EQ(ff::parsePackingSection(nlohmann::json::object()).reequilibrate_method, ff::ReequilibrateMethod::Capacity);
  EXPECT_EQ(ff::ReequilibrateOptions().method, ff::ReequilibrateMethod::Capacity);
  EXPECT_THROW(ff::parsePackingSection(R"({"reequilibrate_method": "flips"})"_json), ff::Error);
}

// Pins of a solved shell: interior supports (pillars) and boundary corners, not the rest of the rim.
TEST(PackSolvedShell, PinsPillarsAndCorners) {
  ff::Outline outline;
  outline.outer = {{0, 0}, {4, 0}, {4, 3}, {0, 3}};
  outline.points = {{2.0, 1.5}};
  ff::PlanMeshOptions mo;
  mo.max_edge = 0.5;
  ff::ShellProblem p;
  p.plan = ff::meshPlan(outline, mo).mesh;
  p.loads = ff::uniformVertexLoads(p.plan, 1.0);
  p.support = ff::boundaryVertices(p.plan);
  const int pillar = ff::nearestVertex(p.plan, 2.0, 1.5);
  p.support[pillar] = true;
  p.support_height = Eigen::VectorXd::Zero(p.plan.n_vertices());
  p.support_height[pillar] = 0.5;
  const ff::SelfSupportingResult shell = ff::solveSelfSupporting(p);
  std::vector<int> pins = ff::solvedShellPins(shell);
  std::sort(pins.begin(), pins.end());
  ASSERT_EQ(pins.size(), 5u);
  EXPECT_TRUE(std::binary_search(pins.begin(), pins.end(), pillar));
  for (int corner = 0; corner < 4; ++corner)  // outline vertices come first, in outline order
    EXPECT_TRUE(std::binary_search(pins.begin(), pins.end(), corner)) << corner;
}

TEST(PackingSpec, ParsesAndRejectsBadKeys) {
  const ff::PackingSpec s = ff::parsePackingSection(nlohmann::json::parse(
      R"({"method": "degoes", "iterations": 20, "tolerance": 1e-9, "weighting": "uniform", "reequilibrate": true, "rounds": 5})"));
  EXPECT_EQ(s.options.method, ff::PackingMethod::DeGoes);
  EXPECT_EQ(s.options.max_outer_iterations, 20);
  EXPECT_DOUBLE_EQ(s.options.tolerance, 1e-9);
  EXPECT_EQ(s.options.weighting, ff::TriangleWeighting::Uniform);
  EXPECT_TRUE(s.reequilibrate);
  EXPECT_EQ(s.rounds, 5);
  EXPECT_EQ(ff::parsePackingSpec(nlohmann::json::object()).max_outer_iterations, ff::PackingOptions{}.max_outer_iterations);
  EXPECT_EQ(ff::parsePackingSpec(R"({"method": "schiftner"})"_json).method, ff::PackingMethod::Schiftner);
  auto message = [](const char* text) {
    try {
      ff::parsePackingSection(nlohmann::json::parse(text));
    } catch (const ff::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(R"({"iteratons": 3})").find("packing.iteratons"), std::string::npos);
  EXPECT_NE(message(R"({"iterations": "3"})").find("packing.iterations"), std::string::npos);
  EXPECT_NE(message(R"({"iterations": 0})").find("packing.iterations"), std::string::npos);
  EXPECT_NE(message(R"({"iterations": 2.5})").find("packing.iterations"), std::string::npos);
  EXPECT_NE(message(R"({"tolerance": -1})").find("packing.tolerance"), std::string::npos);
  EXPECT_NE(message(R"({"method": "foo"})").find("packing.method"), std::string::npos);
  EXPECT_NE(message(R"({"weighting": 1})").find("packing.weighting"), std::string::npos);
  EXPECT_NE(message(R"({"reequilibrate": "yes"})").find("packing.reequilibrate"), std::string::npos);
  EXPECT_NE(message(R"({"rounds": -2})").find("packing.rounds"), std::string::npos);
  EXPECT_NE(message(R"([1, 2])").find("packing"), std::string::npos);
}

// A packed vault on its four corners with free edges (issue 14): method capacity re-solves the
// packed plan with its chains closed again, every re-solved shell in equilibrium to 1e-12 of the
// largest load with no reaction at a free vertex; method equilibrium-weights refuses in one line.
TEST(PackAndReequilibrate, FreeEdgesAreClosedAgainOnThePackedPlan) {
  ff::ShellProblem p;
  p.plan = fftest::archedSquare(10, 0.1, 0.8);
  const int nv = static_cast<int>(p.plan.n_vertices());
  p.support.assign(nv, false);
  for (const auto& [x, y] : {std::pair{0.0, 0.0}, {10.0, 0.0}, {10.0, 10.0}, {0.0, 10.0}}) p.support[ff::nearestVertex(p.plan, x, y)] = true;
  p.support_height = Eigen::VectorXd::Zero(nv);
  p.loads = ff::uniformVertexLoads(p.plan, 1.0);
  p.rise = 3.0;
  const ff::SelfSupportingResult initial = ff::solveSelfSupporting(p);
  ASSERT_TRUE(initial.converged) << initial.message;
  ASSERT_EQ(initial.free_edges.size(), 4u);
  const auto loads = [](const ff::TriMesh& plan) { return ff::uniformVertexLoads(plan, 1.0); };
  ff::ReequilibrateOptions o;
  o.rounds = 3;
  const ff::ReequilibrateResult r = ff::packAndReequilibrate(p, initial, loads, o);
  ASSERT_FALSE(r.rounds.empty());
  for (const ff::ReequilibrateRound& round : r.rounds) {
    EXPECT_TRUE(round.solved && round.solve_converged) << round.round;
    EXPECT_LE(round.equilibrium_residual, 1e-12) << round.round;
    EXPECT_NEAR(round.max_height, 3.0, 1e-12) << round.round;
  }
  EXPECT_LT(r.tangency_max, 0.1 * r.initial_tangency_max);
  EXPECT_EQ(r.folded_faces, 0);
  const ff::SelfSupportingResult& s = r.shell;
  EXPECT_TRUE(s.converged) << s.message;
  ASSERT_EQ(s.free_edges.size(), 4u);
  EXPECT_LE(s.equilibrium_residual, 1e-12);
  EXPECT_LE(s.horizontal_residual, 1e-12);
  EXPECT_NEAR(s.total_reaction, s.total_load, 1e-12 * s.total_load);
  EXPECT_EQ(s.support, p.support);
  for (int v = 0; v < nv; ++v)
    if (!s.support[v]) EXPECT_EQ(s.reactions.row(v).cwiseAbs().maxCoeff(), 0.0) << v;
  for (const ff::FreeEdgeFigures& f : s.free_edges) {
    EXPECT_GT(f.min_axial_force, 0) << "the packed free edge is still an arch in compression";
    ASSERT_TRUE(f.sag.has_value());
    // The packing moves each free edge as a whole and only as far as an exact packing needs
    // (free_edge_shape.h): the arch keeps its sag to a few per cent (0.098 after 3 rounds here).
    EXPECT_NEAR(*f.sag, 0.1, 5e-3);
  }
  EXPECT_LT(r.tangency_max, 1e-3 * r.initial_tangency_max) << "3 rounds contract it 1e3-fold and more";
  std::printf("packed free-edge vault: %zu rounds, tangency %.3e -> %.3e, residual %.2e\n", r.rounds.size(),
              r.initial_tangency_max, r.tangency_max, s.equilibrium_residual);
  o.method = ff::ReequilibrateMethod::EquilibriumWeights;
  try {
    ff::packAndReequilibrate(p, initial, loads, o);
    FAIL() << "equilibrium-weights accepted free chains";
  } catch (const ff::Error& e) {
    EXPECT_NE(std::string(e.what()).find("does not close free chains (4 free chain(s)): use method capacity"),
              std::string::npos) << e.what();
  }
}

}  // namespace
