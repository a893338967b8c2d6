#pragma once
// Self weight of a shell (de Goes et al. 2014, §6.1): vertex loads from the lifted surface, which
// depend on the heights they produce, so the solve iterates loads -> weights -> heights until the
// heights settle (self_supporting.h).
// Units: density force / length^3, thickness and heights in length, loads in force.
#include <Eigen/Core>

#include "formfinding/shell/shell_problem.h"

namespace ff {

// Self-weight vertex loads (force, #V) of the 3D surface X (#V x 3) with faces F (#F x 3):
// self_weight.density * thickness * 1/3 of the area of every incident triangle (zero when disabled).
Eigen::VectorXd selfWeightLoads(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F, const SelfWeight& self_weight);

// How far the heights of one self-weight iteration moved from the previous one's (both #V).
struct HeightChange {
  double max_change = 0;  // max |z - z_prev|
  double scale = 1;       // max |z - lowest support|, at least 1e-300
  // The heights have settled: max_change <= tolerance * scale.
  bool settled(double tolerance) const { return max_change <= tolerance * scale; }
  double relative() const { return max_change / scale; }
};
HeightChange heightChange(const Eigen::VectorXd& z, const Eigen::VectorXd& z_prev, double lowest_support);

}  // namespace ff
