// DXF export read back with dxflib: one 3DFACE per triangle on SHELL with exact coordinates,
// members as LINEs on MEMBERS, spheres as CIRCLEs on SPHERES in the tangent plane; bad inputs.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include <dl_creationadapter.h>
#include <dl_dxf.h>

#include "formfinding/base/error.h"
#include "formfinding/export/export.h"
#include "tests/formfinding/export/result_folder_fixture.h"

namespace ff {
namespace {

namespace fs = std::filesystem;

struct Face {
  Eigen::Vector3d p[4];
};

class Collector : public DL_CreationAdapter {
 public:
  std::vector<Face> faces;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> lines;
  struct Circle {
    Eigen::Vector3d ocs_center, normal;
    double radius;
  };
  std::vector<Circle> circles;
  std::map<std::string, int> per_layer;
  std::vector<std::string> layers;

  void addLayer(const DL_LayerData& d) override { layers.push_back(d.name); }
  void add3dFace(const DL_3dFaceData& d) override {
    Face f;
    for (int k = 0; k < 4; ++k) f.p[k] = Eigen::Vector3d(d.x[k], d.y[k], d.z[k]);
    faces.push_back(f);
    ++per_layer[attributes.getLayer()];
  }
  void addLine(const DL_LineData& d) override {
    lines.emplace_back(Eigen::Vector3d(d.x1, d.y1, d.z1), Eigen::Vector3d(d.x2, d.y2, d.z2));
    ++per_layer[attributes.getLayer()];
  }
  void addCircle(const DL_CircleData& d) override {
    const double* n = getExtrusion()->getDirection();
    circles.push_back({Eigen::Vector3d(d.cx, d.cy, d.cz), Eigen::Vector3d(n[0], n[1], n[2]), d.radius});
    ++per_layer[attributes.getLayer()];
  }
};

Collector readDxf(const std::string& path) {
  Collector c;
  DL_Dxf dxf;
  EXPECT_TRUE(dxf.in(path, &c)) << path;
  return c;
}

// DXF's arbitrary-axis algorithm, written out independently of the exporter.
Eigen::Vector3d ocsToWcs(const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  Eigen::Vector3d ax = (std::abs(n.x()) < 1.0 / 64 && std::abs(n.y()) < 1.0 / 64) ? Eigen::Vector3d(0, 1, 0).cross(n)
                                                                                   : Eigen::Vector3d(0, 0, 1).cross(n);
  ax.normalize();
  const Eigen::Vector3d ay = n.cross(ax).normalized();
  return p.x() * ax + p.y() * ay + p.z() * n;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

ExportOptions dxfOptions(bool members, bool spheres, const std::string& unit = "m") {
  ExportOptions o;
  o.format = ExportFormat::Dxf;
  o.members = members;
  o.spheres = spheres;
  o.unit = unit;
  return o;
}

TEST(DxfExport, OneFacePerTriangleWithExactCoordinates) {
  // Coordinates far from the origin and not representable in few digits.
  test::DomeMesh m = test::makeDome(9);
  m.V.col(0).array() += 123456.789012345;
  m.V.col(2).array() *= 1.0 / 3.0;
  const std::string dir = test::freshDir("dxf_faces");
  test::writeResultFolder(dir, m.V, m.F, m.boundary);
  const std::string file = dir + "/dome.dxf";
  exportResult(dir, dxfOptions(false, false), file);
  const Collector c = readDxf(file);
  ASSERT_EQ(static_cast<Eigen::Index>(c.faces.size()), m.F.rows());
  EXPECT_EQ(c.per_layer.at("SHELL"), m.F.rows());
  EXPECT_EQ(c.per_layer.size(), 1u);
  double worst = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) worst = std::max(worst, (c.faces[f].p[k] - m.V.row(m.F(f, k)).transpose()).norm());
    worst = std::max(worst, (c.faces[f].p[3] - m.V.row(m.F(f, 2)).transpose()).norm());
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_NE(std::find(c.layers.begin(), c.layers.end(), "SHELL"), c.layers.end());
  // $INSUNITS 6 = metres.
  EXPECT_NE(slurp(file).find("$INSUNITS\n 70\n6\n"), std::string::npos);
  EXPECT_EQ(test::temporaryFiles(dir), 0);
}

TEST(DxfExport, MembersAndSpheresOnTheirLayers) {
  const test::DomeMesh m = test::makeDome(4);
  const std::string dir = test::freshDir("dxf_members");
  test::writeResultFolder(dir, m.V, m.F, m.boundary, true);
  const std::string file = dir + "/dome_all.dxf";
  exportResult(dir, dxfOptions(true, true, "mm"), file);
  EXPECT_NE(slurp(file).find("$INSUNITS\n 70\n4\n"), std::string::npos);
  const Collector c = readDxf(file);
  const auto edges = test::meshEdges(m.F);
  EXPECT_EQ(c.per_layer.at("SHELL"), m.F.rows());
  ASSERT_EQ(c.lines.size(), edges.size());
  EXPECT_EQ(c.per_layer.at("MEMBERS"), static_cast<int>(edges.size()));
  for (size_t e = 0; e < edges.size(); ++e) {  // edges.csv order
    EXPECT_LT((c.lines[e].first - m.V.row(edges[e].first).transpose()).norm(), 1e-9);
    EXPECT_LT((c.lines[e].second - m.V.row(edges[e].second).transpose()).norm(), 1e-9);
  }
  ASSERT_EQ(static_cast<Eigen::Index>(c.circles.size()), m.V.rows());
  EXPECT_EQ(c.per_layer.at("SPHERES"), m.V.rows());
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    const auto& circle = c.circles[static_cast<size_t>(i)];
    EXPECT_NEAR(circle.normal.norm(), 1.0, 1e-12);
    EXPECT_GT(circle.normal.z(), 0.5);  // the dome's normals point up
    EXPECT_LT((ocsToWcs(circle.ocs_center, circle.normal) - m.V.row(i).transpose()).norm(), 1e-9) << i;
    EXPECT_GT(circle.radius, 0);
  }
}

TEST(DxfExport, BadInputsGiveErrorsAndNoFile) {
  const test::DomeMesh m = test::makeDome(2);
  const std::string dir = test::freshDir("dxf_bad");
  test::writeResultFolder(dir, m.V, m.F, m.boundary);
  EXPECT_THROW(exportResult(dir, dxfOptions(false, true), dir + "/s.dxf"), Error);  // no spheres.csv
  EXPECT_THROW(exportResult(dir, dxfOptions(false, false), dir + "/no/such/folder/s.dxf"), Error);
  EXPECT_THROW(exportResult(dir + "/missing", dxfOptions(false, false), dir + "/s.dxf"), Error);
  ExportOptions thick = dxfOptions(false, false);
  thick.thickness = 0.1;
  EXPECT_THROW(exportResult(dir, thick, dir + "/s.dxf"), Error);
  EXPECT_FALSE(fs::exists(dir + "/s.dxf"));
  EXPECT_EQ(test::temporaryFiles(dir), 0);
  // A face refers to a vertex that is not there: the folder is refused, nothing written.
  std::ofstream(dir + "/shell.obj", std::ios::app) << "f 1 2 999\n";
  EXPECT_THROW(exportResult(dir, dxfOptions(false, false), dir + "/s.dxf"), Error);
  EXPECT_FALSE(fs::exists(dir + "/s.dxf"));
}

}  // namespace
}  // namespace ff
