#include "formfinding/plan/outline_arching.h"

#include <cmath>
#include <string>

#include "formfinding/base/error.h"
#include "formfinding/base/format_number.h"
#include "formfinding/mesh/circular_arc.h"

namespace ff {

namespace {

struct ArchedPolygon {
  Polygon2 points;
  std::vector<bool> point_supported, segment_supported;
  int runs = 0;
};

// `into_plan_is_left`: the plan lies to the left of the polygon's direction of travel.
ArchedPolygon archPolygon(const Polygon2& poly, const std::vector<bool>& points, const std::vector<bool>& segments,
                          double sag, double spacing, bool into_plan_is_left) {
  const size_t n = poly.size();
  std::vector<bool> anchor(n, false);
  for (size_t k = 0; k < n; ++k) anchor[k] = points[k] || segments[k] || segments[(k + n - 1) % n];
  size_t first = 0;
  while (first < n && !anchor[first]) ++first;
  size_t anchors = 0;
  for (bool a : anchor) anchors += a;
  ArchedPolygon out;
  if (anchors < 2) {  // an opening, or a single support: nothing to arch
    out.points = poly;
    out.point_supported = points;
    out.segment_supported = segments;
    return out;
  }
  // Walk the polygon once from the first anchor; at each anchor either copy a supported segment or
  // replace the free run to the next anchor by an arc.
  size_t k = first;
  do {
    out.points.push_back(poly[k]);
    out.point_supported.push_back(points[k]);
    if (segments[k]) {
      out.segment_supported.push_back(true);
      k = (k + 1) % n;
      continue;
    }
    size_t next = (k + 1) % n;
    while (!anchor[next]) next = (next + 1) % n;
    const Eigen::Vector2d a = poly[k], b = poly[next];
    // pointOnArc bulges to the right of a -> b; the plan is on the right when it is not on the left.
    const auto arc = [&](double t) {
      return into_plan_is_left ? pointOnArc(b, a, sag, 1 - t) : pointOnArc(a, b, sag, t);
    };
    const int pieces = std::max(1, static_cast<int>(std::ceil(arcLength(a, b, sag) / spacing)));
    out.segment_supported.push_back(false);
    for (int j = 1; j < pieces; ++j) {
      out.points.push_back(arc(static_cast<double>(j) / pieces));
      out.point_supported.push_back(false);
      out.segment_supported.push_back(false);
    }
    ++out.runs;
    k = next;
  } while (k != first);
  return out;
}

}  // namespace

OutlineSupportParts OutlineSupportParts::none(const Outline& outline) {
  OutlineSupportParts p;
  p.points.emplace_back(outline.outer.size(), false);
  p.segments.emplace_back(outline.outer.size(), false);
  for (const auto& h : outline.holes) {
    p.points.emplace_back(h.size(), false);
    p.segments.emplace_back(h.size(), false);
  }
  return p;
}

ArchedOutline archOutline(const Outline& outline, const OutlineSupportParts& supported, double sag, double spacing) {
  if (!(sag > 0 && sag < 0.5))
    throw Error("free_edges.sag = " + formatNumber(sag) +
                " must be in (0, 0.5): the rise of each free edge's arc as a fraction of its chord (0.1 is usual)");
  if (!(spacing > 0)) throw Error("outline arching: the point spacing must be positive");
  const size_t polygons = 1 + outline.holes.size();
  if (supported.points.size() != polygons || supported.segments.size() != polygons)
    throw Error("outline arching: supported parts for " + std::to_string(supported.points.size()) + " polygons, the outline has " +
                std::to_string(polygons));
  ArchedOutline out;
  out.outline.points = outline.points;
  for (size_t p = 0; p < polygons; ++p) {
    const Polygon2& poly = p == 0 ? outline.outer : outline.holes[p - 1];
    if (supported.points[p].size() != poly.size() || supported.segments[p].size() != poly.size())
      throw Error("outline arching: supported flags of polygon " + std::to_string(p) + " do not match its points");
    // The domain is left of a counter-clockwise outer polygon, right of a counter-clockwise hole.
    const bool ccw = signedArea(poly) > 0;
    const ArchedPolygon a =
        archPolygon(poly, supported.points[p], supported.segments[p], sag, spacing, p == 0 ? ccw : !ccw);
    (p == 0 ? out.outline.outer : out.outline.holes.emplace_back()) = a.points;
    out.supported.points.push_back(a.point_supported);
    out.supported.segments.push_back(a.segment_supported);
    out.runs += a.runs;
  }
  validateOutline(out.outline, "the outline arched by free_edges.sag = " + formatNumber(sag));
  return out;
}

}  // namespace ff
