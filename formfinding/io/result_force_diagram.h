#pragma once
// The force diagram of a solve folder (ResultFolder, result_folder_reader.h): what the GUI's force
// diagram view and the DXF export's force-diagram layers draw (one place for both).
//
// The orthogonal dual of the weighted plan triangulation (de Goes et al. 2014, Fig. 1): one segment
// per edge, forceDiagramSegments (shell/force_diagram.h) of the plan = the shell's x, y with the
// shell's faces (which include any flips) and vertices.csv's weights. The free chains' edges end at
// their chain's dual point p_c (issue 14), recovered from the weights (chainDualPoints). Each
// segment is orthogonal to its edge and as long as |l*| (the member's horizontal force for unit stress
// scale): the thrust network's force diagram, drawn in place (rotated by 90 degrees).
// Tension: edges.csv's dual length (closure included) by the library's tension rule (tension_rule.h),
// as report.json counts them.
// Sizes: per edges.csv row (#E, file order): from, to, dual_length, chain, tension; dual_points one
// per free chain (report.json's "free_edges" order). Coordinates: plan units.
// Failure: ff::Error for a packing folder (no weights) or a degenerate plan.
#include <Eigen/Core>
#include <vector>

#include "formfinding/io/result_folder_reader.h"
#include "formfinding/shell/self_supporting.h"

namespace ff {

struct ResultForceDiagram {
  Eigen::MatrixX2d from, to;         // #E segments, edges.csv order
  Eigen::VectorXd dual_lengths;      // #E, signed l* (edges.csv)
  std::vector<int> chain;            // #E: index into free_edges of the chain whose p_c the segment ends at, or -1
  std::vector<bool> tension;         // #E: a tension member (tension_rule.h)
  int tension_count = 0;
  std::vector<FreeEdgeFigures> free_edges;  // vertices, closed, dual_point of each chain
};

ResultForceDiagram resultForceDiagram(const ResultFolder& result);

}  // namespace ff
