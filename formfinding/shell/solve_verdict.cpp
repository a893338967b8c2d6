#include "formfinding/shell/solve_verdict.h"

#include <vector>

#include "formfinding/base/format_number.h"

namespace ff {

void judgeSelfSupporting(SelfSupportingResult& R, const SolveVerdictInput& in) {
  R.failure = in.weight_failure;
  std::vector<std::string> problems;
  auto fail = [&](SolveFailure kind, const std::string& why) {
    if (problems.empty() && R.failure == SolveFailure::None) R.failure = kind;
    problems.push_back(why);
  };
  const bool weight_failed = in.weight_failure != SolveFailure::None;
  if (weight_failed) problems.push_back(in.weight_failure_message);
  if (!(R.equilibrium_residual <= in.equilibrium_tolerance))
    fail(SolveFailure::Equilibrium, "equilibrium residual " + formatNumber(R.equilibrium_residual) + " exceeds " +
                                        formatNumber(in.equilibrium_tolerance));
  if (!weight_failed) {
    if (R.method != CompressionMethod::Newton && R.tension_edges > 0 && in.tension_message.empty())
      fail(SolveFailure::Tension, std::to_string(R.tension_edges) + " edge(s) have negative dual lengths (tension)");
    if (!in.tension_message.empty()) fail(SolveFailure::Tension, in.tension_message);
    if (!in.self_weight_settled)
      fail(SolveFailure::SelfWeight, "self weight did not settle in " + std::to_string(in.max_self_weight_iterations) +
                                         " iterations");
  }
  R.converged = problems.empty();
  if (R.converged) {
    R.message = "in equilibrium (residual " + formatNumber(R.equilibrium_residual) + ")";
    if (R.method == CompressionMethod::Newton)
      R.message += ", " + std::to_string(R.tension_edges) + " tension edge(s)";
    else
      R.message += ", compression-only";
  } else {
    std::string m;
    for (size_t k = 0; k < problems.size(); ++k) m += (k ? "; " : "") + problems[k];
    R.message = m;
  }
}

}  // namespace ff
