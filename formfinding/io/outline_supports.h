#pragma once
// Supports of a plan given as an outline, resolved on the outline itself (issue 14): which parts of
// the outline are supported, so that its free edges can be arched before meshing
// (plan/outline_arching.h), and which vertices of a mesh of it lie on those parts.
//
// From a SupportSpec (shell/supports.h): "boundary" true supports every polygon, "outer" the outer
// one; "corners" the outline points where the outline turns by more than kCornerAngleDeg;
// "segments" k the outer polygon's segment k (point k to point k + 1); "holes" k every point of
// hole k; "points" on the outline (within 1e-9 of the outline's size) become supported outline
// points, inserted into their segment where they do not coincide with a point; points inside the
// domain stay pillars. "vertices" (ids) and "heights" are for the mesh and are not used here.
// Failure: ff::Error naming the key for a segment or hole index that does not exist.
#include <optional>
#include <vector>

#include "formfinding/mesh/mesh.h"
#include "formfinding/plan/outline.h"
#include "formfinding/plan/outline_arching.h"
#include "formfinding/shell/supports.h"

namespace ff {

struct OutlineSupports {
  Outline outline;                       // the outline with on-outline support points inserted
  OutlineSupportParts parts;             // its supported points and segments
  std::vector<SupportSpec::Point> pillars;  // support points inside the domain
  std::vector<SupportSpec::Point> on_outline;  // support points on the outline (their z: heights)
};

OutlineSupports outlineSupports(const Outline& outline, const SupportSpec& spec);

// The outline an outline plan is meshed on (project.h, `formfind mesh-plan --sag`): its supports
// resolved on it (outlineSupports), then with a sag its free runs arched inward by sag x chord
// (archOutline) with arc points every max_edge / 2. Without a sag, arched is the resolved outline
// and parts unchanged (runs 0). Failure: as outlineSupports and archOutline (a sag outside
// (0, 0.5), arcs that cross).
struct OutlineToMesh {
  OutlineSupports supports;
  ArchedOutline arched;
};
OutlineToMesh outlineToMesh(const Outline& outline, const SupportSpec& spec, std::optional<double> sag, double max_edge);

// #V: the boundary vertices of `plan` (a mesh of `outline`) that lie on a supported part.
std::vector<bool> supportsOnOutline(const TriMesh& plan, const Outline& outline, const OutlineSupportParts& parts);

}  // namespace ff
