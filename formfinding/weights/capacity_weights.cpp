#include "formfinding/weights/capacity_weights.h"

#include <algorithm>
#include <cmath>

#include "formfinding/base/error.h"
#include "formfinding/base/format_number.h"
#include "formfinding/weights/space_capacity.h"
#include "formfinding/weights/weight_space.h"

namespace ff {

void CapacityOptions::validate() const {
  if (!(relative_tolerance > 0)) throw Error("capacity tolerance must be positive");
  if (max_iterations < 1) throw Error("capacity iterations must be at least 1");
  if (!(roundoff_factor >= 1)) throw Error("capacity round-off factor must be at least 1");
  if (max_boundary_crawl < 0) throw Error("capacity crawl limit must be >= 0");
}

CapacityResult solveCapacityWeights(const WeightedTriangulation& wt, const Eigen::VectorXd& targets,
                                    const std::vector<bool>& fixed, const Eigen::VectorXd& initial,
                                    const CapacityOptions& options, const NewtonProgress& progress) {
  options.validate();
  const int nv = wt.numVertices();
  if (targets.size() != nv) throw Error("capacity: expected one target per vertex (" + std::to_string(nv) + ")");
  if (!fixed.empty() && static_cast<int>(fixed.size()) != nv) throw Error("capacity: fixed flags must have one entry per vertex");
  if (initial.size() != 0 && initial.size() != nv) throw Error("capacity: initial weights must have one entry per vertex");

  const bool all_free = fixed.empty() || std::none_of(fixed.begin(), fixed.end(), [](bool b) { return b; });
  std::vector<bool> held(nv, false);  // the vertices whose weights the solve keeps
  if (!all_free)
    held = fixed;
  else if (nv > 0)
    held[0] = true;  // gauge: w up to a constant, hold vertex 0 during the solve
  std::vector<bool> judged(nv, true);  // the vertices with a target: all, or the free ones
  if (!all_free)
    for (int v = 0; v < nv; ++v) judged[v] = !fixed[v];

  double target_sum = 0;
  const double tolerance = capacityGradientTolerance(targets, judged, options, &target_sum);
  if (all_free) {
    const double area = wt.area();
    if (std::abs(target_sum - area) > 1e-9 * area) {
      throw Error("capacity targets sum to " + formatNumber(target_sum, 12) + " but the mesh area is " +
                  formatNumber(area, 12) + ": with every vertex free they must be equal (Theorem 13)");
    }
  }

  const Eigen::VectorXd w0 = initial.size() ? initial : Eigen::VectorXd::Zero(nv);
  const WeightSpace space = WeightSpace::allBut(held, w0);
  Eigen::VectorXd x0(space.numUnknowns());
  for (int v = 0, r = 0; v < nv; ++v)
    if (!held[v]) x0[r++] = w0[v];
  return minimizeCapacityInSpace(wt, targets, space, x0, tolerance, judged, all_free, options, progress);
}

}  // namespace ff
