#include "formfinding/mesh/stl_reader.h"

#include <cstdint>
#include <cstring>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "formfinding/mesh/mesh_text.h"

namespace ff {

using namespace mesh_text;

namespace {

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

// The nesting of an ascii STL: solid > facet > outer loop > vertex.
struct StlAsciiState {
  bool in_solid = false, in_facet = false, in_loop = false, seen_solid = false;
  int loop_vertices = 0;
  long long facet = 0;
};

// A "vertex x y z" line inside a loop.
void readStlVertex(const std::string& path, int line, const std::vector<std::string_view>& tokens,
                   StlAsciiState& s, Welder& welder, std::vector<int>& faces) {
  if (tokens.size() != 4) fail(path, line, "a 'vertex' line needs 3 coordinates");
  if (s.loop_vertices == 3) fail(path, line, polygonMessage(s.facet, 4));
  double p[3];
  for (int c = 0; c < 3; ++c)
    if (!parseDouble(tokens[static_cast<size_t>(c + 1)], p[c]))
      fail(path, line, "'" + printable(tokens[static_cast<size_t>(c + 1)]) + "' is not a number");
  checkFinite(path, line, p, 3 * s.facet + s.loop_vertices);
  faces.push_back(welder.add(p));
  ++s.loop_vertices;
}

TriangleSoup readStlAscii(const std::string& path, const std::string& data) {
  LineReader reader(data);
  std::string_view line;
  std::vector<std::string_view> tokens;
  Welder welder(data.size() / 40);
  std::vector<int> faces;
  StlAsciiState s;
  while (reader.next(line)) {
    tokenize(line, tokens);
    if (tokens.empty()) continue;
    const std::string_view key = tokens[0];
    auto expect = [&](bool ok, const char* what) {
      if (!ok) fail(path, reader.line(), std::string("unexpected '") + printable(key) + "': expected " + what);
    };
    if (key == "solid") {
      expect(!s.in_solid, "'endsolid' before a new 'solid'");
      s.in_solid = s.seen_solid = true;
    } else if (key == "endsolid") {
      expect(s.in_solid && !s.in_facet, "'endfacet' before 'endsolid'");
      s.in_solid = false;
    } else if (key == "facet") {
      expect(s.in_solid && !s.in_facet, "'facet' inside 'solid'");
      s.in_facet = true;
    } else if (key == "outer") {
      expect(s.in_facet && !s.in_loop && tokens.size() == 2 && tokens[1] == "loop", "'outer loop' inside 'facet'");
      s.in_loop = true;
      s.loop_vertices = 0;
    } else if (key == "vertex") {
      expect(s.in_loop, "'vertex' inside 'outer loop'");
      readStlVertex(path, reader.line(), tokens, s, welder, faces);
    } else if (key == "endloop") {
      expect(s.in_loop, "'endloop' after 'outer loop'");
      if (s.loop_vertices != 3) fail(path, reader.line(), polygonMessage(s.facet, s.loop_vertices));
      s.in_loop = false;
    } else if (key == "endfacet") {
      expect(s.in_facet && !s.in_loop, "'endloop' before 'endfacet'");
      s.in_facet = false;
      ++s.facet;
    } else {
      fail(path, reader.line(), "'" + printable(key) + "' is not an ascii STL keyword");
    }
  }
  if (!s.seen_solid) fail(path, 0, "no 'solid' in the ascii STL");
  if (s.in_solid || s.in_facet) fail(path, reader.line(), "the file ends inside a facet or solid (truncated?)");
  return makeSoup(welder.coords, faces);
}

}  // namespace

TriangleSoup readStl(const std::string& path, const std::string& data) {
  const bool starts_solid = data.compare(firstContent(data), 5, "solid") == 0;
  // Some binary STL headers start with "solid" too: ascii STL never holds a NUL byte.
  const bool has_nul = std::memchr(data.data(), 0, data.size()) != nullptr;
  if (starts_solid && !has_nul) return readStlAscii(path, data);
  return readStlBinary(path, data);
}

}  // namespace ff
