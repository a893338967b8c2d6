#pragma once
// Wavefront OBJ: "v x y z" and "f a b c" lines (a, b, c as v, v/vt, v/vt/vn or v//vn; 1-based, or
// negative = relative to the last vertex so far); comments (#) and the other OBJ statements are
// ignored. Vertex and face order are kept; coordinates in double precision.
//
// `data` is the whole file, `path` names it in messages. Throws ff::Error "PATH:LINE: ..." for a
// statement that is not OBJ, a 'v' line without 3 numbers, a non-finite coordinate, a face with
// other than 3 vertices (triangulate first; with Polygons::Fan, one of more than 3 is split into
// its fan), an index that is not an integer, is 0, is out of range or (relative) reaches before the
// first vertex, or a file without vertices.
#include <string>

#include "formfinding/mesh/triangle_soup.h"

namespace ff {

TriangleSoup readObj(const std::string& path, const std::string& data, Polygons polygons = Polygons::Refuse);

}  // namespace ff
