#pragma once
// DXF (AutoCAD 2000, ASCII) export of a shell through dxflib.
//
//   layer SHELL    one 3DFACE per triangle (4th corner = 3rd), in mesh face order
//   layer MEMBERS  with members: one LINE per edge (edges.csv order; the mesh's edges for a
//                  packing folder); axial forces are not in the DXF, see the csv export
//   layer SPHERES  with spheres: one CIRCLE per vertex sphere, centred at the sphere centre in
//                  the plane through it normal to the shell (the vertex normal), radius = the
//                  sphere's; written with that extrusion direction (DXF's arbitrary-axis OCS)
// Coordinates are written with 16 decimals (dxflib's full precision); $INSUNITS states `unit`
// ("m" -> 6, "mm" -> 4, "cm" -> 5, "ft" -> 2, "in" -> 1), nothing is rescaled.
// Written to a temporary file and renamed; throws ff::Error (and leaves no file) on failure.
#include <string>

namespace ff {

struct ResultFolder;

struct DxfExportOptions {
  bool members = false;
  bool spheres = false;  // needs result.has_spheres
  std::string unit = "m";
};

void writeDxf(const ResultFolder& result, const DxfExportOptions& options, const std::string& path);

}  // namespace ff
