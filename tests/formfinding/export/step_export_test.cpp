// STEP/IGES export read back with OpenCASCADE: validity, one shell, one face per triangle,
// shared edges, area, the unit, the thick solid's volume, named spheres; bad inputs.
#include "formfinding/mesh/mesh.h"  // OpenMesh before OCCT (OCCT's Handle() macro)

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRep_Tool.hxx>
#include <GProp_GProps.hxx>
#include <IGESCAFControl_Reader.hxx>
#include <IGESControl_Reader.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Interface_Static.hxx>
#include <STEPCAFControl_Reader.hxx>
#include <STEPControl_Reader.hxx>
#include <TCollection_AsciiString.hxx>
#include <TDF_ChildIterator.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>

#include "formfinding/base/error.h"
#include "formfinding/export/export.h"
#include "formfinding/io/result_folder_reader.h"
#include "formfinding/export/step_export.h"
#include "tests/formfinding/export/result_folder_fixture.h"

namespace ff {
namespace {

namespace fs = std::filesystem;
using test::makeDome;
using test::triangleArea;

TopoDS_Shape readStep(const std::string& path, const char* cascade_unit = "M") {
  STEPControl_Reader reader;
  Interface_Static::SetCVal("xstep.cascade.unit", cascade_unit);
  EXPECT_EQ(reader.ReadFile(path.c_str()), IFSelect_RetDone) << path;
  reader.TransferRoots();
  return reader.OneShape();
}

TopoDS_Shape readIges(const std::string& path) {
  IGESControl_Reader reader;
  Interface_Static::SetCVal("xstep.cascade.unit", "M");
  EXPECT_EQ(reader.ReadFile(path.c_str()), IFSelect_RetDone) << path;
  reader.TransferRoots();
  return reader.OneShape();
}

int count(const TopoDS_Shape& s, TopAbs_ShapeEnum type) {
  TopTools_IndexedMapOfShape map;
  TopExp::MapShapes(s, type, map);
  return map.Extent();
}

double area(const TopoDS_Shape& s) {
  GProp_GProps props;
  BRepGProp::SurfaceProperties(s, props);
  return props.Mass();
}

double volume(const TopoDS_Shape& s) {
  GProp_GProps props;
  BRepGProp::VolumeProperties(s, props);
  return props.Mass();
}

// Edges with one face and with two faces; any other count fails the test.
std::pair<int, int> edgeUse(const TopoDS_Shape& s) {
  TopTools_IndexedDataMapOfShapeListOfShape map;
  TopExp::MapShapesAndAncestors(s, TopAbs_EDGE, TopAbs_FACE, map);
  int one = 0, two = 0;
  for (int k = 1; k <= map.Extent(); ++k) {
    const int n = map(k).Extent();
    if (n == 1)
      ++one;
    else if (n == 2)
      ++two;
    else
      ADD_FAILURE() << "an edge in " << n << " faces";
  }
  return {one, two};
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct DomeFolder {
  test::DomeMesh mesh;
  std::string dir;
};

DomeFolder domeFolder(const std::string& name, int K, bool spheres = false) {
  DomeFolder d{makeDome(K), test::freshDir(name)};
  test::writeResultFolder(d.dir, d.mesh.V, d.mesh.F, d.mesh.boundary, spheres);
  return d;
}

ExportOptions options(ExportFormat f, double thickness = 0, bool spheres = false, const std::string& unit = "m") {
  ExportOptions o;
  o.format = f;
  o.thickness = thickness;
  o.spheres = spheres;
  o.unit = unit;
  return o;
}

void expectShellMatchesMesh(const TopoDS_Shape& shape, const test::DomeMesh& m) {
  const auto edges = test::meshEdges(m.F);
  EXPECT_TRUE(BRepCheck_Analyzer(shape).IsValid());
  EXPECT_EQ(count(shape, TopAbs_SHELL), 1);
  EXPECT_EQ(count(shape, TopAbs_FACE), m.F.rows());
  EXPECT_EQ(count(shape, TopAbs_EDGE), static_cast<int>(edges.size()));
  EXPECT_EQ(count(shape, TopAbs_VERTEX), m.V.rows());
  const auto [one, two] = edgeUse(shape);
  EXPECT_EQ(one, static_cast<int>(m.boundary.size()));  // only the outer ring is free: edges are shared
  EXPECT_EQ(two, static_cast<int>(edges.size() - m.boundary.size()));
  for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next()) {
    const auto type = BRep_Tool::Surface(TopoDS::Face(ex.Current()))->DynamicType();
    ASSERT_STREQ(type->Name(), "Geom_Plane");
  }
  const double mesh_area = triangleArea(m.V, m.F);
  EXPECT_NEAR(area(shape), mesh_area, 1e-9 * mesh_area);
}

TEST(StepExport, DomeShellIsOneValidShellOfPlanarFaces) {
  const DomeFolder d = domeFolder("step_shell", 9);
  ASSERT_EQ(d.mesh.F.rows(), 486);
  const std::string file = d.dir + "/dome.step";
  exportResult(d.dir, options(ExportFormat::Step), file);
  const std::string text = slurp(file);
  EXPECT_NE(text.find("AUTOMOTIVE_DESIGN"), std::string::npos);  // AP214
  EXPECT_NE(text.find("SI_UNIT($,.METRE.)"), std::string::npos);
  EXPECT_NE(text.find("'shell'"), std::string::npos);
  const TopoDS_Shape shape = readStep(file);
  expectShellMatchesMesh(shape, d.mesh);
  EXPECT_EQ(test::temporaryFiles(d.dir), 0);
}

TEST(StepExport, UnitIsStatedAndCoordinatesAreNotRescaled) {
  const DomeFolder d = domeFolder("step_unit", 4);
  const std::string file = d.dir + "/dome_mm.stp";
  exportResult(d.dir, options(ExportFormat::Step, 0, false, "mm"), file);
  EXPECT_NE(slurp(file).find("SI_UNIT(.MILLI.,.METRE.)"), std::string::npos);
  const double mesh_area = triangleArea(d.mesh.V, d.mesh.F);
  // Read into millimetres: the numbers are the result's, now labelled mm.
  EXPECT_NEAR(area(readStep(file, "MM")), mesh_area, 1e-9 * mesh_area);
  // Read into metres: the reader honours the stated unit and scales by 1e-3 (area by 1e-6).
  EXPECT_NEAR(area(readStep(file, "M")), 1e-6 * mesh_area, 1e-15 * mesh_area);
}

TEST(StepExport, ThicknessGivesOneClosedValidSolidOfVolumeAreaTimesThickness) {
  const DomeFolder d = domeFolder("step_solid", 9);
  const double T = 0.08;
  const std::string file = d.dir + "/dome_solid.step";
  exportResult(d.dir, options(ExportFormat::Step, T), file);
  const TopoDS_Shape shape = readStep(file);
  EXPECT_TRUE(BRepCheck_Analyzer(shape).IsValid());
  ASSERT_EQ(count(shape, TopAbs_SOLID), 1);
  ASSERT_EQ(count(shape, TopAbs_SHELL), 1);
  TopExp_Explorer ex(shape, TopAbs_SHELL);
  EXPECT_TRUE(BRep_Tool::IsClosed(ex.Current()));
  const auto [one, two] = edgeUse(shape);
  EXPECT_EQ(one, 0);  // closed: every edge between two faces
  EXPECT_EQ(count(shape, TopAbs_FACE), 2 * d.mesh.F.rows() + 2 * static_cast<int>(d.mesh.boundary.size()));
  const double expected = triangleArea(d.mesh.V, d.mesh.F) * T;
  const double v = volume(shape);
  EXPECT_GT(v, 0);
  EXPECT_NEAR(v, expected, 0.01 * expected);
  std::printf("STEP solid: volume %.9g, area x T %.9g, relative difference %.2e\n", v, expected,
              std::abs(v - expected) / expected);
}

TEST(StepExport, ThickenedShellIsClosedAndOriented) {
  const auto m = makeDome(5);
  const ThickenedShell t = thickenShell(m.V, m.F, 0.1);
  // Every directed edge appears once and its reverse once: closed and consistently oriented.
  std::map<std::pair<int, int>, int> directed;
  for (Eigen::Index f = 0; f < t.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) ++directed[{t.F(f, c), t.F(f, (c + 1) % 3)}];
  for (const auto& [e, n] : directed) {
    EXPECT_EQ(n, 1);
    EXPECT_EQ(directed.count({e.second, e.first}), 1u);
  }
  // Divergence theorem: volume from the outward-oriented triangles is positive.
  double vol = 0;
  for (Eigen::Index f = 0; f < t.F.rows(); ++f)
    vol += t.V.row(t.F(f, 0)).dot(t.V.row(t.F(f, 1)).cross(t.V.row(t.F(f, 2)))) / 6.0;
  EXPECT_GT(vol, 0);
  // Skins are at distance T/2 along the unit normals.
  EXPECT_NEAR((t.V.row(0) - t.V.row(m.V.rows())).norm(), 0.1, 1e-14);
  // Thicker than the radius of curvature (R = 10): the inner skin turns inside out.
  EXPECT_THROW(thickenShell(m.V, m.F, 25.0), Error);
  EXPECT_THROW(thickenShell(m.V, m.F, 0.0), Error);
  EXPECT_THROW(thickenShell(m.V, m.F, -1.0), Error);
}

std::set<std::string> stepNames(const std::string& path, int* solids) {
  Handle(TDocStd_Document) doc;
  XCAFApp_Application::GetApplication()->NewDocument("MDTV-XCAF", doc);
  STEPCAFControl_Reader reader;
  reader.SetNameMode(true);
  Interface_Static::SetCVal("xstep.cascade.unit", "M");
  EXPECT_EQ(reader.ReadFile(path.c_str()), IFSelect_RetDone);
  EXPECT_TRUE(reader.Transfer(doc));
  Handle(XCAFDoc_ShapeTool) tool = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  std::set<std::string> names;
  *solids = 0;
  TDF_LabelSequence labels;
  tool->GetShapes(labels);
  for (int k = 1; k <= labels.Length(); ++k) {
    Handle(TDataStd_Name) name;
    if (labels(k).FindAttribute(TDataStd_Name::GetID(), name))
      names.insert(TCollection_AsciiString(name->Get()).ToCString());
    const TopoDS_Shape s = tool->GetShape(labels(k));
    if (s.ShapeType() == TopAbs_SOLID) ++*solids;
  }
  XCAFApp_Application::GetApplication()->Close(doc);
  return names;
}

TEST(StepExport, SpheresAreNamedSolidsBesideTheShell) {
  const DomeFolder d = domeFolder("step_spheres", 2, true);
  const std::string file = d.dir + "/dome_spheres.step";
  exportResult(d.dir, options(ExportFormat::Step, 0, true), file);
  int solids = 0;
  const std::set<std::string> names = stepNames(file, &solids);
  EXPECT_TRUE(names.count("shell"));
  EXPECT_TRUE(names.count("spheres"));
  for (int i = 0; i < d.mesh.V.rows(); ++i) EXPECT_TRUE(names.count("sphere_" + std::to_string(i))) << i;
  EXPECT_EQ(solids, d.mesh.V.rows());
  const TopoDS_Shape shape = readStep(file);
  EXPECT_TRUE(BRepCheck_Analyzer(shape).IsValid());
  EXPECT_EQ(count(shape, TopAbs_SOLID), d.mesh.V.rows());
  EXPECT_EQ(count(shape, TopAbs_SHELL), 1 + d.mesh.V.rows());
  // The spheres' total volume is that of the radii in spheres.csv.
  const ResultFolder r = readResultFolder(d.dir);
  double expected = 0, got = 0;
  for (Eigen::Index i = 0; i < r.sphere_radius.size(); ++i) expected += 4.0 / 3.0 * M_PI * std::pow(r.sphere_radius[i], 3);
  for (TopExp_Explorer ex(shape, TopAbs_SOLID); ex.More(); ex.Next()) got += volume(ex.Current());
  EXPECT_NEAR(got, expected, 1e-6 * expected);
}

TEST(IgesExport, DomeShellIsOneValidShellOfPlanarFaces) {
  const DomeFolder d = domeFolder("iges_shell", 9);
  const std::string file = d.dir + "/dome.iges";
  exportResult(d.dir, options(ExportFormat::Iges), file);
  const TopoDS_Shape shape = readIges(file);
  expectShellMatchesMesh(shape, d.mesh);
}

TEST(IgesExport, ThicknessGivesOneClosedValidSolid) {
  const DomeFolder d = domeFolder("iges_solid", 9);
  const double T = 0.08;
  const std::string file = d.dir + "/dome_solid.igs";
  exportResult(d.dir, options(ExportFormat::Iges, T), file);
  const TopoDS_Shape shape = readIges(file);
  EXPECT_TRUE(BRepCheck_Analyzer(shape).IsValid());
  ASSERT_EQ(count(shape, TopAbs_SOLID), 1);
  const double expected = triangleArea(d.mesh.V, d.mesh.F) * T;
  EXPECT_NEAR(volume(shape), expected, 0.01 * expected);
}

TEST(IgesExport, SpheresAreSolids) {
  const DomeFolder d = domeFolder("iges_spheres", 2, true);
  const std::string file = d.dir + "/dome_spheres.igs";
  exportResult(d.dir, options(ExportFormat::Iges, 0, true), file);
  const TopoDS_Shape shape = readIges(file);
  EXPECT_EQ(count(shape, TopAbs_SOLID), d.mesh.V.rows());
  EXPECT_TRUE(BRepCheck_Analyzer(shape).IsValid());
  // Names survive as IGES entity labels.
  Handle(TDocStd_Document) doc;
  XCAFApp_Application::GetApplication()->NewDocument("MDTV-XCAF", doc);
  IGESCAFControl_Reader reader;
  reader.SetNameMode(true);
  ASSERT_EQ(reader.ReadFile(file.c_str()), IFSelect_RetDone);
  ASSERT_TRUE(reader.Transfer(doc));
  Handle(XCAFDoc_ShapeTool) tool = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  std::set<std::string> names;  // on shapes and sub-shapes: IGES has no assemblies
  for (TDF_ChildIterator it(tool->Label(), Standard_True); it.More(); it.Next()) {
    Handle(TDataStd_Name) name;
    if (it.Value().FindAttribute(TDataStd_Name::GetID(), name))
      names.insert(TCollection_AsciiString(name->Get()).ToCString());
  }
  XCAFApp_Application::GetApplication()->Close(doc);
  EXPECT_TRUE(names.count("shell"));
  EXPECT_TRUE(names.count("spheres"));
  // OCCT's IGES reader does not hand the group members' names on, but they are in the file as
  // name properties (entity 406 form 15) of the sphere solids.
  const std::string text = slurp(file);
  for (int i = 0; i < d.mesh.V.rows(); ++i) {
    const std::string name = "sphere_" + std::to_string(i);
    EXPECT_NE(text.find(std::to_string(name.size()) + "H" + name + ";"), std::string::npos) << name;
  }
}

TEST(StepExport, LargerShellStaysOneValidShell) {
  // Export times of large shells are measured in bench/, not asserted here.
  const DomeFolder d = domeFolder("step_large", 30);
  ASSERT_GT(d.mesh.F.rows(), 5000);
  const std::string file = d.dir + "/dome_large.step";
  exportResult(d.dir, options(ExportFormat::Step), file);
  expectShellMatchesMesh(readStep(file), d.mesh);
}

TEST(StepExport, BadInputsGiveOneLineErrorsAndNoFile) {
  const DomeFolder d = domeFolder("step_bad", 3);
  const std::string out = d.dir + "/out.step";
  // Missing folder.
  EXPECT_THROW(exportResult(d.dir + "/nope", options(ExportFormat::Step), out), Error);
  // Unwritable path (folder does not exist).
  EXPECT_THROW(exportResult(d.dir, options(ExportFormat::Step), d.dir + "/missing/out.step"), Error);
  // --spheres without spheres.csv.
  EXPECT_THROW(exportResult(d.dir, options(ExportFormat::Step, 0, true), out), Error);
  // Wrong extension, bad thickness, thickness on a mesh format, bad unit.
  EXPECT_THROW(exportResult(d.dir, options(ExportFormat::Step), d.dir + "/out.iges"), Error);
  EXPECT_THROW(exportResult(d.dir, options(ExportFormat::Step, -1), out), Error);
  EXPECT_THROW(exportResult(d.dir, options(ExportFormat::Obj, 0.1), d.dir + "/out.obj"), Error);
  EXPECT_THROW(exportResult(d.dir, options(ExportFormat::Step, 0, false, "furlong"), out), Error);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(test::temporaryFiles(d.dir), 0);
  // Incomplete folders: each file missing in turn, and a vertex count that disagrees.
  for (const char* name : {"shell.obj", "vertices.csv", "edges.csv", "report.json"}) {
    const DomeFolder e = domeFolder(std::string("step_missing_") + name, 2);
    fs::remove(e.dir + "/" + name);
    try {
      exportResult(e.dir, options(ExportFormat::Step), e.dir + "/out.step");
      ADD_FAILURE() << "no error without " << name;
    } catch (const Error& err) {
      const std::string msg = err.what();
      EXPECT_EQ(msg.find('\n'), std::string::npos);
      if (std::string(name) != "shell.obj") EXPECT_NE(msg.find(name), std::string::npos) << msg;
    }
    EXPECT_FALSE(fs::exists(e.dir + "/out.step"));
  }
  {
    const DomeFolder e = domeFolder("step_inconsistent", 2);
    std::ofstream(e.dir + "/vertices.csv", std::ios::app) << "999,0,0,0,0,1,0.5,0.5,0,0,0,0\n";
    EXPECT_THROW(exportResult(e.dir, options(ExportFormat::Step), e.dir + "/out.step"), Error);
    EXPECT_FALSE(fs::exists(e.dir + "/out.step"));
  }
  {
    const DomeFolder e = domeFolder("step_truncated", 2);
    fs::resize_file(e.dir + "/edges.csv", fs::file_size(e.dir + "/edges.csv") / 2);
    EXPECT_THROW(exportResult(e.dir, options(ExportFormat::Step), e.dir + "/out.step"), Error);
  }
  // An earlier file of the same name survives a failed export.
  std::ofstream(out) << "earlier";
  EXPECT_THROW(exportResult(d.dir, options(ExportFormat::Step, 0, true), out), Error);
  EXPECT_EQ(slurp(out), "earlier");
}

TEST(ExportList, ParsesAndRejectsClearly) {
  const auto list = nlohmann::json::parse(
      R"([{"format": "step", "thickness": 0.1}, {"file": "s.dxf", "members": true}, {"format": "csv", "file": "f.csv"}])");
  const auto req = parseExportList(list, "mm");
  ASSERT_EQ(req.size(), 3u);
  EXPECT_EQ(req[0].file, "shell.step");
  EXPECT_EQ(req[0].options.unit, "mm");
  EXPECT_EQ(req[1].options.format, ExportFormat::Dxf);
  EXPECT_TRUE(req[1].options.members);
  EXPECT_THROW(parseExportList(nlohmann::json::parse(R"([{"format": "step", "colour": 1}])")), Error);
  EXPECT_THROW(parseExportList(nlohmann::json::parse(R"([{"format": "step", "thickness": "thick"}])")), Error);
  EXPECT_THROW(parseExportList(nlohmann::json::parse(R"([{"format": "obj", "spheres": true}])")), Error);
  EXPECT_THROW(parseExportList(nlohmann::json::parse(R"([{}])")), Error);
  EXPECT_THROW(parseExportList(nlohmann::json::parse(R"({"format": "step"})")), Error);
  try {
    parseExportList(nlohmann::json::parse(R"([{"format": "step"}, {"format": "stp", "colour": 1}])"));
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("export[1]"), std::string::npos) << e.what();
  }
  // runExports resolves files in the result folder.
  const DomeFolder d = domeFolder("export_list", 3);
  const auto written = runExports(d.dir, parseExportList(nlohmann::json::parse(
                                               R"([{"format": "obj"}, {"format": "csv", "file": "net.csv"}])")));
  ASSERT_EQ(written.size(), 3u);
  for (const auto& w : written) EXPECT_TRUE(fs::exists(w)) << w;
  EXPECT_TRUE(fs::exists(d.dir + "/net_members.csv"));
}

}  // namespace
}  // namespace ff
