// Weight-solver failures of the self-supporting solve (issue 8 / issue 3): an iteration cap of
// Newton on C, of Ipopt and of Newton inside the flips rounds comes back as a whole result with
// converged = false, a one-line message naming the solver and the fix ("max_iterations"), finite
// heights solved exactly for the returned weights (equilibrium residual at round-off), and the
// best iterate (capacity error no worse than the start's); the result folder of such a result is
// written and read back marked "converged": false. Bad input still throws.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "formfinding/weights/capacity_weights.h"
#include "formfinding/base/error.h"
#include "formfinding/io/project.h"
#include "formfinding/io/result_folder.h"
#include "formfinding/io/result_folder_reader.h"
#include "formfinding/shell/self_supporting.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "support/fixtures.h"

namespace {

namespace fs = std::filesystem;

ff::ShellProblem uniformProblem(const ff::TriMesh& plan, ff::CompressionMethod method) {
  ff::ShellProblem p;
  p.plan = plan;
  const ff::WeightedTriangulation wt(plan);
  const int nv = wt.numVertices();
  p.loads = Eigen::VectorXd::Zero(nv);
  for (int f = 0; f < wt.numFaces(); ++f)
    for (int c = 0; c < 3; ++c) p.loads[wt.faces()(f, c)] += wt.faceAreas()[f] / 3;
  p.support = wt.isBoundaryVertex();
  p.support_height = Eigen::VectorXd::Zero(nv);
  p.method = method;
  return p;
}

// max over free vertices of |sum_j q_ij (z_i - z_j) - rho_i| / max rho, recomputed from the result.
double recomputedResidual(const ff::SelfSupportingResult& r) {
  const int nv = static_cast<int>(r.heights.size());
  Eigen::VectorXd v = Eigen::VectorXd::Zero(nv);
  for (int e = 0; e < r.edges.rows(); ++e) {
    const int i = r.edges(e, 0), j = r.edges(e, 1);
    v[i] += r.force_densities[e] * (r.heights[i] - r.heights[j]);
    v[j] -= r.force_densities[e] * (r.heights[i] - r.heights[j]);
  }
  double res = 0, mx = 0;
  for (int i = 0; i < nv; ++i)
    if (!r.support[i]) {
      res = std::max(res, std::abs(v[i] - r.loads[i]));
      mx = std::max(mx, r.loads[i]);
    }
  return res / mx;
}

// Max relative capacity error of weights w for the result's targets.
double capacityError(const ff::TriMesh& mesh, const Eigen::VectorXd& w, const Eigen::VectorXd& targets,
                     const std::vector<bool>& support) {
  ff::TriMesh plan = mesh;  // the plan of a shell: z = 0 (after flips, the shell's faces)
  for (auto v : plan.vertices()) {
    auto q = plan.point(v);
    q[2] = 0;
    plan.set_point(v, q);
  }
  const Eigen::VectorXd a = ff::WeightedTriangulation(plan).dualAreas(w);
  double e = 0;
  for (int v = 0; v < a.size(); ++v)
    if (!support[v]) e = std::max(e, std::abs(a[v] - targets[v]) / targets[v]);
  return e;
}

void expectWholeFailedResult(const ff::SelfSupportingResult& r, const ff::ShellProblem& p) {
  const int nv = static_cast<int>(p.plan.n_vertices());
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.message.find('\n'), std::string::npos) << r.message;
  ASSERT_EQ(r.heights.size(), nv);
  ASSERT_EQ(r.weights.size(), nv);
  EXPECT_TRUE(r.heights.allFinite());
  EXPECT_TRUE(r.weights.allFinite());
  EXPECT_EQ(r.shell.n_vertices(), static_cast<size_t>(nv));
  EXPECT_EQ(r.dual_lengths.size(), r.edges.rows());
  EXPECT_EQ(r.force_densities.size(), r.edges.rows());
  EXPECT_EQ(r.reactions.rows(), nv);
  for (int v = 0; v < nv; ++v)
    if (p.support[v]) EXPECT_EQ(r.weights[v], 0.0);
  // Heights are solved exactly for the returned weights, so the shell is in equilibrium for them.
  EXPECT_LT(r.equilibrium_residual, 1e-10);
  EXPECT_LT(recomputedResidual(r), 1e-10);
  EXPECT_NEAR(r.total_reaction, r.total_load, 1e-10 * r.total_load);
  // The reported capacity residual is the one of the returned weights, and the targets are missed.
  EXPECT_NEAR(r.capacity_residual, capacityError(r.shell, r.weights, r.targets, r.support),
              1e-12 + 1e-9 * r.capacity_residual);
  EXPECT_GT(r.capacity_residual, 1e-9);
}

TEST(SolveFailure, NewtonIterationCapReturnsTheBestIterateLiftedExactly) {
  const ff::ShellProblem base = uniformProblem(fftest::delaunayDisk(8), ff::CompressionMethod::Newton);
  const ff::SelfSupportingResult full = ff::solveSelfSupporting(base);
  ASSERT_TRUE(full.converged) << full.message;
  ASSERT_GT(full.iterations, 2);  // so that a cap of 1 iteration does bite

  for (int cap : {1, 2}) {
    if (full.iterations <= cap) continue;
    ff::ShellProblem p = base;
    p.max_iterations = cap;  // the project's "max_iterations"
    const ff::SelfSupportingResult r = ff::solveSelfSupporting(p);
    expectWholeFailedResult(r, p);
    EXPECT_EQ(r.failure, ff::SolveFailure::IterationLimit) << ff::toString(r.failure);
    // The direct attempt (capacity_stages.h) stops at the cap: the cap bounds the whole solve.
    EXPECT_EQ(r.iterations, cap);
    EXPECT_NE(r.message.find("Newton on C"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("limit of " + std::to_string(cap) + " iteration"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("\"max_iterations\""), std::string::npos) << r.message;
    EXPECT_EQ(r.message.find("worked is"), std::string::npos) << "an iteration cap is not an H problem: " << r.message;
    // The weights are exactly plain Newton's (unrestricted by Eq. 8) after `cap` steps, and better
    // than the start w = 0.
    {
      ff::CapacityOptions co;
      co.max_iterations = cap;
      co.enforce_dual_metric = false;
      const ff::CapacityResult cr =
          ff::solveCapacityWeights(ff::WeightedTriangulation(p.plan), r.targets, p.support, {}, co);
      EXPECT_LT((cr.weights - r.weights).cwiseAbs().maxCoeff(), 1e-15 + 1e-12 * cr.weights.cwiseAbs().maxCoeff());
    }
    EXPECT_LT(r.capacity_residual,
              capacityError(p.plan, Eigen::VectorXd::Zero(r.weights.size()), r.targets, p.support));
  }
  // The options' limit (formfind solve --max-iterations) does the same.
  ff::SelfSupportingOptions o;
  o.capacity.max_iterations = 1;
  const ff::SelfSupportingResult r = ff::solveSelfSupporting(base, o);
  EXPECT_EQ(r.failure, ff::SolveFailure::IterationLimit) << ff::toString(r.failure);
  EXPECT_NE(r.message.find("(now 1)"), std::string::npos) << r.message;
}

TEST(SolveFailure, IpoptIterationCapReturnsItsLastIterateLiftedExactly) {
  ff::ShellProblem p = uniformProblem(fftest::obtuseWithHole(), ff::CompressionMethod::Ipopt);
  const ff::SelfSupportingResult full = ff::solveSelfSupporting(p);
  ASSERT_TRUE(full.converged) << full.message;
  ASSERT_GT(full.iterations, 1);
  p.max_iterations = 1;
  const ff::SelfSupportingResult r = ff::solveSelfSupporting(p);
  expectWholeFailedResult(r, p);
  EXPECT_EQ(r.failure, ff::SolveFailure::IterationLimit) << ff::toString(r.failure);
  EXPECT_EQ(r.ipopt_status, ff::IpoptStatus::MaximumIterationsExceeded);
  EXPECT_NE(r.message.find("Ipopt failed with status Maximum_Iterations_Exceeded"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("\"max_iterations\""), std::string::npos) << r.message;
}

TEST(SolveFailure, FlipsNewtonCapNamesTheRoundAndTheLimit) {
  ff::ShellProblem p = uniformProblem(fftest::obtuseWithHole(), ff::CompressionMethod::Flips);
  p.max_iterations = 1;
  const ff::SelfSupportingResult r = ff::solveSelfSupporting(p);
  expectWholeFailedResult(r, p);
  EXPECT_EQ(r.failure, ff::SolveFailure::IterationLimit) << ff::toString(r.failure);
  EXPECT_NE(r.message.find("flip round 1"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("\"max_iterations\""), std::string::npos) << r.message;
}

TEST(SolveFailure, SelfWeightLoopStopsAtTheFailedIteration) {
  ff::ShellProblem p = uniformProblem(fftest::delaunayDisk(8), ff::CompressionMethod::Newton);
  p.rise = 0.5;
  p.self_weight = {24.0, 0.1};
  p.max_iterations = 1;
  const ff::SelfSupportingResult r = ff::solveSelfSupporting(p);
  expectWholeFailedResult(r, p);
  EXPECT_EQ(r.failure, ff::SolveFailure::IterationLimit) << ff::toString(r.failure);
  EXPECT_EQ(r.self_weight_iterations, 1);
  EXPECT_NEAR(r.max_height, 0.5, 1e-12);  // the rise is still met exactly by the lifted iterate
}

TEST(SolveFailure, FailedResultFolderIsWrittenWholeAndReadsBackNotConverged) {
  const fs::path dir = fs::temp_directory_path() / ("ff_solve_failure_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  ff::ShellProblem p = uniformProblem(fftest::delaunayDisk(6), ff::CompressionMethod::Newton);
  ff::writeResultFolder(dir.string(), ff::solveSelfSupporting(p));  // an earlier, converged result
  EXPECT_TRUE(ff::readResultFolder(dir.string()).converged);
  p.max_iterations = 1;
  const ff::SelfSupportingResult r = ff::solveSelfSupporting(p);
  ff::writeResultFolder(dir.string(), r);
  const ff::ResultFolder back = ff::readResultFolder(dir.string());
  EXPECT_FALSE(back.converged);
  std::ifstream in(dir / "report.json");
  const nlohmann::json rep = nlohmann::json::parse(in);
  EXPECT_EQ(rep["converged"], false);
  EXPECT_EQ(rep["failure"], "iteration_limit");
  EXPECT_EQ(rep["message"], r.message);
  ASSERT_EQ(back.numVertices(), static_cast<int>(r.heights.size()));
  for (int v = 0; v < back.numVertices(); ++v)
    EXPECT_EQ(back.shell.point(back.shell.vertex_handle(v))[2], r.heights[v]);  // %.17g round trip
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  fs::remove_all(dir);
}

TEST(SolveFailure, ProjectMaxIterationsKey) {
  nlohmann::json j = {{"plan", "plan.obj"}, {"max_iterations", 7}};
  const ff::Project p = ff::parseProject(j, "/nonexistent");
  ASSERT_TRUE(p.max_iterations.has_value());
  EXPECT_EQ(*p.max_iterations, 7);
  EXPECT_EQ(ff::toJson(p)["max_iterations"], 7);
  EXPECT_FALSE(ff::parseProject({{"plan", "plan.obj"}}, "/nonexistent").max_iterations.has_value());
  for (const nlohmann::json bad : {nlohmann::json(0), nlohmann::json(-3), nlohmann::json(2.5), nlohmann::json("many")}) {
    j["max_iterations"] = bad;
    try {
      ff::parseProject(j, "/nonexistent");
      FAIL() << "max_iterations = " << bad.dump() << " was accepted";
    } catch (const ff::Error& e) {
      EXPECT_NE(std::string(e.what()).find("max_iterations"), std::string::npos) << e.what();
    }
  }
}

TEST(SolveFailure, BadInputStillThrows) {
  ff::ShellProblem p = uniformProblem(fftest::delaunayDisk(6), ff::CompressionMethod::Newton);
  p.max_iterations = 1;  // a capped solve does not hide bad input
  ff::ShellProblem nan = p;
  nan.loads[3] = std::nan("");
  EXPECT_THROW(ff::solveSelfSupporting(nan), ff::Error);
  ff::ShellProblem infeasible = p;
  infeasible.H = 1e-6;
  EXPECT_THROW(ff::solveSelfSupporting(infeasible), ff::Error);
}

}  // namespace
