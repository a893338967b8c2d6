#pragma once
// The verdict of a self-supporting solve: SelfSupportingResult::converged, failure and message,
// from the shell's figures (computeShellFigures) and what the solve saw on the way.
//
// A failed weight step is the one reason given (tension edges or an unsettled self weight are its
// consequences), and its kind is the failure. Otherwise every check that fails is named, the first
// one classifying the failure: equilibrium residual above the tolerance (Equilibrium); methods
// ipopt / flips with tension edges (Tension); the self weight not settled (SelfWeight). A converged
// shell's message is a summary: "in equilibrium (residual r), N tension edge(s)" (method newton)
// or "in equilibrium (residual r), compression-only".
#include <string>

#include "formfinding/shell/self_supporting.h"

namespace ff {

struct SolveVerdictInput {
  SolveFailure weight_failure = SolveFailure::None;  // the failed weight step's kind
  std::string weight_failure_message;                // its message (weight_failure.h)
  std::string tension_message;                       // flips: why tension edges are left ("": none)
  bool self_weight_settled = true;
  int max_self_weight_iterations = 0;
  double equilibrium_tolerance = 0;
};

// Sets R.converged, R.failure and R.message; reads R.method, R.equilibrium_residual and R.tension_edges.
void judgeSelfSupporting(SelfSupportingResult& R, const SolveVerdictInput& in);

}  // namespace ff
