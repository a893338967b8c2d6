#pragma once
// Reading, checking and writing triangle meshes: OBJ, OFF, PLY (ascii and binary), STL (ascii and
// binary). Our own readers (not OpenMesh's, which silently drop non-manifold faces and may reorder
// vertices): vertex and face order are kept exactly, coordinates are read in double precision.
// One reader per format (obj_reader.h, off_reader.h, ply_reader.h, stl_reader.h, sharing
// mesh_text.h); the manifold checks are mesh_validation.h.
//
// Failure behaviour: every problem throws ff::Error with one line naming the file and the problem
// (with the line number for text formats) and ending with a hint on how to fix it.
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "formfinding/mesh/mesh.h"
#include "formfinding/mesh/mesh_validation.h"
#include "formfinding/mesh/triangle_soup.h"

namespace ff {

// File extensions readTriangleSoup/saveMesh understand (lower case, with the dot).
const std::vector<std::string>& supportedMeshExtensions();

// Reads a mesh file chosen by its extension (case-insensitive): .obj, .off, .ply, .stl.
// OBJ: "v" and "f" lines (v, v/vt, v/vt/vn, v//vn, negative indices); other lines ignored;
//      polygons with more than 3 vertices are an error (triangulate first), or with
//      Polygons::Fan (a target surface) split into their fans (triangle_soup.h), as in OFF and PLY.
// OFF: plain "OFF" header, triangles only (or fans).
// PLY: ascii, binary_little_endian, binary_big_endian; vertex x, y, z of any numeric type (other
//      properties skipped); face list "vertex_indices" or "vertex_index" (any count/index type).
// STL: ascii or binary; exactly equal coordinates are welded into one vertex, vertices numbered
//      by first appearance.
// Throws ff::Error for a missing, empty, truncated or malformed file, non-finite coordinates,
// face indices out of range, or an unknown extension. Does not check manifoldness
// (validateTriangles, mesh_validation.h, does).
TriangleSoup readTriangleSoup(const std::string& path, Polygons polygons = Polygons::Refuse);

// validateTriangles + buildMesh: vertex i and face f of the soup are vertex i and face f of the mesh.
TriMesh meshFromSoup(const TriangleSoup& soup);

// readTriangleSoup + meshFromSoup.
TriMesh loadMesh(const std::string& path);

// Writes the mesh by extension: .obj, .off, .ply (ascii), .stl (binary, float precision).
// Text formats use %.17g, so reading the file back gives bitwise-equal coordinates. Written
// atomically (writeFileAtomically). Throws ff::Error for an unknown extension or a write failure.
void saveMesh(const TriMesh& mesh, const std::string& path);

// Ascii PLY with extra per-vertex double properties (each vector of size #V; names must be
// valid PLY identifiers and not x, y, z). Throws ff::Error on a size or name mismatch.
void savePly(const TriMesh& mesh, const std::string& path,
             const std::vector<std::pair<std::string, Eigen::VectorXd>>& vertex_properties);

}  // namespace ff
