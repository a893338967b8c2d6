#pragma once
// The capacity energy C (capacity_energy.h, Eq. 16) over an affine space of weights
// (weight_space.h), w = offset + scale * B x, in its coordinates x:
//
//   f(x) = C(w) / scale^2,   grad f = B^T (a*(w) - t) / scale,   Hess f = B^T (1/2 Delta^w) B
//
// with t the targets masked to 0 where the space holds a weight (rows of B that are zero). This is
// the weight step of a plan with free chains (free_chains.h): the chains' columns keep their dual
// cells closed at one dual point each, so C is minimised over the weights that close them. Where
// the space gives a vertex a column of its own, a minimiser meets its target; a chain's vertices
// share a few columns and meet their targets only in the least-squares sense of B^T (a* - t) = 0.
// scale = 1 is Newton on C (capacity_weights.h, and the closure space of weight_step.h); a squared
// mean edge length makes the problem O(1) for Ipopt (compression_ipopt.h). For the supports held
// at w = 0 and every other vertex free (WeightSpace::allBut), this is C over the free weights.
// One class serves both solvers: it is a NewtonProblem and an IpoptObjective.
// Sizes: targets #V, x #U (space.numUnknowns()). Units: weights and areas length^2, C length^4.
// The Hessian keeps one sparsity pattern (space_laplacian.h) and is assembled without allocation.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/weights/capacity_weights.h"
#include "formfinding/weights/space_laplacian.h"
#include "formfinding/weights/weight_space.h"
#include "solver/ipopt_problem.h"
#include "solver/newton.h"

namespace ff {

class SpaceCapacity : public NewtonProblem, public IpoptObjective {
 public:
  // wt and space must outlive the object. enforce_dual_metric: inDomain also asks for Eq. 8.
  SpaceCapacity(const WeightedTriangulation& wt, const Eigen::VectorXd& targets, const WeightSpace& space,
                double scale = 1, bool enforce_dual_metric = false);

  // The #V weights of coordinates x (a reference to an internal buffer, valid until the next call).
  const Eigen::VectorXd& expand(const Eigen::VectorXd& x);

  double value(const Eigen::VectorXd& x) override;
  void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) override;
  void hessian(const Eigen::VectorXd& x, Eigen::SparseMatrix<double>& H) override;
  bool inDomain(const Eigen::VectorXd& x) override;

 private:
  const WeightedTriangulation& wt_;
  const WeightSpace& space_;
  double scale_;
  bool enforce_;
  Eigen::VectorXd targets_;   // masked: 0 on the rows the space holds
  SpaceLaplacianAssembler assembler_;
  Eigen::VectorXd w_, ls_, areas_;
};

// Newton on C over the space (capacity_weights.h's options and result; `x0` the start coordinates).
// Converged when |B^T (a* - t)|_inf <= relative_tolerance * mean target of the vertices with a row
// in the space. The result's weights are the space's at the last iterate; its area errors are over
// the vertices with a column of their own (the others share theirs and are not judged by them).
// Never throws for a non-convergent solve; ff::Error for bad arguments.
CapacityResult solveCapacityInSpace(const WeightedTriangulation& wt, const Eigen::VectorXd& targets,
                                    const WeightSpace& space, const Eigen::VectorXd& x0,
                                    const CapacityOptions& options = {}, const NewtonProgress& progress = {});

// What the two Newton entry points share (solveCapacityWeights, solveCapacityInSpace): Newton on C
// over `space` from x0 until |grad|_inf <= gradient_tolerance; `judged` (#V) are the vertices whose
// area errors the result reports; zero_mean shifts the final weights to mean 0 (the all-free gauge).
CapacityResult minimizeCapacityInSpace(const WeightedTriangulation& wt, const Eigen::VectorXd& targets,
                                       const WeightSpace& space, const Eigen::VectorXd& x0, double gradient_tolerance,
                                       const std::vector<bool>& judged, bool zero_mean, const CapacityOptions& options,
                                       const NewtonProgress& progress);

// The Newton gradient tolerance of options.relative_tolerance at the mean target of the `counted`
// vertices (#V flags; each such target must be finite, else ff::Error naming the vertex); `sum`
// receives their target sum.
double capacityGradientTolerance(const Eigen::VectorXd& targets, const std::vector<bool>& counted,
                                 const CapacityOptions& options, double* sum = nullptr);

}  // namespace ff
