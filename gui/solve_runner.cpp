#include "gui/solve_runner.h"

#include <QDir>

#include <cstdio>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/error.h"
#include "formfinding/mesh/mesh_io.h"
#include "formfinding/io/result_folder.h"
#include "formfinding/mesh/mesh.h"
#include "formfinding/shell/self_supporting.h"
#include "formfinding/packing/sphere_packing.h"

namespace ffgui {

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
  // Through the result folder, so the views, the results panel and export all read exactly what
  // `formfind solve` writes for the same project.
  const std::string dir = result_dir.toStdString();
  ff::prepareOutputFolder(dir);
  ff::writeResultFolder(dir, result);
  outcome->result = ff::readResultFolder(dir);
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
  // packed.obj and spheres.csv beside the solve's files (as `formfind pack` writes them), so
  // export can add the spheres.
  const std::string dir = solve.result_dir.toStdString();
  ff::saveMesh(p.mesh, dir + "/packed.obj");
  ff::writeFileAtomically(dir + "/spheres.csv", [&](std::ostream& s) {
    s << "id,x,y,z,radius\n";
    char line[160];
    for (auto v : p.mesh.vertices()) {
      const auto x = p.mesh.point(v);
      std::snprintf(line, sizeof line, "%d,%.17g,%.17g,%.17g,%.17g\n", v.idx(), x[0], x[1], x[2], p.radii[v.idx()]);
      s << line;
    }
  });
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
