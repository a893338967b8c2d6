#pragma once
// The one-line message of a failed weight step (weight_step.h) with its fix, built from the
// step's WeightFailure values:
// - an iteration or time limit asks for a higher limit (the project key "max_iterations" or
//   formfind solve --max-iterations), and names H "auto" when H is far from it;
// - a stalled Newton line search, and an Ipopt failure that is not a limit, get the H nearest to
//   the given one at which plain Newton still meets the targets (bisection between H "auto" and
//   H: up to 7 extra Newton solves, run only then).
// Every message says that the best (Newton) or last (Ipopt) iterate is written, in the words
// "; the best iterate is written" / "; the last iterate is written)".
#include <Eigen/Core>
#include <string>
#include <vector>

#include "formfinding/mesh/mesh.h"
#include "formfinding/shell/weight_step.h"

namespace ff {

// What the message needs besides the step: the solve's plan (before any flips; #V vertices), its
// loads (#V) and supports (#V), the H of the step and H "auto", and the options the step ran with.
struct WeightFailureContext {
  const TriMesh& plan;
  const Eigen::VectorXd& loads;
  const std::vector<bool>& support;
  const ChainClosure& closure;  // the plan's free chains (the H hint solves in their space)
  double H = 0;
  double H_auto = 0;
  const WeightOptions& options;
};

// The message of a failed step (step.failed()); "" when it did not fail.
std::string describeWeightFailure(const WeightStep& step, const WeightFailureContext& context);

}  // namespace ff
