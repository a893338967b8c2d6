#include "formfinding/shell/rise.h"

#include "formfinding/base/error.h"
#include "formfinding/base/format_number.h"

namespace ff {

RiseLift liftToRise(const HeightLifter& lifter, const Eigen::VectorXd& loads, const Eigen::VectorXd& support_height,
                    double lowest_support, double rise) {
  const Eigen::Index nv = loads.size();
  // z = z0 + t z1 with t = 1/s: z0 carries the support heights, z1 the loads.
  const Eigen::VectorXd z0 = lifter.solve(Eigen::VectorXd::Zero(nv), support_height);
  const Eigen::VectorXd z1 = lifter.solve(loads, Eigen::VectorXd::Zero(nv));
  const double target = lowest_support + rise;
  if (z0.maxCoeff() > target)
    throw Error("rise " + formatNumber(rise) + " is below the highest support (" +
                formatNumber(z0.maxCoeff() - lowest_support) + " above the lowest): give a larger rise");
  double t = 1;
  for (int k = 0; k < 200; ++k) {  // Newton on the convex piecewise-linear max_i (z0_i + t z1_i)
    Eigen::Index i;
    (z0 + t * z1).maxCoeff(&i);
    if (!(z1[i] > 0)) throw Error("the loads do not lift the shell above its supports: a rise cannot be reached");
    const double t_new = (target - z0[i]) / z1[i];
    if (t_new == t) break;
    t = t_new;
  }
  if (!(t > 0)) throw Error("the rise cannot be reached with a positive stress scale");
  RiseLift out;
  out.heights = z0 + t * z1;
  // The rounding of z0 + t z1 is a residual of eps |z| times the force densities, which free
  // chains' members (100x the interior ones) make visible: refine against the loads in star units.
  lifter.refine(t * loads, out.heights);
  out.stress_scale = 1 / t;
  return out;
}

}  // namespace ff
