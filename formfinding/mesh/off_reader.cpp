#include "formfinding/mesh/off_reader.h"

#include <string_view>
#include <vector>

#include "formfinding/mesh/mesh_text.h"

namespace ff {

using namespace mesh_text;

namespace {

// The tokens of the next line with content (comments stripped).
class OffLines {
 public:
  explicit OffLines(const std::string& data) : reader_(data) {}
  bool next() {
    std::string_view line;
    while (reader_.next(line)) {
      tokenize(stripComment(line), tokens);
      if (!tokens.empty()) return true;
    }
    return false;
  }
  int line() const { return reader_.line(); }
  std::vector<std::string_view> tokens;

 private:
  LineReader reader_;
};

// The header and the vertex and face counts.
void readOffCounts(const std::string& path, const std::string& data, OffLines& lines, long long& nv, long long& nf) {
  if (!lines.next()) fail(path, 0, "the file is empty");
  const std::string_view magic = lines.tokens[0];
  if (magic != "OFF" && magic != "COFF" && magic != "NOFF" && magic != "CNOFF" && magic != "STOFF")
    fail(path, lines.line(),
         "'" + printable(magic) + "' is not an OFF header (the file must start with OFF; 4OFF and nOFF are not supported)");
  std::vector<std::string_view> counts(lines.tokens.begin() + 1, lines.tokens.end());
  if (counts.empty()) {
    if (!lines.next()) fail(path, lines.line(), "the file ends before the vertex and face counts");
    counts = lines.tokens;
  }
  if (counts.size() < 2 || !parseInteger(counts[0], nv) || !parseInteger(counts[1], nf) || nv < 0 || nf < 0)
    fail(path, lines.line(), "expected '#vertices #faces #edges' after the OFF header");
  if (nv > static_cast<long long>(data.size()) || nf > static_cast<long long>(data.size()))
    fail(path, lines.line(),
         "the header promises " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
             " faces, more than the file can hold (truncated?)");
}

// Moves to the line of record `done` of `total` ("vertices" or "faces"); fails at the end of the file.
void nextRecord(const std::string& path, OffLines& lines, long long done, long long total, const char* what) {
  if (!lines.next())
    fail(path, lines.line(), "the file ends after " + std::to_string(done) + " of " + std::to_string(total) + " " +
                                 what + " (truncated?)");
}

std::vector<double> readOffVertices(const std::string& path, OffLines& lines, long long nv) {
  std::vector<double> coords;
  coords.reserve(static_cast<size_t>(3 * nv));
  for (long long i = 0; i < nv; ++i) {
    nextRecord(path, lines, i, nv, "vertices");
    const auto& tokens = lines.tokens;
    if (tokens.size() < 3) fail(path, lines.line(), "vertex " + std::to_string(i) + " needs 3 coordinates");
    double p[3];
    for (int c = 0; c < 3; ++c)
      if (!parseDouble(tokens[static_cast<size_t>(c)], p[c]))
        fail(path, lines.line(), "'" + printable(tokens[static_cast<size_t>(c)]) + "' is not a number");
    checkFinite(path, lines.line(), p, i);
    coords.insert(coords.end(), p, p + 3);
  }
  return coords;
}

std::vector<int> readOffFaces(const std::string& path, OffLines& lines, long long nv, long long nf, Polygons polygons) {
  std::vector<int> faces;
  faces.reserve(static_cast<size_t>(3 * nf));
  for (long long f = 0; f < nf; ++f) {
    nextRecord(path, lines, f, nf, "faces");
    const auto& tokens = lines.tokens;
    long long count = 0;
    if (!parseInteger(tokens[0], count) || count < 0)
      fail(path, lines.line(), "'" + printable(tokens[0]) + "' is not a vertex count of face " + std::to_string(f));
    if (count < 3 || (count > 3 && polygons == Polygons::Refuse))
      fail(path, lines.line(), polygonMessage(f, static_cast<double>(count)));
    if (tokens.size() < static_cast<size_t>(count) + 1)
      fail(path, lines.line(), "face " + std::to_string(f) + " lists fewer than " + std::to_string(count) + " vertices");
    for (size_t c = 1; c <= static_cast<size_t>(count); ++c) {
      long long index = 0;
      if (!parseInteger(tokens[c], index))
        fail(path, lines.line(), "'" + printable(tokens[c]) + "' is not a vertex index");
      if (index < 0 || index >= nv)
        fail(path, lines.line(), "face " + std::to_string(f) + " refers to vertex " + std::to_string(index) +
                                     " but the file has " + std::to_string(nv) + " vertices");
      faces.push_back(static_cast<int>(index));
    }
    fanLastPolygon(faces, static_cast<size_t>(count));
  }
  return faces;
}

}  // namespace

TriangleSoup readOff(const std::string& path, const std::string& data, Polygons polygons) {
  OffLines lines(data);
  long long nv = 0, nf = 0;
  readOffCounts(path, data, lines, nv, nf);
  const std::vector<double> coords = readOffVertices(path, lines, nv);
  const std::vector<int> faces = readOffFaces(path, lines, nv, nf, polygons);
  return makeSoup(coords, faces);
}

}  // namespace ff
