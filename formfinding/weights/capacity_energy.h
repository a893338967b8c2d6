#pragma once
// The capacity constraint energy C(w) of de Goes et al. 2014, Eq. 16 (Definition 12):
//
//   C(w) = sum_i w_i (a*_i - target_i) - sum_ijk sum_edges ( (d_ij^3 + d_ji^3) h / 4 + l_ij h^3 / 12 )
//
// gradient  dC/dw_i = a*_i(w) - target_i       (dual cell area minus its target)
// Hessian   d2C/dw2 = 1/2 Delta^w              (PSD, constants in its kernel, under Eq. 8)
// Units: w in length^2, areas in length^2, C in length^4. Vectors have size #V.
// Convex on the dual metric polytope (Eq. 8), whose minimiser meets the targets when they are
// positive and sum to the mesh area (Theorem 13).
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "formfinding/mesh/weighted_triangulation.h"

namespace ff {

// C(w) for #V weights and #V targets (one O(#F) pass; no object needed).
double capacityEnergy(const WeightedTriangulation& wt, const Eigen::VectorXd& w, const Eigen::VectorXd& targets);

class CapacityEnergy {
 public:
  CapacityEnergy(const WeightedTriangulation& wt, Eigen::VectorXd targets);

  const WeightedTriangulation& triangulation() const { return wt_; }
  const Eigen::VectorXd& targets() const { return targets_; }

  double value(const Eigen::VectorXd& w) const;
  Eigen::VectorXd gradient(const Eigen::VectorXd& w) const;
  Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& w) const;

 private:
  const WeightedTriangulation& wt_;
  Eigen::VectorXd targets_;
};

}  // namespace ff
