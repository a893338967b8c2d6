#include "gui/solve_runner.h"

#include <QDir>

#include "formfinding/error.h"
#include "formfinding/mesh.h"
#include "formfinding/self_supporting.h"
#include "formfinding/sphere_packing.h"

namespace ffgui {

namespace {

// The solve's result as the views read it (the same fields readResultFolder fills).
ff::ResultFolder toResultFolder(const ff::SelfSupportingResult& r, const std::string& dir) {
  ff::ResultFolder f;
  f.dir = dir;
  f.shell_file = dir + "/shell.obj";
  f.shell = r.shell;
  f.V = ff::vertexMatrix(r.shell);
  f.F = ff::faceMatrix(r.shell);
  f.has_solve_data = true;
  const int n = f.numVertices();
  f.weight = r.weights;
  f.load = r.loads;
  f.dual_area = r.dual_areas;
  f.target_dual_area = r.targets;
  f.support.resize(n);
  for (int i = 0; i < n; ++i) f.support[i] = r.support[i] ? 1 : 0;
  f.reaction = r.reactions;
  f.edge_vertices = r.edges;
  f.dual_length = r.dual_lengths;
  f.star = r.stars;
  f.force_density = r.force_densities;
  f.axial_force = r.axial_forces;
  f.converged = r.converged;
  nlohmann::json& j = f.report;
  j["method"] = ff::toString(r.method);
  j["H"] = r.H;
  j["stress_scale"] = r.stress_scale;
  j["converged"] = r.converged;
  j["message"] = r.message;
  j["iterations"] = r.iterations;
  j["flips"] = r.flips;
  j["ipopt_status"] = r.ipopt_status;
  j["tension_edges"] = r.tension_edges;
  j["equilibrium_residual"] = r.equilibrium_residual;
  j["min_dual_length"] = r.min_dual_length;
  j["capacity_residual"] = r.capacity_residual;
  j["total_load"] = r.total_load;
  j["total_reaction"] = r.total_reaction;
  j["max_height"] = r.max_height;
  j["seconds"] = {{"weights", r.seconds_weights}, {"heights", r.seconds_heights}, {"total", r.seconds_total}};
  return f;
}

}  // namespace

SolveOutcomePtr runSolve(const ff::ShellProblem& problem, int revision, const QString& result_dir,
                         const BackgroundJob::Report& report) {
  ff::SolveCallback callback = [&report](const ff::SolveProgress& p) {
    return report(QString::fromStdString(p.stage), p.iteration, p.error);
  };
  const ff::SelfSupportingResult result = ff::solveSelfSupporting(problem, ff::SelfSupportingOptions{}, callback);
  if (!report("done", 0, 0)) throw ff::Error("cancelled");
  auto outcome = std::make_shared<SolveOutcome>();
  outcome->result_dir = result_dir;
  outcome->document_revision = revision;
  outcome->result = toResultFolder(result, result_dir.toStdString());
  outcome->force_diagram = computeForceDiagram(outcome->result);
  return outcome;
}

PackingOutcome runPacking(const SolveOutcome& solve, int max_outer_iterations, const BackgroundJob::Report& report) {
  const ff::ResultFolder& r = solve.result;
  ff::PackingOptions options;
  options.max_outer_iterations = max_outer_iterations;
  for (int i = 0; i < r.numVertices(); ++i)
    if (r.support.size() == r.numVertices() && r.support[i] && !r.shell.is_boundary(r.shell.vertex_handle(i)))
      options.fixed_vertices.push_back(i);  // pillars stay; boundary supports slide on the boundary
  options.validate();
  ff::PackingProgress progress = [&report](const ff::PackingIterate& it) {
    return report(QString("packing round %1").arg(it.outer), it.evaluations, it.tangency_max);
  };
  const ff::PackingResult p = ff::packMesh(r.shell, r.shell, options, progress);
  if (p.cancelled || !report("done", 0, 0)) throw ff::Error("cancelled");
  auto display = std::make_shared<PackingDisplay>();
  display->V = ff::vertexMatrix(p.mesh);
  display->F = ff::faceMatrix(p.mesh);
  display->radii = p.radii;
  PackingOutcome out;
  out.display = display;
  out.converged = p.converged;
  out.message = QString::fromStdString(p.message);
  out.report = {{"converged", p.converged},       {"message", p.message},
                {"iterations", p.iterations},     {"evaluations", p.evaluations},
                {"tangency_max", p.tangency_max}, {"tangency_rms", p.tangency_rms},
                {"hausdorff", p.hausdorff},       {"min_angle_deg", p.min_angle_deg},
                {"folded_faces", p.folded_faces}, {"seconds", p.seconds}};
  return out;
}

}  // namespace ffgui
