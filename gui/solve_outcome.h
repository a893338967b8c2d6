#pragma once
// What the views show after a solve or a fit: the result folder as read back (ff::ResultFolder: shell,
// weights, stars, force densities, axial forces, reactions, report) plus the force diagram
// derived from it, and the solve's own result (for the packing). Built off the GUI thread
// (solve_runner.h) and shared read-only afterwards.
#include <QLineF>
#include <QString>

#include <memory>
#include <vector>

#include "formfinding/io/result_folder_reader.h"
#include "formfinding/shell/self_supporting.h"
#include "gui/shell_scene.h"

namespace ffgui {

// The orthogonal dual of the weighted plan triangulation (de Goes et al. 2014, Fig. 1): one
// segment per primal edge (ff::WeightedTriangulation::dualSegments), between the weighted
// circumcentres of its two faces (on a boundary edge: from the face's dual vertex to the edge's
// power point x_i + d_ij e_ij / l_ij), in the edge order of the plan's triangulation. Its
// length is the dual length l*, i.e. the horizontal force of the member for unit stress scale:
// this is the thrust network's force diagram, drawn in place (rotated by 90 degrees).
// With free edges (issue 14) the segments of a free chain's edges end at the chain's dual point
// p_c, which closes the cells of its vertices (ff::forceDiagramSegments).
struct ForceDiagram {
  std::vector<QLineF> segments;    // plan coordinates
  std::vector<char> negative;      // per segment: l* < 0 on an edge with a free endpoint (tension)
  std::vector<int> chain;          // per segment: the free chain whose p_c it ends at, or -1
  std::vector<QPointF> dual_points;  // per free chain: p_c (plan coordinates)
  std::vector<int> chain_tension;    // per free chain: its edges in tension (negative and chain == c)
  int negative_count = 0;
};

// Computes the force diagram of a solve folder (plan = the shell's x, y with the shell's faces,
// which include any flips; weights from vertices.csv; tension from edges.csv's dual lengths, the
// closure included) with the solve's free chains. Throws ff::Error for a degenerate plan.
ForceDiagram computeForceDiagram(const ff::ResultFolder& result, const std::vector<ff::FreeEdgeFigures>& free_edges);

struct SolveOutcome {
  ff::ResultFolder result;
  ff::SelfSupportingResult solved;  // the solve as computed, before writing: what a packing packs
  ForceDiagram force_diagram;
  FitDisplay fit;          // after a fit (fit_runner.h): the target and the deviation; empty after a solve
  QString result_dir;      // where the folder lives (a temporary folder unless saved)
  int document_revision = 0;  // the document revision it was solved for
};

using SolveOutcomePtr = std::shared_ptr<const SolveOutcome>;

}  // namespace ffgui
