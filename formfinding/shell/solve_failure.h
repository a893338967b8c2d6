#pragma once
// Why a self-supporting solve did not converge, as a value a program can test
// (SelfSupportingResult::failure; report.json's "failure" holds toString of it).
#include <string>

namespace ff {

enum class SolveFailure {
  None,            // converged
  IterationLimit,  // Newton on C or Ipopt hit its iteration (or time) limit: raise "max_iterations"
  LineSearch,      // Newton on C stalled (H far from auto, or C non-convex outside Eq. 8)
  Ipopt,           // another Ipopt failure, or a negative dual length after its "success"
  Tension,         // methods ipopt / flips left tension edges
  Equilibrium,     // the equilibrium residual is above the tolerance
  SelfWeight       // the self-weight iteration did not settle
};
// "" | "iteration_limit" | "line_search" | "ipopt" | "tension" | "equilibrium" | "self_weight".
const char* toString(SolveFailure f);
// The inverse of toString; throws ff::Error naming the text otherwise.
SolveFailure parseSolveFailure(const std::string& name);

}  // namespace ff
