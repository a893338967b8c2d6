#pragma once
// What a warm re-solve keeps between solves of one plan (shell_session.h; issue 16, item 3): the
// capacity Newton's Hessian factor and the height lifter with its factor. A solve given a workspace
// (SelfSupportingOptions::workspace) preconditions its Newton steps and its lift with them by
// conjugate gradients and factorises only where CG does not converge (newton.h "Factor reuse",
// height_lift.h factorize(stars, reuse)).
// Safety: a kept factor is only ever a preconditioner, and only for a matrix of its own pattern
// (SparseCholesky::samePattern; the lifter is kept only for the same edges and supports); the
// results meet the same tolerances as without a workspace. The owner clears it when the plan
// changes (clear()): a solve with an empty workspace is bit for bit the solve without one. Not
// thread-safe: one workspace per solving thread.
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "formfinding/shell/height_lift.h"
#include "solver/sparse_cholesky.h"

namespace ff {

struct SolveWorkspace {
  std::unique_ptr<SparseCholesky> newton_factor = std::make_unique<SparseCholesky>();
  std::unique_ptr<HeightLifter> lifter;  // for lifter_edges and lifter_support
  Eigen::MatrixX2i lifter_edges;
  std::vector<bool> lifter_support;

  // The kept lifter when it is of these edges and supports; otherwise a new one (kept from now on).
  HeightLifter& lifterFor(const Eigen::MatrixX2i& edges, const std::vector<bool>& support, bool& reused) {
    reused = lifter && lifter_support == support && lifter_edges.rows() == edges.rows() && lifter_edges == edges;
    if (!reused) {
      lifter = std::make_unique<HeightLifter>(edges, support);
      lifter_edges = edges;
      lifter_support = support;
    }
    return *lifter;
  }
  // Numeric factorisations done with the kept factors so far (Newton's Hessian and the lift's L_FF).
  int factorizations() const { return newton_factor->factorizations() + (lifter ? lifter->factorizations() : 0); }
  void clear() {
    newton_factor = std::make_unique<SparseCholesky>();
    lifter.reset();
    lifter_edges.resize(0, 2);
    lifter_support.clear();
  }
};

}  // namespace ff
