#pragma once
// What a self-supporting shell solve (de Goes et al. 2014, §6.1) needs, independent of where it
// came from (a project file, the GUI, a study case, Python). Built from a Project by
// project.h's buildShellProblem(); consumed by self_supporting.h's solveSelfSupporting().
//
// Units: lengths in the plan's unit (metres unless the project says otherwise), loads in force
// units (kN by convention), H in 1/length (loads / area / H ~ length^2), heights in length.
// Signs: loads rho_i > 0 act downwards (gravity); the lifted shell has z_i above its supports
// for compression-only force densities q_ij = s * star_ij > 0.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "formfinding/mesh/mesh.h"

namespace ff {

enum class CompressionMethod {
  Newton,  // plain Newton on C, no dual-length control: negative l* are tension members
  Ipopt,   // Ipopt with linear constraints l*_e(w) >= 0 (Eq. 8 optional)
  Flips    // Newton alternating with flips of edges whose l* < 0 (regular triangulation)
};
const char* toString(CompressionMethod m);
// Parses "newton" | "ipopt" | "flips"; throws ff::Error naming the value otherwise.
CompressionMethod parseCompressionMethod(const std::string& name);

struct SelfWeight {
  double density = 0;    // weight per volume (force / length^3), e.g. 24 kN/m^3 for concrete
  double thickness = 0;  // shell thickness (length)
  bool enabled() const { return density > 0 && thickness > 0; }
};

struct ShellProblem {
  TriMesh plan;                     // planar triangle mesh (all z equal), validated
  Eigen::VectorXd loads;            // #V vertex loads rho_i (force), >= 0, without self weight
  std::vector<bool> support;        // #V, true = support (w = 0, z prescribed)
  Eigen::VectorXd support_height;   // #V, z at supports (ignored elsewhere)
  std::optional<double> H;          // target relative mean curvature; nullopt = "auto" (DESIGN.md)
  std::optional<double> rise;       // target maximum height above the lowest support; scales stress
  CompressionMethod method = CompressionMethod::Newton;
  SelfWeight self_weight;           // adds density * thickness * lifted area share, iterated
  bool ipopt_dual_metric = false;   // add Eq. 8 as Ipopt constraints (off by default, issue 3)
  int max_iterations = 0;           // iteration limit of each weight solve (Newton on C, Ipopt);
                                    // 0 = the solver defaults (100 Newton / 1000 Ipopt)
};

// The preconditions of a solve; throws ff::Error (one line, with the fix) for the first one that
// fails: a plan without triangles or not planar, sizes that are not #V, a NaN or negative load, a
// NaN support height, no support or no free vertex, a connected part of the plan without a support
// (its heights would be undetermined), H or rise not positive, a negative or NaN self weight,
// max_iterations < 0. Free boundary vertices are allowed: self_supporting.h closes their chains.
void checkShellProblem(const ShellProblem& problem);

}  // namespace ff
