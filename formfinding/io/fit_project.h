#pragma once
// The fit problem of a project (formfind fit, issue 15): the solve's plan, supports, loads and self
// weight (project.h's buildShellProblem) with the target heights of the project's "target"
// (fit_target.h), and the result files of a fit.
//
// Result folder: the solve's four files (result_folder.h) with, in vertices.csv, the columns
// target_z (zbar_i) and deviation (z_i - zbar_i) after the solve's, and in report.json the solve's
// keys ("method" "ipopt", "H" 0) plus "fit": {target (mesh | image | csv), supports (fixed |
// free_heights: then vertices.csv's z at the supports are the fitted heights), deviation
// {max, rms, max_relative, rms_relative, support_max} (relative: divided by the plan's diameter;
// support_max the largest |z - zbar| at a support), diameter,
// target_self_supporting, target_residual, target_tension_edges, first_step and refined
// {max_deviation, rms_deviation, objective, iterations, seconds, tension_edges}, refined_kept,
// refine_from_zero_weights,
// refine_method, refine_converged, refine_status (Ipopt's, limited-memory method only; each null
// when not run), iterations (of both steps), self_weight_iterations, seconds}.
//
// Failure behaviour: ff::Error (one line) for a project without "target", "fit": {"plan": "free"}
// (not supported yet), and every error of buildShellProblem and targetHeights.
#include <string>

#include <nlohmann/json.hpp>

#include "formfinding/io/fit_target.h"
#include "formfinding/io/project.h"
#include "formfinding/shell/shell_fit.h"

namespace ff {

class AtomicFileSet;

FitProblem buildFitProblem(const Project& project);
// The project's "target" (Kind::None without one) and "fit" (defaults without one) sections.
TargetSpec projectTarget(const Project& project);
FitSettings projectFitSettings(const Project& project);

// The "fit" object of report.json (see above).
nlohmann::json fitReport(const FitResult& result, const Project& project);
// Stages the four files of the fit's result folder in `files` (the caller commits).
void writeFitFolder(AtomicFileSet& files, const std::string& dir, const FitResult& result, const Project& project);

}  // namespace ff
