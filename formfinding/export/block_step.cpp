#include "formfinding/export/block_step.h"

#include <algorithm>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRep_Builder.hxx>
#include <GProp_GProps.hxx>
#include <Geom_Plane.hxx>
#include <IFSelect_ReturnStatus.hxx>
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
#include "formfinding/export/polygon_triangulation.h"
#include "formfinding/export/voussoirs.h"

namespace ff {

namespace {

gp_Pnt point(const Eigen::Vector3d& p) { return gp_Pnt(p.x(), p.y(), p.z()); }

// The blocks as solids with shared topology: a point is one vertex, a segment one edge, and a
// joint face that two blocks share (the same loop reversed) one face, used reversed by the second
// block, so that neighbouring solids touch on one face (the STEP writer still writes it per solid).
class BlockBrep {
 public:
  explicit BlockBrep(const Voussoirs& v) : v_(v), vertices_(v.points.size()) {}

  TopoDS_Solid solid(int b) {
    TopoDS_Shell shell;
    builder_.MakeShell(shell);
    for (const BlockFace& f : v_.blocks[b].faces) {
      if (f.kind != BlockFaceKind::Joint) {
        builder_.Add(shell, face(b, f));
        continue;
      }
      std::vector<int> key = f.loop, reversed(f.loop.rbegin(), f.loop.rend());
      std::rotate(key.begin(), std::min_element(key.begin(), key.end()), key.end());
      std::rotate(reversed.begin(), std::min_element(reversed.begin(), reversed.end()), reversed.end());
      auto other = joints_.find(reversed);
      if (other != joints_.end()) {
        builder_.Add(shell, other->second.Reversed());
      } else {
        const TopoDS_Face made = face(b, f);
        joints_.emplace(std::move(key), made);
        builder_.Add(shell, made);
      }
    }
    shell.Closed(true);
    TopoDS_Solid solid;
    builder_.MakeSolid(solid);
    builder_.Add(solid, shell);
    return solid;
  }

 private:
  const TopoDS_Vertex& vertex(int p) {
    if (vertices_[p].IsNull()) builder_.MakeVertex(vertices_[p], point(v_.points[p]), Precision::Confusion());
    return vertices_[p];
  }
  TopoDS_Edge edge(int b, int a, int c) {
    const int lo = std::min(a, c), hi = std::max(a, c);
    const std::uint64_t key = (static_cast<std::uint64_t>(lo) << 32) | static_cast<std::uint32_t>(hi);
    auto it = edges_.find(key);
    if (it == edges_.end()) {
      BRepBuilderAPI_MakeEdge make(vertex(lo), vertex(hi));
      if (!make.IsDone())
        throw Error("block " + std::to_string(b) + " (vertex " + std::to_string(v_.blocks[b].vertex) +
                    ") has an edge too short for CAD (OCCT's tolerance is 1e-7)");
      it = edges_.emplace(key, make.Edge()).first;
    }
    return a == lo ? it->second : TopoDS::Edge(it->second.Reversed());
  }
  // A planar face bounded by the loop, in the plane of its Newell normal through its centroid.
  TopoDS_Face face(int b, const BlockFace& f) {
    std::vector<Eigen::Vector3d> loop;
    for (int p : f.loop) loop.push_back(v_.points[p]);
    const Eigen::Vector3d n = newellNormal(loop);
    if (!(n.norm() > 0))
      throw Error("block " + std::to_string(b) + " (vertex " + std::to_string(v_.blocks[b].vertex) + ") has a " +
                  toString(f.kind) + " face without area");
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const auto& p : loop) centre += p;
    centre /= static_cast<double>(loop.size());
    const Eigen::Vector3d x = loop[1] - loop[0];
    Handle(Geom_Plane) plane =
        new Geom_Plane(gp_Ax3(point(centre), gp_Dir(n.x(), n.y(), n.z()), gp_Dir(x.x(), x.y(), x.z())));
    TopoDS_Wire wire;
    builder_.MakeWire(wire);
    for (size_t k = 0; k < f.loop.size(); ++k) builder_.Add(wire, edge(b, f.loop[k], f.loop[(k + 1) % f.loop.size()]));
    wire.Closed(true);
    TopoDS_Face face;
    builder_.MakeFace(face, plane, 10 * Precision::Confusion());
    builder_.Add(face, wire);
    return face;
  }

  const Voussoirs& v_;
  BRep_Builder builder_;
  std::vector<TopoDS_Vertex> vertices_;
  std::unordered_map<std::uint64_t, TopoDS_Edge> edges_;
  std::map<std::vector<int>, TopoDS_Face> joints_;
};

// Every block's solid, each checked by BRepCheck_Analyzer (geometric checks included) on its own:
// one analyzer over all of them would hold every sub-shape's result at once (5 GB at 1e4 blocks).
// With volumes: OCCT's volume of each.
std::vector<TopoDS_Solid> checkedSolids(const Voussoirs& v, BlockSolidCheck& check, bool volumes) {
  std::vector<TopoDS_Solid> solids;
  solids.reserve(v.blocks.size());
  BlockBrep brep(v);
  for (size_t b = 0; b < v.blocks.size(); ++b) {
    solids.push_back(brep.solid(static_cast<int>(b)));
    if (check.first_invalid < 0 && !BRepCheck_Analyzer(solids.back(), Standard_True).IsValid())
      check.first_invalid = static_cast<int>(b);
    if (volumes) {
      GProp_GProps props;
      BRepGProp::VolumeProperties(solids.back(), props);
      check.volumes.push_back(props.Mass());
    }
  }
  check.checked = static_cast<int>(solids.size());
  return solids;
}

// The XDE document: assembly "blocks" with one named component per block; closed on destruction.
class BlocksDocument {
 public:
  BlocksDocument(const std::vector<TopoDS_Solid>& solids, double metres_per_unit) {
    app_ = XCAFApp_Application::GetApplication();
    app_->NewDocument("MDTV-XCAF", doc_);
    XCAFDoc_DocumentTool::SetLengthUnit(doc_, metres_per_unit);
    Handle(XCAFDoc_ShapeTool) tool = XCAFDoc_DocumentTool::ShapeTool(doc_->Main());
    TDF_Label assembly = tool->NewShape();
    TDataStd_Name::Set(assembly, "blocks");
    for (size_t k = 0; k < solids.size(); ++k) {
      const std::string name = "block_" + std::to_string(k);
      TDF_Label solid = tool->AddShape(solids[k], false);
      TDataStd_Name::Set(solid, TCollection_ExtendedString(name.c_str()));
      TDF_Label component = tool->AddComponent(assembly, solid, TopLoc_Location());
      TDataStd_Name::Set(component, TCollection_ExtendedString(name.c_str()));
    }
    tool->UpdateAssemblies();
  }
  ~BlocksDocument() {
    if (!doc_.IsNull() && !app_.IsNull() && doc_->CanClose() == CDM_CCS_OK) app_->Close(doc_);
  }
  BlocksDocument(const BlocksDocument&) = delete;
  BlocksDocument& operator=(const BlocksDocument&) = delete;
  const Handle(TDocStd_Document)& doc() const { return doc_; }

 private:
  Handle(TDocStd_Application) app_;
  Handle(TDocStd_Document) doc_;
};

}  // namespace

BlockSolidCheck checkBlockSolids(const Voussoirs& blocks) {
  BlockSolidCheck check;
  try {
    checkedSolids(blocks, check, true);
  } catch (const Standard_Failure& e) {
    throw Error(std::string("OpenCASCADE cannot build the blocks: ") + e.GetMessageString());
  }
  return check;
}

void writeBlocksStep(const Voussoirs& blocks, const std::string& unit, const std::string& path) {
  const OcctUnit u = occtUnit(unit);
  std::lock_guard<std::mutex> lock(occtDataExchangeMutex());
  silenceOcct();
  try {
    BlockSolidCheck check;
    const std::vector<TopoDS_Solid> solids = checkedSolids(blocks, check, false);
    if (check.first_invalid >= 0)
      throw Error("OpenCASCADE finds block " + std::to_string(check.first_invalid) + " (vertex " +
                  std::to_string(blocks.blocks[check.first_invalid].vertex) +
                  ") an invalid solid (self-touching or degenerate faces): try another thickness");
    BlocksDocument document(solids, u.metres);
    OcctStaticParameters parameters;
    STEPControl_Controller::Init();
    parameters.set("write.step.schema", "AP214IS");
    parameters.set("write.step.unit", u.occt);
    parameters.set("xstep.cascade.unit", u.occt);
    parameters.set("write.step.product.name", "blocks");
    parameters.set("write.surfacecurve.mode", 0);  // planar faces: the 3D lines define the edges
    writePathAtomically(
        path,
        [&](const std::string& tmp) {
          STEPCAFControl_Writer writer;
          writer.SetNameMode(true);
          if (!writer.Transfer(document.doc(), STEPControl_AsIs)) return false;
          return writer.Write(tmp.c_str()) == IFSelect_RetDone;
        },
        "STEP file");
  } catch (const Standard_Failure& e) {
    throw Error(std::string("OpenCASCADE failed writing ") + path + ": " + e.GetMessageString());
  }
}

}  // namespace ff
