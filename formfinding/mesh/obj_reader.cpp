#include "formfinding/mesh/obj_reader.h"

#include <limits>
#include <string_view>
#include <vector>

#include "formfinding/mesh/mesh_text.h"

namespace ff {

using namespace mesh_text;

namespace {

bool isKnownObjKeyword(std::string_view k) {
  static const char* const known[] = {"vt",     "vn",    "vp",       "l",        "p",       "g",        "o",
                                      "s",      "usemtl", "mtllib",  "cstype",   "deg",     "bmat",     "step",
                                      "curv",   "curv2", "surf",     "parm",     "trim",    "hole",     "scrv",
                                      "sp",     "end",   "con",      "mg",       "bevel",   "c_interp", "d_interp",
                                      "lod",    "shadow_obj", "trace_obj", "ctech", "stech", "maplib", "usemap",
                                      "call",   "csh"};
  for (const char* s : known)
    if (k == s) return true;
  return false;
}

// The 0-based vertex of one corner token ("7", "7/1", "7//3", "-1") of face `face`, with `nv`
// vertices read so far.
int objCorner(const std::string& path, int line, std::string_view t, long long face, long long nv) {
  const size_t slash = t.find('/');
  const std::string_view index_text = slash == std::string_view::npos ? t : t.substr(0, slash);
  long long index = 0;
  if (!parseInteger(index_text, index)) fail(path, line, "'" + printable(t) + "' is not a vertex index");
  if (index == 0) fail(path, line, "vertex index 0 in face " + std::to_string(face) + " (OBJ indices start at 1)");
  if (index < 0) {
    if (index < -nv)  // (not -index > nv: -index overflows for the most negative long long)
      fail(path, line, "face " + std::to_string(face) + " has relative index " + std::to_string(index) +
                           " but only " + std::to_string(nv) + " vertices precede it");
    index = nv + index;
  } else {
    index -= 1;
  }
  if (index > std::numeric_limits<int>::max())
    fail(path, line, "face " + std::to_string(face) + " refers to vertex " + std::to_string(index + 1) +
                         ", which is too large");
  return static_cast<int>(index);
}

}  // namespace

TriangleSoup readObj(const std::string& path, const std::string& data, Polygons polygons) {
  std::vector<double> coords;
  std::vector<int> faces;
  std::vector<int> face_lines;
  std::vector<std::string_view> tokens;
  LineReader reader(data);
  std::string_view line;
  while (reader.next(line)) {
    // A trailing backslash continues a line in OBJ; we do not support that (rare).
    tokenize(stripComment(line), tokens);
    if (tokens.empty()) continue;
    const std::string_view key = tokens[0];
    if (key == "v") {
      if (tokens.size() < 4) fail(path, reader.line(), "a 'v' line needs 3 coordinates");
      double p[3];
      for (int c = 0; c < 3; ++c)
        if (!parseDouble(tokens[static_cast<size_t>(c + 1)], p[c]))
          fail(path, reader.line(), "'" + printable(tokens[static_cast<size_t>(c + 1)]) + "' is not a number");
      checkFinite(path, reader.line(), p, static_cast<long long>(coords.size() / 3));
      coords.insert(coords.end(), p, p + 3);
    } else if (key == "f") {
      const long long face = static_cast<long long>(faces.size() / 3);
      const size_t count = tokens.size() - 1;
      if (count < 3 || (count > 3 && polygons == Polygons::Refuse))
        fail(path, reader.line(), polygonMessage(face, static_cast<double>(count)));
      const long long nv = static_cast<long long>(coords.size() / 3);
      for (size_t c = 1; c <= count; ++c) faces.push_back(objCorner(path, reader.line(), tokens[c], face, nv));
      fanLastPolygon(faces, count);
      face_lines.insert(face_lines.end(), count - 2, reader.line());
    } else if (!isKnownObjKeyword(key)) {
      fail(path, reader.line(), "'" + printable(key) + "' is not an OBJ statement (is this an OBJ file?)");
    }
  }
  if (coords.empty()) fail(path, 0, "the file has no vertices ('v' lines)");
  checkFaceRange(path, faces, coords.size() / 3, &face_lines, true);
  return makeSoup(coords, faces);
}

}  // namespace ff
