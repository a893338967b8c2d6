#include "formfinding/export/dxf_export.h"

#include <algorithm>
#include <cmath>
#include <Eigen/Geometry>
#include <memory>

#include <dl_attributes.h>
#include <dl_codes.h>
#include <dl_dxf.h>
#include <dl_entities.h>
#include <dl_writer_ascii.h>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/error.h"
#include "formfinding/mesh/mesh_geometry.h"
#include "formfinding/io/result_folder_reader.h"
#include "formfinding/export/step_export.h"

namespace ff {

namespace {

int insUnits(const std::string& unit) {
  if (unit == "m") return 6;
  if (unit == "mm") return 4;
  if (unit == "cm") return 5;
  if (unit == "ft") return 2;
  if (unit == "in") return 1;
  throw Error("unknown length unit \"" + unit + "\": use m, mm, cm, ft or in");
}

DL_Attributes onLayer(const char* layer) { return DL_Attributes(layer, 256 /*BYLAYER*/, -1, "BYLAYER", 1.0); }

// DXF's arbitrary-axis algorithm: the object coordinate system of a planar entity with normal n.
void arbitraryAxes(const Eigen::Vector3d& n, Eigen::Vector3d& ax, Eigen::Vector3d& ay) {
  const double limit = 1.0 / 64.0;
  if (std::abs(n.x()) < limit && std::abs(n.y()) < limit)
    ax = Eigen::Vector3d::UnitY().cross(n).normalized();
  else
    ax = Eigen::Vector3d::UnitZ().cross(n).normalized();
  ay = n.cross(ax).normalized();
}

// dxflib leaves DL_Dxf's handle of the standard text style uninitialised (it sets it only for a
// style named "Standard", and ours is "standard"), and writeDimStyle writes it (group 340): the file
// would hold whatever the stack held. Value-initialising this wrapper, ZeroedDxf(), zero-fills the
// object before DL_Dxf's constructor runs, so that handle is always written as 0.
struct ZeroedDxf : DL_Dxf {};

void writeTables(DL_Dxf& dxf, DL_WriterA& dw, const std::string& unit, bool members, bool spheres,
                 long entities) {
  // dxflib's writeHeader() states $HANDSEED = FFFF, which a shell of more than ~30k triangles
  // exceeds (AutoCAD then asks to repair the file): write the same header with a seed above
  // every handle this file will use (one per entity plus the tables').
  dw.comment("formfind (dxflib)");
  dw.sectionHeader();
  dw.dxfString(9, "$ACADVER");
  dw.dxfString(1, "AC1015");
  dw.dxfString(9, "$HANDSEED");
  dw.dxfHex(5, static_cast<int>(std::max(0xFFFFL, 0x1000L + 2 * entities)));
  dw.dxfString(9, "$INSUNITS");
  dw.dxfInt(70, insUnits(unit));
  dw.dxfString(9, "$MEASUREMENT");
  dw.dxfInt(70, (unit == "ft" || unit == "in") ? 0 : 1);
  dw.sectionEnd();

  dw.sectionTables();
  dxf.writeVPort(dw);
  dw.tableLinetypes(3);
  dxf.writeLinetype(dw, DL_LinetypeData("BYBLOCK", "", 0, 0, 0.0));
  dxf.writeLinetype(dw, DL_LinetypeData("BYLAYER", "", 0, 0, 0.0));
  dxf.writeLinetype(dw, DL_LinetypeData("CONTINUOUS", "Solid line", 0, 0, 0.0));
  dw.tableEnd();
  dw.tableLayers(2 + (members ? 1 : 0) + (spheres ? 1 : 0));
  dxf.writeLayer(dw, DL_LayerData("0", 0), DL_Attributes("", 7, 0, "CONTINUOUS", 1.0));
  dxf.writeLayer(dw, DL_LayerData("SHELL", 0), DL_Attributes("", 8, 0, "CONTINUOUS", 1.0));  // grey
  if (members) dxf.writeLayer(dw, DL_LayerData("MEMBERS", 0), DL_Attributes("", 1, 0, "CONTINUOUS", 1.0));  // red
  if (spheres) dxf.writeLayer(dw, DL_LayerData("SPHERES", 0), DL_Attributes("", 5, 0, "CONTINUOUS", 1.0));  // blue
  dw.tableEnd();
  dw.tableStyle(1);
  dxf.writeStyle(dw, DL_StyleData("standard", 0, 2.5, 1.0, 0.0, 0, 2.5, "txt", ""));
  dw.tableEnd();
  dxf.writeView(dw);
  dxf.writeUcs(dw);
  dw.tableAppid(1);
  dxf.writeAppid(dw, "ACAD");
  dw.tableEnd();
  dxf.writeDimStyle(dw, 1, 1, 1, 1, 1);
  dxf.writeBlockRecord(dw);
  dw.tableEnd();
  dw.sectionEnd();

  dw.sectionBlocks();
  dxf.writeBlock(dw, DL_BlockData("*Model_Space", 0, 0.0, 0.0, 0.0));
  dxf.writeEndBlock(dw, "*Model_Space");
  dxf.writeBlock(dw, DL_BlockData("*Paper_Space", 0, 0.0, 0.0, 0.0));
  dxf.writeEndBlock(dw, "*Paper_Space");
  dxf.writeBlock(dw, DL_BlockData("*Paper_Space0", 0, 0.0, 0.0, 0.0));
  dxf.writeEndBlock(dw, "*Paper_Space0");
  dw.sectionEnd();
}

void writeEntities(DL_Dxf& dxf, DL_WriterA& dw, const ResultFolder& r, const DxfExportOptions& o) {
  const Eigen::MatrixX3d& V = r.positions;
  dw.sectionEntities();
  const DL_Attributes shell = onLayer("SHELL");
  for (int f = 0; f < r.numFaces(); ++f) {
    const int a = r.faces(f, 0), b = r.faces(f, 1), c = r.faces(f, 2);
    dxf.write3dFace(dw,
                    DL_3dFaceData(V(a, 0), V(a, 1), V(a, 2), V(b, 0), V(b, 1), V(b, 2), V(c, 0), V(c, 1), V(c, 2),
                                  V(c, 0), V(c, 1), V(c, 2)),
                    shell);
  }
  if (o.members) {
    const DL_Attributes layer = onLayer("MEMBERS");
    auto line = [&](int i, int j) {
      dxf.writeLine(dw, DL_LineData(V(i, 0), V(i, 1), V(i, 2), V(j, 0), V(j, 1), V(j, 2)), layer);
    };
    if (r.has_solve_data) {
      for (Eigen::Index e = 0; e < r.edges.rows(); ++e) line(r.edges(e, 0), r.edges(e, 1));
    } else {
      for (auto e : r.shell.edges()) {
        const auto h = r.shell.halfedge_handle(e, 0);
        line(r.shell.from_vertex_handle(h).idx(), r.shell.to_vertex_handle(h).idx());
      }
    }
  }
  if (o.spheres) {
    const Eigen::MatrixX3d N = vertexNormals(V, r.faces);
    const DL_Attributes layer = onLayer("SPHERES");
    for (Eigen::Index i = 0; i < r.sphere_radius.size(); ++i) {
      const Eigen::Vector3d n = N.row(i).transpose();
      Eigen::Vector3d ax, ay;
      arbitraryAxes(n, ax, ay);
      const Eigen::Vector3d p = r.sphere_center.row(i).transpose();
      dw.entity("CIRCLE");
      dw.dxfString(100, "AcDbEntity");
      dw.entityAttributes(layer);
      dw.dxfString(100, "AcDbCircle");
      dw.coord(10, p.dot(ax), p.dot(ay), p.dot(n));  // centre in the object coordinate system
      dw.dxfReal(40, r.sphere_radius[i]);
      dw.dxfReal(210, n.x());
      dw.dxfReal(220, n.y());
      dw.dxfReal(230, n.z());
    }
  }
  dw.sectionEnd();
}

}  // namespace

void writeDxf(const ResultFolder& result, const DxfExportOptions& options, const std::string& path) {
  insUnits(options.unit);
  if (options.spheres && !result.has_spheres)
    throw Error("--spheres needs spheres.csv in " + result.dir + ": run formfind pack on the shell first");
  writePathAtomically(
      path,
      [&](const std::string& tmp) {
        ZeroedDxf dxf = ZeroedDxf();
        std::unique_ptr<DL_WriterA> dw(dxf.out(tmp.c_str(), DL_Codes::AC1015));
        if (!dw) return false;
        const long entities = static_cast<long>(result.numFaces()) +
                              (options.members ? static_cast<long>(result.shell.n_edges()) : 0L) +
                              (options.spheres ? static_cast<long>(result.sphere_radius.size()) : 0L);
        if (entities > 0x3FFFFFFFL) throw Error("too many DXF entities for one file: export a coarser mesh");
        writeTables(dxf, *dw, options.unit, options.members, options.spheres, entities);
        writeEntities(dxf, *dw, result, options);
        dxf.writeObjects(*dw);
        dxf.writeObjectsEnd(*dw);
        dw->dxfEOF();
        dw->close();
        return !dw->openFailed();
      },
      "DXF file");
}

}  // namespace ff
