#pragma once
// Mesh exports of a result folder: OBJ, PLY, STL (through ff::saveMesh / ff::savePly).
//
// Vertex and face order are the result's. OBJ and PLY are ASCII with %.17g (bitwise round
// trip); STL is binary and therefore float precision (vertices are welded again on reading).
// PLY of a solve folder carries per-vertex double properties weight, load, support (0/1),
// reaction_x, reaction_y, reaction_z (and radius when the folder has spheres); of a packing
// folder only radius. The file name's extension chooses the format and must be .obj, .ply or
// .stl. Written atomically; throws ff::Error on failure (no file left behind).
#include <string>

namespace ff {

struct ResultFolder;

void writeMeshExport(const ResultFolder& result, const std::string& path);

}  // namespace ff
