#include "formfinding/plan/dxf_reader.h"

#include <dxflib/dl_creationadapter.h>
#include <dxflib/dl_dxf.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "formfinding/base/error.h"
#include "formfinding/base/isolated_call.h"

namespace ff {

namespace {

constexpr long kMaxCount = 10000000;

class ShapeCollector : public DL_CreationAdapter {
 public:
  DxfShapes shapes;
  void addPolyline(const DL_PolylineData& data) override {
    shapes.polylines.push_back({});
    shapes.polylines.back().closed = (data.flags & 1) != 0;
    in_polyline_ = true;
  }
  void addVertex(const DL_VertexData& data) override {
    if (!in_polyline_ || shapes.polylines.empty()) return;
    shapes.polylines.back().points.emplace_back(data.x, data.y);
    shapes.polylines.back().bulges.push_back(data.bulge);
  }
  void endSequence() override { in_polyline_ = false; }
  void addCircle(const DL_CircleData& c) override { shapes.circles.push_back({{c.cx, c.cy}, c.radius}); }
  void addLine(const DL_LineData&) override { ++shapes.other_entities; }
  void addArc(const DL_ArcData&) override { ++shapes.other_entities; }
  void addSpline(const DL_SplineData&) override { ++shapes.other_entities; }

 private:
  bool in_polyline_ = false;
};

// DL_Dxf::getStrippedLine: one fgets piece of at most DL_DXF_MAXLINE - 1 bytes (a longer line is
// several pieces), trailing CR/LF/blanks and leading blanks removed, up to the first NUL; a piece
// that is empty or NUL-led leaves s as it was. False once the file is at its end. `lines` counts
// the file's completed lines, for messages.
bool strippedPiece(std::string& s, std::FILE* fp, long& lines) {
  if (std::feof(fp)) return false;
  char buffer[DL_DXF_MAXLINE];
  char* line = std::fgets(buffer, sizeof buffer, fp);
  if (line == nullptr) return true;
  size_t n = std::strlen(line);
  if (n > 0 && line[n - 1] == '\n') ++lines;
  if (line[0] != '\0') {
    while (n > 0 && (line[n - 1] == '\n' || line[n - 1] == '\r' || line[n - 1] == ' ' || line[n - 1] == '\t'))
      line[--n] = '\0';
    while (*line == ' ' || *line == '\t') ++line;
    s = line;
  }
  return true;
}

// dxflib's toInt: strtol, truncated to int.
int dxflibInt(const std::string& s) { return static_cast<int>(std::strtol(s.c_str(), nullptr, 10)); }

// Guard 1: the counts dxflib allocates from, read group by group as DL_Dxf::readDxfGroups does.
// The entity type is the value of the last group 0 or 9 (dxflib's currentObjectType).
void checkCounts(const std::string& path) {
  std::FILE* fp = std::fopen(path.c_str(), "rt");
  if (fp == nullptr) throw Error("cannot open DXF " + path + ": " + std::strerror(errno));
  std::string code_text, value, entity;
  long lines = 0;
  bool more = true;
  while (more) {
    if (strippedPiece(code_text, fp, lines)) {
      const long value_line = lines + 1;
      if (strippedPiece(value, fp, lines)) {
        const int code = dxflibInt(code_text);
        if (code == 0 || code == 9) {
          entity = value;
        } else if ((entity == "LWPOLYLINE" && code == 90) || (entity == "SPLINE" && code >= 72 && code <= 74) ||
                   (entity == "LEADER" && code == 76)) {
          const int n = dxflibInt(value);
          if (n > kMaxCount || n < -kMaxCount) {
            std::fclose(fp);
            throw Error("DXF " + path + " line " + std::to_string(value_line) + ": the " + entity +
                        " element count (group " + std::to_string(code) + ") " + value.substr(0, 24) +
                        " is out of range (at most " + std::to_string(kMaxCount) +
                        "); the file is malformed, re-export it");
          }
        }
      }
    }
    more = !std::feof(fp);
  }
  std::fclose(fp);
}

// The child's answer: doubles, counts included (exact below 2^53), closed by a marker so a child
// that died half-way is never mistaken for a short file.
constexpr double kEndMarker = -20140714.0;

std::vector<double> serialize(const DxfShapes& s) {
  std::vector<double> out;
  out.push_back(static_cast<double>(s.polylines.size()));
  for (const auto& p : s.polylines) {
    out.push_back(p.closed ? 1 : 0);
    out.push_back(static_cast<double>(p.points.size()));
    for (size_t i = 0; i < p.points.size(); ++i) out.insert(out.end(), {p.points[i].x(), p.points[i].y(), p.bulges[i]});
  }
  out.push_back(static_cast<double>(s.circles.size()));
  for (const auto& c : s.circles) out.insert(out.end(), {c.centre.x(), c.centre.y(), c.radius});
  out.push_back(s.other_entities);
  out.push_back(kEndMarker);
  return out;
}

// Returns false for a truncated or inconsistent answer.
bool deserialize(const std::vector<double>& in, DxfShapes& s) {
  size_t k = 0;
  auto count = [&](size_t& n, size_t per_item) {
    if (k >= in.size() || !(in[k] >= 0) || in[k] > static_cast<double>((in.size() - k) / per_item)) return false;
    n = static_cast<size_t>(in[k++]);
    return true;
  };
  size_t polylines = 0, circles = 0;
  if (!count(polylines, 2)) return false;
  for (size_t p = 0; p < polylines; ++p) {
    DxfPolyline line;
    size_t n = 0;
    if (k >= in.size()) return false;
    line.closed = in[k++] != 0;
    if (!count(n, 3)) return false;
    for (size_t i = 0; i < n; ++i, k += 3) {
      line.points.emplace_back(in[k], in[k + 1]);
      line.bulges.push_back(in[k + 2]);
    }
    s.polylines.push_back(std::move(line));
  }
  if (!count(circles, 3)) return false;
  for (size_t c = 0; c < circles; ++c, k += 3) s.circles.push_back({{in[k], in[k + 1]}, in[k + 2]});
  if (k + 2 != in.size() || in[k + 1] != kEndMarker) return false;
  s.other_entities = static_cast<int>(in[k]);
  return true;
}

// Guard 2: dxflib in a child process (formfinding/isolated_call.h).
DxfShapes readInChild(const std::string& path) {
  const IsolatedResult r = runIsolated(
      [&] {
        ShapeCollector collector;
        DL_Dxf dxf;
        if (!dxf.in(path, &collector)) return std::string();  // no answer: unreadable
        const std::vector<double> answer = serialize(collector.shapes);
        return std::string(reinterpret_cast<const char*>(answer.data()), answer.size() * sizeof(double));
      },
      size_t{2} << 30);
  const std::string what = "cannot read DXF " + path + ": ";
  switch (r.outcome) {
    case IsolatedResult::Outcome::kCrashed:
      throw Error(what + "the DXF reader (dxflib) crashed on it (signal " + std::to_string(r.signal) +
                  "); the file is malformed, re-export it from the CAD program");
    case IsolatedResult::Outcome::kOutOfMemory:
      throw Error(what + "the DXF reader ran out of memory; the file is malformed or too large");
    case IsolatedResult::Outcome::kThrew:
      throw Error(what + "the DXF reader failed; the file is malformed, re-export it from the CAD program");
    case IsolatedResult::Outcome::kFinished: break;
  }
  if (r.bytes.empty()) throw Error(what + "not a readable file");
  std::vector<double> answer(r.bytes.size() / sizeof(double));
  std::memcpy(answer.data(), r.bytes.data(), answer.size() * sizeof(double));
  DxfShapes shapes;
  if (r.bytes.size() % sizeof(double) != 0 || !deserialize(answer, shapes))
    throw Error(what + "the DXF reader stopped half-way; the file is malformed, re-export it from the CAD program");
  return shapes;
}

}  // namespace

DxfShapes readDxfShapes(const std::string& path) {
  checkCounts(path);
  return readInChild(path);
}

}  // namespace ff
