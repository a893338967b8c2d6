#include "formfinding/io/fit_project.h"

#include "formfinding/base/error.h"
#include "formfinding/io/result_extras.h"

namespace ff {

namespace {
const char* kindName(TargetSpec::Kind k) {
  switch (k) {
    case TargetSpec::Kind::Mesh: return "mesh";
    case TargetSpec::Kind::Image: return "image";
    case TargetSpec::Kind::Csv: return "csv";
    case TargetSpec::Kind::None: break;
  }
  return "none";
}

nlohmann::json stepJson(const FitDeviationFigures& f) {
  return {{"max_deviation", f.max_abs}, {"rms_deviation", f.rms},           {"objective", f.objective},
          {"iterations", f.iterations}, {"seconds", f.seconds},             {"tension_edges", f.tension_edges}};
}
}  // namespace

TargetSpec projectTarget(const Project& project) {
  if (!project.raw.is_object() || !project.raw.contains("target")) return {};
  return parseTargetSection(project.raw["target"], project.base_dir);
}

FitSettings projectFitSettings(const Project& project) {
  if (!project.raw.is_object() || !project.raw.contains("fit")) return {};
  return parseFitSection(project.raw["fit"]);
}

FitProblem buildFitProblem(const Project& project) {
  const FitSettings fit = projectFitSettings(project);
  const TargetSpec target = projectTarget(project);
  if (fit.plan == FitPlan::Free)
    throw Error("fit.plan = \"free\" (interior plan vertices moving horizontally) is not supported yet; use \"fixed\"");
  if (target.kind == TargetSpec::Kind::None)
    throw Error("the project has no \"target\": add \"target\": {\"mesh\": FILE} | {\"image\": PNG, \"min\": a, "
                "\"max\": b} | {\"csv\": FILE} to fit it");
  FitProblem problem;
  problem.shell = buildShellProblem(project);
  problem.target = targetHeights(problem.shell.plan, target);
  problem.free_support_heights = fit.supports == FitSupports::FreeHeights;
  return problem;
}

nlohmann::json fitReport(const FitResult& r, const Project& project) {
  nlohmann::json j;
  const FitSettings fit = projectFitSettings(project);
  j["target"] = kindName(projectTarget(project).kind);
  j["supports"] = toString(fit.supports);
  j["plan"] = toString(fit.plan);
  j["diameter"] = r.diameter;
  j["deviation"] = {{"max", r.max_deviation},
                    {"rms", r.rms_deviation},
                    {"max_relative", r.max_deviation / r.diameter},
                    {"rms_relative", r.rms_deviation / r.diameter},
                    {"support_max", r.support_max_deviation}};
  j["target_self_supporting"] = r.target_self_supporting;
  j["target_residual"] = r.target_residual;
  j["target_tension_edges"] = r.target_tension_edges;
  j["first_step"] = stepJson(r.first_step);
  j["refined"] = stepJson(r.refined);
  j["refined_kept"] = r.refined_kept;
  j["refine_from_zero_weights"] = r.refine_from_zero_weights;
  if (r.refine_method) j["refine_method"] = toString(*r.refine_method);
  else j["refine_method"] = nullptr;
  if (r.refine_converged) j["refine_converged"] = *r.refine_converged;
  else j["refine_converged"] = nullptr;
  if (r.refine_status) j["refine_status"] = toString(*r.refine_status);
  else j["refine_status"] = nullptr;
  j["iterations"] = r.first_step.iterations + r.refined.iterations;
  j["self_weight_iterations"] = r.self_weight_iterations;
  j["converged"] = r.converged;
  j["seconds"] = r.seconds;
  return j;
}

void writeFitFolder(AtomicFileSet& files, const std::string& dir, const FitResult& r, const Project& project) {
  ResultExtras extras;
  extras.vertex_columns = {{"target_z", r.target}, {"deviation", r.deviation}};
  extras.report["fit"] = fitReport(r, project);
  writeResultFolder(files, dir, r.shell, extras);
}

}  // namespace ff
