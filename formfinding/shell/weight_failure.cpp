#include "formfinding/shell/weight_failure.h"

#include <cmath>
#include <string>

#include "formfinding/base/format_number.h"

namespace ff {

namespace {

// "raise the limit" fix naming the project key and the CLI option.
std::string raiseLimitHint(int limit) {
  return "raise the limit: project key \"max_iterations\" (now " + std::to_string(limit) +
         ") or formfind solve --max-iterations N";
}

// After a failed solve at H_bad: bisect between H "auto" and H_bad (6 solves at most, each from
// w = 0) for the H nearest to H_bad at which plain Newton still meets the targets.
std::string workingHHint(const WeightFailureContext& c) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(c.loads.size());
  auto works = [&](double H) {
    return !solveWeightsNewton(c.plan, capacityTargets(c.loads, c.support, H), c.support, c.closure, zero, c.options).failed();
  };
  if (!works(c.H_auto)) return "Newton fails even at H \"auto\" = " + formatNumber(c.H_auto) + "; refine the plan or move supports";
  double good = c.H_auto, bad = c.H;
  for (int k = 0; k < 6; ++k) {
    const double mid = 0.5 * (good + bad);
    (works(mid) ? good : bad) = mid;
  }
  return "the H nearest to " + formatNumber(c.H) + " that worked is " + formatNumber(good) + " (H \"auto\" = " + formatNumber(c.H_auto) +
         "); H is a fine adjustment around auto";
}

// A failed Newton on C (plain or inside a flip round): an iteration cap asks for a higher limit; a
// stalled line search (H too far from auto, or C non-convex outside Eq. 8) gets the H that worked.
std::string newtonFailureMessage(const WeightFailure& f, const WeightFailureContext& c) {
  const int limit = c.options.capacity.max_iterations;
  std::string m = f.flip_round > 0 ? "flips: Newton on C (flip round " + std::to_string(f.flip_round) + ")" : "Newton on C";
  m += " did not converge: ";
  if (f.newton_status == NewtonStatus::MaxIterations)
    m += "it reached its limit of " + std::to_string(limit) + " iteration(s)" +
         (f.outside_dual_metric ? " inside Eq. 8 and again outside it" : "");
  else
    m += std::string(toString(f.newton_status)) + " after " + std::to_string(f.newton_iterations) + " iteration(s)" +
         (f.outside_dual_metric ? " (held inside Eq. 8, then outside it)" : "");
  m += " (capacity error " + formatNumber(f.capacity_error) + ", H = " + formatNumber(c.H);
  if (f.dual_metric_lost) m += ", Eq. 8 lost: the weights left the dual metric polytope";
  m += "); the best iterate is written; ";
  if (f.newton_status == NewtonStatus::MaxIterations) {
    m += raiseLimitHint(limit);
    // H far from auto is the other likely cause; say so cheaply (no extra solves).
    if (!(c.H <= 2 * c.H_auto && c.H >= 0.5 * c.H_auto))
      m += "; if that does not help, move H towards \"auto\" (" + formatNumber(c.H_auto) + "; H is " + formatNumber(c.H / c.H_auto) +
           " x auto)";
  } else {
    m += workingHHint(c);
  }
  return m;
}

// A failed Ipopt solve: the message of compression_ipopt.h, Ipopt's status when that message does
// not name it, H, and the fix that fits the cause.
std::string ipoptFailureMessage(const WeightStep& step, const WeightFailureContext& c) {
  const WeightFailure& f = step.failure;
  const bool plain = f.ipopt_failure == CompressionIpoptFailure::IpoptFailed;  // its message names the status
  const IpoptStatus status = step.ipopt_status.value_or(IpoptStatus::Unknown);
  std::string m = "ipopt: " + f.ipopt_message + " (" +
                  (plain ? "" : "Ipopt " + std::string(toString(status)) + " after " + std::to_string(step.iterations) +
                                    " iterations, ") +
                  "H = " + formatNumber(c.H) + "; the last iterate is written)";
  if (plain && status == IpoptStatus::MaximumIterationsExceeded)
    m += "; " + raiseLimitHint(c.options.ipopt.max_iterations);
  else if (plain && status == IpoptStatus::MaximumCpuTimeExceeded)
    m += "; give Ipopt more time (IpoptOptions::max_seconds, now " + formatNumber(c.options.ipopt.max_seconds) + " s)";
  else if (std::abs(c.H - c.H_auto) <= 1e-12 * c.H_auto)
    m += "; try method \"flips\"";  // H is "auto": no H nearer to it to suggest
  else
    m += "; try method \"flips\", or " + workingHHint(c);
  return m;
}

}  // namespace

std::string describeWeightFailure(const WeightStep& step, const WeightFailureContext& context) {
  if (!step.failed()) return "";
  if (step.failure.ipopt_failure != CompressionIpoptFailure::None) return ipoptFailureMessage(step, context);
  return newtonFailureMessage(step.failure, context);
}

}  // namespace ff
