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

// The force diagram of a solve folder as the views draw it: ff::resultForceDiagram
// (io/result_force_diagram.h: the orthogonal dual of the weighted plan triangulation, one segment per
// edge in edges.csv order, as long as the edge's |l*|, the thrust network's force diagram drawn in
// place, rotated by 90 degrees; the free chains' edges ending at their dual points p_c; tension by
// the library's rule), in Qt's types.
struct ForceDiagram {
  std::vector<QLineF> segments;    // plan coordinates
  std::vector<char> negative;      // per segment: l* < 0 on an edge with a free endpoint (tension)
  std::vector<int> chain;          // per segment: the free chain whose p_c it ends at, or -1
  std::vector<QPointF> dual_points;  // per free chain: p_c (plan coordinates)
  std::vector<int> chain_tension;    // per free chain: its edges in tension (negative and chain == c)
  int negative_count = 0;
};

// Throws ff::Error for a degenerate plan. An empty diagram for a folder without solve data.
ForceDiagram computeForceDiagram(const ff::ResultFolder& result);

// The result folder `result` would read back as (result_folder_reader.h), built in memory, for a
// solve that is shown but not written (a live re-solve): the same fields from the same numbers
// (the files round-trip exactly), report = ff::solveReport(result), dir and shell_file empty.
ff::ResultFolder resultFolderOf(const ff::SelfSupportingResult& result);

struct SolveOutcome {
  ff::ResultFolder result;
  ff::SelfSupportingResult solved;  // the solve as computed, before writing: what a packing packs
  ForceDiagram force_diagram;
  FitDisplay fit;          // after a fit (fit_runner.h): the target and the deviation; empty after a solve
  QString result_dir;      // where the folder lives (a temporary folder unless saved); empty: not written
                           // (a live re-solve: nothing to export, pack or cut until the final solve)
  int document_revision = 0;  // the document revision it was solved for
  bool written() const { return !result_dir.isEmpty(); }
};

using SolveOutcomePtr = std::shared_ptr<const SolveOutcome>;

}  // namespace ffgui
