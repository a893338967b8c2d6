#pragma once
// The capacity energy C (capacity_energy.h, Eq. 16) restricted to the free weights, the others
// held at given values, in the unknowns x of the free vertices (w_v = scale * x_r for the free
// vertex v of unknown r):
//
//   f(x) = C(w) / scale^2,   grad f = (a*_F(w) - target_F) / scale,   Hess f = 1/2 Delta^w_FF
//
// The fixed vertices enter C with target 0, which shifts C by a constant and keeps the gradient
// a* - target on the unknowns. scale = 1 is C itself (Newton on C, capacity_weights.h); the squared
// mean edge length makes the problem O(1) for Ipopt (compression_ipopt.h). One class serves both
// solvers: it is a NewtonProblem and an IpoptObjective.
// Sizes: targets and base weights #V; x the number of free vertices. Units: weights length^2,
// areas length^2, C length^4. The Hessian keeps one sparsity pattern (the free-free 1-rings).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "formfinding/base/free_vertex_index.h"
#include "formfinding/mesh/laplacian.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "solver/ipopt_problem.h"
#include "solver/newton.h"

namespace ff {

class ReducedCapacity : public NewtonProblem, public IpoptObjective {
 public:
  // wt, targets and index must outlive the object. base: #V weights whose fixed entries are held
  // (free entries are overwritten). enforce_dual_metric: inDomain also asks for Eq. 8.
  ReducedCapacity(const WeightedTriangulation& wt, const Eigen::VectorXd& targets, const FreeVertexIndex& index,
                  Eigen::VectorXd base, double scale = 1, bool enforce_dual_metric = false);

  // The #V weights of unknowns x (a reference to an internal buffer, valid until the next call).
  const Eigen::VectorXd& expand(const Eigen::VectorXd& x);

  double value(const Eigen::VectorXd& x) override;
  void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) override;
  void hessian(const Eigen::VectorXd& x, Eigen::SparseMatrix<double>& H) override;
  // Finite weights, and inside Eq. 8 when enforce_dual_metric (Newton's line search).
  bool inDomain(const Eigen::VectorXd& x) override;

 private:
  const WeightedTriangulation& wt_;
  const Eigen::VectorXd& targets_;
  const std::vector<int>& vertex_of_;
  Eigen::VectorXd w_;
  double scale_;
  bool enforce_;
  LaplacianAssembler assembler_;
  Eigen::VectorXd masked_targets_;  // targets with 0 at the fixed vertices
  Eigen::VectorXd ls_, areas_;
};

}  // namespace ff
