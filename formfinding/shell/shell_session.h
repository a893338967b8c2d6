#pragma once
// A designer's session on one plan (issue 16, item 1): repeated solves of a plan while H, the rise,
// the loads or the method change, each warm from the last solve's weights.
//
// solve(problem) is warm when the session's last result converged on the same plan (the same faces
// and the same x, y, exactly) with the same supports: solveSelfSupporting with options.start_weights =
// that result's weights and plain Newton on C (capacity.enforce_dual_metric = false: the last
// solution usually sits on the boundary of Eq. 8's polytope, where the staged solve of
// capacity_stages.h would crawl). A warm solve that does not converge is repeated cold, and so is
// every other solve: solveSelfSupporting(problem, options) from w = 0, bit for bit as without a
// session. The session also keeps the CHOLMOD factors of its last solve (solve_workspace.h): a warm
// solve's Newton steps and lift are conjugate gradients preconditioned with them, factorising only
// where CG does not converge; a cold solve clears them first, so a changed plan never meets a stale
// factor. A rise-only change leaves the weights' targets as they were, so Newton stops at its first
// gradient test (0 iterations) and only the lift runs; a change of H or loads takes a few Newton
// steps from the last weights. Warm and cold solves converge to the same weights within the solver's
// tolerance (the stationary point of C that both reach).
// Sizes and units: as solveSelfSupporting (self_supporting.h).
// Failure behaviour: as solveSelfSupporting (ff::Error on bad input; a failed weight solver's best
// iterate is returned with converged = false). A solve that throws leaves the session as it was; a
// result that is not finite is never used as a start.
// Not thread-safe: one session per thread (the GUI keeps one on its solve thread).
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "formfinding/shell/self_supporting.h"
#include "formfinding/shell/shell_problem.h"
#include "formfinding/shell/solve_workspace.h"

namespace ff {

class ShellSession {
 public:
  explicit ShellSession(SelfSupportingOptions options = {});

  // Solves the problem (warm when the plan and supports are the last solve's; see above).
  const SelfSupportingResult& solve(const ShellProblem& problem, const SolveCallback& progress = {});

  bool hasResult() const { return last_.has_value(); }
  const SelfSupportingResult& result() const;  // the last result; ff::Error before the first solve
  bool lastWasWarm() const { return last_warm_; }  // the last result came from the warm start
  // CHOLMOD factorisations of the last solve (Newton's Hessians and the lift's; Ipopt's not counted).
  int lastFactorizations() const { return last_factorizations_; }
  // The options of every solve (start_weights and workspace are the session's to set: ignored here).
  SelfSupportingOptions& options() { return options_; }
  void reset();  // forget the last result: the next solve is cold

 private:
  bool samePlan(const ShellProblem& problem) const;

  SelfSupportingOptions options_;
  SolveWorkspace workspace_;   // the factors of the last solve of this plan (cleared for another plan)
  std::optional<SelfSupportingResult> last_;
  bool last_warm_ = false;
  int last_factorizations_ = 0;
  Eigen::MatrixX3i faces_;     // the plan's faces of the last solve (before any flips)
  Eigen::MatrixX2d xy_;        // its x, y
  std::vector<bool> support_;  // its supports
};

}  // namespace ff
