#include "tests/support/arched_plans.h"

#include <cmath>

#include "formfinding/plan/plan_mesher.h"
#include "formfinding/shell/load_map.h"

namespace fftest {

ff::Polygon2 arcPoints(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double sag, double spacing) {
  ff::Polygon2 out;
  const double chord = (b - a).norm();
  if (sag == 0) {
    const int n = std::max(1, static_cast<int>(std::ceil(chord / spacing)));
    for (int k = 1; k < n; ++k) out.push_back(a + (b - a) * (double(k) / n));
    return out;
  }
  const Eigen::Vector2d mid = 0.5 * (a + b), dir = (b - a) / chord, left(-dir.y(), dir.x());
  const double s = std::abs(sag), radius = (chord * chord / 4 + s * s) / (2 * s);
  const Eigen::Vector2d side = sag > 0 ? left : Eigen::Vector2d(-left);
  const Eigen::Vector2d centre = mid + (s - radius) * side;
  const double half = std::asin(std::min(1.0, chord / (2 * radius)));
  const double angle = s > radius ? 2 * M_PI - 2 * half : 2 * half;
  const int n = std::max(2, static_cast<int>(std::ceil(angle * radius / spacing)));
  const Eigen::Vector2d ra = a - centre;
  const double start = std::atan2(ra.y(), ra.x());
  const double turn = sag > 0 ? -angle : angle;  // left of a->b: clockwise about the centre
  for (int k = 1; k < n; ++k) {
    const double t = start + turn * k / n;
    out.emplace_back(centre.x() + radius * std::cos(t), centre.y() + radius * std::sin(t));
  }
  return out;
}

ff::TriMesh archedSquare(double side, double sag_fraction, double max_edge) {
  const Eigen::Vector2d c[4] = {{0, 0}, {side, 0}, {side, side}, {0, side}};
  ff::Outline o;
  for (int k = 0; k < 4; ++k) o.outer.push_back(c[k]);
  ff::Polygon2 ring;
  for (int k = 0; k < 4; ++k) {
    ring.push_back(c[k]);
    // Counter-clockwise outline: inward is to the left of each side.
    for (const auto& p : arcPoints(c[k], c[(k + 1) % 4], sag_fraction * side, 0.5 * max_edge)) ring.push_back(p);
  }
  o.outer = ring;
  ff::PlanMeshOptions options;
  options.max_edge = max_edge;
  return ff::meshPlan(o, options).mesh;
}

ff::TriMesh diskWithOculus(double r, double r_hole, double max_edge) {
  auto circle = [&](double radius) {
    ff::Polygon2 p;
    const int n = std::max(8, static_cast<int>(std::ceil(2 * M_PI * radius / max_edge)));
    for (int k = 0; k < n; ++k) p.emplace_back(radius * std::cos(2 * M_PI * k / n), radius * std::sin(2 * M_PI * k / n));
    return p;
  };
  ff::Outline o{circle(r), {circle(r_hole)}, {}};
  ff::PlanMeshOptions options;
  options.max_edge = max_edge;
  ff::TriMesh mesh = ff::meshPlan(o, options).mesh;
  // The mesher may split outline segments (points on chords, just inside a circle): put every
  // boundary vertex back on its circle, so that each boundary loop is exactly concyclic.
  for (auto v : mesh.vertices()) {
    if (!mesh.is_boundary(v)) continue;
    auto p = mesh.point(v);
    const double radius = std::hypot(p[0], p[1]) > 0.5 * (r + r_hole) ? r : r_hole;
    const double scale = radius / std::hypot(p[0], p[1]);
    p[0] *= scale;
    p[1] *= scale;
    mesh.set_point(v, p);
  }
  return mesh;
}

ff::ShellProblem uniformProblemOn(const ff::TriMesh& plan, const std::vector<bool>& support) {
  ff::ShellProblem p;
  p.plan = plan;
  p.support = support;
  p.support_height = Eigen::VectorXd::Zero(plan.n_vertices());
  p.loads = ff::uniformVertexLoads(plan, 1.0);
  return p;
}

}  // namespace fftest
