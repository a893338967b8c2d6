#pragma once
// OFF: a header "OFF" (or COFF, NOFF, CNOFF, STOFF: extra per-vertex values are ignored), then
// "#vertices #faces #edges" (on the header line or the next), the vertices ("x y z ...") and the
// faces ("3 a b c", 0-based). Comments (#) and blank lines are skipped. 4OFF and nOFF are not read.
//
// `data` is the whole file, `path` names it in messages. Throws ff::Error "PATH:LINE: ..." for a
// missing header or counts, counts larger than the file can hold, a truncated file, a coordinate
// that is not a finite number, a face with other than 3 vertices (with Polygons::Fan: fewer than
// 3; more are split into their fan), or an index out of range.
#include <string>

#include "formfinding/mesh/triangle_soup.h"

namespace ff {

TriangleSoup readOff(const std::string& path, const std::string& data, Polygons polygons = Polygons::Refuse);

}  // namespace ff
