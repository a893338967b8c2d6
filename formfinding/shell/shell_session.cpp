#include "formfinding/shell/shell_session.h"

#include <utility>

#include "formfinding/base/error.h"
#include "formfinding/mesh/mesh.h"

namespace ff {

ShellSession::ShellSession(SelfSupportingOptions options) : options_(std::move(options)) {}

const SelfSupportingResult& ShellSession::result() const {
  if (!last_) throw Error("shell session: nothing solved yet");
  return *last_;
}

void ShellSession::reset() {
  last_.reset();
  last_warm_ = false;
}

bool ShellSession::samePlan(const ShellProblem& problem) const {
  if (!last_ || !last_->converged || problem.support != support_ || !last_->weights.allFinite()) return false;
  const Eigen::MatrixX3i faces = faceMatrix(problem.plan);
  if (faces.rows() != faces_.rows() || faces != faces_) return false;
  const Eigen::MatrixX3d V = vertexMatrix(problem.plan);
  return V.rows() == xy_.rows() && V.leftCols<2>() == xy_;
}

const SelfSupportingResult& ShellSession::solve(const ShellProblem& problem, const SolveCallback& progress) {
  bool warm = samePlan(problem);
  int factorizations = warm ? -workspace_.factorizations() : 0;
  SelfSupportingOptions options = options_;
  options.start_weights = Eigen::VectorXd();
  std::optional<SelfSupportingResult> r;
  if (warm) {
    SelfSupportingOptions warm_options = options;
    warm_options.start_weights = last_->weights;
    warm_options.capacity.enforce_dual_metric = false;
    warm_options.workspace = &workspace_;
    r = solveSelfSupporting(problem, warm_options, progress);
    factorizations += workspace_.factorizations();
    if (!r->converged) warm = false;  // too far from the last solve: cold, as a new session
  }
  if (!warm) {
    workspace_.clear();  // a cold solve, bit for bit as without the session; its factors kept for the next
    options.workspace = &workspace_;
    r = solveSelfSupporting(problem, options, progress);
    factorizations += workspace_.factorizations();
  }
  faces_ = faceMatrix(problem.plan);
  xy_ = vertexMatrix(problem.plan).leftCols<2>();
  support_ = problem.support;
  last_ = std::move(*r);
  last_warm_ = warm;
  last_factorizations_ = factorizations;
  return *last_;
}

}  // namespace ff
