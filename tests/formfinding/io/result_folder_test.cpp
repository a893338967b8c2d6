// The result folder (result_folder.h / result_folder_reader.h): a folder read back looks like the
// result it was written from, field by field under the same names, exactly (%.17g round trip);
// the report holds the enums' strings.
#include "formfinding/io/result_folder_reader.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "formfinding/io/result_folder.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/shell/self_supporting.h"
#include "support/fixtures.h"
#include "support/test_files.h"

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

// shell.obj starts with the comment line, then one "v x y z" per vertex (%.17g) and one 1-based
// "f i j k" per face; the CSVs have their headers.
TEST(ResultFolder, WritesObjAndCsvLines) {
  const std::string dir = fftest::freshTestDir("ff_result_folder_lines");
  const ff::SelfSupportingResult r =
      ff::solveSelfSupporting(problemOn(fftest::obtuseWithHole(), ff::CompressionMethod::Newton));
  ff::writeResultFolder(dir, r);
  std::ifstream obj(dir + "/shell.obj");
  std::string line;
  std::getline(obj, line);
  EXPECT_EQ(line, "# self-supporting shell (formfind solve): " + std::to_string(r.heights.size()) + " vertices, " +
                      std::to_string(r.faces.rows()) + " faces");
  std::getline(obj, line);
  const auto& p = r.shell.point(r.shell.vertex_handle(0));
  char expected[128];
  std::snprintf(expected, sizeof expected, "v %.17g %.17g %.17g", p[0], p[1], p[2]);
  EXPECT_EQ(line, expected);
  for (size_t v = 1; v < r.shell.n_vertices(); ++v) std::getline(obj, line);
  std::getline(obj, line);
  std::snprintf(expected, sizeof expected, "f %d %d %d", r.faces(0, 0) + 1, r.faces(0, 1) + 1, r.faces(0, 2) + 1);
  EXPECT_EQ(line, expected);
  std::ifstream vertices(dir + "/vertices.csv"), edges(dir + "/edges.csv");
  std::getline(vertices, line);
  EXPECT_EQ(line, "id,x,y,z,weight,load,dual_area,target_dual_area,support,reaction_x,reaction_y,reaction_z");
  std::getline(edges, line);
  EXPECT_EQ(line, "i,j,dual_length,star,force_density,axial_force");
  std::filesystem::remove_all(dir);
}

// A report.json that is not JSON (an interrupted write) or not an object is named, with what to do.
TEST(ResultFolder, BrokenReportIsNamed) {
  const std::string dir = fftest::freshTestDir("ff_result_folder_report");
  ff::writeResultFolder(dir, ff::solveSelfSupporting(problemOn(fftest::obtuseWithHole(), ff::CompressionMethod::Newton)));
  fftest::writeTestFile(dir, "report.json", "{\"converged\": tr");
  fftest::expectError([&] { ff::readResultFolder(dir); },
                      {dir + "/report.json is not valid JSON", "line 1", "run formfind solve again"});
  fftest::writeTestFile(dir, "report.json", "[1, 2]");
  fftest::expectError([&] { ff::readResultFolder(dir); }, {"report.json is not a JSON object", "run formfind solve again"});
  fftest::writeTestFile(dir, "report.json", "{\"converged\": 1}");
  fftest::expectError([&] { ff::readResultFolder(dir); }, {"\"converged\" is not true/false"});
  std::filesystem::remove_all(dir);
}

}  // namespace
