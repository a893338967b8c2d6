#include "formfinding/weights/closed_dual_lengths.h"

#include <string>

#include "formfinding/base/error.h"

namespace ff {

Eigen::SparseMatrix<double> closedDualLengthJacobian(const WeightedTriangulation& wt, const WeightSpace& space,
                                                     const ExtraDualLengths& extra) {
  Eigen::SparseMatrix<double> D = wt.dualLengthJacobian() * space.basis;  // l*(w) = l*(0) + J w
  if (!extra.empty()) D += extra.jacobian;
  return D;
}

void checkExtraDualLengths(const WeightedTriangulation& wt, const WeightSpace& space, const ExtraDualLengths& extra,
                           const char* who) {
  const int n = space.numUnknowns();
  if (!extra.empty() && (extra.offset.size() != wt.numEdges() || extra.jacobian.rows() != wt.numEdges() ||
                         extra.jacobian.cols() != n))
    throw Error(std::string(who) + ": the extra dual lengths need one row per edge (" + std::to_string(wt.numEdges()) +
                ") and one column per unknown (" + std::to_string(n) + ")");
}

}  // namespace ff
