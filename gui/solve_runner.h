#pragma once
// The GUI's calls into formfinding/ for its long operations, run on a BackgroundJob's thread.
// No numerics here: solveSelfSupporting / packSolvedShell do the work; this file only moves their
// results into what the views show and into a result folder (so export reads exactly what the
// CLI would write).
#include <QString>

#include <memory>

#include "formfinding/packing/sphere_packing.h"
#include "formfinding/shell/shell_problem.h"
#include "gui/background_job.h"
#include "gui/shell_scene.h"
#include "gui/solve_outcome.h"

namespace ffgui {

// Solves `problem` (ff::solveSelfSupporting, as `formfind solve`) and writes it (writeSolveOutcome).
// A weight solver that fails (iteration limit, Ipopt status) gives an outcome whose
// result.converged is false (the best iterate, with the reason in its message); ff::Error is thrown
// only for bad input (or "cancelled" after report() returned false).
SolveOutcomePtr runSolve(const ff::ShellProblem& problem, int revision, const QString& result_dir,
                         const BackgroundJob::Report& report);

// A computed solve as Solve keeps it: the result folder written into result_dir (created; the four
// result files replaced all or nothing, as `formfind solve` writes them), read back, and its force
// diagram. Throws ff::Error when a file cannot be written or read back.
SolveOutcomePtr writeSolveOutcome(ff::SelfSupportingResult result, int revision, const QString& result_dir);

// A computed solve shown without writing anything (a live re-solve, live_solver.h): the result as
// its folder would read back (resultFolderOf), its force diagram; result_dir empty.
SolveOutcomePtr unwrittenSolveOutcome(ff::SelfSupportingResult result, int revision);

struct PackingOutcome {
  std::shared_ptr<const PackingDisplay> display;
  nlohmann::json report;  // ff::packingReport of the packing
  QString message;
  bool converged = false;
};

// Sphere packing of a solved shell as `formfind pack --project` does it without --reequilibrate:
// ff::packSolvedShell of solve.solved with `options` (the project's "packing" section; supports
// and boundary corners pinned, boundary vertices sliding on the boundary), packed.obj and
// spheres.csv written beside the solve's files in solve.result_dir (ff::writePackingFiles), the
// report from ff::packingReport. Throws ff::Error for bad options, a failed write, or
// "cancelled" after report() returned false.
PackingOutcome runPacking(const SolveOutcome& solve, const ff::PackingOptions& options,
                          const BackgroundJob::Report& report);

}  // namespace ffgui
