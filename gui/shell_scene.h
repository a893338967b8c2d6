#pragma once
// The 3D shell view's scene, built on the CPU from a result and the view settings: plain vertex
// arrays (position, normal, colour) that shell_view.cpp uploads as they are. No OpenGL, no widgets.
//
// What the scene holds (lengths in the project's unit, in the shell's coordinates):
//   the shell's triangles with area-weighted vertex normals, coloured by height, force density or
//     dual length (per face: the mean over its edges that have a free endpoint; the colour scale
//     of those two spans their 1st to 99th percentile, diverging about 0 when tension is present),
//     or after a fit by deviation z - target (per vertex, diverging about 0 over +-max |deviation|);
//   after a fit, the target (issue 15) as a ghost: the plan's faces at the target heights, a
//     separate triangle list (`ghost`) that the view draws translucent over everything else;
//   members: a ribbon per such edge, lifted 0.004 diagonal off the surface on its normal side,
//     width 0.3 mean edge length x |axial force| / max |axial force| (dark: compression, red:
//     tension), none below 1e-3 of the maximum;
//   arches (free edges, issue 14): each free chain's edges as a square beam of side 0.25 to 0.6
//     mean edge length (growing with |axial force| / the chains' max), coloured by axial force on
//     its own scale (arch_scale: the warm ramp over the chains' forces, diverging if one is tension);
//   supports: a pyramid below each support point; reactions: an arrow ending at each support,
//     length 0.07 diagonal x |R| / max |R| (every reaction_stride-th boundary support, every pillar);
//   after a packing, in place of the shell and its members: the packed mesh (grey), one sphere per
//     vertex (blue) and each face's incircle (ff::faceIncircles) as a 24-segment line loop.
// An empty result (no faces) gives an empty scene without a colour scale.
#include <QString>

#include <Eigen/Core>
#include <vector>

#include "formfinding/io/result_folder_reader.h"
#include "formfinding/shell/self_supporting.h"
#include "gui/colour_map.h"

namespace ffgui {

enum class ColourBy { Height, ForceDensity, DualLength, Deviation };

// A fit's target over the plan (issue 15): #V target heights and #V deviations z - target; both
// empty after a solve.
struct FitDisplay {
  Eigen::VectorXd target, deviation;
  bool present() const { return target.size() > 0; }
};

// A packing to show: the packed mesh (positions, faces) and one sphere radius per vertex.
struct PackingDisplay {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  Eigen::VectorXd radii;
};

struct ShellSceneSettings {
  ColourBy colour_by = ColourBy::Height;  // falls back to Height for a result without edges.csv, and
                                          // Deviation to Height without a fit
  bool members = true, reactions = true, supports = true, spheres = true, incircles = true, arches = true;
  bool ghost = true;                      // the fit's target surface
  QString length_unit = "m";              // for the colour scale's title
};

// One vertex as the shader reads it: position, unit normal (lines: +z), RGB colour in [0, 1].
struct SceneVertex {
  float p[3], n[3], c[3];
};

struct ShellScene {
  std::vector<SceneVertex> triangles;  // lit triangle list, 3 vertices per triangle
  std::vector<SceneVertex> lines;      // unlit line list, 2 vertices per segment
  std::vector<SceneVertex> ghost;      // lit triangle list drawn translucent (the fit's target)
  bool has_scale = false;              // scale holds the surface colours' legend
  ColourScale scale;
  bool has_arch_scale = false;         // arch_scale holds the free edges' axial force legend
  ColourScale arch_scale;
  int reaction_stride = 1;             // reactions: one arrow per this many supports
};

// packing: null or a packing with no vertices shows the shell itself. free_edges: the solve's
// free chains (SelfSupportingResult::free_edges; their vertex pairs must be edges of the result).
// fit: null or empty after a solve; else #V target and deviation of the result's vertices.
ShellScene buildShellScene(const ff::ResultFolder& result, const PackingDisplay* packing,
                           const ShellSceneSettings& settings,
                           const std::vector<ff::FreeEdgeFigures>& free_edges = {}, const FitDisplay* fit = nullptr);

}  // namespace ffgui
