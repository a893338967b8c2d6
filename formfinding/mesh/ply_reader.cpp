#include "formfinding/mesh/ply_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <utility>
#include <vector>

#include "formfinding/base/format_number.h"
#include "formfinding/mesh/mesh_text.h"

namespace ff {

using namespace mesh_text;

namespace {

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool plyType(std::string_view name, PlyType& type) {
  static const std::pair<const char*, PlyType> names[] = {
      {"char", PlyType::Int8},     {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
      {"uint8", PlyType::UInt8},   {"short", PlyType::Int16},     {"int16", PlyType::Int16},
      {"ushort", PlyType::UInt16}, {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
      {"int32", PlyType::Int32},   {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
      {"float", PlyType::Float32}, {"float32", PlyType::Float32}, {"double", PlyType::Float64},
      {"float64", PlyType::Float64}};
  for (const auto& [n, t] : names)
    if (name == n) {
      type = t;
      return true;
    }
  return false;
}

bool isFloat(PlyType t) { return t == PlyType::Float32 || t == PlyType::Float64; }

size_t plySize(PlyType t) {
  switch (t) {
    case PlyType::Int8:
    case PlyType::UInt8: return 1;
    case PlyType::Int16:
    case PlyType::UInt16: return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 0;
}

enum class PlyFormat { Ascii, BinaryLittle, BinaryBig };

struct PlyProperty {
  std::string name;
  bool is_list = false;
  PlyType count_type = PlyType::UInt8;
  PlyType type = PlyType::Float32;
};

struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  size_t body_start = 0;  // offset of the first byte after "end_header\n"
  int body_line = 0;      // line number of the body's first line
};

// Where the soup's data sit among the header's elements.
struct PlyLayout {
  const PlyElement* vertex = nullptr;
  const PlyElement* face = nullptr;  // nullptr: no faces
  int xyz[3] = {-1, -1, -1};         // property indices of x, y, z in the vertex element
  int index_list = -1;               // property index of the face's index list
};

// Reads successive scalars of a PLY body, ascii or binary. Every value comes back as a double
// (exact for all PLY integer types).
class PlyBody {
 public:
  PlyBody(const std::string& path, const std::string& data, size_t start, int first_line, PlyFormat format)
      : path_(path), data_(data), pos_(start), line_(first_line), format_(format) {}

  // `element`, `index` and `count` describe the value for error messages (e.g. vertex 12 of 40).
  double read(PlyType type, const std::string& element, long long index, long long count) {
    if (format_ == PlyFormat::Ascii) return readAscii(type, element, index, count);
    const size_t n = plySize(type);
    if (pos_ + n > data_.size())
      fail(path_, 0, "truncated: the data ends in " + element + " " + std::to_string(index) + " of " +
                         std::to_string(count) + " that the header promises");
    unsigned char bytes[8];
    std::memcpy(bytes, data_.data() + pos_, n);
    pos_ += n;
    if (format_ == PlyFormat::BinaryBig) std::reverse(bytes, bytes + n);  // this code assumes a little-endian host
    switch (type) {
      case PlyType::Int8: return static_cast<double>(static_cast<int8_t>(bytes[0]));
      case PlyType::UInt8: return static_cast<double>(bytes[0]);
      case PlyType::Int16: { int16_t v; std::memcpy(&v, bytes, 2); return v; }
      case PlyType::UInt16: { uint16_t v; std::memcpy(&v, bytes, 2); return v; }
      case PlyType::Int32: { int32_t v; std::memcpy(&v, bytes, 4); return v; }
      case PlyType::UInt32: { uint32_t v; std::memcpy(&v, bytes, 4); return v; }
      case PlyType::Float32: { float v; std::memcpy(&v, bytes, 4); return static_cast<double>(v); }
      case PlyType::Float64: { double v; std::memcpy(&v, bytes, 8); return v; }
    }
    return 0;
  }
  int line() const { return format_ == PlyFormat::Ascii ? line_ : 0; }
  bool ascii() const { return format_ == PlyFormat::Ascii; }
  size_t remaining() const { return data_.size() - std::min(pos_, data_.size()); }
  // Ascii: moves on to the next line (each element instance is one line).
  void endInstance() {
    if (format_ != PlyFormat::Ascii) return;
    while (pos_ < data_.size() && data_[pos_] != '\n') {
      if (!isSpace(data_[pos_]))
        fail(path_, line_, "unexpected extra value '" + printable(std::string_view(data_).substr(pos_, 12)) +
                               "' at the end of the line");
      ++pos_;
    }
  }

 private:
  double readAscii(PlyType type, const std::string& element, long long index, long long count) {
    // Skip white space, counting lines.
    while (pos_ < data_.size() && (isSpace(data_[pos_]) || data_[pos_] == '\n')) {
      if (data_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= data_.size())
      fail(path_, line_, "truncated: the data ends in " + element + " " + std::to_string(index) + " of " +
                             std::to_string(count) + " that the header promises");
    size_t end = pos_;
    while (end < data_.size() && !isSpace(data_[end]) && data_[end] != '\n') ++end;
    const std::string_view token(data_.data() + pos_, end - pos_);
    pos_ = end;
    double value = 0;
    if (!parseDouble(token, value))
      fail(path_, line_, "'" + printable(token) + "' is not a number (in " + element + " " + std::to_string(index) + ")");
    if (!isFloat(type) && value != std::floor(value))
      fail(path_, line_, "'" + printable(token) + "' is not an integer (in " + element + " " + std::to_string(index) + ")");
    return value;
  }

  const std::string& path_;
  const std::string& data_;
  size_t pos_;
  int line_;
  PlyFormat format_;
};

// One "property <type> <name>" or "property list <count type> <type> <name>" line.
PlyProperty parsePlyProperty(const std::string& path, int line_number, std::string_view line,
                             const std::vector<std::string_view>& tokens) {
  PlyProperty p;
  if (tokens.size() == 5 && tokens[1] == "list") {
    p.is_list = true;
    if (!plyType(tokens[2], p.count_type) || !plyType(tokens[3], p.type))
      fail(path, line_number, "unknown PLY list type in '" + printable(line) + "'");
    if (isFloat(p.count_type)) fail(path, line_number, "a list count must have an integer type");
    p.name = std::string(tokens[4]);
  } else if (tokens.size() == 3) {
    if (!plyType(tokens[1], p.type)) fail(path, line_number, "unknown PLY type '" + printable(tokens[1]) + "'");
    p.name = std::string(tokens[2]);
  } else {
    fail(path, line_number, "expected 'property <type> <name>' or 'property list <type> <type> <name>'");
  }
  return p;
}

PlyFormat parsePlyFormat(const std::string& path, int line_number, const std::vector<std::string_view>& tokens) {
  if (tokens.size() < 2) fail(path, line_number, "incomplete 'format' line");
  if (tokens[1] == "ascii") return PlyFormat::Ascii;
  if (tokens[1] == "binary_little_endian") return PlyFormat::BinaryLittle;
  if (tokens[1] == "binary_big_endian") return PlyFormat::BinaryBig;
  fail(path, line_number, "unknown PLY format '" + printable(tokens[1]) + "'");
}

// The header, from "ply" to "end_header".
PlyHeader parsePlyHeader(const std::string& path, const std::string& data) {
  LineReader reader(data);
  std::string_view line;
  std::vector<std::string_view> tokens;
  if (!reader.next(line) || line != "ply") fail(path, 1, "not a PLY file (the first line must be 'ply')");
  PlyHeader header;
  bool have_format = false, have_end = false;
  while (!have_end && reader.next(line)) {
    tokenize(line, tokens);
    if (tokens.empty()) continue;
    const std::string_view key = tokens[0];
    if (key == "end_header") {
      have_end = true;
    } else if (key == "comment" || key == "obj_info") {
      continue;
    } else if (key == "format") {
      header.format = parsePlyFormat(path, reader.line(), tokens);
      have_format = true;
    } else if (key == "element") {
      long long count = 0;
      if (tokens.size() != 3 || !parseInteger(tokens[2], count) || count < 0)
        fail(path, reader.line(), "expected 'element <name> <count>'");
      header.elements.push_back({std::string(tokens[1]), count, {}});
    } else if (key == "property") {
      if (header.elements.empty()) fail(path, reader.line(), "'property' before any 'element'");
      header.elements.back().properties.push_back(parsePlyProperty(path, reader.line(), line, tokens));
    } else {
      fail(path, reader.line(), "unknown PLY header line '" + printable(line) + "'");
    }
  }
  if (!have_end) fail(path, 0, "the PLY header has no 'end_header'");
  if (!have_format) fail(path, 0, "the PLY header has no 'format' line");
  header.body_start = reader.position();
  header.body_line = reader.line() + 1;
  return header;
}

// Locates vertex x, y, z and the face index list.
PlyLayout locatePlyData(const std::string& path, const PlyHeader& header) {
  PlyLayout layout;
  for (const auto& e : header.elements) {
    if (e.name == "vertex") layout.vertex = &e;
    if (e.name == "face") layout.face = &e;
  }
  if (!layout.vertex) fail(path, 0, "the PLY header declares no 'vertex' element");
  const auto& vertex_properties = layout.vertex->properties;
  for (size_t i = 0; i < vertex_properties.size(); ++i) {
    const auto& p = vertex_properties[i];
    for (int c = 0; c < 3; ++c)
      if (p.name == std::string(1, static_cast<char>('x' + c))) {
        if (p.is_list) fail(path, 0, "vertex property " + p.name + " is a list");
        layout.xyz[c] = static_cast<int>(i);
      }
  }
  for (int c = 0; c < 3; ++c)
    if (layout.xyz[c] < 0) fail(path, 0, std::string("the vertex element has no property ") + static_cast<char>('x' + c));
  if (!layout.face) return layout;
  const auto& face_properties = layout.face->properties;
  for (size_t i = 0; i < face_properties.size(); ++i) {
    const auto& p = face_properties[i];
    if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) layout.index_list = static_cast<int>(i);
  }
  if (layout.index_list < 0) fail(path, 0, "the face element has no list property 'vertex_indices' or 'vertex_index'");
  if (isFloat(face_properties[static_cast<size_t>(layout.index_list)].type))
    fail(path, 0, "face vertex indices must have an integer type");
  return layout;
}

// Guards against absurd counts before allocating: every element instance takes some bytes.
void checkPlyCounts(const std::string& path, const PlyHeader& header, const PlyBody& body) {
  for (const auto& e : header.elements) {
    size_t min_bytes = 0;
    for (const auto& p : e.properties) min_bytes += body.ascii() ? 2 : plySize(p.is_list ? p.count_type : p.type);
    if (min_bytes > 0 && static_cast<unsigned long long>(e.count) > body.remaining() / min_bytes + 1)
      fail(path, 0, "truncated: the header promises " + std::to_string(e.count) + " " + e.name +
                        " elements, more than the file holds");
  }
}

// Reads list property `prop` of instance i of element e; the values go to `faces` when they are
// the face indices (`indices`), else they are skipped. Values are range-checked as doubles before
// any conversion to an integer type (an ascii file may hold 1e300 where an index belongs), and
// printed as the doubles they are.
void readPlyList(const std::string& path, PlyBody& body, const PlyElement& e, long long i, const PlyProperty& prop,
                 bool indices, long long num_vertices, Polygons polygons, std::vector<int>& faces) {
  const double count_value = body.read(prop.count_type, e.name, i, e.count);
  if (count_value < 0) fail(path, body.line(), "negative list length in " + e.name + " " + std::to_string(i));
  if (indices && (count_value < 3 || (count_value > 3 && polygons == Polygons::Refuse)))
    fail(path, body.line(), polygonMessage(i, count_value));
  if (count_value > static_cast<double>(body.remaining()))
    fail(path, body.line(), "truncated: " + e.name + " " + std::to_string(i) + " has a list of " +
                                exactNumber(count_value) + " values, more than the file holds");
  const long long count = static_cast<long long>(count_value);
  for (long long j = 0; j < count; ++j) {
    const double value = body.read(prop.type, e.name, i, e.count);
    if (!indices) continue;
    if (!(value >= 0 && value < static_cast<double>(num_vertices)))
      fail(path, body.line(), "face " + std::to_string(i) + " refers to vertex " + exactNumber(value) +
                                  " but the file has " + std::to_string(num_vertices) + " vertices");
    faces.push_back(static_cast<int>(value));
  }
  if (indices) fanLastPolygon(faces, static_cast<size_t>(count));
}

// Reads every element in header order, keeping the vertex coordinates and the face indices.
TriangleSoup readPlyBody(const std::string& path, const PlyHeader& header, const PlyLayout& layout, PlyBody& body,
                         Polygons polygons) {
  std::vector<double> coords;
  std::vector<int> faces;
  coords.reserve(static_cast<size_t>(3 * layout.vertex->count));
  if (layout.face) faces.reserve(static_cast<size_t>(3 * layout.face->count));
  for (const auto& e : header.elements) {
    const bool is_vertex = &e == layout.vertex, is_face = &e == layout.face;
    for (long long i = 0; i < e.count; ++i) {
      double p[3] = {0, 0, 0};
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const auto& prop = e.properties[k];
        if (prop.is_list) {
          const bool indices = is_face && static_cast<int>(k) == layout.index_list;
          readPlyList(path, body, e, i, prop, indices, layout.vertex->count, polygons, faces);
          continue;
        }
        const double value = body.read(prop.type, e.name, i, e.count);
        if (is_vertex)
          for (int c = 0; c < 3; ++c)
            if (static_cast<int>(k) == layout.xyz[c]) p[c] = value;
      }
      body.endInstance();
      if (is_vertex) {
        checkFinite(path, body.line(), p, i);
        coords.insert(coords.end(), p, p + 3);
      }
    }
  }
  return makeSoup(coords, faces);
}

}  // namespace

TriangleSoup readPly(const std::string& path, const std::string& data, Polygons polygons) {
  const PlyHeader header = parsePlyHeader(path, data);
  const PlyLayout layout = locatePlyData(path, header);
  PlyBody body(path, data, header.body_start, header.body_line, header.format);
  checkPlyCounts(path, header, body);
  return readPlyBody(path, header, layout, body, polygons);
}

}  // namespace ff
