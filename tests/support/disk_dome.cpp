#include "support/disk_dome.h"

#include <cmath>

#include "formfinding/shell/load_map.h"
#include "formfinding/plan/plan_mesher.h"
#include "formfinding/shell/supports.h"

namespace fftest {

ff::ShellProblem diskDome(double max_edge, ff::CompressionMethod method, bool lattice_seed) {
  ff::Outline outline;
  const int n = 48;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    outline.outer.emplace_back(5 * std::cos(a), 5 * std::sin(a));
  }
  ff::PlanMeshOptions mo;
  mo.max_edge = max_edge;
  mo.lattice_seed = lattice_seed;
  ff::ShellProblem p;
  p.plan = ff::meshPlan(outline, mo).mesh;
  p.loads = ff::uniformVertexLoads(p.plan, 1.0);
  p.support = ff::boundaryVertices(p.plan);
  p.support_height = Eigen::VectorXd::Zero(p.plan.n_vertices());
  p.method = method;
  return p;
}

}  // namespace fftest
