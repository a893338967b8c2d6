#pragma once
// One Gauss-Newton round of the packing (sphere_packing.h) as a LeastSquaresProblem
// (levenberg_marquardt.h) whose point stays on the reference: the state is the positions P (#V x 3,
// on the reference), their tangent frames and the weights w (#V; 0 where w is no unknown). A trial
// step dz (PackingUnknowns layout) retracts the positions (surface_retraction.h) and adds its
// weight part to w; the residual (packing_residuals.h) is evaluated there, and an accepted step
// re-linearises where the vertices landed, so the round converges to a packing of the vertices on
// the reference itself, not of their tangent-plane images.
// A trial is rejected when a face folds: its normal turns by 90 degrees or more within the step
// (n . n_current <= 1e-12 h^2), or it is guarded by the round's FoldBarrier and turned against the
// reference; or when a residual block is degenerate.
// Solved (acceptTrial true): incircles, when the tangency of P (tangency.h) is <= tolerance (and
// the free edges' shape rows, free_edge_shape.h, when checkFreeEdges was given them);
// well-centring (barycentres), when a step lowers F by less than 1e-12 of it.
#include <Eigen/Core>
#include <functional>

#include "formfinding/packing/face_orientation.h"
#include "formfinding/packing/normal_equations_assembly.h"
#include "formfinding/packing/packing_residuals.h"
#include "formfinding/packing/surface_retraction.h"
#include "solver/levenberg_marquardt.h"

namespace ff {

class PackingLeastSquares : public LeastSquaresProblem {
 public:
  // The objects passed by reference must outlive this one. `evaluations` is incremented by every
  // evaluation; `proceed` is called before every step with the current F (false stops).
  PackingLeastSquares(const SurfaceRetraction& retraction, const PackingResiduals& residuals,
                      const NormalEquationsAssembly& assembly, const PackingUnknowns& unknowns,
                      const Eigen::MatrixX3i& faces, double h, TriangleCenter center, double tolerance,
                      int& evaluations, std::function<bool(double value)> proceed);

  // Starts a round at P with its frames and weights, guarded by `barrier`; evaluates the model
  // there into `current` (false: not finite, e.g. degenerate faces).
  bool start(const Eigen::MatrixX3d& P, const TangentFrames& frames, const Eigen::VectorXd& w, FoldBarrier barrier,
             NormalEquations& current);

  bool evaluateTrial(const Eigen::VectorXd& dz, NormalEquations& trial) override;
  bool acceptTrial(double relative_decrease) override;
  bool proceed(double value) override { return !proceed_ || proceed_(value); }

  const Eigen::MatrixX3d& positions() const { return P_; }
  const TangentFrames& frames() const { return frames_; }
  const Eigen::VectorXd& weights() const { return w_; }
  // An accepted step that lowers F by less than this fraction also ends the round (0: never; the
  // anchored first round of a packing with free edges packs only as well as it can, sphere_packing.cpp).
  void stopAtDecreaseBelow(double fraction) { stall_decrease_ = fraction; }
  // With free edges (may be null): solved also needs their shape rows within the tolerance.
  void checkFreeEdges(const FreeEdgeShape* shape) { shape_ = shape; }

 private:
  bool evaluate(const Eigen::MatrixX3d& Q, const TangentFrames& R, const Eigen::VectorXd& w, NormalEquations& out);

  const SurfaceRetraction& retraction_;
  const PackingResiduals& residuals_;
  const NormalEquationsAssembly& assembly_;
  const PackingUnknowns& unknowns_;
  const Eigen::MatrixX3i& F_;
  double h_;
  TriangleCenter center_;
  double tolerance_;
  double stall_decrease_ = 0;
  const FreeEdgeShape* shape_ = nullptr;
  int& evaluations_;
  std::function<bool(double)> proceed_;
  FoldBarrier barrier_;
  Eigen::MatrixX3d P_, Pt_;
  TangentFrames frames_, frames_t_;
  Eigen::VectorXd w_, wt_;
  Eigen::MatrixX3d n_step_;  // unit face normals at P (the per-step fold test)
  ResidualBlock block_;
};

}  // namespace ff
