#include "formfinding/io/packing_files.h"

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/atomic_file_set.h"
#include "formfinding/base/csv.h"
#include "formfinding/base/error.h"
#include "formfinding/io/result_folder.h"
#include "formfinding/mesh/mesh_io.h"

namespace ff {

nlohmann::json packingReport(const PackingResult& r, const PackingOptions& o) {
  nlohmann::json history = nlohmann::json::array();
  for (const auto& it : r.history)
    history.push_back({{"outer", it.outer}, {"evaluations", it.evaluations}, {"energy", it.energy},
                       {"tangency_max", it.tangency_max}, {"seconds", it.seconds}});
  const bool degoes = o.method == PackingMethod::DeGoes;
  nlohmann::json report = {{"method", toString(o.method)},
          {"weighting", degoes ? toString(o.weighting) : "none"},
          {"weight_update", degoes ? toString(o.weight_update) : "none"},
          {"solver", toString(o.inner_solver)},
          {"pinned", r.pinned},
          {"iterations", r.iterations},
          {"evaluations", r.evaluations},
          {"energy", r.energy},
          {"tangency_max", r.tangency_max},
          {"tangency_rms", r.tangency_rms},
          {"tolerance", o.tolerance},
          {"hausdorff", r.hausdorff},
          {"min_angle_deg", r.min_angle_deg},
          {"folded_faces", r.folded_faces},
          {"vertices", r.mesh.n_vertices()},
          {"faces", r.mesh.n_faces()},
          {"seconds", r.seconds},
          {"converged", r.converged},
          {"message", r.message},
          {"history", history}};
  if (r.free_edges > 0) {  // the free edges move as a whole (free_edge_shape.h)
    report["free_edges"] = r.free_edges;
    report["free_edge_shape"] = r.free_edge_shape;
    report["free_edge_offset"] = r.free_edge_offset;
  }
  return report;
}

nlohmann::json reequilibrateReport(const ReequilibrateResult& r, const ReequilibrateOptions& o) {
  nlohmann::json rounds = nlohmann::json::array();
  for (const auto& k : r.rounds) {
    nlohmann::json round = {{"round", k.round},
                      {"packing",
                       {{"tangency_max", k.pack_tangency_max},
                        {"tangency_rms", k.pack_tangency_rms},
                        {"hausdorff", k.pack_hausdorff},
                        {"min_angle_deg", k.pack_min_angle_deg},
                        {"folded_faces", k.pack_folded_faces},
                        {"iterations", k.pack_iterations},
                        {"converged", k.pack_converged},
                        {"seconds", k.pack_seconds}}},
                      {"solve",
                       {{"tangency_max", k.tangency_max},
                        {"tangency_rms", k.tangency_rms},
                        {"min_angle_deg", k.min_angle_deg},
                        {"folded_faces", k.folded_faces},
                        {"equilibrium_residual", k.equilibrium_residual},
                        {"min_dual_length", k.min_dual_length},
                        {"tension_edges", k.tension_edges},
                        {"capacity_residual", k.capacity_residual},
                        {"max_height", k.max_height},
                        {"stress_scale", k.stress_scale},
                        {"converged", k.solve_converged},
                        {"seconds", k.solve_seconds}}}};
    if (!k.weights_solver.empty())
      round["weights"] = {{"solver", k.weights_solver},
                          {"equilibrium_residual", k.weights_residual},
                          {"exact_tension_edges", k.weights_exact_tension_edges},
                          {"exact_min_dual_length", k.weights_exact_min_dual_length},
                          {"compression_only_residual", k.compression_residual < 0 ? nlohmann::json(nullptr)
                                                                                   : nlohmann::json(k.compression_residual)},
                          {"compression_only_status", k.compression_status ? toString(*k.compression_status) : ""}};
    if (!k.solved) round["solve"] = nullptr;  // the round ended before or in the re-solve
    rounds.push_back(round);
  }
  nlohmann::json final_figures = {{"tangency_max", r.tangency_max},
                                  {"tangency_rms", r.tangency_rms},
                                  {"hausdorff", r.packing.hausdorff},
                                  {"min_angle_deg", r.min_angle_deg},
                                  {"folded_faces", r.folded_faces},
                                  {"equilibrium_residual", r.shell.equilibrium_residual},
                                  {"min_dual_length", r.shell.min_dual_length},
                                  {"tension_edges", r.shell.tension_edges},
                                  {"capacity_residual", r.shell.capacity_residual},
                                  {"max_height", r.shell.max_height},
                                  {"stress_scale", r.shell.stress_scale}};
  // Top level: the final shell's solve report (result folders stay readable as solve results),
  // with converged / message of the combined result; the packing figures alongside.
  nlohmann::json report = solveReport(r.shell);
  report["solve_converged"] = r.shell.converged;
  report["solve_message"] = r.shell.message;
  report["reequilibrate"] = true;
  report["reequilibrate_method"] = toString(o.method);
  report["rounds_requested"] = o.rounds;
  report["rounds"] = rounds;
  report["initial_tangency_max"] = r.initial_tangency_max;
  report["initial_tension_edges"] = r.initial_tension_edges;
  report["require_compression"] = o.require_compression;
  report["tolerance"] = o.packing.tolerance;
  report["final"] = final_figures;
  report["packing"] = packingReport(r.packing, o.packing);
  report["converged"] = r.converged;
  report["message"] = r.message;
  report["seconds_reequilibrate"] = r.seconds;
  return report;
}

void writeSpheresCsv(const std::string& path, const TriMesh& mesh, const Eigen::VectorXd& radii) {
  if (radii.size() != static_cast<Eigen::Index>(mesh.n_vertices()))
    throw Error("spheres.csv: " + std::to_string(radii.size()) + " radii for " + std::to_string(mesh.n_vertices()) +
                " vertices");
  writeFileAtomically(path, [&](std::ostream& out) {
    CsvWriter csv(out);
    csv.row("id", "x", "y", "z", "radius");
    for (auto v : mesh.vertices()) {
      const auto p = mesh.point(v);
      csv.row(v.idx(), p[0], p[1], p[2], radii[v.idx()]);
    }
  });
}

void writePackingFiles(AtomicFileSet& files, const std::string& dir, const TriMesh& mesh, const Eigen::VectorXd& radii) {
  if (radii.size() != static_cast<Eigen::Index>(mesh.n_vertices()))
    throw Error("writePackingFiles: " + std::to_string(radii.size()) + " radii for " +
                std::to_string(mesh.n_vertices()) + " vertices");
  files.write(dir + "/packed.obj", [&](const std::string& path) { saveMesh(mesh, path); });
  files.write(dir + "/spheres.csv", [&](const std::string& path) { writeSpheresCsv(path, mesh, radii); });
}

void writePackingFiles(const std::string& dir, const TriMesh& mesh, const Eigen::VectorXd& radii) {
  AtomicFileSet files;
  writePackingFiles(files, dir, mesh, radii);
  files.commit();
}

}  // namespace ff
