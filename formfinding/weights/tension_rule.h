#pragma once
// The tension rule: which edges of a weighted triangulation are tension members.
//
// An edge is a tension edge when it has a free endpoint (not both endpoints supports / fixed) and
// its dual length is negative beyond the precision of the compression solves:
// l* < -kTensionTolerance * mean edge length. A dual length within that of 0 is a zero member, neither
// tension nor compression: Ipopt meets its bounds l* >= 0 to this precision (1e3 x its constraint
// tolerance of 1e-12, in units of the mean edge; compression_ipopt.h), and edges that every
// compression-only solution holds at l* = 0 (a free chain's corner ears) end anywhere within it.
// Its force density is below 1e-9 of a typical member's (l* ~ the mean edge). The
// solve's figures and verdict (self_supporting.h), the edge flips, the equilibrium weights of a
// given shell, the result folder and the GUI's force diagram all count tension edges by this rule.
// Units: dual lengths and edge lengths in plan length.
#include <Eigen/Core>
#include <vector>

namespace ff {

// The zero-member allowance of a dual length, relative to the mean edge length.
constexpr double kTensionTolerance = 1e-9;

// The allowance in length units: a dual length below -tensionAllowance(mean) is negative.
inline double tensionAllowance(double mean_edge_length) { return kTensionTolerance * mean_edge_length; }

// A dual length that counts as negative, for an allowance from tensionAllowance().
inline bool isNegativeDualLength(double dual_length, double allowance) { return dual_length < -allowance; }

// The rule for one edge: a free endpoint and a negative dual length.
inline bool isTensionEdge(double dual_length, bool free_endpoint, double allowance) {
  return free_endpoint && isNegativeDualLength(dual_length, allowance);
}

struct TensionEdges {
  double min_dual_length = 0;  // over the edges with a free endpoint (0 when there is none)
  std::vector<int> edges;      // the tension edges, in edge order
};
// edges: #E x 2 vertex ids; dual_lengths: #E; fixed: #V flags (supports); mean_edge_length of the plan.
TensionEdges findTensionEdges(const Eigen::MatrixX2i& edges, const Eigen::VectorXd& dual_lengths,
                              const std::vector<bool>& fixed, double mean_edge_length);

}  // namespace ff
