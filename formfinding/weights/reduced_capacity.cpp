#include "formfinding/weights/reduced_capacity.h"

#include "formfinding/weights/capacity_energy.h"

namespace ff {

ReducedCapacity::ReducedCapacity(const WeightedTriangulation& wt, const Eigen::VectorXd& targets,
                                 const FreeVertexIndex& index, Eigen::VectorXd base, double scale,
                                 bool enforce_dual_metric)
    : wt_(wt),
      targets_(targets),
      vertex_of_(index.vertex_of),
      w_(std::move(base)),
      scale_(scale),
      enforce_(enforce_dual_metric),
      assembler_(wt.edges(), index.unknown),
      masked_targets_(targets) {
  for (int v = 0; v < wt_.numVertices(); ++v)
    if (index.unknown[v] < 0) masked_targets_[v] = 0;
}

const Eigen::VectorXd& ReducedCapacity::expand(const Eigen::VectorXd& x) {
  for (size_t r = 0; r < vertex_of_.size(); ++r) w_[vertex_of_[r]] = scale_ * x[r];
  return w_;
}

double ReducedCapacity::value(const Eigen::VectorXd& x) {
  return capacityEnergy(wt_, expand(x), masked_targets_) / (scale_ * scale_);
}

void ReducedCapacity::gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
  wt_.dualLengthsAndAreas(expand(x), ls_, areas_);
  g.resize(vertex_of_.size());
  for (size_t r = 0; r < vertex_of_.size(); ++r) g[r] = (areas_[vertex_of_[r]] - targets_[vertex_of_[r]]) / scale_;
}

void ReducedCapacity::hessian(const Eigen::VectorXd& x, Eigen::SparseMatrix<double>& H) {
  wt_.dualLengthsAndAreas(expand(x), ls_, areas_);
  assembler_.assemble(ls_.cwiseQuotient(wt_.edgeLengths()), H, 0.5);
}

bool ReducedCapacity::inDomain(const Eigen::VectorXd& x) {
  const Eigen::VectorXd& w = expand(x);
  if (!w.allFinite()) return false;
  return !enforce_ || wt_.satisfiesDualMetric(w);
}

}  // namespace ff
