#include "gui/fit_runner.h"

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/atomic_file_set.h"
#include "formfinding/base/error.h"
#include "formfinding/io/fit_project.h"
#include "formfinding/io/result_folder_reader.h"
#include "formfinding/shell/shell_fit.h"

namespace ffgui {

SolveOutcomePtr runFit(const ff::Project& project, const ff::ShellProblem& shell, int revision,
                       const QString& result_dir, const BackgroundJob::Report& report) {
  ff::FitProblem problem = ff::buildFitProblem(project);
  if (problem.shell.plan.n_vertices() != shell.plan.n_vertices())
    throw ff::Error("the document's plan is not the project's: save and open the project again");
  problem.shell = shell;
  const ff::FitCallback progress = [&report](const ff::FitProgress& p) {
    return report(QString::fromUtf8(ff::toString(p.stage)), p.iteration, p.error);
  };
  const ff::FitResult fit = ff::fitShell(problem, ff::FitOptions{}, progress);
  if (fit.cancelled || !report("done", 0, 0)) throw ff::Error("cancelled");
  const std::string dir = result_dir.toStdString();
  ff::prepareOutputFolder(dir);
  ff::AtomicFileSet files;
  ff::writeFitFolder(files, dir, fit, project);
  files.commit();
  auto outcome = std::make_shared<SolveOutcome>();
  outcome->result_dir = result_dir;
  outcome->document_revision = revision;
  outcome->result = ff::readResultFolder(dir);
  outcome->force_diagram = computeForceDiagram(outcome->result);
  outcome->fit.target = fit.target;
  outcome->fit.deviation = fit.deviation;
  outcome->solved = fit.shell;
  return outcome;
}

}  // namespace ffgui
