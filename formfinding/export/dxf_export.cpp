#include "formfinding/export/dxf_export.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <Eigen/Geometry>
#include <vector>

#include <dl_attributes.h>
#include <dl_dxf.h>
#include <dl_entities.h>
#include <dl_writer_ascii.h>

#include "formfinding/base/error.h"
#include "formfinding/export/dxf_document.h"
#include "formfinding/mesh/mesh_geometry.h"
#include "formfinding/io/result_folder_reader.h"
#include "formfinding/io/result_force_diagram.h"
#include "formfinding/export/step_export.h"

namespace ff {

namespace {

// DXF's arbitrary-axis algorithm: the object coordinate system of a planar entity with normal n.
void arbitraryAxes(const Eigen::Vector3d& n, Eigen::Vector3d& ax, Eigen::Vector3d& ay) {
  const double limit = 1.0 / 64.0;
  if (std::abs(n.x()) < limit && std::abs(n.y()) < limit)
    ax = Eigen::Vector3d::UnitY().cross(n).normalized();
  else
    ax = Eigen::Vector3d::UnitZ().cross(n).normalized();
  ay = n.cross(ax).normalized();
}

// The force diagram's layers (see the header), in the plane z = 0.
void writeForceDiagram(DL_Dxf& dxf, DL_WriterA& dw, const ResultForceDiagram& d) {
  const DL_Attributes compression = dxfOnLayer("FORCE_DIAGRAM"), tension = dxfOnLayer("FORCE_TENSION"),
                      closing = dxfOnLayer("FORCE_CLOSING"), points = dxfOnLayer("FORCE_POINTS");
  for (Eigen::Index e = 0; e < d.from.rows(); ++e)
    dxf.writeLine(dw, DL_LineData(d.from(e, 0), d.from(e, 1), 0, d.to(e, 0), d.to(e, 1), 0),
                  d.tension[e] ? tension : d.chain[e] >= 0 ? closing : compression);
  // Labels a tenth of the mean segment long, beside the point.
  const double text_height = d.from.rows() > 0 ? 0.1 * (d.to - d.from).rowwise().norm().mean() : 1.0;
  for (size_t c = 0; c < d.free_edges.size(); ++c) {
    const Eigen::Vector2d p = d.free_edges[c].dual_point;
    dxf.writePoint(dw, DL_PointData(p.x(), p.y(), 0), points);
    const std::string label = "p" + std::to_string(c + 1);
    dxf.writeText(dw,
                  DL_TextData(p.x() + text_height, p.y() + text_height, 0, 0, 0, 0, text_height, 1, 0, 0, 0, label,
                              "standard", 0),
                  points);
  }
}

void writeEntities(DL_Dxf& dxf, DL_WriterA& dw, const ResultFolder& r, const DxfExportOptions& o,
                   const ResultForceDiagram* force_diagram) {
  const Eigen::MatrixX3d& V = r.positions;
  dw.sectionEntities();
  const DL_Attributes shell = dxfOnLayer("SHELL");
  for (int f = 0; f < r.numFaces(); ++f) {
    const int a = r.faces(f, 0), b = r.faces(f, 1), c = r.faces(f, 2);
    dxf.write3dFace(dw,
                    DL_3dFaceData(V(a, 0), V(a, 1), V(a, 2), V(b, 0), V(b, 1), V(b, 2), V(c, 0), V(c, 1), V(c, 2),
                                  V(c, 0), V(c, 1), V(c, 2)),
                    shell);
  }
  if (o.members) {
    const DL_Attributes layer = dxfOnLayer("MEMBERS");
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
    const DL_Attributes layer = dxfOnLayer("SPHERES");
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
  if (force_diagram) writeForceDiagram(dxf, dw, *force_diagram);
  dw.sectionEnd();
}

}  // namespace

void writeDxf(const ResultFolder& result, const DxfExportOptions& options, const std::string& path) {
  dxfInsUnits(options.unit);
  if (options.spheres && !result.has_spheres)
    throw Error("--spheres needs spheres.csv in " + result.dir + ": run formfind pack on the shell first");
  if (options.force_diagram && !result.has_solve_data)
    throw Error("--force-diagram needs a solve folder: " + result.dir + " is a packing folder; export the solve's folder");
  std::optional<ResultForceDiagram> force_diagram;
  if (options.force_diagram) force_diagram = resultForceDiagram(result);
  const long entities = static_cast<long>(result.numFaces()) +
                        (options.members ? static_cast<long>(result.shell.n_edges()) : 0L) +
                        (options.spheres ? static_cast<long>(result.sphere_radius.size()) : 0L) +
                        (force_diagram ? static_cast<long>(force_diagram->from.rows() + 2 * force_diagram->free_edges.size())
                                       : 0L);
  if (entities > 0x3FFFFFFFL) throw Error("too many DXF entities for one file: export a coarser mesh");
  std::vector<DxfLayer> layers{{"SHELL", 8}};              // grey
  if (options.members) layers.push_back({"MEMBERS", 1});  // red
  if (options.spheres) layers.push_back({"SPHERES", 5});  // blue
  if (force_diagram)
    layers.insert(layers.end(), {{"FORCE_DIAGRAM", 3}, {"FORCE_TENSION", 1}, {"FORCE_CLOSING", 6}, {"FORCE_POINTS", 6}});
  writeDxfFile(path, options.unit, layers, entities, [&](DL_Dxf& dxf, DL_WriterA& dw) {
    writeEntities(dxf, dw, result, options, force_diagram ? &*force_diagram : nullptr);
  });
}

}  // namespace ff
