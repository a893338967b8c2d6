// formfind blocks' library side on a solved dome written as a result folder: every block a valid
// OCCT solid whose volumes add up to the STEP solid of `export --thickness`, the STEP read back
// with its assembly and names, the DXF outlines, OBJ/PLY/CSV contents, and the bad inputs (one
// line, nothing written).
#include "formfinding/mesh/mesh.h"  // OpenMesh before OCCT (OCCT's Handle() macro)

#include <filesystem>
#include <functional>
#include <map>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <BRepGProp.hxx>
#include <GProp_GProps.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Interface_Static.hxx>
#include <STEPCAFControl_Reader.hxx>
#include <STEPControl_Reader.hxx>
#include <TCollection_AsciiString.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <dl_creationadapter.h>
#include <dl_dxf.h>

#include "formfinding/base/csv.h"
#include "formfinding/base/error.h"
#include "formfinding/base/json_file.h"
#include "formfinding/export/block_cut.h"
#include "formfinding/export/block_files.h"
#include "formfinding/export/block_step.h"
#include "formfinding/export/export.h"
#include "formfinding/io/result_folder.h"
#include "formfinding/io/result_folder_reader.h"
#include "formfinding/packing/tangency.h"
#include "formfinding/shell/self_supporting.h"
#include "support/disk_dome.h"
#include "support/test_files.h"

namespace ff {
namespace {

namespace fs = std::filesystem;

// A solved dome (flips, compression-only) in a result folder, once per test binary.
const std::string& domeFolder() {
  static const std::string dir = [] {
    const std::string d = fftest::freshTestDir("blocks_dome");
    writeResultFolder(d, solveSelfSupporting(fftest::diskDome(0.9, CompressionMethod::Flips)));
    return d;
  }();
  return dir;
}

BlockOptions thickness(double t) {
  BlockOptions o;
  o.thickness = t;
  return o;
}

double stepVolume(const std::string& path) {
  STEPControl_Reader reader;
  Interface_Static::SetCVal("xstep.cascade.unit", "M");
  EXPECT_EQ(reader.ReadFile(path.c_str()), IFSelect_RetDone) << path;
  reader.TransferRoots();
  GProp_GProps props;
  BRepGProp::VolumeProperties(reader.OneShape(), props);
  return props.Mass();
}

TEST(BlockFiles, SolidsAreValidAndFillTheExportedSolid) {
  const ResultFolder r = readResultFolder(domeFolder());
  const BlockCut cut = cutIntoBlocks(r, thickness(0.15));
  const BlockSolidCheck check = checkBlockSolids(cut.blocks);
  EXPECT_EQ(check.checked, static_cast<int>(cut.blocks.blocks.size()));
  EXPECT_EQ(check.first_invalid, -1);
  double occt = 0;
  for (size_t b = 0; b < check.volumes.size(); ++b) {
    EXPECT_NEAR(check.volumes[b], cut.blocks.blocks[b].volume, 1e-9 * cut.blocks.blocks[b].volume) << b;
    occt += check.volumes[b];
  }
  ExportOptions o;
  o.format = ExportFormat::Step;
  o.thickness = 0.15;
  const std::string solid = domeFolder() + "/solid.step";
  exportResult(domeFolder(), o, solid);
  const double exported = stepVolume(solid);
  EXPECT_NEAR(occt + cut.blocks.cut_volume, exported, 1e-6 * exported);
  EXPECT_NEAR(cut.blocks.shell_solid_volume, exported, 1e-9 * exported);
}

TEST(BlockFiles, PackingCellsOfAPackedFolder) {
  const ResultFolder solved = readResultFolder(domeFolder());
  const std::string dir = fftest::freshTestDir("blocks_packed");
  // A "packing" beside the solve: the shell itself with its mean tangent lengths as radii.
  fs::copy(domeFolder() + "/shell.obj", dir + "/packed.obj");
  for (const char* f : {"shell.obj", "vertices.csv", "edges.csv", "report.json"}) fs::copy(domeFolder() + "/" + f, dir + "/" + f);
  const TangencyMeasure t = measureTangency(solved.positions, solved.faces);
  {
    std::ofstream out(dir + "/spheres.csv");
    CsvWriter csv(out);
    csv.row("id", "x", "y", "z", "radius");
    for (int i = 0; i < solved.numVertices(); ++i)
      csv.row(i, solved.positions(i, 0), solved.positions(i, 1), solved.positions(i, 2), t.radius[i]);
  }
  BlockOptions o = thickness(0.1);
  o.cells = BlockCells::Packing;
  const BlockCut cut = cutIntoBlocks(readResultFolder(dir), o);
  EXPECT_EQ(cut.blocks.cells, BlockCells::Packing);
  EXPECT_EQ(checkBlockSolids(cut.blocks).first_invalid, -1);
  double sum = cut.blocks.cut_volume;
  for (const auto& b : cut.blocks.blocks) sum += b.volume;
  EXPECT_NEAR(sum, cut.blocks.shell_solid_volume, 1e-9 * sum);
}

struct OutlineCounter : DL_CreationAdapter {
  std::map<std::string, int> polylines;
  int vertices = 0;
  void addPolyline(const DL_PolylineData&) override { ++polylines[attributes.getLayer()]; }
  void addVertex(const DL_VertexData&) override { ++vertices; }
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(BlockFiles, TheFolderHoldsEveryFile) {
  const ResultFolder r = readResultFolder(domeFolder());
  BlockOptions o = thickness(0.15);
  o.density = 2.0;
  const BlockCut cut = cutIntoBlocks(r, o);
  const std::string out = fftest::freshTestDir("blocks_out") + "/cut";
  writeBlockFolder(out, cut, o, {domeFolder(), true, "m", 0.5});
  const size_t n = cut.blocks.blocks.size();
  for (const auto& name : blockFileNames()) EXPECT_TRUE(fs::is_regular_file(out + "/" + name)) << name;
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 6);

  const CsvTable csv = readCsv(out + "/blocks.csv");
  EXPECT_EQ(csv.header, (std::vector<std::string>{"block", "vertex", "volume", "mass", "top_area", "max_joint_angle_deg"}));
  ASSERT_EQ(csv.rows.size(), n);
  for (size_t b = 0; b < n; ++b) {
    EXPECT_EQ(csv.integer(b, 0), static_cast<long>(b));
    EXPECT_EQ(csv.integer(b, 1), cut.blocks.blocks[b].vertex);
    EXPECT_EQ(csv.number(b, 2), cut.blocks.blocks[b].volume);
    EXPECT_EQ(csv.number(b, 3), 2.0 * cut.blocks.blocks[b].volume);
  }
  const nlohmann::json report = readJsonFile(out + "/report.json");
  EXPECT_EQ(report["blocks"], n);
  EXPECT_EQ(report["cells"], "dual");
  EXPECT_EQ(report["joints"], cut.joints.count);
  EXPECT_LT(report["volume"]["relative_difference"].get<double>(), 1e-9);
  EXPECT_EQ(report["joint_angle_deg"]["over_friction"], cut.joints.over_friction);

  // OBJ: one object per block; PLY: the faces with their block ids.
  const std::string obj = slurp(out + "/blocks.obj");
  size_t objects = 0, faces = 0;
  for (size_t p = obj.find("\no block_"); p != std::string::npos; p = obj.find("\no block_", p + 1)) ++objects;
  for (const auto& b : cut.blocks.blocks) faces += b.faces.size();
  EXPECT_EQ(objects, n);
  EXPECT_NE(slurp(out + "/blocks.ply").find("element face " + std::to_string(faces) + "\n"), std::string::npos);

  // DXF: one closed outline per block on each surface, one per springer cut.
  OutlineCounter counter;
  DL_Dxf dxf;
  ASSERT_TRUE(dxf.in(out + "/blocks.dxf", &counter));
  EXPECT_EQ(counter.polylines["BLOCK_TOP"], static_cast<int>(n));
  EXPECT_EQ(counter.polylines["BLOCK_BOTTOM"], static_cast<int>(n));
  int springers = 0;
  for (const auto& b : cut.blocks.blocks) springers += b.springer ? 1 : 0;
  EXPECT_GE(counter.polylines["SUPPORT_CUT"], springers);

  // STEP: an assembly "blocks" of named solids.
  Handle(TDocStd_Document) doc;
  XCAFApp_Application::GetApplication()->NewDocument("MDTV-XCAF", doc);
  STEPCAFControl_Reader reader;
  reader.SetNameMode(true);
  ASSERT_EQ(reader.ReadFile((out + "/blocks.step").c_str()), IFSelect_RetDone);
  ASSERT_TRUE(reader.Transfer(doc));
  Handle(XCAFDoc_ShapeTool) tool = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  TDF_LabelSequence free_shapes, components;
  tool->GetFreeShapes(free_shapes);
  ASSERT_EQ(free_shapes.Length(), 1);
  EXPECT_TRUE(tool->IsAssembly(free_shapes(1)));
  Handle(TDataStd_Name) name;
  ASSERT_TRUE(free_shapes(1).FindAttribute(TDataStd_Name::GetID(), name));
  EXPECT_EQ(std::string(TCollection_AsciiString(name->Get()).ToCString()), "blocks");
  tool->GetComponents(free_shapes(1), components);
  EXPECT_EQ(components.Length(), static_cast<int>(n));
  std::set<std::string> names;
  for (int k = 1; k <= components.Length(); ++k) {
    TDF_Label solid;
    ASSERT_TRUE(tool->GetReferredShape(components(k), solid));
    EXPECT_EQ(tool->GetShape(solid).ShapeType(), TopAbs_SOLID);
    if (solid.FindAttribute(TDataStd_Name::GetID(), name)) names.insert(TCollection_AsciiString(name->Get()).ToCString());
  }
  EXPECT_EQ(names.size(), n);
  EXPECT_TRUE(names.count("block_0"));
  XCAFApp_Application::GetApplication()->Close(doc);
}

// Every bad input is one line and leaves the output folder as it was (here: absent).
void expectRefused(const std::function<void()>& call, const std::string& words) {
  try {
    call();
    ADD_FAILURE() << "accepted; expected: " << words;
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(words), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

TEST(BlockFiles, BadInputsAreOneLineAndWriteNothing) {
  const ResultFolder r = readResultFolder(domeFolder());
  const std::string out = fftest::freshTestDir("blocks_bad") + "/cut";
  auto cutTo = [&](const BlockOptions& o) {
    return [&r, o, out] { writeBlockFolder(out, cutIntoBlocks(r, o), o, {r.dir, true, "m", 0}); };
  };
  expectRefused(cutTo(thickness(0)), "thickness must be a positive number");
  expectRefused(cutTo(thickness(-0.1)), "thickness must be a positive number");
  expectRefused(cutTo(thickness(std::nan(""))), "thickness must be a positive number");
  expectRefused(cutTo(thickness(30)), "at vertex ");
  BlockOptions packing = thickness(0.1);
  packing.cells = BlockCells::Packing;
  expectRefused(cutTo(packing), "holds no packing");
  BlockOptions friction = thickness(0.1);
  friction.friction_deg = 95;
  expectRefused(cutTo(friction), "friction angle");
  expectRefused([] { parseBlockCells("voronoi"); }, "--cells voronoi");
  const std::string not_a_shell = fftest::freshTestDir("blocks_not_a_shell");
  expectRefused([&] { readResultFolder(not_a_shell); }, "has neither shell.obj");
  // A packing folder has no force diagram.
  const std::string pack = fftest::freshTestDir("blocks_pack_only");
  fs::copy(domeFolder() + "/shell.obj", pack + "/packed.obj");
  fs::copy(domeFolder() + "/report.json", pack + "/report.json");
  {
    std::ofstream out_csv(pack + "/spheres.csv");
    CsvWriter csv(out_csv);
    csv.row("id", "x", "y", "z", "radius");
    for (int i = 0; i < r.numVertices(); ++i) csv.row(i, r.positions(i, 0), r.positions(i, 1), r.positions(i, 2), 0.1);
  }
  const ResultFolder packed = readResultFolder(pack);
  expectRefused([&] { cutIntoBlocks(packed, thickness(0.1)); }, "is a packing folder");
  EXPECT_FALSE(fs::exists(out));
  // A failure while writing keeps an earlier cut as it was.
  const BlockOptions good = thickness(0.15);
  const BlockCut cut = cutIntoBlocks(r, good);
  writeBlockFolder(out, cut, good, {r.dir, true, "m", 0});
  const std::string before = slurp(out + "/blocks.csv");
  expectRefused([&] { writeBlockFolder(out, cut, good, {r.dir, true, "furlong", 0}); }, "unknown length unit");
  EXPECT_EQ(slurp(out + "/blocks.csv"), before);
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 6);
}

}  // namespace
}  // namespace ff
