// Project files (project.h): parsing, validation, round trip, overrides, and the ShellProblems of
// the bundled projects.
#include "formfinding/io/project.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "formfinding/base/error.h"
#include "formfinding/mesh/mesh_io.h"
#include "support/fixtures.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path tempDir(const std::string& name) {
  const fs::path dir = fs::absolute(fs::path(FF_BINARY_DIR) / "test_tmp" / ("project_" + name));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string parseError(const json& j, const std::string& base = "/tmp") {
  try {
    ff::parseProject(j, base);
  } catch (const ff::Error& e) {
    return e.what();
  }
  return "";
}

std::string buildError(const json& j, const std::string& base) {
  try {
    ff::buildShellProblem(ff::parseProject(j, base));
  } catch (const ff::Error& e) {
    return e.what();
  }
  return "";
}

TEST(Project, ParsesEveryKey) {
  const json j = json::parse(R"({
    "name": "n", "description": "d",
    "plan": {"outline": "o/outline.json", "max_edge": 0.5},
    "supports": {"boundary": true, "vertices": [4, 7], "heights": {"4": 1.5, "7": -2}},
    "loads": {"image": "maps/m.png", "min": 0.25, "max": 3,
              "point_loads": [{"vertex": 3, "load": 10}],
              "self_weight": {"density": 24, "thickness": 0.1}},
    "H": 2.5, "rise": 3, "method": "flips", "ipopt_dual_metric": true, "units": "mm",
    "packing": {"iterations": 5}, "export": [{"format": "step"}]
  })");
  const ff::Project p = ff::parseProject(j, "/base/dir");
  EXPECT_EQ(p.name, "n");
  EXPECT_EQ(p.description, "d");
  EXPECT_TRUE(p.plan.isOutline());
  EXPECT_EQ(p.plan.outline_path, "/base/dir/o/outline.json");
  EXPECT_EQ(p.plan.max_edge, 0.5);
  EXPECT_EQ(p.supports.boundary, ff::BoundarySupports::All);
  EXPECT_EQ(p.supports.vertices, (std::vector<int>{4, 7}));
  EXPECT_EQ(p.supports.heights.at(4), 1.5);
  EXPECT_EQ(p.supports.heights.at(7), -2.0);
  EXPECT_EQ(p.loads.kind, ff::LoadSpec::Kind::Image);
  EXPECT_EQ(p.loads.image_path, "/base/dir/maps/m.png");
  EXPECT_EQ(p.loads.image_min, 0.25);
  EXPECT_EQ(p.loads.image_max, 3.0);
  ASSERT_EQ(p.loads.point_loads.size(), 1u);
  EXPECT_EQ(p.loads.point_loads[0].vertex, 3);
  EXPECT_EQ(p.loads.point_loads[0].load, 10.0);
  EXPECT_EQ(p.self_weight.density, 24.0);
  EXPECT_EQ(p.self_weight.thickness, 0.1);
  ASSERT_TRUE(p.H.has_value());
  EXPECT_EQ(*p.H, 2.5);
  ASSERT_TRUE(p.rise.has_value());
  EXPECT_EQ(*p.rise, 3.0);
  EXPECT_EQ(p.method, ff::CompressionMethod::Flips);
  EXPECT_TRUE(p.ipopt_dual_metric);
  EXPECT_EQ(p.units, "mm");
  EXPECT_EQ(ff::metresPerUnit(p.units), 1e-3);
  EXPECT_EQ(p.packing, json({{"iterations", 5}}));
  EXPECT_EQ(p.exports, json::parse(R"([{"format": "step"}])"));
  EXPECT_EQ(p.raw, j);

  // The nested image form and the other load sources.
  const ff::Project nested = ff::parseProject(
      json::parse(R"({"plan": "/abs/p.obj", "loads": {"image": {"path": "m.png", "min": 1, "max": 2}}})"), "/b");
  EXPECT_EQ(nested.plan.mesh_path, "/abs/p.obj");
  EXPECT_EQ(nested.loads.image_path, "/b/m.png");
  EXPECT_EQ(nested.loads.image_min, 1.0);
  EXPECT_EQ(nested.loads.image_max, 2.0);
  const ff::Project csv = ff::parseProject(json::parse(R"({"plan": "p.obj", "loads": {"csv": "../l.csv"}})"), "/b/c");
  EXPECT_EQ(csv.loads.kind, ff::LoadSpec::Kind::Csv);
  EXPECT_EQ(csv.loads.csv_path, "/b/l.csv");
  const ff::Project pillars_only =
      ff::parseProject(json::parse(R"({"plan": "p.obj", "supports": {"vertices": [1]}, "H": "auto"})"), "/b");
  EXPECT_EQ(pillars_only.supports.boundary, ff::BoundarySupports::None);
  EXPECT_FALSE(pillars_only.H.has_value());
}

TEST(Project, Defaults) {
  const ff::Project p = ff::parseProject(json::parse(R"({"plan": "plan.obj"})"), "/x");
  EXPECT_EQ(p.plan.mesh_path, "/x/plan.obj");
  EXPECT_FALSE(p.plan.isOutline());
  EXPECT_EQ(p.supports.boundary, ff::BoundarySupports::All);
  EXPECT_TRUE(p.supports.vertices.empty());
  EXPECT_EQ(p.loads.kind, ff::LoadSpec::Kind::Uniform);
  EXPECT_EQ(p.loads.uniform, 1.0);
  EXPECT_FALSE(p.self_weight.enabled());
  EXPECT_FALSE(p.H.has_value());
  EXPECT_FALSE(p.rise.has_value());
  EXPECT_EQ(p.method, ff::CompressionMethod::Newton);
  EXPECT_FALSE(p.ipopt_dual_metric);
  EXPECT_EQ(p.units, "m");
  EXPECT_TRUE(p.packing.is_object());
  EXPECT_TRUE(p.exports.is_array());
}

TEST(Project, UnknownKeysAndWrongTypesAreNamed) {
  auto expectError = [](const char* text, const std::string& needle) {
    const std::string e = parseError(json::parse(text));
    EXPECT_NE(e.find(needle), std::string::npos) << text << "\n  gave: " << e;
  };
  expectError(R"({"plan": "p.obj", "lods": {}})", "unknown key \"lods\"");
  expectError(R"({"plan": "p.obj", "loads": {"unifrom": 1}})", "unknown key \"loads.unifrom\"");
  expectError(R"({"plan": "p.obj", "loads": {"self_weight": {"density": 1, "thick": 2}}})",
              "unknown key \"loads.self_weight.thick\"");
  expectError(R"({"plan": {"outline": "o.json", "max_edge": 1, "size": 2}})", "unknown key \"plan.size\"");
  expectError(R"({"plan": "p.obj", "supports": {"vertex": [1]}})", "unknown key \"supports.vertex\"");
  expectError(R"({"plan": "p.obj", "loads": {"image": {"path": "m.png", "min": "0", "max": 1}}})",
              "loads.image.min must be a number");
  expectError(R"({"plan": "p.obj", "loads": {"image": "m.png", "min": 0, "max": true}})", "loads.max must be a number");
  expectError(R"({"plan": "p.obj", "loads": {"image": "m.png"}})", "loads.max is missing");
  expectError(R"({"plan": "p.obj", "loads": {"uniform": -1}})", "loads.uniform = -1 must be >= 0");
  expectError(R"({"plan": "p.obj", "loads": {"uniform": 1, "csv": "l.csv"}})", "more than one of uniform, image, csv");
  expectError(R"({"plan": "p.obj", "loads": {"uniform": 1, "min": 0}})", "loads.min is only used with loads.image");
  expectError(R"({"plan": "p.obj", "loads": {"point_loads": [{"vertex": 1.5, "load": 1}]}})",
              "loads.point_loads[0].vertex must be an integer");
  expectError(R"({"plan": "p.obj", "loads": {"point_loads": [{"vertex": 1}]}})", "needs both");
  expectError(R"({"plan": "p.obj", "H": "big"})", "H must be a positive number or \"auto\"");
  expectError(R"({"plan": "p.obj", "H": -1})", "H = -1 must be > 0");
  expectError(R"({"plan": "p.obj", "rise": "2"})", "rise must be a number");
  expectError(R"({"plan": "p.obj", "method": "lbfgs"})", "unknown method \"lbfgs\"");
  expectError(R"({"plan": "p.obj", "method": 1})", "method must be a string");
  expectError(R"({"plan": "p.obj", "ipopt_dual_metric": "yes"})", "ipopt_dual_metric must be true or false");
  expectError(R"({"plan": "p.obj", "units": "km"})", "units = \"km\" is unknown");
  expectError(R"({"plan": "p.obj", "supports": "edges"})", "supports = \"edges\" is unknown");
  expectError(R"({"plan": "p.obj", "supports": {"vertices": [1, "2"]}})", "supports.vertices[1] must be an integer");
  expectError(R"({"plan": "p.obj", "supports": {"vertices": [1], "heights": {"a": 1}}})",
              "supports.heights[\"a\"]: the key must be a vertex id");
  expectError(R"({"plan": "p.obj", "supports": {"boundary": 1}})", "supports.boundary must be true (every boundary loop), false or \"outer\"");
  expectError(R"({"plan": 3})", "plan must be a mesh path");
  expectError(R"({"plan": {"outline": "o.json"}})", "plan.max_edge is missing");
  expectError(R"({"plan": {"outline": "o.json", "max_edge": 0}})", "plan.max_edge = 0 must be > 0");
  expectError(R"({"supports": "boundary"})", "has no \"plan\"");
  expectError(R"({"plan": "p.obj", "packing": []})", "packing must be an object");
  expectError(R"({"plan": "p.obj", "export": {}})", "export must be an array");
  expectError(R"({"plan": "p.obj", "name": 5})", "name must be a string");
  expectError(R"([1, 2])", "must be a JSON object");
}

TEST(Project, MalformedJsonGivesLineAndColumn) {
  const fs::path dir = tempDir("malformed");
  std::ofstream(dir / "project.json") << "{\n  \"plan\": \"p.obj\",\n  \"H\": ,\n}\n";
  try {
    ff::loadProject((dir / "project.json").string());
    FAIL();
  } catch (const ff::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("project.json is not valid JSON"), std::string::npos) << m;
    EXPECT_NE(m.find("line 3, column"), std::string::npos) << m;
  }
  std::ofstream(dir / "bad_key.json") << R"({"plan": "p.obj", "Hh": 1})";
  try {
    ff::loadProject((dir / "bad_key.json").string());
    FAIL();
  } catch (const ff::Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad_key.json: unknown key \"Hh\""), std::string::npos) << e.what();
  }
  EXPECT_THROW(ff::loadProject((dir / "missing.json").string()), ff::Error);
}

TEST(Project, RelativePathsFollowTheProjectFileAndSurviveSavingElsewhere) {
  const fs::path dir = tempDir("paths");
  fs::create_directories(dir / "sub");
  ff::saveMesh(fftest::delaunayDisk(3), (dir / "plan.obj").string());
  std::ofstream(dir / "sub" / "project.json") << R"({"plan": "../plan.obj", "loads": {"csv": "loads.csv"}})";
  const ff::Project p = ff::loadProject((dir / "sub" / "project.json").string());
  EXPECT_EQ(fs::path(p.plan.mesh_path), (dir / "plan.obj").lexically_normal());
  EXPECT_EQ(fs::path(p.loads.csv_path), (dir / "sub" / "loads.csv").lexically_normal());
  EXPECT_EQ(toJson(p)["plan"], "../plan.obj");

  // Saved into another folder: paths are rewritten so they still name the same files.
  fs::create_directories(dir / "other" / "deeper");
  ff::saveProject(p, (dir / "other" / "deeper" / "copy.json").string());
  const ff::Project q = ff::loadProject((dir / "other" / "deeper" / "copy.json").string());
  EXPECT_EQ(q.plan.mesh_path, p.plan.mesh_path);
  EXPECT_EQ(q.loads.csv_path, p.loads.csv_path);
  EXPECT_EQ(q.raw["plan"], "../../plan.obj");
}

TEST(Project, RoundTripThroughToJson) {
  const json j = json::parse(R"({
    "name": "n", "plan": {"outline": "o.json", "max_edge": 0.5},
    "supports": {"boundary": true, "vertices": [4], "heights": {"4": 1.5}},
    "loads": {"uniform": 2, "point_loads": [{"vertex": 3, "load": 10}], "self_weight": {"density": 24, "thickness": 0.1}},
    "H": 2.5, "method": "ipopt", "units": "ft", "packing": {"a": 1}, "export": ["x"]})");
  const ff::Project p = ff::parseProject(j, "/base");
  const json out = ff::toJson(p);
  const ff::Project q = ff::parseProject(out, "/base");
  EXPECT_EQ(ff::toJson(q), out);
  EXPECT_EQ(q.plan.outline_path, p.plan.outline_path);
  EXPECT_EQ(q.supports.heights, p.supports.heights);
  EXPECT_EQ(q.loads.uniform, 2.0);
  EXPECT_EQ(q.self_weight.density, 24.0);
  EXPECT_EQ(out["H"], 2.5);
  EXPECT_EQ(ff::toJson(ff::parseProject(json::parse(R"({"plan": "p.obj"})"), "/base"))["H"], "auto");
  EXPECT_EQ(ff::toJson(ff::parseProject(json::parse(R"({"plan": "p.obj"})"), "/base"))["supports"], "boundary");
}

TEST(Project, OverridesMergeDeeplyAndSwitchLoadSources) {
  json base = json::parse(R"({"plan": "p.obj", "H": "auto",
    "loads": {"image": "m.png", "min": 0, "max": 2, "point_loads": [{"vertex": 1, "load": 3}]},
    "packing": {"a": 1, "b": {"c": 2}}})");
  ff::applyOverrides(base, json::parse(R"({"H": 1.5, "packing": {"b": {"d": 3}}, "loads": {"max": 4}})"));
  EXPECT_EQ(base["H"], 1.5);
  EXPECT_EQ(base["packing"], json::parse(R"({"a": 1, "b": {"c": 2, "d": 3}})"));
  EXPECT_EQ(base["loads"]["max"], 4);
  EXPECT_EQ(base["loads"]["image"], "m.png");
  ff::applyOverrides(base, json::parse(R"({"loads": {"uniform": 2}, "packing": null})"));
  EXPECT_EQ(base["loads"], json::parse(R"({"uniform": 2, "point_loads": [{"vertex": 1, "load": 3}]})"));
  EXPECT_FALSE(base.contains("packing"));
  EXPECT_NO_THROW(ff::parseProject(base, "/b"));
  ff::applyOverrides(base, json::parse(R"({"supports": {"vertices": [2]}})"));
  EXPECT_EQ(base["supports"], json::parse(R"({"vertices": [2]})"));
  EXPECT_THROW(ff::applyOverrides(base, json::array()), ff::Error);
}

TEST(Project, BuildRefusesNonPlanarPlansAndNoLoad) {
  const fs::path dir = tempDir("build");
  ff::TriMesh mesh = fftest::delaunayDisk(3);
  mesh.point(mesh.vertex_handle(0))[2] = 0.25;
  ff::saveMesh(mesh, (dir / "bumpy.obj").string());
  const std::string e = buildError(json::parse(R"({"plan": "bumpy.obj"})"), dir.string());
  EXPECT_NE(e.find("plan is not planar: z ranges from 0 to 0.25; a plan must have all z equal"), std::string::npos) << e;
  ff::saveMesh(fftest::delaunayDisk(3), (dir / "flat.obj").string());
  EXPECT_NE(buildError(json::parse(R"({"plan": "flat.obj", "loads": {"uniform": 0}})"), dir.string()).find("no load"),
            std::string::npos);
  EXPECT_NE(buildError(json::parse(R"({"plan": "flat.obj", "supports": {"vertices": [1000]}})"), dir.string())
                .find("supports.vertices[0] = 1000 is not a vertex"),
            std::string::npos);
  EXPECT_NE(buildError(json::parse(R"({"plan": "missing.obj"})"), dir.string()).find("missing.obj"), std::string::npos);
  std::ofstream(dir / "nan.csv") << "id,load\n0,nan\n";
  EXPECT_NE(buildError(json::parse(R"({"plan": "flat.obj", "loads": {"csv": "nan.csv"}})"), dir.string()), "");
}

TEST(Project, BuildReorientsClockwisePlans) {
  const fs::path dir = tempDir("orient");
  const ff::TriMesh ccw = fftest::delaunayDisk(4);
  Eigen::MatrixX3i F = ff::faceMatrix(ccw);
  F.col(1).swap(F.col(2));
  ff::saveMesh(ff::buildMesh(ff::vertexMatrix(ccw), F), (dir / "cw.obj").string());
  const ff::ShellProblem p = ff::buildShellProblem(ff::parseProject(json::parse(R"({"plan": "cw.obj"})"), dir.string()));
  EXPECT_EQ(ff::vertexMatrix(p.plan), ff::vertexMatrix(ccw));
  EXPECT_EQ(ff::faceMatrix(p.plan), ff::faceMatrix(ccw));
}

TEST(Project, PillarPointsOnAnOutlinePlanAreExactVertices) {
  const fs::path dir = tempDir("pillar_points");
  std::ofstream(dir / "outline.json") << R"({"outer": [[0, 0], [8, 0], [8, 6], [0, 6]]})";
  const json j = json::parse(R"({"plan": {"outline": "outline.json", "max_edge": 0.5},
      "supports": {"boundary": true, "points": [[2.2, 3.1, 0.75], [5.9, 2.05]]}})");
  const ff::Project project = ff::parseProject(j, dir.string());
  ASSERT_EQ(project.supports.points.size(), 2u);
  EXPECT_EQ(*project.supports.points[0].z, 0.75);
  EXPECT_FALSE(project.supports.points[1].z.has_value());
  EXPECT_EQ(ff::toJson(project)["supports"]["points"], j["supports"]["points"]);
  const ff::ShellProblem p = ff::buildShellProblem(project);
  const double pts[2][3] = {{2.2, 3.1, 0.75}, {5.9, 2.05, 0.0}};
  for (const auto& q : pts) {
    const int v = ff::nearestVertex(p.plan, q[0], q[1]);
    EXPECT_EQ(p.plan.point(p.plan.vertex_handle(v))[0], q[0]);
    EXPECT_EQ(p.plan.point(p.plan.vertex_handle(v))[1], q[1]);
    EXPECT_TRUE(p.support[v]);
    EXPECT_EQ(p.support_height[v], q[2]);
  }
  EXPECT_NE(parseError(json::parse(R"({"plan": "p.obj", "supports": {"points": [[1]]}})")).find("supports.points[0] must be"),
            std::string::npos);
  EXPECT_NE(buildError(json::parse(R"({"plan": {"outline": "outline.json", "max_edge": 0.5},
      "supports": {"boundary": true, "points": [[9, 3]]}})"), dir.string()).find("is not strictly inside"),
            std::string::npos);
}

class BundledProject : public ::testing::TestWithParam<std::string> {};

TEST_P(BundledProject, BuildsAValidShellProblem) {
  const std::string path = std::string(FF_SOURCE_DIR) + "/projects/" + GetParam() + "/project.json";
  const ff::Project project = ff::loadProject(path);
  const ff::ShellProblem p = ff::buildShellProblem(project);
  const int n = static_cast<int>(p.plan.n_vertices());
  EXPECT_GT(n, 1000);
  EXPECT_LE(n, 5000);
  ASSERT_EQ(p.loads.size(), n);
  ASSERT_EQ(static_cast<int>(p.support.size()), n);
  ASSERT_EQ(p.support_height.size(), n);
  EXPECT_GE(p.loads.minCoeff(), 0.0);
  const Eigen::MatrixX3d V = ff::vertexMatrix(p.plan);
  EXPECT_EQ(V.col(2).minCoeff(), V.col(2).maxCoeff());
  int supports = 0, boundary = 0;
  for (const auto& v : p.plan.vertices()) {
    supports += p.support[v.idx()];
    boundary += p.plan.is_boundary(v);
    if (p.plan.is_boundary(v)) EXPECT_TRUE(p.support[v.idx()]);
  }
  EXPECT_GE(supports, boundary);
  EXPECT_LT(supports, n);
  const double area = ff::meshArea(p.plan);
  if (project.loads.kind == ff::LoadSpec::Kind::Uniform)
    EXPECT_NEAR(p.loads.sum(), project.loads.uniform * area, 1e-12 * p.loads.sum());
  if (project.loads.kind == ff::LoadSpec::Kind::Image) {
    EXPECT_GT(p.loads.sum(), project.loads.image_min * area);
    EXPECT_LT(p.loads.sum(), project.loads.image_max * area);
  }
  for (int id : project.supports.vertices) {
    EXPECT_TRUE(p.support[id]);
    EXPECT_FALSE(p.plan.is_boundary(p.plan.vertex_handle(id))) << "pillar " << id << " is on the boundary";
    EXPECT_EQ(p.support_height[id], project.supports.heights.at(id));
  }
}

INSTANTIATE_TEST_SUITE_P(Projects, BundledProject,
                         ::testing::Values("dome", "loadmap", "courtyard", "pillars", "outline", "packed_dome"));

}  // namespace
