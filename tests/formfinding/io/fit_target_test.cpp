// The target of a fit (fit_target.h, fit_project.h): vertical projection of a 3D mesh, height-field
// images, per-vertex CSVs, the "target" / "fit" project keys, and every bad input's one line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "formfinding/base/csv.h"
#include "formfinding/base/error.h"
#include "formfinding/io/fit_project.h"
#include "formfinding/io/fit_target.h"
#include "formfinding/io/project.h"
#include "formfinding/mesh/mesh_io.h"
#include "formfinding/shell/load_map.h"
#include "support/fixtures.h"
#include "support/test_files.h"

namespace {

// A square [-s, s]^2 grid of n x n cells lifted to z = f(x, y), as an OBJ text.
template <class F>
std::string gridObj(double s, int n, F f) {
  std::string text;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = -s + 2 * s * i / n, y = -s + 2 * s * j / n;
      text += "v " + ff::formatDouble(x) + " " + ff::formatDouble(y) + " " + ff::formatDouble(f(x, y)) + "\n";
    }
  auto id = [&](int i, int j) { return std::to_string(j * (n + 1) + i + 1); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      text += "f " + id(i, j) + " " + id(i + 1, j) + " " + id(i + 1, j + 1) + "\n";
      text += "f " + id(i, j) + " " + id(i + 1, j + 1) + " " + id(i, j + 1) + "\n";
    }
  return text;
}

TEST(FitTarget, ProjectsAPlaneExactly) {
  const ff::TriMesh plan = fftest::delaunayDisk(4);  // unit disk
  const std::string dir = fftest::freshTestDir("fit_target");
  auto plane = [](double x, double y) { return 0.5 + 0.25 * x - 0.125 * y; };
  const std::string path = fftest::writeTestFile(dir, "t.obj", gridObj(1.5, 7, plane));
  const Eigen::VectorXd z = ff::targetHeights(plan, {ff::TargetSpec::Kind::Mesh, path});
  ASSERT_EQ(z.size(), static_cast<Eigen::Index>(plan.n_vertices()));
  for (auto v : plan.vertices())
    EXPECT_NEAR(z[v.idx()], plane(plan.point(v)[0], plan.point(v)[1]), 1e-12) << "vertex " << v.idx();
}

TEST(FitTarget, ProjectsACurvedTargetOntoItsFacets) {
  const ff::TriMesh plan = fftest::delaunayDisk(4);
  const std::string dir = fftest::freshTestDir("fit_target");
  auto bowl = [](double x, double y) { return 2 - x * x - y * y; };
  const std::string path = fftest::writeTestFile(dir, "t.obj", gridObj(1.2, 40, bowl));
  const Eigen::VectorXd z = ff::targetHeights(plan, {ff::TargetSpec::Kind::Mesh, path});
  for (auto v : plan.vertices())  // a facet lies below the concave surface by at most h^2 / 4 (h = 0.06)
    EXPECT_NEAR(z[v.idx()], bowl(plan.point(v)[0], plan.point(v)[1]), 2e-3) << "vertex " << v.idx();
}

TEST(FitTarget, RefusesATargetThatDoesNotCoverThePlan) {
  const ff::TriMesh plan = fftest::delaunayDisk(4);
  const std::string dir = fftest::freshTestDir("fit_target");
  const std::string path = fftest::writeTestFile(dir, "small.obj", gridObj(0.5, 3, [](double, double) { return 1.0; }));
  fftest::expectError([&] { ff::targetHeights(plan, {ff::TargetSpec::Kind::Mesh, path}); },
                      {"small.obj", "does not cover the plan", "plan vertices miss it (vertices "});
}

TEST(FitTarget, RefusesAFoldNamingTheVertex) {
  const ff::TriMesh plan = fftest::delaunayDisk(2);
  const std::string dir = fftest::freshTestDir("fit_target");
  // Two sheets over the plan: z = 1 and z = 2 (a surface folded back over itself).
  std::string text = gridObj(1.5, 2, [](double, double) { return 1.0; });
  const std::string upper = gridObj(1.5, 2, [](double, double) { return 2.0; });
  for (size_t pos = 0, line_end; pos < upper.size(); pos = line_end + 1) {
    line_end = upper.find('\n', pos);
    std::string line = upper.substr(pos, line_end - pos);
    if (line[0] == 'f') {
      int a, b, c;
      std::sscanf(line.c_str(), "f %d %d %d", &a, &b, &c);
      line = "f " + std::to_string(a + 9) + " " + std::to_string(c + 9) + " " + std::to_string(b + 9);
    }
    text += line + "\n";
  }
  const std::string path = fftest::writeTestFile(dir, "fold.obj", text);
  fftest::expectError([&] { ff::targetHeights(plan, {ff::TargetSpec::Kind::Mesh, path}); },
                      {"fold.obj", "not a height field", "plan vertex 0", "heights 1 and 2"});
}

TEST(FitTarget, RefusesNaNHeights) {
  const ff::TriMesh plan = fftest::delaunayDisk(2);
  const std::string dir = fftest::freshTestDir("fit_target");
  const std::string obj = fftest::writeTestFile(dir, "nan.obj", "v -2 -2 0\nv 2 -2 nan\nv 0 2 0\nf 1 2 3\n");
  fftest::expectError([&] { ff::targetHeights(plan, {ff::TargetSpec::Kind::Mesh, obj}); }, {"nan.obj", "non-finite"});
  std::string csv = "id,z\n";
  for (size_t v = 0; v < plan.n_vertices(); ++v) csv += std::to_string(v) + "," + (v == 3 ? "nan" : "1") + "\n";
  const std::string path = fftest::writeTestFile(dir, "nan.csv", csv);
  fftest::expectError([&] { ff::targetHeights(plan, {ff::TargetSpec::Kind::Csv, path}); }, {"nan.csv"});
}

TEST(FitTarget, ReadsACsvAndRefusesTheWrongVertexCount) {
  const ff::TriMesh plan = fftest::delaunayDisk(2);
  const std::string dir = fftest::freshTestDir("fit_target");
  std::string csv = "id,z\n";
  for (size_t v = 0; v < plan.n_vertices(); ++v) csv += std::to_string(v) + "," + std::to_string(0.5 * v) + "\n";
  const Eigen::VectorXd z = ff::targetHeights(plan, {ff::TargetSpec::Kind::Csv, fftest::writeTestFile(dir, "z.csv", csv)});
  for (size_t v = 0; v < plan.n_vertices(); ++v) EXPECT_EQ(z[static_cast<Eigen::Index>(v)], 0.5 * v);
  const std::string short_csv = fftest::writeTestFile(dir, "short.csv", "id,z\n0,1\n1,1\n");
  fftest::expectError([&] { ff::targetHeights(plan, {ff::TargetSpec::Kind::Csv, short_csv}); },
                      {"short.csv", "has 2 rows but the mesh has " + std::to_string(plan.n_vertices()) + " vertices"});
}

TEST(FitTarget, ReadsAHeightFieldImage) {
  const ff::TriMesh plan = fftest::delaunayDisk(3);
  const std::string dir = fftest::freshTestDir("fit_target");
  ff::GreyImage image;
  image.width = 2;
  image.height = 1;
  image.grey = {0.0, 1.0};  // left black, right white: z linear in x between the pixel centres
  ff::writeGreyPng(image, dir + "/h.png", 16);
  ff::TargetSpec spec{ff::TargetSpec::Kind::Image, dir + "/h.png", 1.0, 3.0};
  const Eigen::VectorXd z = ff::targetHeights(plan, spec);
  for (auto v : plan.vertices()) {
    const double x = plan.point(v)[0];
    const double g = std::clamp((x + 0.5) / 1.0, 0.0, 1.0);  // pixel centres at x = -0.5 and 0.5
    EXPECT_NEAR(z[v.idx()], 1.0 + 2.0 * g, 1e-12) << "vertex " << v.idx();
  }
}

TEST(FitProject, ParsesTargetAndFitKeysAndRoundTrips) {
  const std::string dir = fftest::freshTestDir("fit_project");
  const nlohmann::json j = {{"plan", "plan.obj"},
                            {"target", {{"image", "h.png"}, {"min", 0}, {"max", 2}}},
                            {"fit", {{"supports", "fixed"}, {"plan", "free"}}}};
  const ff::Project p = ff::parseProject(j, dir);
  const ff::TargetSpec t = ff::projectTarget(p);
  EXPECT_EQ(t.kind, ff::TargetSpec::Kind::Image);
  EXPECT_EQ(t.path, dir + "/h.png");
  EXPECT_EQ(t.max, 2);
  EXPECT_EQ(ff::projectFitSettings(p).plan, ff::FitPlan::Free);
  // Saved into another folder, the target's path is re-based and still names the same file.
  const std::string other = fftest::freshTestDir("fit_project_other");
  const ff::Project back = ff::parseProject(ff::toJson(p, other), other);
  EXPECT_EQ(ff::projectTarget(back).path, t.path);
  EXPECT_EQ(ff::projectTarget(back).min, 0);
  EXPECT_EQ(ff::projectFitSettings(back).plan, ff::FitPlan::Free);
  fftest::expectError([&] { ff::buildFitProblem(p); }, {"fit.plan = \"free\"", "not supported yet"});
}

TEST(FitProject, RefusesBadTargetSections) {
  const std::string dir = fftest::freshTestDir("fit_project");
  auto parse = [&](const nlohmann::json& target) {
    return ff::parseProject({{"plan", "plan.obj"}, {"target", target}}, dir);
  };
  fftest::expectError([&] { parse({{"image", "h.png"}}); }, {"target.image needs \"min\" and \"max\""});
  fftest::expectError([&] { parse({{"image", "h.png"}, {"min", 0}}); }, {"target.image needs \"min\" and \"max\""});
  fftest::expectError([&] { parse({{"mesh", "a.obj"}, {"csv", "z.csv"}}); }, {"exactly one of"});
  fftest::expectError([&] { parse({{"mesh", "a.obj"}, {"max", 2}}); }, {"image target only"});
  fftest::expectError([&] { parse({{"meshh", "a.obj"}}); }, {"unknown key \"target.meshh\""});
  fftest::expectError([&] { ff::parseProject({{"plan", "p.obj"}, {"fit", {{"supports", "loose"}}}}, dir); },
                      {"fit.supports = \"loose\" is unknown"});
  const ff::Project none = ff::parseProject({{"plan", "plan.obj"}}, dir);
  fftest::expectError([&] { ff::buildFitProblem(none); }, {"no \"target\""});
}

}  // namespace
