#pragma once
// Progress of a long self-supporting solve (self_supporting.h), reported through a callback so
// that the command line, the GUI and Python can show it (and cancel) without the solve knowing them.
#include <functional>
#include <string>

namespace ff {

enum class SolveStage {
  Weights,    // Newton on C (methods newton, ipopt's start point); error = |gradient|_inf (area units)
  Flips,      // a Newton + flip round (method flips); error = relative capacity error
  Ipopt,      // an Ipopt iteration (method ipopt); error = Ipopt's dual infeasibility
  SelfWeight  // a self-weight iteration; error = max height change / max height
};
// "weights" | "flips" | "ipopt" | "self weight".
const char* toString(SolveStage s);
// The inverse of toString; throws ff::Error naming the text otherwise.
SolveStage parseSolveStage(const std::string& name);

struct SolveProgress {
  SolveStage stage;
  int iteration;
  double error;  // stage-dependent, see SolveStage
};
using SolveCallback = std::function<bool(const SolveProgress&)>;  // false: cancel (throws ff::Error)

}  // namespace ff
