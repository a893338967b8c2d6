#pragma once
// The stress scale for a target rise (de Goes et al. 2014, §6.1: the heights scale with 1 / s).
//
// With force densities q = s * star, the heights are z = z0 + t z1, t = 1/s, where z0 solves the
// lift with zero loads and the support heights, and z1 the lift with the loads and zero support
// heights. The rise is the maximum height above the lowest support; t is chosen so that
// max_i (z0_i + t z1_i) = lowest support + rise exactly (Newton on that convex piecewise-linear
// function of t, which ends in a few steps). The heights z0 + t z1 then get the lifter's refinement
// (HeightLifter::refine, against the loads times t), which moves them by a few ulps: the rise holds
// to round-off, and the equilibrium residual drops to the round-off of the heights themselves.
// Sizes: loads and support heights #V (support heights are read at supports only). Units: rise in
// length, s in force / length. Throws ff::Error (one line, with the fix) when the rise is below
// the highest support, when the loads do not lift the shell, or when no positive s reaches it;
// the lifter's own errors (a singular L_FF) pass through.
#include <Eigen/Core>

#include "formfinding/shell/height_lift.h"

namespace ff {

struct RiseLift {
  Eigen::VectorXd heights;  // #V, max height - lowest support = rise
  double stress_scale = 1;  // s
};

// lifter: factorised for the shell's stars. lowest_support: the smallest support height; rise > 0.
RiseLift liftToRise(const HeightLifter& lifter, const Eigen::VectorXd& loads, const Eigen::VectorXd& support_height,
                    double lowest_support, double rise);

}  // namespace ff
