#include "formfinding/shell/solve_progress.h"

#include "formfinding/base/error.h"

namespace ff {

const char* toString(SolveStage s) {
  switch (s) {
    case SolveStage::Weights: return "weights";
    case SolveStage::Flips: return "flips";
    case SolveStage::Ipopt: return "ipopt";
    case SolveStage::SelfWeight: return "self weight";
  }
  return "weights";
}

SolveStage parseSolveStage(const std::string& name) {
  for (SolveStage s : {SolveStage::Weights, SolveStage::Flips, SolveStage::Ipopt, SolveStage::SelfWeight})
    if (name == toString(s)) return s;
  throw Error("\"" + name + "\" is not a solve stage (\"weights\", \"flips\", \"ipopt\" or \"self weight\")");
}

}  // namespace ff
