#include "formfinding/plan/outline.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>

#include "formfinding/base/error.h"
#include "formfinding/base/format_number.h"
#include "formfinding/base/json_file.h"
#include "formfinding/plan/dxf_reader.h"
#include "formfinding/plan/polygon_predicates.h"

namespace ff {

namespace {

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string pointText(const Eigen::Vector2d& p) {
  return "(" + formatNumber(p.x()) + ", " + formatNumber(p.y()) + ")";
}

Polygon2 polygonFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array()) throw Error(where + " must be an array of [x, y] points");
  Polygon2 poly;
  poly.reserve(j.size());
  for (size_t i = 0; i < j.size(); ++i) {
    const auto& p = j[i];
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
      throw Error(where + "[" + std::to_string(i) + "] must be a point [x, y] of two numbers");
    poly.emplace_back(p[0].get<double>(), p[1].get<double>());
  }
  if (poly.size() > 1 && poly.front() == poly.back()) poly.pop_back();  // explicitly closed
  return poly;
}

// Arc from a to b with DXF bulge = tan(included angle / 4) (positive: counter-clockwise), as
// points strictly between a and b, one every <= 5 degrees.
void appendBulge(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double bulge, Polygon2& out) {
  if (bulge == 0 || !std::isfinite(bulge)) return;
  const double theta = 4 * std::atan(bulge);  // signed included angle
  const double chord = (b - a).norm();
  if (chord == 0) return;
  const double radius = chord / (2 * std::sin(std::abs(theta) / 2));
  const Eigen::Vector2d mid = 0.5 * (a + b), dir = (b - a) / chord, left(-dir.y(), dir.x());
  // Centre to the left of a->b for a counter-clockwise arc (to the right once it exceeds a half
  // circle: the cosine turns negative).
  const double offset = radius * std::cos(std::abs(theta) / 2);
  const Eigen::Vector2d centre = mid + (theta > 0 ? 1.0 : -1.0) * offset * left;
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(theta) / (5 * M_PI / 180))));
  const double start = std::atan2(a.y() - centre.y(), a.x() - centre.x());
  for (int k = 1; k < n; ++k) {
    const double t = start + theta * k / n;
    out.emplace_back(centre.x() + radius * std::cos(t), centre.y() + radius * std::sin(t));
  }
}

Outline readDxfOutline(const std::string& path) {
  DxfShapes shapes = readDxfShapes(path);
  std::vector<Polygon2> closed;
  for (size_t k = 0; k < shapes.polylines.size(); ++k) {
    auto& line = shapes.polylines[k];
    if (line.points.size() > 1 && line.points.front() == line.points.back()) {
      line.points.pop_back();
      line.bulges.pop_back();
      line.closed = true;
    }
    if (!line.closed)
      throw Error(path + ": polyline " + std::to_string(k + 1) + " (starting at " +
                  (line.points.empty() ? std::string("nowhere") : pointText(line.points.front())) +
                  ") is open; close it in the CAD tool (outlines and holes must be closed polylines)");
    Polygon2 poly;
    const size_t n = line.points.size();
    for (size_t i = 0; i < n; ++i) {
      poly.push_back(line.points[i]);
      appendBulge(line.points[i], line.points[(i + 1) % n], line.bulges[i], poly);
    }
    closed.push_back(std::move(poly));
  }
  for (const auto& c : shapes.circles) {
    Polygon2 p;
    const int n = 72;  // 5 degrees per segment
    for (int k = 0; k < n; ++k)
      p.push_back(c.centre + c.radius * Eigen::Vector2d(std::cos(2 * M_PI * k / n), std::sin(2 * M_PI * k / n)));
    closed.push_back(std::move(p));
  }
  if (closed.empty())
    throw Error(path + " has no closed LWPOLYLINE/POLYLINE or CIRCLE" +
                (shapes.other_entities ? " (only " + std::to_string(shapes.other_entities) + " lines/arcs/splines)"
                                       : std::string()) +
                "; draw the outline and holes as closed polylines");
  size_t outer = 0;
  for (size_t k = 1; k < closed.size(); ++k)
    if (std::abs(signedArea(closed[k])) > std::abs(signedArea(closed[outer]))) outer = k;
  Outline outline;
  outline.outer = closed[outer];
  for (size_t k = 0; k < closed.size(); ++k)
    if (k != outer) outline.holes.push_back(closed[k]);
  return outline;
}

std::string polygonName(int k) { return k < 0 ? "outer" : "hole " + std::to_string(k); }

// The outer polygon, then the holes; polygon k of the list is named polygonName(k - 1).
std::vector<const Polygon2*> polygonsOf(const Outline& outline) {
  std::vector<const Polygon2*> polys{&outline.outer};
  for (const auto& h : outline.holes) polys.push_back(&h);
  return polys;
}

// At least 3 points, finite, no point repeated by the next; returns the largest |coordinate|.
double checkPolygonPoints(const std::vector<const Polygon2*>& polys, const std::string& what) {
  double extent = 0;
  for (size_t k = 0; k < polys.size(); ++k) {
    const Polygon2& p = *polys[k];
    const std::string name = polygonName(static_cast<int>(k) - 1);
    if (p.size() < 3)
      throw Error(what + ": " + name + " has " + std::to_string(p.size()) + " points; a polygon needs at least 3");
    for (size_t i = 0; i < p.size(); ++i) {
      if (!std::isfinite(p[i].x()) || !std::isfinite(p[i].y()))
        throw Error(what + ": " + name + " point " + std::to_string(i) + " is not finite");
      extent = std::max({extent, std::abs(p[i].x()), std::abs(p[i].y())});
      if (p[i] == p[(i + 1) % p.size()])
        throw Error(what + ": " + name + " repeats point " + std::to_string(i) + " " + pointText(p[i]) +
                    "; remove the duplicate");
    }
  }
  return extent;
}

// Segment `index` of polygon `poly` (in polygonsOf order), from a to b.
struct Segment {
  int poly, index;
  Eigen::Vector2d a, b;
};

std::string describe(const std::vector<const Polygon2*>& polys, const Segment& s) {
  const int n = static_cast<int>(polys[static_cast<size_t>(s.poly)]->size());
  return "segment " + std::to_string(s.index) + " (points " + std::to_string(s.index) + "-" +
         std::to_string((s.index + 1) % n) + ", " + pointText(s.a) + "-" + pointText(s.b) + ")";
}

// Throws when two segments whose x ranges overlap conflict: adjacent ones of a polygon that fold
// back onto each other, other ones of a polygon that cross or touch (self-intersection), or ones
// of two polygons that cross or touch.
void checkSegmentPair(const std::vector<const Polygon2*>& polys, const Segment& S, const Segment& T,
                      const std::string& what) {
  if (S.poly != T.poly) {
    if (!segmentsIntersect(S.a, S.b, T.a, T.b)) return;
    const Segment& lo = S.poly < T.poly ? S : T;
    const Segment& hi = S.poly < T.poly ? T : S;
    throw Error(what + ": " + polygonName(lo.poly - 1) + " " + describe(polys, lo) + " crosses or touches " +
                polygonName(hi.poly - 1) + " " + describe(polys, hi) +
                "; holes must lie strictly inside the outer polygon and apart from each other");
  }
  const int n = static_cast<int>(polys[static_cast<size_t>(S.poly)]->size());
  const bool next = (S.index + 1) % n == T.index, prev = (T.index + 1) % n == S.index;
  if (next || prev) {
    // Adjacent segments share one point; they conflict only if they fold back onto each other.
    const Segment& first = next ? S : T;
    const Segment& second = next ? T : S;
    if (foldsBack(first.a, first.b, second.b))
      throw Error(what + ": " + polygonName(S.poly - 1) + " folds back on itself at point " +
                  std::to_string(second.index) + " " + pointText(second.a) + "; remove the spike");
    return;
  }
  if (!segmentsIntersect(S.a, S.b, T.a, T.b)) return;
  const Segment& lo = S.index < T.index ? S : T;
  const Segment& hi = S.index < T.index ? T : S;
  throw Error(what + ": " + polygonName(S.poly - 1) + " is self-intersecting: " + describe(polys, lo) + " crosses " +
              describe(polys, hi) + "; fix the polygon so its edges do not cross");
}

// All segments, swept in order of their smallest x: only pairs whose x ranges overlap are tested.
void checkCrossings(const std::vector<const Polygon2*>& polys, const std::string& what) {
  std::vector<Segment> segs;
  for (size_t k = 0; k < polys.size(); ++k) {
    const Polygon2& p = *polys[k];
    for (size_t i = 0; i < p.size(); ++i)
      segs.push_back({static_cast<int>(k), static_cast<int>(i), p[i], p[(i + 1) % p.size()]});
  }
  std::vector<int> order(segs.size());
  std::iota(order.begin(), order.end(), 0);
  auto xmin = [&](int s) { return std::min(segs[s].a.x(), segs[s].b.x()); };
  auto xmax = [&](int s) { return std::max(segs[s].a.x(), segs[s].b.x()); };
  std::sort(order.begin(), order.end(), [&](int l, int r) { return xmin(l) < xmin(r); });
  std::vector<int> active;
  for (int s : order) {
    const double x = xmin(s);
    active.erase(std::remove_if(active.begin(), active.end(), [&](int t) { return xmax(t) < x; }), active.end());
    for (int t : active) checkSegmentPair(polys, segs[s], segs[t], what);
    active.push_back(s);
  }
}

void checkAreas(const std::vector<const Polygon2*>& polys, double extent, const std::string& what) {
  for (size_t k = 0; k < polys.size(); ++k) {
    const double a = std::abs(signedArea(*polys[k]));
    if (!(a > 1e-14 * extent * extent))
      throw Error(what + ": " + polygonName(static_cast<int>(k) - 1) +
                  " has zero area; its points are collinear or it folds onto itself");
  }
}

// Interior points: strictly inside the outer polygon, strictly outside every hole, distinct.
void checkInteriorPoints(const Outline& outline, const std::string& what) {
  for (size_t k = 0; k < outline.points.size(); ++k) {
    const Eigen::Vector2d& p = outline.points[k];
    const std::string name = what + ": points[" + std::to_string(k) + "] " + pointText(p);
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) throw Error(name + " is not finite");
    bool in = sideOfPolygon(outline.outer, p) == PolygonSide::Inside;
    for (const auto& h : outline.holes) in = in && sideOfPolygon(h, p) == PolygonSide::Outside;
    if (!in) throw Error(name + " is not strictly inside the plan (outside, in a hole or on an edge)");
    for (size_t m = 0; m < k; ++m)
      if (outline.points[m] == p) throw Error(name + " repeats points[" + std::to_string(m) + "]");
  }
}

// With no crossings, one point of a hole decides where the hole lies.
void checkHolesInside(const Outline& outline, const std::string& what) {
  for (size_t k = 0; k < outline.holes.size(); ++k) {
    const Eigen::Vector2d& corner = outline.holes[k].front();
    if (sideOfPolygon(outline.outer, corner) != PolygonSide::Inside)
      throw Error(what + ": hole " + std::to_string(k) + " is outside the outer polygon; holes must lie inside it");
    for (size_t m = 0; m < outline.holes.size(); ++m)
      if (m != k && sideOfPolygon(outline.holes[m], corner) == PolygonSide::Inside)
        throw Error(what + ": hole " + std::to_string(k) + " lies inside hole " + std::to_string(m) +
                    "; nested holes are not supported (an island in a hole is a separate plan)");
  }
}

}  // namespace

double signedArea(const Polygon2& polygon) {
  double a = 0;
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    const auto& p = polygon[i];
    const auto& q = polygon[(i + 1) % n];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

double outlineArea(const Outline& outline) {
  double a = std::abs(signedArea(outline.outer));
  for (const auto& h : outline.holes) a -= std::abs(signedArea(h));
  return a;
}

Outline outlineFromJson(const nlohmann::json& json, const std::string& what) {
  if (!json.is_object()) throw Error(what + " must be a JSON object {\"outer\": [[x, y], ...], \"holes\": [...]}");
  for (auto it = json.begin(); it != json.end(); ++it)
    if (it.key() != "outer" && it.key() != "holes" && it.key() != "points")
      throw Error("unknown key \"" + it.key() + "\" in " + what + "; known keys: outer, holes, points");
  if (!json.contains("outer")) throw Error(what + " has no \"outer\" polygon");
  Outline outline;
  outline.outer = polygonFromJson(json["outer"], what + ": outer");
  if (json.contains("holes")) {
    const auto& holes = json["holes"];
    if (!holes.is_array()) throw Error(what + ": holes must be an array of polygons");
    for (size_t k = 0; k < holes.size(); ++k)
      outline.holes.push_back(polygonFromJson(holes[k], what + ": holes[" + std::to_string(k) + "]"));
  }
  if (json.contains("points")) {
    outline.points = polygonFromJson(json["points"], what + ": points");
    if (json["points"].size() > 1 && json["points"].front() == json["points"].back())
      outline.points.push_back(outline.points.front());  // not a polygon: keep a repeated point (validation names it)
  }
  return outline;
}

nlohmann::json toJson(const Outline& outline) {
  auto poly = [](const Polygon2& p) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& x : p) a.push_back({x.x(), x.y()});
    return a;
  };
  nlohmann::json j;
  j["outer"] = poly(outline.outer);
  j["holes"] = nlohmann::json::array();
  for (const auto& h : outline.holes) j["holes"].push_back(poly(h));
  if (!outline.points.empty()) j["points"] = poly(outline.points);
  return j;
}

Outline readOutline(const std::string& path) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  if (!std::filesystem::exists(path)) throw Error("outline file " + path + " does not exist; check the path");
  Outline outline;
  if (ext == ".dxf") {
    outline = readDxfOutline(path);
  } else if (ext == ".json") {
    outline = outlineFromJson(readJsonFile(path, "outline"), path);
  } else {
    throw Error("outline " + path + ": unknown extension \"" + ext + "\"; use .json or .dxf");
  }
  validateOutline(outline, path);
  return outline;
}

void validateOutline(const Outline& outline, const std::string& what) {
  const std::vector<const Polygon2*> polys = polygonsOf(outline);
  const double extent = checkPolygonPoints(polys, what);
  checkCrossings(polys, what);
  checkAreas(polys, extent, what);
  checkInteriorPoints(outline, what);
  checkHolesInside(outline, what);
}

}  // namespace ff
