#include "gui/solve_runner.h"

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/error.h"
#include "formfinding/io/packing_files.h"
#include "formfinding/io/result_folder.h"
#include "formfinding/mesh/mesh.h"
#include "formfinding/shell/reequilibrate.h"
#include "formfinding/shell/self_supporting.h"

namespace ffgui {

SolveOutcomePtr runSolve(const ff::ShellProblem& problem, int revision, const QString& result_dir,
                         const BackgroundJob::Report& report) {
  ff::SolveCallback callback = [&report](const ff::SolveProgress& p) {
    return report(QString::fromUtf8(ff::toString(p.stage)), p.iteration, p.error);
  };
  ff::SelfSupportingResult result = ff::solveSelfSupporting(problem, ff::SelfSupportingOptions{}, callback);
  if (!report("done", 0, 0)) throw ff::Error("cancelled");
  return writeSolveOutcome(std::move(result), revision, result_dir);
}

SolveOutcomePtr writeSolveOutcome(ff::SelfSupportingResult result, int revision, const QString& result_dir) {
  auto outcome = std::make_shared<SolveOutcome>();
  outcome->result_dir = result_dir;
  outcome->document_revision = revision;
  // Through the result folder, so the views, the results panel and export all read exactly what
  // `formfind solve` writes for the same project.
  const std::string dir = result_dir.toStdString();
  ff::prepareOutputFolder(dir);
  ff::writeResultFolder(dir, result);
  outcome->result = ff::readResultFolder(dir);
  outcome->force_diagram = computeForceDiagram(outcome->result);
  outcome->solved = std::move(result);
  return outcome;
}

SolveOutcomePtr unwrittenSolveOutcome(ff::SelfSupportingResult result, int revision) {
  auto outcome = std::make_shared<SolveOutcome>();
  outcome->document_revision = revision;
  outcome->result = resultFolderOf(result);
  outcome->force_diagram = computeForceDiagram(outcome->result);
  outcome->solved = std::move(result);
  return outcome;
}

PackingOutcome runPacking(const SolveOutcome& solve, const ff::PackingOptions& options,
                          const BackgroundJob::Report& report) {
  options.validate();
  ff::PackingProgress progress = [&report](const ff::PackingIterate& it) {
    return report(QString("packing round %1").arg(it.outer), it.evaluations, it.tangency_max);
  };
  const ff::PackingResult p = ff::packSolvedShell(solve.solved, options, progress);
  if (p.cancelled || !report("done", 0, 0)) throw ff::Error("cancelled");
  // packed.obj and spheres.csv beside the solve's files (as `formfind pack` writes them), so
  // export can add the spheres.
  ff::writePackingFiles(solve.result_dir.toStdString(), p.mesh, p.radii);
  auto display = std::make_shared<PackingDisplay>();
  display->V = ff::vertexMatrix(p.mesh);
  display->F = ff::faceMatrix(p.mesh);
  display->radii = p.radii;
  PackingOutcome out;
  out.display = display;
  out.converged = p.converged;
  out.message = QString::fromStdString(p.message);
  out.report = ff::packingReport(p, options);
  return out;
}

}  // namespace ffgui
