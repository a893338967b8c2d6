#pragma once
// DXF (AutoCAD 2000, ASCII) export of a shell through dxflib.
//
//   layer SHELL    one 3DFACE per triangle (4th corner = 3rd), in mesh face order
//   layer MEMBERS  with members: one LINE per edge (edges.csv order; the mesh's edges for a
//                  packing folder); axial forces are not in the DXF, see the csv export
//   layer SPHERES  with spheres: one CIRCLE per vertex sphere, centred at the sphere centre in
//                  the plane through it normal to the shell (the vertex normal), radius = the
//                  sphere's; written with that extrusion direction (DXF's arbitrary-axis OCS)
//   with force_diagram (a solve folder): the force diagram in the plane z = 0 (io/result_force_diagram.h),
//   one LINE per edge, edges.csv order, on
//     FORCE_DIAGRAM  compression members (and members with both ends on supports),
//     FORCE_TENSION  tension members (the tension rule of report.json's count),
//     FORCE_CLOSING  the free chains' edges, whose duals end at the chain's dual point p_c (issue 14);
//   and on FORCE_POINTS one POINT per free chain at p_c with a TEXT label "p1", "p2", ... (report.json's
//   "free_edges" order). Lines run from the dual of the edge's inner face to the other end (p_c on a
//   chain edge); a line is as long as the edge's |l*| (plan units; force = l* x stress_scale).
// Coordinates are written with 16 decimals (dxflib's full precision); $INSUNITS states `unit`
// ("m" -> 6, "mm" -> 4, "cm" -> 5, "ft" -> 2, "in" -> 1), nothing is rescaled.
// Written to a temporary file and renamed; throws ff::Error (and leaves no file) on failure.
#include <string>

namespace ff {

struct ResultFolder;

struct DxfExportOptions {
  bool members = false;
  bool spheres = false;  // needs result.has_spheres
  bool force_diagram = false;  // needs a solve folder (weights)
  std::string unit = "m";
};

void writeDxf(const ResultFolder& result, const DxfExportOptions& options, const std::string& path);

}  // namespace ff
