#pragma once
// Which plan vertices are supports (pinned: weight 0, height prescribed) of a self-supporting
// shell, and at what height.
//
// Project file forms ("supports" key, see project.h):
//   "boundary"                                   every boundary vertex, holes included (default)
//   {"vertices": [3, 17], "heights": {"3": 0.5}} exactly these vertices (0-based plan ids)
//   {"boundary": true, "vertices": [...]}        boundary plus extra pillars (interior supports)
// "heights" maps a support's id (a JSON object key, so a string) to its z; unlisted supports get
// z = 0. Heights are absolute z values of the shell, in the plan's length unit.
//
// Failure behaviour: resolveSupports throws ff::Error for an id out of [0, #V), a duplicate id,
// a height given for a vertex that is not a support, a non-finite height, no support at all
// ("no supports: a shell needs at least one support; use \"supports\": \"boundary\""), or every
// vertex a support (nothing left to form-find).
#include <map>
#include <vector>

#include <Eigen/Core>

#include "formfinding/mesh.h"

namespace ff {

struct SupportSpec {
  bool boundary = true;          // all boundary vertices (every boundary loop) are supports
  std::vector<int> vertices;     // extra supports (pillars), 0-based vertex ids, as written
  std::map<int, double> heights; // support id -> z; unlisted supports have z = 0
};

struct ResolvedSupports {
  std::vector<bool> support;     // #V, true = support
  Eigen::VectorXd heights;       // #V, z at supports, 0 elsewhere
  int count = 0;                 // number of supports
};

ResolvedSupports resolveSupports(const TriMesh& plan, const SupportSpec& spec);

// #V: true for every vertex on a boundary loop (outer boundary and holes).
std::vector<bool> boundaryVertices(const TriMesh& plan);

}  // namespace ff
