#pragma once
// Arching the free edges of a plan (issue 14, "free_edges": {"sag": s}): a free edge that is
// straight in plan cannot carry itself (free_chains.h), so each open free chain is moved onto the
// circular arc through its two end supports that bulges into the plan by sag * chord, as designers
// know it from thrust-network tools. Vertices keep their order along the chain and their share of
// its length. The plan's interior follows by a harmonic deformation: the displacement solves the
// cotangent Laplace equation of the original plan with every boundary vertex's displacement
// prescribed (supports and closed chains do not move). Connectivity, vertex and face ids are kept.
//
// Chains from a support around to itself (a hole with one support) and closed chains (openings)
// are left as they are: they have no chord.
// Units: sag is a fraction of each chain's chord (0 < sag < 0.5; 0.5 would be a half circle).
// Failure: ff::Error for a sag out of range ("free_edges.sag = 0.6 must be in (0, 0.5): ..."), for
// a plan without open free chains when asked to arch ("... nothing to arch"), and when the
// deformation would fold a triangle ("... folds triangle 17 near (2.5, 0.4): use a smaller sag or
// a finer plan"). Nothing is returned then.
#include <vector>

#include "formfinding/mesh/mesh.h"

namespace ff {

struct ArchedPlan {
  TriMesh plan;               // the deformed plan (z as the input's)
  int chains = 0;             // open free chains moved onto arcs
  double max_move = 0;        // largest vertex displacement (plan units)
};

ArchedPlan archFreeEdges(const TriMesh& plan, const std::vector<bool>& support, double sag);

}  // namespace ff
