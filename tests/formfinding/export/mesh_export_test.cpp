// OBJ/PLY/STL exports round-trip vertices and faces; PLY carries weight, load, support and
// reactions; the csv export writes members and supports consistent with the folder.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "formfinding/base/csv.h"
#include "formfinding/base/error.h"
#include "formfinding/export/export.h"
#include "formfinding/export/members_csv.h"
#include "formfinding/mesh/mesh_io.h"
#include "formfinding/io/result_folder_reader.h"
#include "tests/formfinding/export/result_folder_fixture.h"

namespace ff {
namespace {

namespace fs = std::filesystem;

struct Folder {
  test::DomeMesh mesh;
  std::string dir;
};

Folder folder(const std::string& name, bool spheres = false) {
  Folder f{test::makeDome(6), test::freshDir(name)};
  f.mesh.V.col(1).array() += 0.1 / 3.0;  // digits that need all 17
  test::writeResultFolder(f.dir, f.mesh.V, f.mesh.F, f.mesh.boundary, spheres);
  return f;
}

ExportOptions fmt(ExportFormat f) {
  ExportOptions o;
  o.format = f;
  return o;
}

TEST(MeshExport, ObjRoundTripIsExact) {
  const Folder f = folder("obj");
  exportResult(f.dir, fmt(ExportFormat::Obj), f.dir + "/out.obj");
  const TriangleSoup s = readTriangleSoup(f.dir + "/out.obj");
  ASSERT_EQ(s.V.rows(), f.mesh.V.rows());
  ASSERT_EQ(s.F.rows(), f.mesh.F.rows());
  EXPECT_EQ((s.V - f.mesh.V).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_TRUE((s.F.array() == f.mesh.F.array()).all());
}

TEST(MeshExport, StlRoundTripKeepsFacesAtFloatPrecision) {
  const Folder f = folder("stl");
  exportResult(f.dir, fmt(ExportFormat::Stl), f.dir + "/out.stl");
  const TriangleSoup s = readTriangleSoup(f.dir + "/out.stl");
  ASSERT_EQ(s.V.rows(), f.mesh.V.rows());  // welded back to the same vertices
  ASSERT_EQ(s.F.rows(), f.mesh.F.rows());
  // STL numbers vertices by first appearance; compare face by face.
  double worst = 0;
  for (Eigen::Index t = 0; t < s.F.rows(); ++t)
    for (int c = 0; c < 3; ++c) worst = std::max(worst, (s.V.row(s.F(t, c)) - f.mesh.V.row(f.mesh.F(t, c))).norm());
  EXPECT_LT(worst, 1e-6);
}

TEST(MeshExport, PlyCarriesVertexPropertiesAndRoundTrips) {
  const Folder f = folder("ply", true);
  const std::string file = f.dir + "/out.ply";
  exportResult(f.dir, fmt(ExportFormat::Ply), file);
  const TriangleSoup s = readTriangleSoup(file);
  ASSERT_EQ(s.V.rows(), f.mesh.V.rows());
  EXPECT_EQ((s.V - f.mesh.V).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_TRUE((s.F.array() == f.mesh.F.array()).all());
  // Parse the ascii PLY's vertex properties independently.
  std::ifstream in(file);
  std::string line;
  std::vector<std::string> props;
  bool in_vertex = false;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream ls(line);
    std::string a, b, c;
    ls >> a >> b >> c;
    if (a == "element") in_vertex = (b == "vertex");
    if (a == "property" && in_vertex) props.push_back(c);
  }
  for (const char* name : {"x", "y", "z", "weight", "load", "reaction_x", "reaction_y", "reaction_z", "radius"})
    EXPECT_NE(std::find(props.begin(), props.end(), name), props.end()) << name;
  const ResultFolder r = readResultFolder(f.dir);
  auto col = [&](const char* name) { return std::find(props.begin(), props.end(), name) - props.begin(); };
  for (Eigen::Index i = 0; i < f.mesh.V.rows(); ++i) {
    std::getline(in, line);
    std::istringstream ls(line);
    std::vector<double> values(props.size());
    for (auto& v : values) ls >> v;
    EXPECT_EQ(values[col("weight")], r.weights[i]);
    EXPECT_EQ(values[col("load")], r.loads[i]);
    EXPECT_EQ(values[col("reaction_x")], r.reactions(i, 0));
    EXPECT_EQ(values[col("reaction_y")], r.reactions(i, 1));
    EXPECT_EQ(values[col("reaction_z")], r.reactions(i, 2));
    EXPECT_EQ(values[col("radius")], r.sphere_radius[i]);
  }
}

TEST(MembersCsv, MembersAndSupportsAgreeWithTheFolder) {
  const Folder f = folder("csv");
  exportResult(f.dir, fmt(ExportFormat::Csv), f.dir + "/net.csv");
  EXPECT_FALSE(fs::exists(f.dir + "/net.csv"));
  const ResultFolder r = readResultFolder(f.dir);
  const CsvTable m = readCsv(f.dir + "/net_members.csv");
  EXPECT_EQ(m.header, (std::vector<std::string>{"i", "j", "length", "force_density", "axial_force"}));
  ASSERT_EQ(static_cast<Eigen::Index>(m.rows.size()), r.edges.rows());
  for (size_t e = 0; e < m.rows.size(); ++e) {
    const long i = m.integer(e, 0), j = m.integer(e, 1);
    EXPECT_EQ(i, r.edges(e, 0));
    EXPECT_EQ(j, r.edges(e, 1));
    const double length = (f.mesh.V.row(j) - f.mesh.V.row(i)).norm();
    EXPECT_NEAR(m.number(e, 2), length, 1e-15 * length);
    EXPECT_EQ(m.number(e, 3), r.force_densities[e]);
    EXPECT_EQ(m.number(e, 4), r.axial_forces[e]);
    EXPECT_NEAR(m.number(e, 4), m.number(e, 3) * m.number(e, 2), 1e-12 * m.number(e, 4));  // q * length
  }
  const CsvTable s = readCsv(f.dir + "/net_supports.csv");
  ASSERT_EQ(s.rows.size(), f.mesh.boundary.size());
  for (size_t k = 0; k < s.rows.size(); ++k) {
    const long id = s.integer(k, 0);
    EXPECT_EQ(id, f.mesh.boundary[k]);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(s.number(k, 1 + c), f.mesh.V(id, c));
    for (int c = 0; c < 3; ++c) EXPECT_EQ(s.number(k, 4 + c), r.reactions(id, c));
  }
}

TEST(MeshExport, BadInputs) {
  const Folder f = folder("mesh_bad");
  EXPECT_THROW(exportResult(f.dir, fmt(ExportFormat::Obj), f.dir + "/out.ply"), Error);  // extension mismatch
  EXPECT_THROW(exportResult(f.dir, fmt(ExportFormat::Ply), f.dir + "/gone/out.ply"), Error);
  EXPECT_THROW(exportResult(f.dir, fmt(ExportFormat::Csv), f.dir + "/gone/net.csv"), Error);
  EXPECT_FALSE(fs::exists(f.dir + "/out.ply"));
  EXPECT_EQ(test::temporaryFiles(f.dir), 0);
  // Vertex coordinates in the CSV that disagree with the OBJ.
  const Folder g = folder("mesh_inconsistent");
  {
    ResultFolder r = readResultFolder(g.dir);
    std::ofstream o(g.dir + "/vertices.csv");
    o << "id,x,y,z,weight,load,dual_area,target_dual_area,support,reaction_x,reaction_y,reaction_z\n";
    for (int i = 0; i < r.numVertices(); ++i)
      o << i << ',' << test::fmt(r.positions(i, 0) + (i == 3 ? 1e-3 : 0)) << ',' << test::fmt(r.positions(i, 1)) << ','
        << test::fmt(r.positions(i, 2)) << ",0,1,1,1,0,0,0,0\n";
  }
  try {
    exportResult(g.dir, fmt(ExportFormat::Obj), g.dir + "/out.obj");
    ADD_FAILURE() << "inconsistent folder accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 3"), std::string::npos) << e.what();
  }
  // A packing folder has no forces: csv refused, mesh formats fine.
  const Folder p = folder("packing_folder", true);
  fs::rename(p.dir + "/shell.obj", p.dir + "/packed.obj");
  fs::remove(p.dir + "/vertices.csv");
  fs::remove(p.dir + "/edges.csv");
  EXPECT_THROW(exportResult(p.dir, fmt(ExportFormat::Csv), p.dir + "/net.csv"), Error);
  exportResult(p.dir, fmt(ExportFormat::Ply), p.dir + "/packed_out.ply");
  EXPECT_EQ(readTriangleSoup(p.dir + "/packed_out.ply").F.rows(), p.mesh.F.rows());
}

}  // namespace
}  // namespace ff
