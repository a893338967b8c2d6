#pragma once
// Which plan vertices are supports (pinned: weight 0, height prescribed) of a self-supporting
// shell, and at what height.
//
// Project file forms ("supports" key, see project.h):
//   "boundary"                                   every boundary vertex, holes included (default)
//   {"vertices": [3, 17], "heights": {"3": 0.5}} exactly these vertices (0-based plan ids)
//   {"boundary": true, "vertices": [...]}        boundary plus extra pillars (interior supports)
//   {"boundary": "outer"}                        the outer boundary loop only: holes are openings
//   {"corners": true}                            the plan's corners (the boundary turns there by
//                                                more than 30 degrees): a vault on its corners
// A boundary vertex that no form names is free: it belongs to a free chain (free_chains.h), which
// must arch inward to carry itself. Outline plans can also support outline segments and holes
// ("segments", "holes": project.h resolves them to vertices).
//   {"boundary": true, "points": [[x, y], [x, y, z]]}   pillars by position: each snaps to the
//                                                nearest plan vertex (z, if given, is its height).
//                                                A plan meshed from an outline gets a vertex
//                                                exactly at every such point (project.h).
// "heights" maps a support's id (a JSON object key, so a string) to its z; unlisted supports get
// z = 0. Heights are absolute z values of the shell, in the plan's length unit.
//
// Failure behaviour: resolveSupports throws ff::Error for an id out of [0, #V), a duplicate id,
// two points (or a point and a listed id) on the same vertex, a height given for a vertex that is
// not a support, a non-finite height or coordinate, no support at all
// ("no supports: a shell needs at least one support; use \"supports\": \"boundary\""), or every
// vertex a support (nothing left to form-find).
#include <map>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "formfinding/mesh/mesh.h"

namespace ff {

enum class BoundarySupports {
  None,   // no boundary vertex unless named
  All,    // every boundary vertex of every loop (holes included)
  Outer   // every vertex of the outer loop (the loop enclosing the largest area); holes are free
};

struct SupportSpec {
  BoundarySupports boundary = BoundarySupports::All;
  bool corners = false;          // boundary vertices where the boundary turns by > corner_angle_deg
  std::vector<int> vertices;     // extra supports (pillars), 0-based vertex ids, as written
  std::map<int, double> heights; // support id -> z; unlisted supports have z = 0
  struct Point {
    double x = 0, y = 0;
    std::optional<double> z;     // support height; nullopt = heights[id] or 0
  };
  std::vector<Point> points;     // pillars by plan position, snapped to the nearest vertex
  // Outline plans only (project.h resolves them against the outline): outer outline segments k
  // (from point k to point k + 1) and holes k supported along their whole length.
  std::vector<int> segments, holes;
};

struct ResolvedSupports {
  std::vector<bool> support;     // #V, true = support
  Eigen::VectorXd heights;       // #V, z at supports, 0 elsewhere
  int count = 0;                 // number of supports
};

// `also` (#V or empty): further supports found elsewhere (an outline's supported parts); they
// count for "no supports" and may carry heights. spec.segments / spec.holes must be empty here
// (ff::Error: they need a plan given as an outline).
ResolvedSupports resolveSupports(const TriMesh& plan, const SupportSpec& spec, const std::vector<bool>& also = {});

// Index of the plan vertex nearest to (x, y) (ties: lowest id); O(#V).
int nearestVertex(const TriMesh& plan, double x, double y);

// #V: true for every vertex on a boundary loop (outer boundary and holes).
std::vector<bool> boundaryVertices(const TriMesh& plan);
// #V: true for every vertex of the outer boundary loop (the one enclosing the largest area).
std::vector<bool> outerBoundaryVertices(const TriMesh& plan);
// The boundary vertices where the plan's boundary turns by more than angle_deg (in plan).
constexpr double kCornerAngleDeg = 30;
std::vector<int> planCorners(const TriMesh& plan, double angle_deg = kCornerAngleDeg);

}  // namespace ff
