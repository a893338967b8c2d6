#pragma once
// Arching the free edges of an outline before meshing it (issue 14, "free_edges": {"sag": s} on a
// plan given as an outline): the mesher then makes a quality mesh of the arched plan, where arching
// a mesh (shell/free_edge_arching.h) has to stretch its triangles.
//
// The supported parts of each polygon (0 = outer, 1.. = holes, as in Outline) are outline points
// and whole segments (segment k runs from point k to point k + 1, cyclically). Their points are
// anchors. A free run is a maximal stretch of unsupported segments from one anchor to the next; it
// is replaced by the arc through its two anchors that bulges into the plan by sag * chord, sampled
// every <= spacing of arc length. A polygon without any supported part (an opening) and a run from
// an anchor around to itself (a polygon with one supported point) keep their shape.
// Orientation of the input does not matter (the side "into the plan" follows from it).
// Failure: ff::Error for a sag outside (0, 0.5), a spacing <= 0, flags of the wrong size, and an
// arched outline that is no longer valid (validateOutline's message: arcs that cross each other or
// a hole).
#include <vector>

#include "formfinding/plan/outline.h"

namespace ff {

struct OutlineSupportParts {
  std::vector<std::vector<bool>> points;    // [polygon][point]: the point is a support
  std::vector<std::vector<bool>> segments;  // [polygon][k]: every point of segment k is a support
  // No part of any polygon supported (every flag false), sized for the outline.
  static OutlineSupportParts none(const Outline& outline);
};

struct ArchedOutline {
  Outline outline;                 // the arched outline (interior points kept)
  OutlineSupportParts supported;   // the same supported parts, in the arched outline's numbering
  int runs = 0;                    // free runs that were arched
};

ArchedOutline archOutline(const Outline& outline, const OutlineSupportParts& supported, double sag, double spacing);

}  // namespace ff
