#include "formfinding/io/outline_supports.h"

#include <cmath>
#include <string>

#include "formfinding/base/error.h"

namespace ff {

namespace {

double outlineSize(const Outline& o) {
  Eigen::Vector2d lo = o.outer.front(), hi = lo;
  for (const auto& p : o.outer) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

double distanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double t = d.squaredNorm() > 0 ? std::min(1.0, std::max(0.0, (p - a).dot(d) / d.squaredNorm())) : 0.0;
  return (a + t * d - p).norm();
}

Polygon2& polygon(Outline& o, size_t k) { return k == 0 ? o.outer : o.holes[k - 1]; }

// Inserts p into the polygon nearest to it if it lies on it; returns whether it did (and marks it).
bool placeOnOutline(Outline& o, OutlineSupportParts& parts, const Eigen::Vector2d& p, double tol) {
  for (size_t k = 0; k <= o.holes.size(); ++k) {
    Polygon2& poly = polygon(o, k);
    for (size_t i = 0; i < poly.size(); ++i) {
      if ((poly[i] - p).norm() <= tol) {
        parts.points[k][i] = true;
        return true;
      }
    }
    for (size_t i = 0; i < poly.size(); ++i) {
      const Eigen::Vector2d a = poly[i], b = poly[(i + 1) % poly.size()];
      if (distanceToSegment(p, a, b) > tol) continue;
      poly.insert(poly.begin() + static_cast<long>(i) + 1, p);
      parts.points[k].insert(parts.points[k].begin() + static_cast<long>(i) + 1, true);
      const bool segment = parts.segments[k][i];  // both halves keep the segment's support
      parts.segments[k].insert(parts.segments[k].begin() + static_cast<long>(i) + 1, segment);
      return true;
    }
  }
  return false;
}

void supportWholePolygon(OutlineSupportParts& parts, size_t k) {
  parts.points[k].assign(parts.points[k].size(), true);
  parts.segments[k].assign(parts.segments[k].size(), true);
}

}  // namespace

OutlineSupports outlineSupports(const Outline& outline, const SupportSpec& spec) {
  OutlineSupports out;
  out.outline = outline;
  out.parts = OutlineSupportParts::none(outline);
  const double tol = 1e-9 * outlineSize(outline);
  for (size_t k = 0; k <= outline.holes.size(); ++k) {
    if (spec.boundary == BoundarySupports::All || (spec.boundary == BoundarySupports::Outer && k == 0))
      supportWholePolygon(out.parts, k);
    if (spec.corners) {
      const Polygon2& poly = polygon(out.outline, k);
      const size_t n = poly.size();
      const double cos_limit = std::cos(kCornerAngleDeg * M_PI / 180);
      for (size_t i = 0; i < n; ++i) {
        const Eigen::Vector2d in = poly[i] - poly[(i + n - 1) % n], to = poly[(i + 1) % n] - poly[i];
        if (in.dot(to) < cos_limit * in.norm() * to.norm()) out.parts.points[k][i] = true;
      }
    }
  }
  for (size_t j = 0; j < spec.segments.size(); ++j) {
    const int s = spec.segments[j];
    if (s < 0 || s >= static_cast<int>(outline.outer.size()))
      throw Error("supports.segments[" + std::to_string(j) + "] = " + std::to_string(s) + ": the outer outline has " +
                  std::to_string(outline.outer.size()) + " segments (0 to " + std::to_string(outline.outer.size() - 1) +
                  ", segment k from point k to point k + 1)");
    out.parts.segments[0][static_cast<size_t>(s)] = true;
    out.parts.points[0][static_cast<size_t>(s)] = true;
    out.parts.points[0][(static_cast<size_t>(s) + 1) % outline.outer.size()] = true;
  }
  for (size_t j = 0; j < spec.holes.size(); ++j) {
    const int h = spec.holes[j];
    if (h < 0 || h >= static_cast<int>(outline.holes.size()))
      throw Error("supports.holes[" + std::to_string(j) + "] = " + std::to_string(h) + ": the outline has " +
                  std::to_string(outline.holes.size()) + " hole(s)" +
                  (outline.holes.empty() ? "" : " (0 to " + std::to_string(outline.holes.size() - 1) + ")"));
    supportWholePolygon(out.parts, static_cast<size_t>(h) + 1);
  }
  for (const auto& p : spec.points) {
    if (placeOnOutline(out.outline, out.parts, {p.x, p.y}, tol))
      out.on_outline.push_back(p);
    else
      out.pillars.push_back(p);
  }
  return out;
}

std::vector<bool> supportsOnOutline(const TriMesh& plan, const Outline& outline, const OutlineSupportParts& parts) {
  std::vector<bool> support(plan.n_vertices(), false);
  const double tol = 1e-9 * outlineSize(outline);
  for (auto v : plan.vertices()) {
    if (!plan.is_boundary(v)) continue;
    const Eigen::Vector2d p(plan.point(v)[0], plan.point(v)[1]);
    for (size_t k = 0; k <= outline.holes.size() && !support[v.idx()]; ++k) {
      const Polygon2& poly = k == 0 ? outline.outer : outline.holes[k - 1];
      for (size_t i = 0; i < poly.size(); ++i) {
        const bool at_point = parts.points[k][i] && (poly[i] - p).norm() <= tol;
        const bool on_segment = parts.segments[k][i] && distanceToSegment(p, poly[i], poly[(i + 1) % poly.size()]) <= tol;
        if (at_point || on_segment) {
          support[v.idx()] = true;
          break;
        }
      }
    }
  }
  return support;
}

OutlineToMesh outlineToMesh(const Outline& outline, const SupportSpec& spec, std::optional<double> sag, double max_edge) {
  OutlineToMesh out{outlineSupports(outline, spec), {}};
  out.arched = sag ? archOutline(out.supports.outline, out.supports.parts, *sag, 0.5 * max_edge)
                   : ArchedOutline{out.supports.outline, out.supports.parts, 0};
  return out;
}

}  // namespace ff
