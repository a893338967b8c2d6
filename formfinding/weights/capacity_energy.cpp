#include "formfinding/weights/capacity_energy.h"

#include "formfinding/base/error.h"

namespace ff {

CapacityEnergy::CapacityEnergy(const WeightedTriangulation& wt, Eigen::VectorXd targets)
    : wt_(wt), targets_(std::move(targets)) {
  if (targets_.size() != wt_.numVertices()) throw Error("capacity targets: one value per vertex is needed");
}

double capacityEnergy(const WeightedTriangulation& wt, const Eigen::VectorXd& w, const Eigen::VectorXd& targets) {
  const Eigen::MatrixX3d h = wt.heights(w);
  const auto& F = wt.faces();
  const auto& FE = wt.faceEdges();
  const auto& l = wt.edgeLengths();
  double cvt = 0;  // the weighted CVT term of Eq. 16, per triangle as in the Appendix
  for (int f = 0; f < wt.numFaces(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const int a = F(f, (c + 1) % 3), b = F(f, (c + 2) % 3);
      const double le = l[FE(f, c)];
      const double dab = (le * le + w[a] - w[b]) / (2 * le), dba = le - dab;
      const double hc = h(f, c);
      cvt += (dab * dab * dab + dba * dba * dba) * hc / 4 + le * hc * hc * hc / 12;
    }
  }
  return w.dot(wt.dualAreas(w) - targets) - cvt;
}

double CapacityEnergy::value(const Eigen::VectorXd& w) const { return capacityEnergy(wt_, w, targets_); }

Eigen::VectorXd CapacityEnergy::gradient(const Eigen::VectorXd& w) const { return wt_.dualAreas(w) - targets_; }

Eigen::SparseMatrix<double> CapacityEnergy::hessian(const Eigen::VectorXd& w) const {
  return 0.5 * wt_.laplacian(w);
}

}  // namespace ff
