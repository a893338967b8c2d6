#include "formfinding/packing/packing_least_squares.h"

#include <utility>

#include "formfinding/mesh/mesh_geometry.h"
#include "formfinding/packing/tangency.h"

namespace ff {

PackingLeastSquares::PackingLeastSquares(const SurfaceRetraction& retraction, const PackingResiduals& residuals,
                                         const NormalEquationsAssembly& assembly, const PackingUnknowns& unknowns,
                                         const Eigen::MatrixX3i& faces, double h, TriangleCenter center,
                                         double tolerance, int& evaluations, std::function<bool(double)> proceed)
    : retraction_(retraction),
      residuals_(residuals),
      assembly_(assembly),
      unknowns_(unknowns),
      F_(faces),
      h_(h),
      center_(center),
      tolerance_(tolerance),
      evaluations_(evaluations),
      proceed_(std::move(proceed)) {}

bool PackingLeastSquares::start(const Eigen::MatrixX3d& P, const TangentFrames& frames, const Eigen::VectorXd& w,
                                FoldBarrier barrier, NormalEquations& current) {
  P_ = P;
  frames_ = frames;
  w_ = w;
  wt_.resize(w.size());
  barrier_ = std::move(barrier);
  unitFaceNormals(P_, F_, n_step_);
  return evaluate(P_, frames_, w_, current);
}

bool PackingLeastSquares::evaluate(const Eigen::MatrixX3d& Q, const TangentFrames& R, const Eigen::VectorXd& w,
                                   NormalEquations& out) {
  ++evaluations_;
  const double h = h_;
  for (Eigen::Index f = 0; f < F_.rows(); ++f) {
    const Eigen::Vector3d n = faceNormal(Q, F_, f);
    if (!(n.dot(n_step_.row(f).transpose()) > 1e-12 * h * h)) return false;
    if (!barrier_.holds(f, n)) return false;
  }
  out.value = 0;
  out.gradient.setZero(assembly_.numUnknowns());
  out.hessian.setZero(assembly_.pattern().nonZeros());
  for (int e = 0; e < residuals_.numBlocks(); ++e) {
    if (!residuals_.block(e, Q, R.t1, R.t2, w, block_)) return false;
    out.value += block_.value;
    assembly_.add(e, block_, out.gradient, out.hessian);
  }
  return true;
}

bool PackingLeastSquares::evaluateTrial(const Eigen::VectorXd& dz, NormalEquations& trial) {
  retraction_.retract(P_, frames_, dz, h_, Pt_, frames_t_);
  for (Eigen::Index v = 0; v < w_.size(); ++v) wt_[v] = unknowns_.weight[v] >= 0 ? w_[v] + dz[unknowns_.weight[v]] : 0.0;
  return evaluate(Pt_, frames_t_, wt_, trial);
}

bool PackingLeastSquares::acceptTrial(double relative_decrease) {
  P_.swap(Pt_);
  std::swap(frames_, frames_t_);
  w_.swap(wt_);
  unitFaceNormals(P_, F_, n_step_);
  if (relative_decrease < stall_decrease_) return true;
  // The iterate lies on the reference: once its tangency meets the tolerance the round (and the
  // packing) is done, whatever F's own stopping level.
  if (center_ == TriangleCenter::Incenter)
    return measureTangency(P_, F_).max <= tolerance_ && (!shape_ || shape_->maxResidual(P_) <= tolerance_);
  return relative_decrease < 1e-12;
}

}  // namespace ff
