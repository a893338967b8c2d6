#include "formfinding/mesh/mesh_text.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "formfinding/base/error.h"
#include "formfinding/base/format_number.h"

namespace ff::mesh_text {

namespace {

const char* const kReadHint = " (check the file, or re-export it from the modelling program)";

}  // namespace

std::string printable(std::string_view token) {
  std::string out;
  for (char c : token.substr(0, 24)) out += (c >= 32 && c < 127) ? c : '?';
  if (token.size() > 24) out += "...";
  return out;
}

namespace {

// The whole of s (an optional leading '+', then what std::from_chars reads as a T) into value.
template <class T>
bool parseWhole(std::string_view s, T& value) {
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto result = std::from_chars(s.data(), s.data() + s.size(), value);
  return result.ec == std::errc() && result.ptr == s.data() + s.size();
}

}  // namespace

bool parseDouble(std::string_view s, double& value) { return parseWhole(s, value); }

bool parseInteger(std::string_view s, long long& value) { return parseWhole(s, value); }

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

size_t firstContent(const std::string& data) {
  size_t first = 0;
  while (first < data.size() && (isSpace(data[first]) || data[first] == '\n')) ++first;
  return first;
}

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

bool LineReader::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  size_t end = text_.find('\n', pos_);
  if (end == std::string_view::npos) end = text_.size();
  line = text_.substr(pos_, end - pos_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos_ = end + 1;
  ++line_;
  return true;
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
  if (firstContent(data) == data.size()) throw Error("cannot read mesh " + path + ": the file is empty" + kReadHint);
  return data;
}

void fail(const std::string& path, int line, const std::string& message) {
  std::string where = path;
  if (line > 0) where += ":" + std::to_string(line);
  throw Error(where + ": " + message + kReadHint);
}

std::string polygonMessage(long long face, double count) {
  if (count < 3)
    return "face " + std::to_string(face) + " has " + exactNumber(count) + " vertices: a face needs 3";
  return "face " + std::to_string(face) + " has " + exactNumber(count) +
         " vertices: only triangles are supported (triangulate it first)";
}

void fanLastPolygon(std::vector<int>& faces, size_t count) {
  if (count <= 3) return;
  thread_local std::vector<int> corners;
  corners.assign(faces.end() - static_cast<std::ptrdiff_t>(count), faces.end());
  faces.resize(faces.size() - count);
  for (size_t i = 1; i + 1 < count; ++i) faces.insert(faces.end(), {corners[0], corners[i], corners[i + 1]});
}

void checkFinite(const std::string& path, int line, const double (&p)[3], long long vertex) {
  for (double c : p)
    if (!std::isfinite(c))
      fail(path, line, "vertex " + std::to_string(vertex) + " has a non-finite coordinate (" +
                           (std::isnan(c) ? std::string("nan") : std::string("inf")) + ")");
}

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

}  // namespace ff::mesh_text
