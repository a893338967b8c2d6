#include "formfinding/shell/solve_failure.h"

#include "formfinding/base/error.h"

namespace ff {

const char* toString(SolveFailure f) {
  switch (f) {
    case SolveFailure::None: return "";
    case SolveFailure::IterationLimit: return "iteration_limit";
    case SolveFailure::LineSearch: return "line_search";
    case SolveFailure::Ipopt: return "ipopt";
    case SolveFailure::Tension: return "tension";
    case SolveFailure::Equilibrium: return "equilibrium";
    case SolveFailure::SelfWeight: return "self_weight";
  }
  return "";
}

SolveFailure parseSolveFailure(const std::string& name) {
  for (SolveFailure f : {SolveFailure::None, SolveFailure::IterationLimit, SolveFailure::LineSearch, SolveFailure::Ipopt,
                         SolveFailure::Tension, SolveFailure::Equilibrium, SolveFailure::SelfWeight})
    if (name == toString(f)) return f;
  throw Error("\"" + name + "\" is not a solve failure (\"\", \"iteration_limit\", \"line_search\", \"ipopt\", "
              "\"tension\", \"equilibrium\" or \"self_weight\")");
}

}  // namespace ff
