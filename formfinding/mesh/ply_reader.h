#pragma once
// PLY (ascii, binary_little_endian, binary_big_endian): the "vertex" element's x, y, z of any
// numeric type (other properties and elements are read and skipped) and the "face" element's list
// "vertex_indices" or "vertex_index" (any integer count and index type; every face a triangle).
// Vertex and face order are kept; coordinates come back as doubles (exact for every PLY type).
//
// `data` is the whole file, `path` names it in messages. Throws ff::Error "PATH[:LINE]: ..." for a
// bad or incomplete header (no format, no end_header, unknown types, no vertex element or x/y/z,
// float face indices), a body shorter than the header promises, a value that is not a number (or
// not an integer where the type is one), extra values on an ascii line, a non-finite coordinate,
// a negative list length, a face with other than 3 vertices (with Polygons::Fan: fewer than 3;
// more are split into their fan), or an index out of range. List
// lengths and indices are range-checked as doubles before any conversion to an integer type.
#include <string>

#include "formfinding/mesh/triangle_soup.h"

namespace ff {

TriangleSoup readPly(const std::string& path, const std::string& data, Polygons polygons = Polygons::Refuse);

}  // namespace ff
