#pragma once
// Does a triangulated plan admit a compression-only dual at all?
//
//   t_max = max_{w, t}  t   s.t.  l*_e(w) >= t * l_e  on every edge e with a free endpoint,  t <= 1,
//
// free weights unbounded, fixed vertices (supports) held at their weights. l* is affine in w, so
// this is a linear program (solved by Ipopt). t_max > 0: some weights make every such dual length
// strictly positive (the plan is a regular triangulation for these supports). t_max <= 0
// (numerically ~0): it is not. Compression-only weights may still exist with some dual lengths
// exactly 0 (zero-force members: the classic twisted-triangles plan), or only degenerate ones
// (concentric rings zipped by angle: w_i = |x_i|^2 - 1 on the unit disk puts every dual vertex at
// the origin, so every interior dual cell is empty and no load can be carried); then only a
// change of connectivity helps (method flips, or re-meshing the plan as a Delaunay triangulation).
// Used to explain an Ipopt failure (it is one more Ipopt solve of the same size): not on the
// success path. Sizes: wt has #V vertices; fixed, fixed_weights: #V (fixed_weights empty = 0).
// Throws ff::Error for bad sizes or when every vertex is fixed.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/weights/closed_dual_lengths.h"
#include "formfinding/weights/weight_space.h"
#include "solver/ipopt_problem.h"

namespace ff {

struct CompressionFeasibility {
  double t_max = 0;       // the largest achievable min_e l*_e / l_e (dimensionless, <= 1)
  bool solved = false;    // false: the LP itself failed (status says why); t_max is then a lower bound
  IpoptStatus status = IpoptStatus::Unknown;  // of the LP
  Eigen::VectorXd weights;  // #V, weights achieving t_max
};

// max_seconds: Ipopt's CPU limit for the LP (then solved = false and t_max a lower bound).
CompressionFeasibility compressionFeasibility(const WeightedTriangulation& wt, const std::vector<bool>& fixed,
                                              const Eigen::VectorXd& fixed_weights = {}, double max_seconds = 1e6);

// The same LP over an affine weight space w = offset + B u (weight_space.h) and the closed dual
// lengths l*(w(u)) + extra(u) (closed_dual_lengths.h; a plan's free chains): the rows are the edges
// with a vertex that has a row of B; u unbounded. compressionFeasibility is this on
// WeightSpace::allBut(fixed, fixed_weights) without an extra term. weights: the space's weights at
// the optimum (#V). Throws ff::Error for bad sizes or a space without unknowns.
CompressionFeasibility compressionFeasibilityInSpace(const WeightedTriangulation& wt, const WeightSpace& space,
                                                     const ExtraDualLengths& extra, double max_seconds = 1e6);

}  // namespace ff
