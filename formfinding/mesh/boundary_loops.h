#pragma once
// The boundary loops of a mesh: each loop's vertices in the order of its boundary halfedges (for a
// counter-clockwise plan: clockwise around the outer boundary, counter-clockwise around each hole,
// so the mesh lies to the right of the walking direction). Loops in the order of their first
// boundary halfedge; each starts at that halfedge's from-vertex. O(#H).
#include <vector>

#include "formfinding/mesh/mesh.h"

namespace ff {

std::vector<std::vector<int>> boundaryLoops(const TriMesh& mesh);

// Twice the signed area (x, y only) enclosed by a loop of vertex ids, positive counter-clockwise.
double loopDoubleArea(const TriMesh& mesh, const std::vector<int>& loop);

}  // namespace ff
