#pragma once
// Reading, checking and writing triangle meshes: OBJ, OFF, PLY (ascii and binary), STL (ascii and
// binary). Our own readers (not OpenMesh's, which silently drop non-manifold faces and may reorder
// vertices): vertex and face order are kept exactly, coordinates are read in double precision.
//
// Failure behaviour: every problem throws ff::Error with one line naming the file and the problem
// (with the line number for text formats) and ending with a hint on how to fix it.
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "formfinding/mesh/mesh.h"

namespace ff {

// Raw arrays as read from a file: #V x 3 positions, #F x 3 0-based vertex indices, in file order.
struct TriangleSoup {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
};

// File extensions readTriangleSoup/saveMesh understand (lower case, with the dot).
const std::vector<std::string>& supportedMeshExtensions();

// Reads a mesh file chosen by its extension (case-insensitive): .obj, .off, .ply, .stl.
// OBJ: "v" and "f" lines (v, v/vt, v/vt/vn, v//vn, negative indices); other lines ignored;
//      polygons with more than 3 vertices are an error (triangulate first).
// OFF: plain "OFF" header, triangles only.
// PLY: ascii, binary_little_endian, binary_big_endian; vertex x, y, z of any numeric type (other
//      properties skipped); face list "vertex_indices" or "vertex_index" (any count/index type).
// STL: ascii or binary; exactly equal coordinates are welded into one vertex, vertices numbered
//      by first appearance.
// Throws ff::Error for a missing, empty, truncated or malformed file, non-finite coordinates,
// face indices out of range, or an unknown extension. Does not check manifoldness
// (validateTriangles does).
TriangleSoup readTriangleSoup(const std::string& path);

// Checks that the soup is an oriented 2-manifold triangle mesh (with or without boundary) that
// buildMesh accepts, in O(F log F). Throws ff::Error naming the first offending element for:
// no faces; index out of range; a vertex repeated in a face; a degenerate (zero-area) face;
// duplicate faces; a non-manifold edge (in more than 2 faces); inconsistent orientation (an edge
// used twice in the same direction); a non-manifold vertex (its faces form more than one fan);
// a vertex not used by any face.
void validateTriangles(const TriangleSoup& soup);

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
