#include "formfinding/io/project.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <limits>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/error.h"
#include "formfinding/base/format_number.h"
#include "formfinding/base/json_file.h"
#include "formfinding/mesh/mesh_io.h"
#include "formfinding/io/fit_target.h"
#include "formfinding/io/outline_supports.h"
#include "formfinding/plan/outline_arching.h"
#include "formfinding/plan/plan_mesher.h"
#include "formfinding/io/project_json.h"
#include "formfinding/shell/free_edge_arching.h"

namespace ff {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using namespace project_json;  // the reader's rules for values (project_json.h)

PlanSpec parsePlan(const json& j, const std::string& base_dir) {
  PlanSpec plan;
  if (j.is_string()) {
    plan.mesh_path = resolve(j.get<std::string>(), base_dir, "plan");
    return plan;
  }
  if (!j.is_object())
    throw Error("plan must be a mesh path (a string) or {\"outline\": \"outline.json\", \"max_edge\": L}");
  checkKeys(j, "plan", {"outline", "max_edge"});
  if (!j.contains("outline")) throw Error("plan.outline is missing: give the outline file (.json or .dxf)");
  if (!j.contains("max_edge")) throw Error("plan.max_edge is missing: give the largest edge length of the plan mesh");
  plan.outline_path = resolve(string(j["outline"], "plan.outline"), base_dir, "plan.outline");
  plan.max_edge = positive(j["max_edge"], "plan.max_edge");
  return plan;
}

SupportSpec parseSupports(const json& j) {
  SupportSpec s;
  if (j.is_string()) {
    if (j.get<std::string>() != "boundary")
      throw Error("supports = \"" + j.get<std::string>() + "\" is unknown: use \"boundary\" or {\"vertices\": [ids]}");
    return s;
  }
  if (!j.is_object())
    throw Error("supports must be \"boundary\" or an object {\"boundary\": bool, \"vertices\": [ids], \"heights\": {\"id\": z}}");
  checkKeys(j, "supports", {"boundary", "corners", "vertices", "points", "heights", "segments", "holes"});
  for (const char* key : {"segments", "holes"}) {
    if (!j.contains(key)) continue;
    const json& v = j[key];
    const std::string path = std::string("supports.") + key;
    if (!v.is_array()) throw Error(path + " must be an array of indices (0-based)");
    std::vector<int>& out = std::string(key) == "segments" ? s.segments : s.holes;
    for (size_t k = 0; k < v.size(); ++k) {
      const std::string where = path + "[" + std::to_string(k) + "]";
      if (!v[k].is_number_integer() || v[k].get<long long>() < 0 || v[k].get<long long>() > 1000000000)
        throw Error(where + " must be a non-negative integer index");
      const int index = static_cast<int>(v[k].get<long long>());
      if (std::find(out.begin(), out.end(), index) != out.end()) throw Error(where + " = " + std::to_string(index) + " is listed twice");
      out.push_back(index);
    }
  }
  s.boundary = BoundarySupports::None;
  if (j.contains("boundary")) {
    const json& b = j["boundary"];
    if (b.is_string() && b.get<std::string>() == "outer")
      s.boundary = BoundarySupports::Outer;
    else if (b.is_boolean())
      s.boundary = b.get<bool>() ? BoundarySupports::All : BoundarySupports::None;
    else
      throw Error("supports.boundary must be true (every boundary loop), false or \"outer\" (the outer loop; holes free)");
  }
  if (j.contains("corners")) s.corners = boolean(j["corners"], "supports.corners");
  if (j.contains("vertices")) {
    const json& v = j["vertices"];
    if (!v.is_array()) throw Error("supports.vertices must be an array of vertex ids");
    for (size_t k = 0; k < v.size(); ++k) s.vertices.push_back(vertexId(v[k], "supports.vertices[" + std::to_string(k) + "]"));
  }
  if (j.contains("points")) {
    const json& pts = j["points"];
    if (!pts.is_array()) throw Error("supports.points must be an array of [x, y] or [x, y, z]");
    for (size_t k = 0; k < pts.size(); ++k) {
      const std::string path = "supports.points[" + std::to_string(k) + "]";
      const json& q = pts[k];
      if (!q.is_array() || q.size() < 2 || q.size() > 3)
        throw Error(path + " must be [x, y] or [x, y, z] (z = support height)");
      SupportSpec::Point point;
      point.x = number(q[0], path + "[0]");
      point.y = number(q[1], path + "[1]");
      if (q.size() == 3) point.z = number(q[2], path + "[2]");
      s.points.push_back(point);
    }
  }
  if (j.contains("heights")) {
    const json& h = j["heights"];
    if (!h.is_object()) throw Error("supports.heights must be an object {\"vertex id\": z}");
    for (auto it = h.begin(); it != h.end(); ++it) {
      const std::string path = "supports.heights[\"" + it.key() + "\"]";
      size_t used = 0;
      long id = -1;
      try {
        id = std::stol(it.key(), &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != it.key().size() || id < 0 || id > std::numeric_limits<int>::max())
        throw Error(path + ": the key must be a vertex id (a non-negative integer)");
      s.heights[static_cast<int>(id)] = number(it.value(), path);
    }
  }
  return s;
}

void parseLoads(const json& j, const std::string& base_dir, LoadSpec& loads, SelfWeight& self_weight) {
  if (!j.is_object()) throw Error("loads must be an object, e.g. {\"uniform\": 1}");
  checkKeys(j, "loads", {"uniform", "image", "min", "max", "csv", "point_loads", "self_weight"});
  const int sources = int(j.contains("uniform")) + int(j.contains("image")) + int(j.contains("csv"));
  if (sources > 1) throw Error("loads has more than one of uniform, image, csv; give one intensity source");
  loads = LoadSpec();
  loads.kind = LoadSpec::Kind::None;
  if (j.contains("uniform")) {
    loads.kind = LoadSpec::Kind::Uniform;
    loads.uniform = nonNegative(j["uniform"], "loads.uniform");
  }
  if (!j.contains("image") && (j.contains("min") || j.contains("max")))
    throw Error(std::string("loads.") + (j.contains("min") ? "min" : "max") + " is only used with loads.image");
  if (j.contains("image")) {
    loads.kind = LoadSpec::Kind::Image;
    const json& img = j["image"];
    const json* min = j.contains("min") ? &j["min"] : nullptr;
    const json* max = j.contains("max") ? &j["max"] : nullptr;
    std::string prefix = "loads.";
    if (img.is_string()) {
      loads.image_path = resolve(img.get<std::string>(), base_dir, "loads.image");
    } else if (img.is_object()) {
      checkKeys(img, "loads.image", {"path", "min", "max"});
      if (min || max) throw Error("loads.min/max go inside loads.image when it is an object");
      if (!img.contains("path")) throw Error("loads.image.path is missing: give the PNG load map");
      loads.image_path = resolve(string(img["path"], "loads.image.path"), base_dir, "loads.image.path");
      min = img.contains("min") ? &img["min"] : nullptr;
      max = img.contains("max") ? &img["max"] : nullptr;
      prefix = "loads.image.";
    } else {
      throw Error("loads.image must be a PNG path (a string) or {\"path\": ..., \"min\": a, \"max\": b}");
    }
    if (!max) throw Error(prefix + "max is missing: give the intensity of white pixels (force per plan area)");
    loads.image_min = min ? nonNegative(*min, prefix + "min") : 0.0;
    loads.image_max = nonNegative(*max, prefix + "max");
  }
  if (j.contains("csv")) {
    loads.kind = LoadSpec::Kind::Csv;
    loads.csv_path = resolve(string(j["csv"], "loads.csv"), base_dir, "loads.csv");
  }
  if (j.contains("point_loads")) {
    const json& p = j["point_loads"];
    if (!p.is_array()) throw Error("loads.point_loads must be an array of {\"vertex\": i, \"load\": p}");
    for (size_t k = 0; k < p.size(); ++k) {
      const std::string path = "loads.point_loads[" + std::to_string(k) + "]";
      if (!p[k].is_object()) throw Error(path + " must be an object {\"vertex\": i, \"load\": p}");
      checkKeys(p[k], path, {"vertex", "load"});
      if (!p[k].contains("vertex") || !p[k].contains("load")) throw Error(path + " needs both \"vertex\" and \"load\"");
      loads.point_loads.push_back({vertexId(p[k]["vertex"], path + ".vertex"), nonNegative(p[k]["load"], path + ".load")});
    }
  }
  self_weight = SelfWeight();
  if (j.contains("self_weight")) {
    const json& s = j["self_weight"];
    if (!s.is_object()) throw Error("loads.self_weight must be an object {\"density\": rho, \"thickness\": t}");
    checkKeys(s, "loads.self_weight", {"density", "thickness"});
    if (!s.contains("density") || !s.contains("thickness"))
      throw Error("loads.self_weight needs both \"density\" (force per volume) and \"thickness\" (length)");
    self_weight.density = nonNegative(s["density"], "loads.self_weight.density");
    self_weight.thickness = nonNegative(s["thickness"], "loads.self_weight.thickness");
  }
}

}  // namespace

double metresPerUnit(const std::string& units) {
  if (units == "m") return 1.0;
  if (units == "mm") return 1e-3;
  if (units == "cm") return 1e-2;
  if (units == "ft") return 0.3048;
  if (units == "in") return 0.0254;
  throw Error("units = \"" + units + "\" is unknown: use \"m\", \"mm\", \"cm\", \"ft\" or \"in\"");
}

Project parseProject(const json& j, const std::string& base_dir) {
  if (!j.is_object()) throw Error("a project must be a JSON object with at least a \"plan\"");
  checkKeys(j, "", {"name", "description", "plan", "supports", "loads", "H", "rise", "method", "ipopt_dual_metric",
                    "max_iterations", "free_edges", "units", "packing", "export", "target", "fit"});
  Project p;
  p.base_dir = base_dir;
  p.raw = j;
  if (j.contains("name")) p.name = string(j["name"], "name");
  if (j.contains("description")) p.description = string(j["description"], "description");
  if (!j.contains("plan")) throw Error("the project has no \"plan\": give a plan mesh path or {\"outline\": ..., \"max_edge\": L}");
  p.plan = parsePlan(j["plan"], base_dir);
  if (j.contains("supports")) p.supports = parseSupports(j["supports"]);
  if (j.contains("loads")) {
    parseLoads(j["loads"], base_dir, p.loads, p.self_weight);
  } else {
    p.loads.kind = LoadSpec::Kind::Uniform;
    p.loads.uniform = 1.0;
  }
  if (j.contains("H")) {
    const json& h = j["H"];
    if (h.is_string()) {
      if (h.get<std::string>() != "auto") throw Error("H must be a positive number or \"auto\"");
    } else {
      if (!h.is_number()) throw Error("H must be a positive number or \"auto\"");
      p.H = positive(h, "H");
    }
  }
  if (j.contains("rise") && !j["rise"].is_null()) p.rise = positive(j["rise"], "rise");
  if (j.contains("method")) {
    const std::string m = string(j["method"], "method");
    try {
      p.method = parseCompressionMethod(m);
    } catch (const Error& e) {
      throw Error(std::string("method: ") + e.what());
    }
  }
  if (j.contains("ipopt_dual_metric")) p.ipopt_dual_metric = boolean(j["ipopt_dual_metric"], "ipopt_dual_metric");
  if (j.contains("max_iterations")) {
    const json& m = j["max_iterations"];
    if (!m.is_number_integer() || m.get<long long>() < 1 || m.get<long long>() > 1000000000)
      throw Error("max_iterations must be a positive integer (the limit of each weight solve)");
    p.max_iterations = static_cast<int>(m.get<long long>());
  }
  if (j.contains("free_edges")) {
    const json& f = j["free_edges"];
    if (!f.is_object()) throw Error("free_edges must be an object {\"sag\": s} (s: a fraction of each free edge's chord)");
    checkKeys(f, "free_edges", {"sag"});
    if (!f.contains("sag")) throw Error("free_edges needs \"sag\": the rise of each free edge's arc as a fraction of its chord");
    const double sag = number(f["sag"], "free_edges.sag");
    if (!(sag > 0 && sag < 0.5))
      throw Error("free_edges.sag = " + formatNumber(sag) + " must be in (0, 0.5): the rise of each free edge's arc as a "
                  "fraction of its chord (0.1 is usual)");
    p.free_edge_sag = sag;
  }
  if (j.contains("units")) {
    p.units = string(j["units"], "units");
    metresPerUnit(p.units);
  }
  if (j.contains("packing")) {
    if (!j["packing"].is_object()) throw Error("packing must be an object");
    p.packing = j["packing"];
  }
  if (j.contains("export")) {
    if (!j["export"].is_array()) throw Error("export must be an array");
    p.exports = j["export"];
  }
  // formfind fit's sections (fit_target.h), checked here so that a bad one fails at load time.
  if (j.contains("target")) parseTargetSection(j["target"], base_dir);
  if (j.contains("fit")) parseFitSection(j["fit"]);
  return p;
}

Project loadProject(const std::string& path) {
  const json j = readJsonFile(path, "project");
  try {
    Project p = parseProject(j, fs::absolute(path).parent_path().string());
    p.path = path;
    return p;
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
}

json toJson(const Project& p, const std::string& base_dir_in) {
  const std::string base = base_dir_in.empty() ? p.base_dir : base_dir_in;
  json j = json::object();
  if (!p.name.empty()) j["name"] = p.name;
  if (!p.description.empty()) j["description"] = p.description;
  if (p.plan.isOutline())
    j["plan"] = {{"outline", relativeTo(p.plan.outline_path, base)}, {"max_edge", p.plan.max_edge}};
  else
    j["plan"] = relativeTo(p.plan.mesh_path, base);
  if (p.supports.boundary == BoundarySupports::All && !p.supports.corners && p.supports.vertices.empty() &&
      p.supports.heights.empty() && p.supports.points.empty() && p.supports.segments.empty() && p.supports.holes.empty()) {
    j["supports"] = "boundary";
  } else {
    json s = {{"boundary", p.supports.boundary == BoundarySupports::Outer ? json("outer")
                                                                         : json(p.supports.boundary == BoundarySupports::All)},
              {"vertices", p.supports.vertices}};
    if (p.supports.corners) s["corners"] = true;
    if (!p.supports.segments.empty()) s["segments"] = p.supports.segments;
    if (!p.supports.holes.empty()) s["holes"] = p.supports.holes;
    if (!p.supports.points.empty()) {
      json pts = json::array();
      for (const auto& q : p.supports.points) {
        json a = {q.x, q.y};
        if (q.z) a.push_back(*q.z);
        pts.push_back(a);
      }
      s["points"] = pts;
    }
    if (!p.supports.heights.empty()) {
      json h = json::object();
      for (const auto& [id, z] : p.supports.heights) h[std::to_string(id)] = z;
      s["heights"] = h;
    }
    j["supports"] = s;
  }
  json loads = json::object();
  switch (p.loads.kind) {
    case LoadSpec::Kind::None: break;
    case LoadSpec::Kind::Uniform: loads["uniform"] = p.loads.uniform; break;
    case LoadSpec::Kind::Image:
      loads["image"] = relativeTo(p.loads.image_path, base);
      loads["min"] = p.loads.image_min;
      loads["max"] = p.loads.image_max;
      break;
    case LoadSpec::Kind::Csv: loads["csv"] = relativeTo(p.loads.csv_path, base); break;
  }
  if (!p.loads.point_loads.empty()) {
    json pl = json::array();
    for (const auto& q : p.loads.point_loads) pl.push_back({{"vertex", q.vertex}, {"load", q.load}});
    loads["point_loads"] = pl;
  }
  if (p.self_weight.density != 0 || p.self_weight.thickness != 0)
    loads["self_weight"] = {{"density", p.self_weight.density}, {"thickness", p.self_weight.thickness}};
  j["loads"] = loads;
  if (p.H) j["H"] = *p.H;
  else j["H"] = "auto";
  if (p.rise) j["rise"] = *p.rise;
  j["method"] = toString(p.method);
  j["ipopt_dual_metric"] = p.ipopt_dual_metric;
  if (p.max_iterations) j["max_iterations"] = *p.max_iterations;
  if (p.free_edge_sag) j["free_edges"] = {{"sag", *p.free_edge_sag}};
  j["units"] = p.units;
  if (!p.packing.empty()) j["packing"] = p.packing;
  if (!p.exports.empty()) j["export"] = p.exports;
  if (p.raw.is_object() && p.raw.contains("target"))
    j["target"] = targetToJson(parseTargetSection(p.raw["target"], p.base_dir), base);
  if (p.raw.is_object() && p.raw.contains("fit")) j["fit"] = fitToJson(parseFitSection(p.raw["fit"]));
  return j;
}

void saveProject(const Project& project, const std::string& path) {
  const std::string dir = fs::absolute(path).parent_path().string();
  const json j = toJson(project, dir);
  writeFileAtomically(path, [&](std::ostream& os) { os << j.dump(2) << "\n"; });
}

namespace {

// An outline meshed with the extra points as vertices (pillars given by position).
TriMesh meshOutlinePlan(Outline outline, const PlanSpec& spec, const std::vector<Eigen::Vector2d>& extra_points) {
  PlanMeshOptions options;
  options.max_edge = spec.max_edge;
  for (const auto& p : extra_points)
    if (std::find(outline.points.begin(), outline.points.end(), p) == outline.points.end()) outline.points.push_back(p);
  validateOutline(outline, spec.outline_path + " with the support points");
  return meshPlan(outline, options).mesh;
}

// The plan checked as loadPlan says (planar, counter-clockwise; `what` names it in messages).
TriMesh checkedPlan(TriMesh mesh, const std::string& what) {
  Eigen::MatrixX3d V = vertexMatrix(mesh);
  Eigen::MatrixX3i F = faceMatrix(mesh);
  const double zmin = V.col(2).minCoeff(), zmax = V.col(2).maxCoeff();
  const double size = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
  if (zmax - zmin > 1e-12 * size)
    throw Error("plan is not planar: z ranges from " + formatNumber(zmin) + " to " + formatNumber(zmax) +
                "; a plan must have all z equal (" + what + ")");
  if (zmax != zmin)
    for (const auto& v : mesh.vertices()) {
      auto x = mesh.point(v);
      x[2] = zmin;
      mesh.set_point(v, x);
    }
  Eigen::Index clockwise = 0, first_cw = -1, first_ccw = -1;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const double cross = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    if (cross < 0) {
      ++clockwise;
      if (first_cw < 0) first_cw = f;
    } else if (first_ccw < 0) {
      first_ccw = f;
    }
  }
  if (clockwise > 0 && clockwise < F.rows())
    throw Error("plan folds over itself: " + std::to_string(clockwise) + " of " + std::to_string(F.rows()) +
                " faces are clockwise seen from +z, the others counter-clockwise (face " +
                std::to_string(clockwise * 2 < F.rows() ? first_cw : first_ccw) + " is in the minority); a plan must be a flat mesh without overlaps (" + what + ")");
  if (clockwise < F.rows()) return mesh;
  F.col(1).swap(F.col(2));  // every face clockwise: reverse them all, vertex and face order kept
  V.col(2).setConstant(zmin);
  return buildMesh(V, F);
}

}  // namespace

TriMesh loadPlan(const PlanSpec& spec, const std::vector<Eigen::Vector2d>& extra_points) {
  if (spec.isOutline()) return checkedPlan(meshOutlinePlan(readOutline(spec.outline_path), spec, extra_points), spec.outline_path);
  if (spec.mesh_path.empty()) throw Error("the project has no plan mesh");
  return checkedPlan(loadMesh(spec.mesh_path), spec.mesh_path);
}

namespace {

// An outline plan: the supports are resolved on the outline (outline_supports.h), its free runs
// arched when "free_edges" asks, the (arched) outline meshed with the pillars as vertices.
void outlinePlanWithParts(const Project& project, ShellProblem& problem) {
  const OutlineToMesh resolved =
      outlineToMesh(readOutline(project.plan.outline_path), project.supports, project.free_edge_sag, project.plan.max_edge);
  const OutlineSupports& on = resolved.supports;
  const ArchedOutline& arched = resolved.arched;
  std::vector<Eigen::Vector2d> pillars;
  for (const auto& p : on.pillars) pillars.emplace_back(p.x, p.y);
  problem.plan = checkedPlan(meshOutlinePlan(arched.outline, project.plan, pillars), project.plan.outline_path);
  SupportSpec rest = project.supports;  // what the outline did not resolve: ids, heights, pillars
  rest.boundary = BoundarySupports::None;
  rest.corners = false;
  rest.segments.clear();
  rest.holes.clear();
  rest.points = on.pillars;
  ResolvedSupports supports = resolveSupports(problem.plan, rest, supportsOnOutline(problem.plan, arched.outline, arched.supported));
  for (const auto& p : on.on_outline)
    if (p.z) supports.heights[nearestVertex(problem.plan, p.x, p.y)] = *p.z;
  problem.support = std::move(supports.support);
  problem.support_height = std::move(supports.heights);
}

}  // namespace

ShellProblem buildShellProblem(const Project& project) {
  ShellProblem problem;
  const SupportSpec& spec = project.supports;
  if (project.plan.isOutline()) {
    outlinePlanWithParts(project, problem);
  } else {
    std::vector<Eigen::Vector2d> pillars;
    for (const auto& p : spec.points) pillars.emplace_back(p.x, p.y);
    problem.plan = loadPlan(project.plan, pillars);
    ResolvedSupports supports = resolveSupports(problem.plan, spec);
    problem.support = std::move(supports.support);
    problem.support_height = std::move(supports.heights);
    if (project.free_edge_sag) problem.plan = archFreeEdges(problem.plan, problem.support, *project.free_edge_sag).plan;
  }
  problem.loads = computeVertexLoads(problem.plan, project.loads);
  double free_load = 0;
  for (Eigen::Index i = 0; i < problem.loads.size(); ++i)
    if (!problem.support[i]) free_load += problem.loads[i];
  if (!(free_load > 0) && !project.self_weight.enabled())
    throw Error("no load on the free (unsupported) vertices: give loads.uniform, loads.image, loads.csv, "
                "loads.point_loads or loads.self_weight");
  problem.H = project.H;
  problem.rise = project.rise;
  problem.method = project.method;
  problem.self_weight = project.self_weight;
  problem.ipopt_dual_metric = project.ipopt_dual_metric;
  problem.max_iterations = project.max_iterations.value_or(0);
  return problem;
}

namespace {
void mergePatch(json& base, const json& patch) {
  if (!patch.is_object()) {
    base = patch;
    return;
  }
  if (!base.is_object()) base = json::object();
  for (auto it = patch.begin(); it != patch.end(); ++it) {
    if (it.value().is_null()) base.erase(it.key());
    else mergePatch(base[it.key()], it.value());
  }
}
}  // namespace

void applyOverrides(json& base, const json& overrides) {
  if (!overrides.is_object()) throw Error("overrides must be a JSON object of project keys");
  if (!base.is_object()) throw Error("the project to override must be a JSON object");
  if (overrides.contains("loads") && overrides["loads"].is_object() && base.contains("loads") &&
      base["loads"].is_object()) {
    const json& o = overrides["loads"];
    json& b = base["loads"];
    for (const char* source : {"uniform", "image", "csv"}) {
      if (!o.contains(source)) continue;
      for (const char* other : {"uniform", "image", "csv"})
        if (std::string(other) != source) b.erase(other);
      if (std::string(source) != "image") {
        b.erase("min");
        b.erase("max");
      }
    }
  }
  mergePatch(base, overrides);
}

}  // namespace ff
