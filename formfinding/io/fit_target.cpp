#include "formfinding/io/fit_target.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <iterator>
#include <list>
#include <optional>
#include <vector>

#include "formfinding/base/csv.h"
#include "formfinding/base/error.h"
#include "formfinding/base/format_number.h"
#include "formfinding/io/project_json.h"
#include "formfinding/mesh/mesh_io.h"
#include "formfinding/shell/load_map.h"

namespace ff {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangle = K::Triangle_3;
using TriangleIt = std::vector<Triangle>::const_iterator;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_triangle_primitive<K, TriangleIt>>>;

// The heights at which the vertical line through (x, y) meets the target triangles (their ids from
// the tree: exact predicates, so a line through a shared edge or corner meets every triangle around
// it). Each height is the triangle's plane at (x, y) by plan barycentric coordinates (exact at its
// corners); a vertical triangle (zero plan area) gives its lowest and highest corner.
std::vector<double> lineHeights(const Tree& tree, double x, double y) {
  const K::Line_3 line(K::Point_3(x, y, 0), K::Direction_3(0, 0, 1));
  std::vector<TriangleIt> hits;
  tree.all_intersected_primitives(line, std::back_inserter(hits));
  std::vector<double> z;
  for (TriangleIt t : hits) {
    const K::Point_3 &a = t->vertex(0), &b = t->vertex(1), &c = t->vertex(2);
    const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    const double scale = std::max({std::abs(b.x() - a.x()), std::abs(c.x() - a.x()), std::abs(b.y() - a.y()),
                                   std::abs(c.y() - a.y())});
    if (std::abs(det) <= 1e-14 * scale * scale) {
      z.push_back(std::min({a.z(), b.z(), c.z()}));
      z.push_back(std::max({a.z(), b.z(), c.z()}));
      continue;
    }
    const double lb = ((x - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (y - a.y())) / det;
    const double lc = ((b.x() - a.x()) * (y - a.y()) - (x - a.x()) * (b.y() - a.y())) / det;
    z.push_back(a.z() + lb * (b.z() - a.z()) + lc * (c.z() - a.z()));
  }
  return z;
}

namespace fs = std::filesystem;
using nlohmann::json;

using namespace project_json;  // the project reader's rules (project_json.h)

std::string vertexList(const std::vector<int>& ids) {
  std::string s;
  for (size_t k = 0; k < ids.size() && k < 5; ++k) s += (k ? ", " : "") + std::to_string(ids[k]);
  if (ids.size() > 5) s += ", ...";
  return s;
}
}  // namespace

// "target" (fit_target.h): exactly one of "mesh", "image" (with "min" and "max") or "csv".
TargetSpec parseTargetSection(const json& j, const std::string& base_dir) {
  if (!j.is_object())
    throw Error("target must be an object: {\"mesh\": FILE} | {\"image\": PNG, \"min\": a, \"max\": b} | {\"csv\": FILE}");
  checkKeys(j, "target", {"mesh", "image", "min", "max", "csv"});
  TargetSpec t;
  const int sources = int(j.contains("mesh")) + int(j.contains("image")) + int(j.contains("csv"));
  if (sources != 1) throw Error("target needs exactly one of \"mesh\", \"image\" or \"csv\"");
  if (j.contains("mesh")) {
    t.kind = TargetSpec::Kind::Mesh;
    t.path = resolve(string(j["mesh"], "target.mesh"), base_dir, "target.mesh");
  } else if (j.contains("csv")) {
    t.kind = TargetSpec::Kind::Csv;
    t.path = resolve(string(j["csv"], "target.csv"), base_dir, "target.csv");
  } else {
    t.kind = TargetSpec::Kind::Image;
    t.path = resolve(string(j["image"], "target.image"), base_dir, "target.image");
    if (!j.contains("min") || !j.contains("max"))
      throw Error("target.image needs \"min\" and \"max\": the heights of black and of white pixels");
    t.min = number(j["min"], "target.min");
    t.max = number(j["max"], "target.max");
  }
  if (t.kind != TargetSpec::Kind::Image && (j.contains("min") || j.contains("max")))
    throw Error("target.min and target.max belong to an image target only");
  return t;
}

// "fit" (fit_target.h): {"supports": "fixed" | "free_heights", "plan": "fixed" | "free"}.
FitSettings parseFitSection(const json& j) {
  if (!j.is_object()) throw Error("fit must be an object {\"supports\": \"fixed\" | \"free_heights\", \"plan\": \"fixed\" | \"free\"}");
  checkKeys(j, "fit", {"supports", "plan"});
  FitSettings f;
  if (j.contains("supports")) {
    const std::string s = string(j["supports"], "fit.supports");
    if (s == "free_heights") f.supports = FitSupports::FreeHeights;
    else if (s != "fixed") throw Error("fit.supports = \"" + s + "\" is unknown: use \"fixed\" or \"free_heights\"");
  }
  if (j.contains("plan")) {
    const std::string s = string(j["plan"], "fit.plan");
    if (s == "free") f.plan = FitPlan::Free;
    else if (s != "fixed") throw Error("fit.plan = \"" + s + "\" is unknown: use \"fixed\" or \"free\"");
  }
  return f;
}

json targetToJson(const TargetSpec& t, const std::string& base_dir) {
  switch (t.kind) {
    case TargetSpec::Kind::None: break;
    case TargetSpec::Kind::Mesh: return {{"mesh", relativeTo(t.path, base_dir)}};
    case TargetSpec::Kind::Csv: return {{"csv", relativeTo(t.path, base_dir)}};
    case TargetSpec::Kind::Image: return {{"image", relativeTo(t.path, base_dir)}, {"min", t.min}, {"max", t.max}};
  }
  return json::object();
}

json fitToJson(const FitSettings& f) { return {{"supports", toString(f.supports)}, {"plan", toString(f.plan)}}; }

const char* toString(FitSupports s) { return s == FitSupports::Fixed ? "fixed" : "free_heights"; }
const char* toString(FitPlan p) { return p == FitPlan::Fixed ? "fixed" : "free"; }

Eigen::VectorXd projectVertically(const TriMesh& plan, const TriangleSoup& target, const std::string& what) {
  if (target.F.rows() == 0) throw Error(what + " has no triangles; give a triangle mesh of the target surface");
  std::vector<Triangle> triangles;
  triangles.reserve(static_cast<size_t>(target.F.rows()));
  auto point = [&](int v) { return K::Point_3(target.V(v, 0), target.V(v, 1), target.V(v, 2)); };
  for (Eigen::Index f = 0; f < target.F.rows(); ++f) {
    const Triangle t(point(target.F(f, 0)), point(target.F(f, 1)), point(target.F(f, 2)));
    if (!t.is_degenerate()) triangles.push_back(t);
  }
  if (triangles.empty()) throw Error(what + " has only degenerate triangles; give a triangle mesh of the target surface");
  const Tree tree(triangles.cbegin(), triangles.cend());
  const double size = (target.V.colwise().maxCoeff() - target.V.colwise().minCoeff()).norm();
  const double tol = 1e-9 * std::max(size, 1e-300);
  Eigen::VectorXd z(static_cast<Eigen::Index>(plan.n_vertices()));
  std::vector<int> missed;
  for (auto v : plan.vertices()) {
    const auto& p = plan.point(v);
    const std::vector<double> h = lineHeights(tree, p[0], p[1]);
    if (h.empty()) {
      missed.push_back(v.idx());
      continue;
    }
    const auto [lo, hi] = std::minmax_element(h.begin(), h.end());
    if (*hi - *lo > tol)
      throw Error(what + " is not a height field over the plan (it folds): the vertical line of plan vertex " +
                  std::to_string(v.idx()) + " meets it at heights " + formatNumber(*lo) + " and " + formatNumber(*hi) +
                  "; give a surface that every vertical line meets once");
    z[v.idx()] = 0.5 * (*lo + *hi);
  }
  if (!missed.empty())
    throw Error(what + " does not cover the plan: the vertical lines of " + std::to_string(missed.size()) +
                " plan vertices miss it (vertices " + vertexList(missed) + "); extend the target over the whole plan");
  return z;
}

Eigen::VectorXd targetHeights(const TriMesh& plan, const TargetSpec& target) {
  const int nv = static_cast<int>(plan.n_vertices());
  switch (target.kind) {
    case TargetSpec::Kind::None: break;
    case TargetSpec::Kind::Mesh: return projectVertically(plan, readTriangleSoup(target.path, Polygons::Fan),
                                                       "target.mesh " + target.path);
    case TargetSpec::Kind::Csv: return readVertexValues(target.path, "z", nv, true);
    case TargetSpec::Kind::Image: {
      double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
      for (auto v : plan.vertices()) {
        const auto& p = plan.point(v);
        x0 = std::min(x0, p[0]), x1 = std::max(x1, p[0]), y0 = std::min(y0, p[1]), y1 = std::max(y1, p[1]);
      }
      const ImageLoadMap map(readGreyPng(target.path), x0, y0, x1, y1, target.min, target.max);
      Eigen::VectorXd z(nv);
      for (auto v : plan.vertices()) z[v.idx()] = map.intensity(plan.point(v)[0], plan.point(v)[1]);
      return z;
    }
  }
  throw Error("the project has no \"target\": add \"target\": {\"mesh\": FILE} | {\"image\": PNG, \"min\": a, \"max\": b} | "
              "{\"csv\": FILE}");
}

}  // namespace ff
