#pragma once
// The fit to a target surface (issue 15) as `formfind fit PROJECT -o DIR` runs it
// (formfinding/cli/fit_command.cpp), on a BackgroundJob's thread: ff::buildFitProblem checks the
// project's "fit" settings and lifts its "target" onto the plan, ff::fitShell fits, and
// ff::writeFitFolder writes the same four files into the result folder; the folder is read back
// for the views, as after a solve (solve_runner.h).
//
// The shell problem is the document's (ProjectDocument::problem(): bit-identical to
// ff::buildShellProblem(project) for an unedited project, so the files equal the command line's;
// painted loads count). Its plan must be the project's (the document's plan always is).
// Failure behaviour: ff::Error (one line) for bad input (no target, a target that does not cover
// the plan or folds, unsupported fit settings, free edges), a failed write, or "cancelled" when
// report() returns false (called per iteration of the fit's steps with ff::toString(FitStage) and
// its error, ff::FitProgress; the fit stops at once and nothing is written). A fit that does not
// converge is an outcome whose result.converged is false, as `formfind fit` writes it.
#include <QString>

#include "formfinding/io/project.h"
#include "formfinding/shell/shell_problem.h"
#include "gui/background_job.h"
#include "gui/solve_outcome.h"

namespace ffgui {

SolveOutcomePtr runFit(const ff::Project& project, const ff::ShellProblem& shell, int revision,
                       const QString& result_dir, const BackgroundJob::Report& report);

}  // namespace ffgui
