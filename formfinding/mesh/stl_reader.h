#pragma once
// STL, ascii ("solid ... facet normal ... outer loop / vertex x y z (3x) / endloop endfacet ...
// endsolid") or binary (80-byte header, uint32 count, 50 bytes per triangle, little endian). A file
// is ascii when it starts with "solid" and holds no NUL byte (some binary headers start with
// "solid" too). Exactly equal coordinates are welded into one vertex (-0 equals +0), vertices
// numbered by first appearance; facet normals are ignored.
//
// `data` is the whole file, `path` names it in messages. Throws ff::Error "PATH[:LINE]: ..." for
// misplaced or unknown ascii keywords, a loop with other than 3 vertices, a coordinate that is not
// a finite number, a truncated ascii file, or a binary file whose size disagrees with its count.
#include <string>

#include "formfinding/mesh/triangle_soup.h"

namespace ff {

TriangleSoup readStl(const std::string& path, const std::string& data);

}  // namespace ff
