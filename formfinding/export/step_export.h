#pragma once
// STEP (AP214) and IGES export of a shell through OpenCASCADE (XDE documents, so names survive).
//
// Geometry: one planar face per triangle, bounded by straight edges that are shared between
// neighbouring faces (built directly from the mesh's vertex/edge map, no sewing tolerance
// involved), all in ONE shell. With thickness > 0 the shell is replaced by one closed solid: the
// two skins x ± (thickness/2)·n (n = vertexNormals of mesh/mesh_geometry.h, so the result shell is the
// middle surface) and two triangles per boundary edge on the side, outward oriented (volume > 0).
// With spheres, the packing's spheres are solids "sphere_<id>" in an assembly "spheres" beside
// the shape "shell" (or "shell_solid").
// Before writing, the shape is checked with BRepCheck_Analyzer; an invalid shape is an error,
// never a file. Lengths are written unchanged and `unit` ("m", "mm", "cm", "ft", "in") is the
// unit stated in the file. Mesh preconditions: an oriented manifold (ResultFolder guarantees
// it), no zero-length edge or zero-area face (ff::Error naming it otherwise).
// IGES is written in B-rep mode (MSBO/shell entities 186/514), so shells and solids read back
// as such and not as loose trimmed surfaces.
//
// OCCT's data exchange settings are process-global; these functions serialise themselves with
// a mutex, so they may be called from several threads.
#include <string>

#include <Eigen/Core>

namespace ff {

struct ResultFolder;

// The triangles of the closed offset solid: vertices 0..#V-1 are x + (t/2)n, #V..2#V-1 are
// x − (t/2)n; faces are the top skin (mesh orientation), the bottom skin (reversed) and two
// side triangles per boundary edge; the result is a closed, consistently oriented manifold with
// outward normals. Throws ff::Error for thickness <= 0, a mesh without boundary (a closed
// surface has no side: export it without thickness), or a vertex whose normal is undefined.
struct ThickenedShell {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
};
ThickenedShell thickenShell(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, double thickness);

struct CadExportOptions {
  double thickness = 0;      // > 0: the closed solid instead of the shell
  bool spheres = false;      // needs result.has_spheres
  std::string unit = "m";
};

// Write result.positions / faces (and spheres) to `path` atomically. Throw ff::Error on invalid input, an
// invalid B-rep or a write failure (no file is left at `path` then).
void writeStep(const ResultFolder& result, const CadExportOptions& options, const std::string& path);
void writeIges(const ResultFolder& result, const CadExportOptions& options, const std::string& path);

}  // namespace ff
