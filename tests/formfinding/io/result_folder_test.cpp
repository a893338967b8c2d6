// The result folder (result_folder.h / result_folder_reader.h): a folder read back looks like the
// result it was written from, field by field under the same names, exactly (%.17g round trip);
// the report holds the enums' strings.
#include "formfinding/io/result_folder_reader.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "formfinding/io/result_folder.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/shell/self_supporting.h"
#include "support/fixtures.h"

namespace {

namespace fs = std::filesystem;

ff::ShellProblem problemOn(const ff::TriMesh& plan, ff::CompressionMethod method) {
  ff::ShellProblem p;
  p.plan = plan;
  const ff::WeightedTriangulation wt(plan);
  p.loads = Eigen::VectorXd::Constant(wt.numVertices(), 0.3);
  p.support = wt.isBoundaryVertex();
  p.support_height = Eigen::VectorXd::Zero(wt.numVertices());
  p.method = method;
  return p;
}

TEST(ResultFolder, ReadsBackAsTheResultItWasWrittenFrom) {
  const fs::path dir = fs::temp_directory_path() /
                       ("ff_result_folder_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  for (auto method : {ff::CompressionMethod::Newton, ff::CompressionMethod::Ipopt, ff::CompressionMethod::Flips}) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    const ff::SelfSupportingResult r = ff::solveSelfSupporting(problemOn(fftest::obtuseWithHole(), method));
    ff::writeResultFolder(dir.string(), r);
    const ff::ResultFolder f = ff::readResultFolder(dir.string());
    const char* name = ff::toString(method);
    ASSERT_TRUE(f.has_solve_data) << name;
    EXPECT_EQ(f.converged, r.converged) << name;
    EXPECT_TRUE(f.faces == r.faces) << name;
    EXPECT_TRUE(f.heights == r.heights) << name;
    EXPECT_EQ(f.support, r.support) << name;
    EXPECT_TRUE(f.weights == r.weights) << name;
    EXPECT_TRUE(f.loads == r.loads) << name;
    EXPECT_TRUE(f.targets == r.targets) << name;
    EXPECT_TRUE(f.dual_areas == r.dual_areas) << name;
    EXPECT_TRUE(f.reactions == r.reactions) << name;
    EXPECT_TRUE(f.edges == r.edges) << name;
    EXPECT_TRUE(f.dual_lengths == r.dual_lengths) << name;
    EXPECT_TRUE(f.stars == r.stars) << name;
    EXPECT_TRUE(f.force_densities == r.force_densities) << name;
    EXPECT_TRUE(f.axial_forces == r.axial_forces) << name;
    for (int v = 0; v < f.numVertices(); ++v) EXPECT_EQ(f.positions(v, 2), r.heights[v]);
    EXPECT_EQ(f.report["failure"], ff::toString(r.failure)) << name;
    EXPECT_EQ(f.report["ipopt_status"], method == ff::CompressionMethod::Ipopt ? "Solve_Succeeded" : "") << name;
    EXPECT_EQ(f.report["tension_edges"], r.tension_edges) << name;
  }
  fs::remove_all(dir);
}

}  // namespace
