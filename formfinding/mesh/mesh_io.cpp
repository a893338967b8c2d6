#include "formfinding/mesh/mesh_io.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <string_view>
#include <unordered_map>

#include <Eigen/Geometry>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/error.h"
#include "formfinding/base/format_number.h"

namespace ff {

namespace {

const char* const kReadHint = " (check the file, or re-export it from the modelling program)";
const char* const kRepairHint = " (repair the mesh, e.g. in MeshLab)";

// ---------------------------------------------------------------------------------------------
// Small text helpers (locale-independent: std::from_chars / std::to_chars).

std::string printable(std::string_view token) {
  std::string out;
  for (char c : token.substr(0, 24)) out += (c >= 32 && c < 127) ? c : '?';
  if (token.size() > 24) out += "...";
  return out;
}

// The whole token must be a number. Accepts a leading '+'. inf/nan parse (and are rejected by
// the callers with a clearer message).
bool parseDouble(std::string_view s, double& value) {
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto result = std::from_chars(s.data(), s.data() + s.size(), value);
  return result.ec == std::errc() && result.ptr == s.data() + s.size();
}

bool parseInteger(std::string_view s, long long& value) {
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto result = std::from_chars(s.data(), s.data() + s.size(), value);
  return result.ec == std::errc() && result.ptr == s.data() + s.size();
}

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// Splits a line into whitespace-separated tokens (reusing `tokens`' storage).
void tokenize(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && isSpace(line[i])) ++i;
    size_t j = i;
    while (j < line.size() && !isSpace(line[j])) ++j;
    if (j > i) tokens.push_back(line.substr(i, j - i));
    i = j;
  }
}

std::string_view stripComment(std::string_view line) {
  const size_t hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

// Iterates over the lines of a buffer, without the line terminator; counts lines from 1.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = end + 1;
    ++line_;
    return true;
  }
  int line() const { return line_; }
  size_t position() const { return pos_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  int line_ = 0;
};

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::string extensionList() {
  std::string list;
  for (const auto& e : supportedMeshExtensions()) list += (list.empty() ? "" : ", ") + e;
  return list;
}

std::string readWholeFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw Error("cannot read mesh " + path + ": no such file (check the path)");
  if (std::filesystem::is_directory(path, ec))
    throw Error("cannot read mesh " + path + ": it is a folder, not a file (give the mesh file's path)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read mesh " + path + ": " + std::strerror(errno) + " (check the file's permissions)");
  std::string data;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw Error("cannot read mesh " + path + ": cannot determine its size");
  data.resize(static_cast<size_t>(size));
  in.seekg(0, std::ios::beg);
  if (size > 0 && !in.read(data.data(), size))
    throw Error("cannot read mesh " + path + ": read failed (" + std::strerror(errno) + ")");
  size_t first = 0;
  while (first < data.size() && (isSpace(data[first]) || data[first] == '\n')) ++first;
  if (first == data.size()) throw Error("cannot read mesh " + path + ": the file is empty" + kReadHint);
  return data;
}

// One-line error for a problem at a line of a text file (line <= 0: no line number).
[[noreturn]] void fail(const std::string& path, int line, const std::string& message) {
  std::string where = path;
  if (line > 0) where += ":" + std::to_string(line);
  throw Error(where + ": " + message + kReadHint);
}

// `count` is a double: a PLY list length is read as one and may be out of any integer's range.
std::string polygonMessage(long long face, double count) {
  if (count < 3)
    return "face " + std::to_string(face) + " has " + exactNumber(count) + " vertices: a face needs 3";
  return "face " + std::to_string(face) + " has " + exactNumber(count) +
         " vertices: only triangles are supported (triangulate it first)";
}

void checkFinite(const std::string& path, int line, const double (&p)[3], long long vertex) {
  for (double c : p)
    if (!std::isfinite(c))
      fail(path, line, "vertex " + std::to_string(vertex) + " has a non-finite coordinate (" +
                           (std::isnan(c) ? std::string("nan") : std::string("inf")) + ")");
}

TriangleSoup makeSoup(const std::vector<double>& coords, const std::vector<int>& faces) {
  TriangleSoup soup;
  soup.V.resize(static_cast<Eigen::Index>(coords.size() / 3), 3);
  for (Eigen::Index i = 0; i < soup.V.rows(); ++i)
    for (int c = 0; c < 3; ++c) soup.V(i, c) = coords[static_cast<size_t>(3 * i + c)];
  soup.F.resize(static_cast<Eigen::Index>(faces.size() / 3), 3);
  for (Eigen::Index f = 0; f < soup.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) soup.F(f, c) = faces[static_cast<size_t>(3 * f + c)];
  return soup;
}

// Checks that every face index is in [0, #V); `lines` (optional) gives each face's line.
void checkFaceRange(const std::string& path, const std::vector<int>& faces, size_t num_vertices,
                    const std::vector<int>* lines, bool one_based) {
  for (size_t i = 0; i < faces.size(); ++i) {
    if (faces[i] < 0 || static_cast<size_t>(faces[i]) >= num_vertices) {
      const long long shown = one_based ? static_cast<long long>(faces[i]) + 1 : faces[i];
      fail(path, lines ? (*lines)[i / 3] : 0,
           "face " + std::to_string(i / 3) + " refers to vertex " + std::to_string(shown) + " but the file has " +
               std::to_string(num_vertices) + " vertices" + (one_based ? " (OBJ indices start at 1)" : ""));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// OBJ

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

TriangleSoup readObj(const std::string& path, const std::string& data) {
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
      if (count != 3) fail(path, reader.line(), polygonMessage(face, static_cast<double>(count)));
      for (size_t c = 1; c <= 3; ++c) {
        std::string_view t = tokens[c];
        const size_t slash = t.find('/');
        const std::string_view index_text = slash == std::string_view::npos ? t : t.substr(0, slash);
        long long index = 0;
        if (!parseInteger(index_text, index))
          fail(path, reader.line(), "'" + printable(t) + "' is not a vertex index");
        const long long nv = static_cast<long long>(coords.size() / 3);
        if (index == 0) fail(path, reader.line(), "vertex index 0 in face " + std::to_string(face) + " (OBJ indices start at 1)");
        if (index < 0) {
          if (index < -nv)  // (not -index > nv: -index overflows for the most negative long long)
            fail(path, reader.line(), "face " + std::to_string(face) + " has relative index " + std::to_string(index) +
                                          " but only " + std::to_string(nv) + " vertices precede it");
          index = nv + index;
        } else {
          index -= 1;
        }
        if (index > std::numeric_limits<int>::max())
          fail(path, reader.line(), "face " + std::to_string(face) + " refers to vertex " + std::to_string(index + 1) +
                                        ", which is too large");
        faces.push_back(static_cast<int>(index));
      }
      face_lines.push_back(reader.line());
    } else if (!isKnownObjKeyword(key)) {
      fail(path, reader.line(), "'" + printable(key) + "' is not an OBJ statement (is this an OBJ file?)");
    }
  }
  if (coords.empty()) fail(path, 0, "the file has no vertices ('v' lines)");
  checkFaceRange(path, faces, coords.size() / 3, &face_lines, true);
  return makeSoup(coords, faces);
}

// ---------------------------------------------------------------------------------------------
// OFF

TriangleSoup readOff(const std::string& path, const std::string& data) {
  LineReader reader(data);
  std::string_view line;
  std::vector<std::string_view> tokens;
  // Next line with content; false at the end of the file.
  auto nextTokens = [&]() {
    while (reader.next(line)) {
      tokenize(stripComment(line), tokens);
      if (!tokens.empty()) return true;
    }
    return false;
  };
  if (!nextTokens()) fail(path, 0, "the file is empty");
  const std::string_view magic = tokens[0];
  if (magic != "OFF" && magic != "COFF" && magic != "NOFF" && magic != "CNOFF" && magic != "STOFF")
    fail(path, reader.line(),
         "'" + printable(magic) + "' is not an OFF header (the file must start with OFF; 4OFF and nOFF are not supported)");
  std::vector<std::string_view> counts(tokens.begin() + 1, tokens.end());
  if (counts.empty()) {
    if (!nextTokens()) fail(path, reader.line(), "the file ends before the vertex and face counts");
    counts = tokens;
  }
  long long nv = 0, nf = 0;
  if (counts.size() < 2 || !parseInteger(counts[0], nv) || !parseInteger(counts[1], nf) || nv < 0 || nf < 0)
    fail(path, reader.line(), "expected '#vertices #faces #edges' after the OFF header");
  if (nv > static_cast<long long>(data.size()) || nf > static_cast<long long>(data.size()))
    fail(path, reader.line(),
         "the header promises " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
             " faces, more than the file can hold (truncated?)");
  std::vector<double> coords;
  coords.reserve(static_cast<size_t>(3 * nv));
  for (long long i = 0; i < nv; ++i) {
    if (!nextTokens())
      fail(path, reader.line(), "the file ends after " + std::to_string(i) + " of " + std::to_string(nv) +
                                    " vertices (truncated?)");
    if (tokens.size() < 3) fail(path, reader.line(), "vertex " + std::to_string(i) + " needs 3 coordinates");
    double p[3];
    for (int c = 0; c < 3; ++c)
      if (!parseDouble(tokens[static_cast<size_t>(c)], p[c]))
        fail(path, reader.line(), "'" + printable(tokens[static_cast<size_t>(c)]) + "' is not a number");
    checkFinite(path, reader.line(), p, i);
    coords.insert(coords.end(), p, p + 3);
  }
  std::vector<int> faces;
  faces.reserve(static_cast<size_t>(3 * nf));
  for (long long f = 0; f < nf; ++f) {
    if (!nextTokens())
      fail(path, reader.line(), "the file ends after " + std::to_string(f) + " of " + std::to_string(nf) +
                                    " faces (truncated?)");
    long long count = 0;
    if (!parseInteger(tokens[0], count) || count < 0)
      fail(path, reader.line(), "'" + printable(tokens[0]) + "' is not a vertex count of face " + std::to_string(f));
    if (count != 3) fail(path, reader.line(), polygonMessage(f, static_cast<double>(count)));
    if (tokens.size() < 4) fail(path, reader.line(), "face " + std::to_string(f) + " lists fewer than 3 vertices");
    for (size_t c = 1; c <= 3; ++c) {
      long long index = 0;
      if (!parseInteger(tokens[c], index))
        fail(path, reader.line(), "'" + printable(tokens[c]) + "' is not a vertex index");
      if (index < 0 || index >= nv)
        fail(path, reader.line(), "face " + std::to_string(f) + " refers to vertex " + std::to_string(index) +
                                      " but the file has " + std::to_string(nv) + " vertices");
      faces.push_back(static_cast<int>(index));
    }
  }
  return makeSoup(coords, faces);
}

// ---------------------------------------------------------------------------------------------
// PLY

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

// Reads successive scalars of a PLY body, ascii or binary. Every value comes back as a double
// (exact for all PLY integer types).
class PlyBody {
 public:
  enum class Format { Ascii, BinaryLittle, BinaryBig };
  PlyBody(const std::string& path, const std::string& data, size_t start, int first_line, Format format)
      : path_(path), data_(data), pos_(start), line_(first_line), format_(format) {}

  // `what` describes the value for error messages (e.g. "property x of vertex 12").
  double read(PlyType type, const std::string& element, long long index, long long count) {
    if (format_ == Format::Ascii) return readAscii(type, element, index, count);
    const size_t n = plySize(type);
    if (pos_ + n > data_.size())
      fail(path_, 0, "truncated: the data ends in " + element + " " + std::to_string(index) + " of " +
                         std::to_string(count) + " that the header promises");
    unsigned char bytes[8];
    std::memcpy(bytes, data_.data() + pos_, n);
    pos_ += n;
    if (format_ == Format::BinaryBig) std::reverse(bytes, bytes + n);  // this code assumes a little-endian host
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
  int line() const { return format_ == Format::Ascii ? line_ : 0; }
  bool ascii() const { return format_ == Format::Ascii; }
  size_t remaining() const { return data_.size() - std::min(pos_, data_.size()); }
  // Ascii: moves on to the next line (each element instance is one line).
  void endInstance() {
    if (format_ != Format::Ascii) return;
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
    if (type != PlyType::Float32 && type != PlyType::Float64 && value != std::floor(value))
      fail(path_, line_, "'" + printable(token) + "' is not an integer (in " + element + " " + std::to_string(index) + ")");
    return value;
  }

  const std::string& path_;
  const std::string& data_;
  size_t pos_;
  int line_;
  Format format_;
};

TriangleSoup readPly(const std::string& path, const std::string& data) {
  LineReader reader(data);
  std::string_view line;
  std::vector<std::string_view> tokens;
  if (!reader.next(line) || line != "ply") fail(path, 1, "not a PLY file (the first line must be 'ply')");
  PlyBody::Format format = PlyBody::Format::Ascii;
  bool have_format = false, have_end = false;
  std::vector<PlyElement> elements;
  while (reader.next(line)) {
    tokenize(line, tokens);
    if (tokens.empty()) continue;
    const std::string_view key = tokens[0];
    if (key == "end_header") {
      have_end = true;
      break;
    } else if (key == "comment" || key == "obj_info") {
      continue;
    } else if (key == "format") {
      if (tokens.size() < 2) fail(path, reader.line(), "incomplete 'format' line");
      if (tokens[1] == "ascii") format = PlyBody::Format::Ascii;
      else if (tokens[1] == "binary_little_endian") format = PlyBody::Format::BinaryLittle;
      else if (tokens[1] == "binary_big_endian") format = PlyBody::Format::BinaryBig;
      else fail(path, reader.line(), "unknown PLY format '" + printable(tokens[1]) + "'");
      have_format = true;
    } else if (key == "element") {
      long long count = 0;
      if (tokens.size() != 3 || !parseInteger(tokens[2], count) || count < 0)
        fail(path, reader.line(), "expected 'element <name> <count>'");
      elements.push_back({std::string(tokens[1]), count, {}});
    } else if (key == "property") {
      if (elements.empty()) fail(path, reader.line(), "'property' before any 'element'");
      PlyProperty p;
      if (tokens.size() == 5 && tokens[1] == "list") {
        p.is_list = true;
        if (!plyType(tokens[2], p.count_type) || !plyType(tokens[3], p.type))
          fail(path, reader.line(), "unknown PLY list type in '" + printable(line) + "'");
        if (p.count_type == PlyType::Float32 || p.count_type == PlyType::Float64)
          fail(path, reader.line(), "a list count must have an integer type");
        p.name = std::string(tokens[4]);
      } else if (tokens.size() == 3) {
        if (!plyType(tokens[1], p.type)) fail(path, reader.line(), "unknown PLY type '" + printable(tokens[1]) + "'");
        p.name = std::string(tokens[2]);
      } else {
        fail(path, reader.line(), "expected 'property <type> <name>' or 'property list <type> <type> <name>'");
      }
      elements.back().properties.push_back(p);
    } else {
      fail(path, reader.line(), "unknown PLY header line '" + printable(line) + "'");
    }
  }
  if (!have_end) fail(path, 0, "the PLY header has no 'end_header'");
  if (!have_format) fail(path, 0, "the PLY header has no 'format' line");

  // Locate vertex x, y, z and the face index list.
  const PlyElement* vertex = nullptr;
  const PlyElement* face = nullptr;
  for (const auto& e : elements) {
    if (e.name == "vertex") vertex = &e;
    if (e.name == "face") face = &e;
  }
  if (!vertex) fail(path, 0, "the PLY header declares no 'vertex' element");
  int xyz[3] = {-1, -1, -1};
  for (size_t i = 0; i < vertex->properties.size(); ++i) {
    const auto& p = vertex->properties[i];
    for (int c = 0; c < 3; ++c)
      if (p.name == std::string(1, static_cast<char>('x' + c))) {
        if (p.is_list) fail(path, 0, "vertex property " + p.name + " is a list");
        xyz[c] = static_cast<int>(i);
      }
  }
  for (int c = 0; c < 3; ++c)
    if (xyz[c] < 0) fail(path, 0, std::string("the vertex element has no property ") + static_cast<char>('x' + c));
  int index_list = -1;
  if (face) {
    for (size_t i = 0; i < face->properties.size(); ++i) {
      const auto& p = face->properties[i];
      if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) index_list = static_cast<int>(i);
    }
    if (index_list < 0) fail(path, 0, "the face element has no list property 'vertex_indices' or 'vertex_index'");
    if (face->properties[static_cast<size_t>(index_list)].type == PlyType::Float32 ||
        face->properties[static_cast<size_t>(index_list)].type == PlyType::Float64)
      fail(path, 0, "face vertex indices must have an integer type");
  }

  PlyBody body(path, data, reader.position(), reader.line() + 1, format);
  // Guard against absurd counts before allocating.
  for (const auto& e : elements) {
    size_t min_bytes = 0;
    for (const auto& p : e.properties) min_bytes += body.ascii() ? 2 : plySize(p.is_list ? p.count_type : p.type);
    if (min_bytes > 0 && static_cast<unsigned long long>(e.count) > body.remaining() / min_bytes + 1)
      fail(path, 0, "truncated: the header promises " + std::to_string(e.count) + " " + e.name +
                        " elements, more than the file holds");
  }
  std::vector<double> coords;
  std::vector<int> faces;
  coords.reserve(static_cast<size_t>(3 * vertex->count));
  if (face) faces.reserve(static_cast<size_t>(3 * face->count));
  for (const auto& e : elements) {
    const bool is_vertex = &e == vertex, is_face = &e == face;
    for (long long i = 0; i < e.count; ++i) {
      double p[3] = {0, 0, 0};
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const auto& prop = e.properties[k];
        if (!prop.is_list) {
          const double value = body.read(prop.type, e.name, i, e.count);
          if (is_vertex)
            for (int c = 0; c < 3; ++c)
              if (static_cast<int>(k) == xyz[c]) p[c] = value;
          continue;
        }
        // Values are range-checked as doubles before any conversion to an integer type (an ASCII
        // file may hold 1e300 where an index belongs), and printed as the doubles they are.
        const double count_value = body.read(prop.count_type, e.name, i, e.count);
        if (count_value < 0) fail(path, body.line(), "negative list length in " + e.name + " " + std::to_string(i));
        const bool indices = is_face && static_cast<int>(k) == index_list;
        if (indices && count_value != 3) fail(path, body.line(), polygonMessage(i, count_value));
        if (count_value > static_cast<double>(body.remaining()))
          fail(path, body.line(), "truncated: " + e.name + " " + std::to_string(i) + " has a list of " +
                                      exactNumber(count_value) + " values, more than the file holds");
        const long long count = static_cast<long long>(count_value);
        for (long long j = 0; j < count; ++j) {
          const double value = body.read(prop.type, e.name, i, e.count);
          if (indices) {
            if (!(value >= 0 && value < static_cast<double>(vertex->count)))
              fail(path, body.line(), "face " + std::to_string(i) + " refers to vertex " + exactNumber(value) +
                                          " but the file has " + std::to_string(vertex->count) + " vertices");
            faces.push_back(static_cast<int>(value));
          }
        }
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

// ---------------------------------------------------------------------------------------------
// STL

struct PointKey {
  double x, y, z;
  bool operator==(const PointKey& o) const { return x == o.x && y == o.y && z == o.z; }
};

struct PointKeyHash {
  size_t operator()(const PointKey& k) const {
    auto bits = [](double d) {
      if (d == 0) d = 0;  // -0 and +0 are equal: same hash
      uint64_t u;
      std::memcpy(&u, &d, 8);
      return u;
    };
    uint64_t h = bits(k.x) * 0x9E3779B97F4A7C15ull;
    h ^= bits(k.y) + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
    h ^= bits(k.z) + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
    return static_cast<size_t>(h ^ (h >> 31));
  }
};

// Welds exactly equal points; vertices numbered by first appearance.
class Welder {
 public:
  explicit Welder(size_t expected_points) { map_.reserve(expected_points / 4 + 16); }
  int add(const double (&p)[3]) {
    const PointKey key{p[0] == 0 ? 0.0 : p[0], p[1] == 0 ? 0.0 : p[1], p[2] == 0 ? 0.0 : p[2]};
    const auto [it, inserted] = map_.emplace(key, static_cast<int>(coords.size() / 3));
    if (inserted) coords.insert(coords.end(), p, p + 3);
    return it->second;
  }
  std::vector<double> coords;

 private:
  std::unordered_map<PointKey, int, PointKeyHash> map_;
};

TriangleSoup readStlBinary(const std::string& path, const std::string& data) {
  if (data.size() < 84)
    fail(path, 0, "too short for a binary STL (" + std::to_string(data.size()) +
                      " bytes) and it does not start with 'solid' (ascii STL)");
  uint32_t n = 0;
  std::memcpy(&n, data.data() + 80, 4);
  const unsigned long long expected = 84ull + 50ull * n;
  if (data.size() != expected)
    fail(path, 0, "binary STL header says " + std::to_string(n) + " triangles (" + std::to_string(expected) +
                      " bytes) but the file has " + std::to_string(data.size()) + " bytes (truncated, or not an STL)");
  Welder welder(3ull * n);
  std::vector<int> faces;
  faces.reserve(3ull * n);
  for (uint32_t f = 0; f < n; ++f) {
    const char* rec = data.data() + 84 + 50ull * f;
    for (int c = 0; c < 3; ++c) {
      float q[3];
      std::memcpy(q, rec + 12 + 12 * c, 12);
      const double p[3] = {q[0], q[1], q[2]};
      checkFinite(path, 0, p, static_cast<long long>(3ull * f + static_cast<unsigned>(c)));
      faces.push_back(welder.add(p));
    }
  }
  return makeSoup(welder.coords, faces);
}

TriangleSoup readStlAscii(const std::string& path, const std::string& data) {
  LineReader reader(data);
  std::string_view line;
  std::vector<std::string_view> tokens;
  Welder welder(data.size() / 40);
  std::vector<int> faces;
  bool in_solid = false, in_facet = false, in_loop = false, seen_solid = false;
  int loop_vertices = 0;
  long long facet = 0;
  while (reader.next(line)) {
    tokenize(line, tokens);
    if (tokens.empty()) continue;
    const std::string_view key = tokens[0];
    auto expect = [&](bool ok, const char* what) {
      if (!ok) fail(path, reader.line(), std::string("unexpected '") + printable(key) + "': expected " + what);
    };
    if (key == "solid") {
      expect(!in_solid, "'endsolid' before a new 'solid'");
      in_solid = seen_solid = true;
    } else if (key == "endsolid") {
      expect(in_solid && !in_facet, "'endfacet' before 'endsolid'");
      in_solid = false;
    } else if (key == "facet") {
      expect(in_solid && !in_facet, "'facet' inside 'solid'");
      in_facet = true;
    } else if (key == "outer") {
      expect(in_facet && !in_loop && tokens.size() == 2 && tokens[1] == "loop", "'outer loop' inside 'facet'");
      in_loop = true;
      loop_vertices = 0;
    } else if (key == "vertex") {
      expect(in_loop, "'vertex' inside 'outer loop'");
      if (tokens.size() != 4) fail(path, reader.line(), "a 'vertex' line needs 3 coordinates");
      if (loop_vertices == 3) fail(path, reader.line(), polygonMessage(facet, 4));
      double p[3];
      for (int c = 0; c < 3; ++c)
        if (!parseDouble(tokens[static_cast<size_t>(c + 1)], p[c]))
          fail(path, reader.line(), "'" + printable(tokens[static_cast<size_t>(c + 1)]) + "' is not a number");
      checkFinite(path, reader.line(), p, 3 * facet + loop_vertices);
      faces.push_back(welder.add(p));
      ++loop_vertices;
    } else if (key == "endloop") {
      expect(in_loop, "'endloop' after 'outer loop'");
      if (loop_vertices != 3) fail(path, reader.line(), polygonMessage(facet, loop_vertices));
      in_loop = false;
    } else if (key == "endfacet") {
      expect(in_facet && !in_loop, "'endloop' before 'endfacet'");
      in_facet = false;
      ++facet;
    } else {
      fail(path, reader.line(), "'" + printable(key) + "' is not an ascii STL keyword");
    }
  }
  if (!seen_solid) fail(path, 0, "no 'solid' in the ascii STL");
  if (in_solid || in_facet) fail(path, reader.line(), "the file ends inside a facet or solid (truncated?)");
  return makeSoup(welder.coords, faces);
}

TriangleSoup readStl(const std::string& path, const std::string& data) {
  size_t first = 0;
  while (first < data.size() && (isSpace(data[first]) || data[first] == '\n')) ++first;
  const bool starts_solid = data.compare(first, 5, "solid") == 0;
  // Some binary STL headers start with "solid" too: ascii STL never holds a NUL byte.
  const bool has_nul = std::memchr(data.data(), 0, data.size()) != nullptr;
  if (starts_solid && !has_nul) return readStlAscii(path, data);
  return readStlBinary(path, data);
}

// ---------------------------------------------------------------------------------------------
// Writing

void appendDouble(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 17);
  out.append(buffer, result.ptr);
}

void appendInt(std::string& out, long long value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

// Writes `out` to the stream when it grows large (keeps memory bounded on big meshes).
void flushIfLarge(std::ostream& os, std::string& out, bool force = false) {
  if (force || out.size() > (1u << 20)) {
    os.write(out.data(), static_cast<std::streamsize>(out.size()));
    out.clear();
  }
}

void checkNoGarbage(const TriMesh& mesh, const std::string& path) {
  bool garbage = false;
  if (mesh.has_vertex_status())
    for (auto v : mesh.all_vertices()) garbage = garbage || mesh.status(v).deleted();
  if (mesh.has_face_status())
    for (auto f : mesh.all_faces()) garbage = garbage || mesh.status(f).deleted();
  if (garbage)
    throw Error("cannot write " + path + ": the mesh has deleted elements (call garbage_collection() first)");
}

void writeText(const TriMesh& mesh, const std::string& path, const std::string& ext,
               const std::vector<std::pair<std::string, Eigen::VectorXd>>& props) {
  const Eigen::MatrixX3d V = vertexMatrix(mesh);
  const Eigen::MatrixX3i F = faceMatrix(mesh);
  writeFileAtomically(path, [&](std::ostream& os) {
    std::string out;
    out.reserve(1u << 21);
    if (ext == ".obj") {
      out += "# " + std::to_string(V.rows()) + " vertices, " + std::to_string(F.rows()) + " triangles\n";
    } else if (ext == ".off") {
      out += "OFF\n" + std::to_string(V.rows()) + " " + std::to_string(F.rows()) + " 0\n";
    } else {
      out += "ply\nformat ascii 1.0\nelement vertex " + std::to_string(V.rows()) +
             "\nproperty double x\nproperty double y\nproperty double z\n";
      for (const auto& p : props) out += "property double " + p.first + "\n";
      out += "element face " + std::to_string(F.rows()) + "\nproperty list uchar int vertex_indices\nend_header\n";
    }
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
      if (ext == ".obj") out += "v ";
      for (int c = 0; c < 3; ++c) {
        if (c) out += ' ';
        appendDouble(out, V(i, c));
      }
      for (const auto& p : props) {
        out += ' ';
        appendDouble(out, p.second[i]);
      }
      out += '\n';
      flushIfLarge(os, out);
    }
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      out += ext == ".obj" ? "f" : "3";
      for (int c = 0; c < 3; ++c) {
        out += ' ';
        appendInt(out, F(f, c) + (ext == ".obj" ? 1 : 0));
      }
      out += '\n';
      flushIfLarge(os, out);
    }
    flushIfLarge(os, out, true);
  });
}

void writeStl(const TriMesh& mesh, const std::string& path) {
  const Eigen::MatrixX3d V = vertexMatrix(mesh);
  const Eigen::MatrixX3i F = faceMatrix(mesh);
  if (F.rows() > std::numeric_limits<uint32_t>::max())
    throw Error("cannot write " + path + ": too many faces for STL");
  writeFileAtomically(
      path,
      [&](std::ostream& os) {
        std::string out(80, ' ');
        const std::string title = "binary STL written by formfind";
        out.replace(0, title.size(), title);
        const uint32_t n = static_cast<uint32_t>(F.rows());
        auto put32 = [&](uint32_t u) {  // little endian regardless of host
          for (int b = 0; b < 4; ++b) out += static_cast<char>((u >> (8 * b)) & 0xFF);
        };
        auto putFloat = [&](double d) {
          const float f = static_cast<float>(d);
          uint32_t u;
          std::memcpy(&u, &f, 4);
          put32(u);
        };
        put32(n);
        for (Eigen::Index f = 0; f < F.rows(); ++f) {
          const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
          Eigen::Vector3d normal = (b - a).cross(c - a);
          const double norm = normal.norm();
          if (norm > 0) normal /= norm;
          for (int k = 0; k < 3; ++k) putFloat(normal[k]);
          for (const Eigen::Vector3d* p : {&a, &b, &c})
            for (int k = 0; k < 3; ++k) putFloat((*p)[k]);
          out += '\0';
          out += '\0';
          flushIfLarge(os, out);
        }
        flushIfLarge(os, out, true);
      },
      true);
}

}  // namespace

// ---------------------------------------------------------------------------------------------

const std::vector<std::string>& supportedMeshExtensions() {
  static const std::vector<std::string> extensions = {".obj", ".off", ".ply", ".stl"};
  return extensions;
}

TriangleSoup readTriangleSoup(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (std::find(supportedMeshExtensions().begin(), supportedMeshExtensions().end(), ext) ==
      supportedMeshExtensions().end())
    throw Error("cannot read mesh " + path + ": unknown file type '" + ext + "' (supported: " + extensionList() + ")");
  const std::string data = readWholeFile(path);
  if (ext == ".obj") return readObj(path, data);
  if (ext == ".off") return readOff(path, data);
  if (ext == ".ply") return readPly(path, data);
  return readStl(path, data);
}

void validateTriangles(const TriangleSoup& soup) {
  const auto& V = soup.V;
  const auto& F = soup.F;
  const Eigen::Index nv = V.rows(), nf = F.rows();
  auto face_text = [&](Eigen::Index f) {
    return "face " + std::to_string(f) + " (" + std::to_string(F(f, 0)) + " " + std::to_string(F(f, 1)) + " " +
           std::to_string(F(f, 2)) + ")";
  };
  if (nf == 0) throw Error(std::string("the mesh has no faces") + kRepairHint);
  for (Eigen::Index i = 0; i < nv; ++i)
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(V(i, c)))
        throw Error("vertex " + std::to_string(i) + " has a non-finite coordinate" + kRepairHint);

  // Per face: indices, repeated vertices, zero area.
  for (Eigen::Index f = 0; f < nf; ++f) {
    for (int c = 0; c < 3; ++c)
      if (F(f, c) < 0 || F(f, c) >= nv)
        throw Error(face_text(f) + " refers to vertex " + std::to_string(F(f, c)) + " but the mesh has " +
                    std::to_string(nv) + " vertices" + kRepairHint);
    if (F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 0) == F(f, 2))
      throw Error(face_text(f) + " uses a vertex twice" + kRepairHint);
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const double longest2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    const double twice_area = (b - a).cross(c - a).norm();
    if (!(twice_area > 1e-14 * longest2))
      throw Error(face_text(f) + " is degenerate (zero area: its vertices are collinear or coincide)" + kRepairHint);
  }

  // Duplicate faces (same vertex set).
  {
    std::vector<std::pair<std::array<int, 3>, int>> sorted(static_cast<size_t>(nf));
    for (Eigen::Index f = 0; f < nf; ++f) {
      std::array<int, 3> key = {F(f, 0), F(f, 1), F(f, 2)};
      std::sort(key.begin(), key.end());
      sorted[static_cast<size_t>(f)] = {key, static_cast<int>(f)};
    }
    std::sort(sorted.begin(), sorted.end());
    for (size_t k = 1; k < sorted.size(); ++k)
      if (sorted[k].first == sorted[k - 1].first)
        throw Error("faces " + std::to_string(sorted[k - 1].second) + " and " + std::to_string(sorted[k].second) +
                    " are duplicates (both use vertices " + std::to_string(sorted[k].first[0]) + " " +
                    std::to_string(sorted[k].first[1]) + " " + std::to_string(sorted[k].first[2]) + ")" + kRepairHint);
  }

  // Edges: sorted list of (undirected edge, face, direction). O(F log F).
  struct HalfEdge {
    uint64_t key;  // min << 32 | max
    int face;
    int corner;    // the edge goes from corner to corner+1 of the face
    bool forward;  // min -> max
    bool operator<(const HalfEdge& o) const { return key != o.key ? key < o.key : face < o.face; }
  };
  std::vector<HalfEdge> halfedges(static_cast<size_t>(3 * nf));
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) {
      const uint32_t a = static_cast<uint32_t>(F(f, c)), b = static_cast<uint32_t>(F(f, (c + 1) % 3));
      const uint64_t key = a < b ? (uint64_t(a) << 32 | b) : (uint64_t(b) << 32 | a);
      halfedges[static_cast<size_t>(3 * f + c)] = {key, static_cast<int>(f), c, a < b};
    }
  std::sort(halfedges.begin(), halfedges.end());
  // Corners (3f + c) joined across interior edges, for the vertex-fan check below.
  std::vector<int> parent(static_cast<size_t>(3 * nf));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[static_cast<size_t>(x)] != x) {
      parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
      x = parent[static_cast<size_t>(x)];
    }
    return x;
  };
  auto unite = [&](int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
  };
  for (size_t k = 0; k < halfedges.size();) {
    size_t end = k + 1;
    while (end < halfedges.size() && halfedges[end].key == halfedges[k].key) ++end;
    if (end - k > 2) {
      std::string faces;
      for (size_t j = k; j < end && j < k + 6; ++j) faces += (j > k ? ", " : "") + std::to_string(halfedges[j].face);
      if (end - k > 6) faces += ", ...";
      throw Error("non-manifold edge between vertices " + std::to_string(halfedges[k].key >> 32) + " and " +
                  std::to_string(halfedges[k].key & 0xFFFFFFFFu) + ": it is shared by " + std::to_string(end - k) +
                  " faces (" + faces + ")" + kRepairHint);
    }
    if (end - k == 2) {
      const HalfEdge& h0 = halfedges[k];
      const HalfEdge& h1 = halfedges[k + 1];
      if (h0.forward == h1.forward) {
        const uint64_t from = h0.forward ? h0.key >> 32 : h0.key & 0xFFFFFFFFu;
        const uint64_t to = h0.forward ? h0.key & 0xFFFFFFFFu : h0.key >> 32;
        throw Error("inconsistent orientation: faces " + std::to_string(h0.face) + " and " + std::to_string(h1.face) +
                    " both use edge " + std::to_string(from) + "->" + std::to_string(to) +
                    " in the same direction (flip one of them so that all faces are ordered the same way)" +
                    kRepairHint);
      }
      // h0 goes a->b at corners (c0, c0+1) of face f0; h1 goes b->a at corners (c1, c1+1) of f1.
      unite(3 * h0.face + h0.corner, 3 * h1.face + (h1.corner + 1) % 3);
      unite(3 * h0.face + (h0.corner + 1) % 3, 3 * h1.face + h1.corner);
    }
    k = end;
  }

  // Unreferenced vertices, and vertices whose faces form more than one fan.
  std::vector<int> fan(static_cast<size_t>(nv), -1);  // a root corner of the vertex, -1 if unused
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) {
      const int corner = static_cast<int>(3 * f + c);
      const int root = find(corner);
      int& seen = fan[static_cast<size_t>(F(f, c))];
      if (seen < 0) {
        seen = root;
      } else if (seen != root) {
        throw Error("vertex " + std::to_string(F(f, c)) + " is non-manifold: its faces form more than one fan (faces " +
                    std::to_string(seen / 3) + " and " + std::to_string(f) +
                    " touch only at this vertex; split the vertex or remove one fan)" + kRepairHint);
      }
    }
  for (Eigen::Index i = 0; i < nv; ++i)
    if (fan[static_cast<size_t>(i)] < 0)
      throw Error("vertex " + std::to_string(i) + " is not used by any face (remove unreferenced vertices)" +
                  kRepairHint);
}

TriMesh meshFromSoup(const TriangleSoup& soup) {
  validateTriangles(soup);
  return buildMesh(soup.V, soup.F);
}

TriMesh loadMesh(const std::string& path) {
  const TriangleSoup soup = readTriangleSoup(path);
  try {
    return meshFromSoup(soup);
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
}

void saveMesh(const TriMesh& mesh, const std::string& path) {
  const std::string ext = lowerExtension(path);
  checkNoGarbage(mesh, path);
  if (ext == ".obj" || ext == ".off" || ext == ".ply") return writeText(mesh, path, ext, {});
  if (ext == ".stl") return writeStl(mesh, path);
  throw Error("cannot write mesh " + path + ": unknown file type '" + ext + "' (supported: " + extensionList() + ")");
}

void savePly(const TriMesh& mesh, const std::string& path,
             const std::vector<std::pair<std::string, Eigen::VectorXd>>& vertex_properties) {
  checkNoGarbage(mesh, path);
  for (size_t k = 0; k < vertex_properties.size(); ++k) {
    const auto& [name, values] = vertex_properties[k];
    bool valid = !name.empty() && !std::isdigit(static_cast<unsigned char>(name[0]));
    for (char c : name) valid = valid && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
    if (!valid || name == "x" || name == "y" || name == "z")
      throw Error("cannot write " + path + ": '" + printable(name) +
                  "' is not a valid PLY property name (letters, digits and _; not x, y or z)");
    for (size_t j = 0; j < k; ++j)
      if (vertex_properties[j].first == name)
        throw Error("cannot write " + path + ": property '" + name + "' is given twice");
    if (values.size() != static_cast<Eigen::Index>(mesh.n_vertices()))
      throw Error("cannot write " + path + ": property '" + name + "' has " + std::to_string(values.size()) +
                  " values but the mesh has " + std::to_string(mesh.n_vertices()) + " vertices");
  }
  const std::string ext = lowerExtension(path);
  if (ext != ".ply") throw Error("cannot write " + path + ": savePly writes .ply files only");
  writeText(mesh, path, ".ply", vertex_properties);
}

}  // namespace ff
