#include "formfinding/shell/shell_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "formfinding/base/error.h"
#include "formfinding/base/format_number.h"

namespace ff {

const char* toString(CompressionMethod m) {
  switch (m) {
    case CompressionMethod::Newton: return "newton";
    case CompressionMethod::Ipopt: return "ipopt";
    case CompressionMethod::Flips: return "flips";
  }
  return "newton";
}

CompressionMethod parseCompressionMethod(const std::string& name) {
  if (name == "newton") return CompressionMethod::Newton;
  if (name == "ipopt") return CompressionMethod::Ipopt;
  if (name == "flips") return CompressionMethod::Flips;
  throw Error("unknown method \"" + name + "\": use \"newton\", \"ipopt\" or \"flips\"");
}

namespace {

// The first vertex of a connected part of the plan without any support, or -1.
int unsupportedPart(const TriMesh& plan, const std::vector<bool>& support) {
  std::vector<int> part(plan.n_vertices(), -1);
  std::vector<int> stack;
  for (auto seed : plan.vertices()) {
    if (part[seed.idx()] >= 0) continue;
    bool supported = false;
    part[seed.idx()] = seed.idx();
    stack.assign(1, seed.idx());
    while (!stack.empty()) {
      const auto v = TriMesh::VertexHandle(stack.back());
      stack.pop_back();
      supported = supported || support[v.idx()];
      for (auto w : plan.vv_range(v))
        if (part[w.idx()] < 0) {
          part[w.idx()] = seed.idx();
          stack.push_back(w.idx());
        }
    }
    if (!supported) return seed.idx();
  }
  return -1;
}

}  // namespace

void checkShellProblem(const ShellProblem& p) {
  const int nv = static_cast<int>(p.plan.n_vertices());
  if (nv == 0 || p.plan.n_faces() == 0) throw Error("the plan has no triangles");
  if (p.loads.size() != nv) throw Error("expected one load per plan vertex (" + std::to_string(nv) + "), got " + std::to_string(p.loads.size()));
  if (static_cast<int>(p.support.size()) != nv) throw Error("expected one support flag per plan vertex");
  if (p.support_height.size() != nv) throw Error("expected one support height per plan vertex");
  int n_support = 0;
  for (int v = 0; v < nv; ++v) {
    if (!std::isfinite(p.loads[v])) throw Error("the load of vertex " + std::to_string(v) + " is not a number");
    if (p.loads[v] < 0) throw Error("the load of vertex " + std::to_string(v) + " is negative (" + formatNumber(p.loads[v]) + "): loads act downwards and must be >= 0");
    if (p.support[v]) {
      ++n_support;
      if (!std::isfinite(p.support_height[v])) throw Error("the height of support " + std::to_string(v) + " is not a number");
    }
  }
  if (n_support == 0) throw Error("no vertex is a support: use \"supports\": \"boundary\" or list support vertices");
  if (n_support == nv) throw Error("every vertex is a support: there is no free vertex to lift");
  if (p.H && !(std::isfinite(*p.H) && *p.H > 0)) throw Error("H must be a positive number or \"auto\"");
  if (p.rise && !(std::isfinite(*p.rise) && *p.rise > 0)) throw Error("rise must be a positive number");
  if (p.self_weight.density < 0 || p.self_weight.thickness < 0 || !std::isfinite(p.self_weight.density) ||
      !std::isfinite(p.self_weight.thickness))
    throw Error("self weight density and thickness must be finite and >= 0");
  // Planarity: all z equal (relative to the plan size).
  double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin, extent = 0;
  for (auto v : p.plan.vertices()) {
    const auto& q = p.plan.point(v);
    zmin = std::min(zmin, q[2]);
    zmax = std::max(zmax, q[2]);
    extent = std::max({extent, std::abs(q[0]), std::abs(q[1])});
  }
  if (zmax - zmin > 1e-9 * std::max(extent, 1e-300))
    throw Error("the plan is not planar (z ranges over " + formatNumber(zmax - zmin) + "): give a flat plan mesh (all z equal)");
  if (const int v = unsupportedPart(p.plan, p.support); v >= 0)
    throw Error("the part of the plan with vertex " + std::to_string(v) + " has no support: its heights are "
                "undetermined; support at least one vertex of every separate part of the plan");
  if (p.max_iterations < 0) throw Error("max_iterations must be a positive integer (0 = the solver defaults)");
}

}  // namespace ff
