#pragma once
// Checks that a triangle soup is an oriented 2-manifold triangle mesh (with or without boundary)
// that buildMesh accepts, in O(F log F).
//
// Failure behaviour: throws ff::Error naming the first offending element, in this order of checks:
// no faces; a non-finite coordinate; per face in order: an index out of range, a vertex repeated
// in the face, a degenerate face (twice its area <= 1e-14 * its longest edge squared); duplicate
// faces (the same vertex set); per edge in order of (min, max) vertex: a non-manifold edge (in
// more than 2 faces), inconsistent orientation (an edge used twice in the same direction); a
// non-manifold vertex (its faces form more than one fan); a vertex not used by any face. Every
// message ends with " (repair the mesh, e.g. in MeshLab)".
#include "formfinding/mesh/triangle_soup.h"

namespace ff {

void validateTriangles(const TriangleSoup& soup);

}  // namespace ff
