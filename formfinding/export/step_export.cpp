#include "formfinding/export/step_export.h"

// OpenMesh (through result_folder_reader.h) before OCCT: OCCT defines a macro Handle(), which
// breaks OpenMesh templates that have a parameter of that name.
#include "formfinding/io/result_folder_reader.h"

#include <algorithm>
#include <cmath>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRepLib.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRep_Builder.hxx>
#include <GProp_GProps.hxx>
#include <Geom_Plane.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <IGESCAFControl_Writer.hxx>
#include <IGESControl_Controller.hxx>
#include <Precision.hxx>
#include <STEPCAFControl_Writer.hxx>
#include <STEPControl_Controller.hxx>
#include <Standard_Failure.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Solid.hxx>
#include <TopoDS_Vertex.hxx>
#include <TopoDS_Wire.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/error.h"
#include "formfinding/export/occt_exchange.h"
#include "formfinding/mesh/mesh_geometry.h"

namespace ff {

namespace {

gp_Pnt point(const Eigen::MatrixX3d& V, int i) { return gp_Pnt(V(i, 0), V(i, 1), V(i, 2)); }

// Shortest edge, for a tolerance check: OCCT's confusion tolerance is 1e-7 model units.
double shortestEdge(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  double m = std::numeric_limits<double>::infinity();
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) m = std::min(m, (V.row(F(f, c)) - V.row(F(f, (c + 1) % 3))).norm());
  return m;
}

// One shell of planar triangles with shared edges, from an oriented manifold triangle mesh.
TopoDS_Shell buildTriangleShell(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, bool closed) {
  const double tol = Precision::Confusion();
  const double shortest = shortestEdge(V, F);
  if (!(shortest > 100 * tol))
    throw Error("the shell has an edge of length " + std::to_string(shortest) +
                ", too short for CAD (OCCT's tolerance is 1e-7): scale the project unit (e.g. mm) or remesh");
  BRep_Builder builder;
  std::vector<TopoDS_Vertex> vertices(static_cast<size_t>(V.rows()));
  for (Eigen::Index i = 0; i < V.rows(); ++i) builder.MakeVertex(vertices[i], point(V, int(i)), tol);

  std::unordered_map<std::uint64_t, TopoDS_Edge> edges;
  edges.reserve(static_cast<size_t>(F.rows()) * 2);
  auto edgeFromTo = [&](int a, int b) -> TopoDS_Edge {
    const int lo = std::min(a, b), hi = std::max(a, b);
    const std::uint64_t key = (static_cast<std::uint64_t>(lo) << 32) | static_cast<std::uint32_t>(hi);
    auto it = edges.find(key);
    if (it == edges.end()) {
      BRepBuilderAPI_MakeEdge make(vertices[lo], vertices[hi]);
      if (!make.IsDone())
        throw Error("cannot build the CAD edge " + std::to_string(lo) + "-" + std::to_string(hi) +
                    " (coincident vertices?): repair the mesh");
      it = edges.emplace(key, make.Edge()).first;
    }
    return a == lo ? it->second : TopoDS::Edge(it->second.Reversed());
  };

  TopoDS_Shell shell;
  builder.MakeShell(shell);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    const gp_Pnt pa = point(V, a), pb = point(V, b), pc = point(V, c);
    const gp_Vec ab(pa, pb), ac(pa, pc);
    const gp_Vec n = ab.Crossed(ac);
    if (!(n.Magnitude() > tol * ab.Magnitude()))
      throw Error("triangle " + std::to_string(f) + " (" + std::to_string(a) + " " + std::to_string(b) + " " +
                  std::to_string(c) + ") has no area, so it has no plane: repair the mesh");
    Handle(Geom_Plane) plane = new Geom_Plane(gp_Ax3(pa, gp_Dir(n), gp_Dir(ab)));
    TopoDS_Wire wire;
    builder.MakeWire(wire);
    builder.Add(wire, edgeFromTo(a, b));
    builder.Add(wire, edgeFromTo(b, c));
    builder.Add(wire, edgeFromTo(c, a));
    wire.Closed(true);
    TopoDS_Face face;
    builder.MakeFace(face, plane, tol);
    builder.Add(face, wire);
    builder.Add(shell, face);
  }
  shell.Closed(closed);
  return shell;
}

void requireValid(const TopoDS_Shape& shape, const char* what) {
  BRepCheck_Analyzer check(shape, Standard_True, Standard_True);  // geometric checks, in parallel
  if (!check.IsValid())
    throw Error(std::string("OpenCASCADE finds the ") + what +
                " built from the mesh invalid (self-touching or degenerate triangles?): check the mesh");
}

struct CadShapes {
  TopoDS_Shape shell;  // a TopoDS_Shell or a TopoDS_Solid
  std::string shell_name;
  std::vector<TopoDS_Solid> spheres;
};

CadShapes buildShapes(const ResultFolder& result, const CadExportOptions& options) {
  CadShapes shapes;
  if (options.thickness > 0) {
    const ThickenedShell thick = thickenShell(result.positions, result.faces, options.thickness);
    TopoDS_Shell shell = buildTriangleShell(thick.V, thick.F, true);
    TopoDS_Solid solid;
    BRep_Builder builder;
    builder.MakeSolid(solid);
    builder.Add(solid, shell);
    GProp_GProps props;
    BRepGProp::VolumeProperties(solid, props);
    if (props.Mass() < 0) {
      // thickenShell orients outward; a negative volume means the offset folded over itself.
      throw Error("the offset solid of thickness " + std::to_string(options.thickness) +
                  " turns inside out (thickness larger than the curvature allows): use a smaller --thickness");
    }
    requireValid(solid, "offset solid");
    shapes.shell = solid;
    shapes.shell_name = "shell_solid";
  } else {
    TopoDS_Shell shell = buildTriangleShell(result.positions, result.faces, false);
    requireValid(shell, "shell");
    shapes.shell = shell;
    shapes.shell_name = "shell";
  }
  if (options.spheres) {
    if (!result.has_spheres)
      throw Error("--spheres needs spheres.csv in " + result.dir + ": run formfind pack on the shell first");
    shapes.spheres.reserve(static_cast<size_t>(result.sphere_radius.size()));
    for (Eigen::Index i = 0; i < result.sphere_radius.size(); ++i) {
      BRepPrimAPI_MakeSphere make(gp_Pnt(result.sphere_center(i, 0), result.sphere_center(i, 1),
                                         result.sphere_center(i, 2)),
                                  result.sphere_radius[i]);
      shapes.spheres.push_back(make.Solid());
    }
  }
  return shapes;
}

// An XDE document with the named shapes; closed on destruction.
class NamedDocument {
 public:
  NamedDocument(const CadShapes& shapes, double metres_per_unit) {
    app_ = XCAFApp_Application::GetApplication();
    app_->NewDocument("MDTV-XCAF", doc_);
    XCAFDoc_DocumentTool::SetLengthUnit(doc_, metres_per_unit);
    Handle(XCAFDoc_ShapeTool) tool = XCAFDoc_DocumentTool::ShapeTool(doc_->Main());
    TDF_Label shell = tool->AddShape(shapes.shell, false);
    TDataStd_Name::Set(shell, TCollection_ExtendedString(shapes.shell_name.c_str()));
    if (!shapes.spheres.empty()) {
      TDF_Label assembly = tool->NewShape();
      TDataStd_Name::Set(assembly, "spheres");
      for (size_t i = 0; i < shapes.spheres.size(); ++i) {
        const std::string name = "sphere_" + std::to_string(i);
        TDF_Label sphere = tool->AddShape(shapes.spheres[i], false);
        TDataStd_Name::Set(sphere, TCollection_ExtendedString(name.c_str()));
        TDF_Label component = tool->AddComponent(assembly, sphere, TopLoc_Location());
        TDataStd_Name::Set(component, TCollection_ExtendedString(name.c_str()));
      }
      tool->UpdateAssemblies();
    }
  }
  ~NamedDocument() {
    if (!doc_.IsNull() && !app_.IsNull() && doc_->CanClose() == CDM_CCS_OK) app_->Close(doc_);
  }
  NamedDocument(const NamedDocument&) = delete;
  NamedDocument& operator=(const NamedDocument&) = delete;
  const Handle(TDocStd_Document)& doc() const { return doc_; }

 private:
  Handle(TDocStd_Application) app_;
  Handle(TDocStd_Document) doc_;
};

}  // namespace

ThickenedShell thickenShell(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, double thickness) {
  if (!(thickness > 0) || !std::isfinite(thickness))
    throw Error("thickness " + std::to_string(thickness) + " must be a positive number");
  const Eigen::Index n = V.rows();
  const Eigen::MatrixX3d N = vertexNormals(V, F);
  ThickenedShell out;
  out.V.resize(2 * n, 3);
  out.V.topRows(n) = V + 0.5 * thickness * N;
  out.V.bottomRows(n) = V - 0.5 * thickness * N;

  // An offset too thick for the local curvature folds a skin over: some offset triangle turns
  // against its original. Refuse that rather than write a self-intersecting solid.
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Eigen::Vector3d normal = triangleNormal(a, b, c);
    for (const Eigen::Index o : {Eigen::Index(0), n}) {
      const Eigen::Vector3d A = out.V.row(F(f, 0) + o), B = out.V.row(F(f, 1) + o), C = out.V.row(F(f, 2) + o);
      if (!(triangleNormal(A, B, C).dot(normal) > 0))
        throw Error("thickness " + std::to_string(thickness) + " folds the " + (o == 0 ? "upper" : "lower") +
                    " skin over at triangle " + std::to_string(f) +
                    " (thicker than the curvature there allows): use a smaller --thickness");
    }
  }
  // Boundary edges: directed edges a->b of a face whose reverse b->a is in no face.
  std::unordered_map<std::uint64_t, int> directed;
  directed.reserve(static_cast<size_t>(F.rows()) * 3);
  auto key = [](int a, int b) { return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b); };
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) directed.emplace(key(F(f, c), F(f, (c + 1) % 3)), 1);
  std::vector<std::pair<int, int>> boundary;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = F(f, c), b = F(f, (c + 1) % 3);
      if (!directed.count(key(b, a))) boundary.emplace_back(a, b);
    }
  if (boundary.empty())
    throw Error("a closed surface has no side faces to thicken: export it without --thickness");

  const int ni = static_cast<int>(n);
  out.F.resize(2 * F.rows() + 2 * static_cast<Eigen::Index>(boundary.size()), 3);
  Eigen::Index k = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) out.F.row(k++) << F(f, 0), F(f, 1), F(f, 2);
  for (Eigen::Index f = 0; f < F.rows(); ++f) out.F.row(k++) << F(f, 0) + ni, F(f, 2) + ni, F(f, 1) + ni;
  for (const auto& [a, b] : boundary) {
    // The top skin runs a+ -> b+, the bottom b- -> a-; the side runs b+ -> a+ and a- -> b-.
    out.F.row(k++) << b, a, a + ni;
    out.F.row(k++) << b, a + ni, b + ni;
  }
  return out;
}

namespace {

// What writeStep and writeIges share: the unit, the data exchange lock, the shapes in a named
// document, OCCT parameters restored afterwards, the atomic write and OCCT failures as ff::Error.
// configure() initialises the format's controller and sets its parameters; write() transfers the
// document and writes it to tmp, returning false on failure.
void writeCad(const ResultFolder& result, const CadExportOptions& options, const std::string& path, const char* what,
              const std::function<void(OcctStaticParameters&, const OcctUnit&, const CadShapes&)>& configure,
              const std::function<bool(const NamedDocument&, const std::string& tmp)>& write) {
  const OcctUnit unit = occtUnit(options.unit);
  std::lock_guard<std::mutex> lock(occtDataExchangeMutex());
  silenceOcct();
  try {
    const CadShapes shapes = buildShapes(result, options);
    NamedDocument document(shapes, unit.metres);
    OcctStaticParameters parameters;
    configure(parameters, unit, shapes);
    writePathAtomically(path, [&](const std::string& tmp) { return write(document, tmp); }, what);
  } catch (const Standard_Failure& e) {
    throw Error(std::string("OpenCASCADE failed writing ") + path + ": " + e.GetMessageString());
  }
}

}  // namespace

void writeStep(const ResultFolder& result, const CadExportOptions& options, const std::string& path) {
  writeCad(
      result, options, path, "STEP file",
      [](OcctStaticParameters& parameters, const OcctUnit& unit, const CadShapes& shapes) {
        STEPControl_Controller::Init();
        parameters.set("write.step.schema", "AP214IS");
        parameters.set("write.step.unit", unit.occt);
        parameters.set("xstep.cascade.unit", unit.occt);
        parameters.set("write.step.product.name", shapes.shell_name.c_str());
        // No 2D pcurves: every face is a plane, the 3D lines define the edges exactly, and the
        // pcurves would double the file size and the time to write and read it.
        parameters.set("write.surfacecurve.mode", 0);
      },
      [](const NamedDocument& document, const std::string& tmp) {
        STEPCAFControl_Writer writer;
        writer.SetNameMode(true);
        if (!writer.Transfer(document.doc(), STEPControl_AsIs)) return false;
        return writer.Write(tmp.c_str()) == IFSelect_RetDone;
      });
}

void writeIges(const ResultFolder& result, const CadExportOptions& options, const std::string& path) {
  writeCad(
      result, options, path, "IGES file",
      [](OcctStaticParameters& parameters, const OcctUnit& unit, const CadShapes&) {
        IGESControl_Controller::Init();
        parameters.set("write.iges.brep.mode", 1);
        parameters.set("write.iges.unit", unit.occt);
        parameters.set("xstep.cascade.unit", unit.occt);
      },
      [](const NamedDocument& document, const std::string& tmp) {
        IGESCAFControl_Writer writer;
        writer.SetNameMode(true);
        if (!writer.Transfer(document.doc())) return false;
        return writer.Write(tmp.c_str()) == Standard_True;
      });
}

}  // namespace ff
