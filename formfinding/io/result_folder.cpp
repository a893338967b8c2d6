#include "formfinding/io/result_folder.h"

#include <filesystem>
#include <functional>
#include <string>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/atomic_file_set.h"
#include "formfinding/base/csv.h"
#include "formfinding/base/error.h"
#include "formfinding/io/result_extras.h"

namespace ff {

namespace {

std::string join(const std::string& dir, const std::string& name) { return (std::filesystem::path(dir) / name).string(); }

}  // namespace

nlohmann::json solveReport(const SelfSupportingResult& r) {
  nlohmann::json j;
  j["method"] = toString(r.method);
  j["H"] = r.H;
  j["stress_scale"] = r.stress_scale;
  j["converged"] = r.converged;
  j["message"] = r.message;
  j["failure"] = toString(r.failure);  // "" when converged (solve_failure.h)
  j["iterations"] = r.iterations;
  j["flips"] = r.flips;
  j["flip_rounds"] = r.flip_rounds;
  j["ipopt_status"] = r.ipopt_status ? toString(*r.ipopt_status) : "";  // "" unless method ipopt
  if (r.method == CompressionMethod::Ipopt)
    j["ipopt"] = {{"rounds", r.ipopt_rounds}, {"working_set_edges", r.ipopt_working_set},
                  {"active_constraints", r.ipopt_active_constraints}, {"start_newton_iterations", r.newton_iterations}};
  j["tension_edges"] = r.tension_edges;
  j["equilibrium_residual"] = r.equilibrium_residual;
  j["horizontal_residual"] = r.horizontal_residual;
  j["min_dual_length"] = r.min_dual_length;
  j["capacity_residual"] = r.capacity_residual;
  j["total_load"] = r.total_load;
  j["total_reaction"] = r.total_reaction;
  j["max_height"] = r.max_height;
  j["self_weight_iterations"] = r.self_weight_iterations;
  nlohmann::json free_edges = nlohmann::json::array();
  for (const FreeEdgeFigures& f : r.free_edges) {
    nlohmann::json c = {{"vertices", f.vertices.size()}, {"closed", f.closed},
                        {"dual_point", {f.dual_point.x(), f.dual_point.y()}},
                        {"min_axial_force", f.min_axial_force}, {"max_axial_force", f.max_axial_force}};
    if (!f.closed) c["supports"] = {f.vertices.front(), f.vertices.back()};
    if (f.sag) c["sag"] = *f.sag;
    free_edges.push_back(std::move(c));
  }
  j["free_edges"] = std::move(free_edges);
  j["vertices"] = r.heights.size();
  j["faces"] = r.faces.rows();
  j["edges"] = r.edges.rows();
  j["seconds"] = {{"weights", r.seconds_weights}, {"heights", r.seconds_heights}, {"total", r.seconds_total}};
  return j;
}

void writeResultFolder(AtomicFileSet& files, const std::string& dir, const SelfSupportingResult& r) {
  writeResultFolder(files, dir, r, ResultExtras{});
}

void writeResultFolder(AtomicFileSet& files, const std::string& dir, const SelfSupportingResult& r,
                       const ResultExtras& extras) {
  const int nv = static_cast<int>(r.heights.size());
  if (nv == 0 || r.shell.n_vertices() != static_cast<size_t>(nv))
    throw Error("result folder: the result has no shell to write");
  // Each file is staged next to its final name; the set renames them only once all were written,
  // so a failure (e.g. a full disk at the third file) keeps an earlier result whole.
  auto stage = [&](const std::string& name, const std::function<void(std::ostream&)>& write) {
    files.write(join(dir, name), [&](const std::string& staging) { writeFileAtomically(staging, write); });
  };
  stage("shell.obj", [&](std::ostream& os) {
    CsvWriter obj(os, ' ');
    obj.row("# self-supporting shell (formfind solve): " + std::to_string(nv) + " vertices, " +
            std::to_string(r.faces.rows()) + " faces");
    for (auto v : r.shell.vertices()) {
      const auto& p = r.shell.point(v);
      obj.row("v", p[0], p[1], p[2]);
    }
    for (int f = 0; f < r.faces.rows(); ++f) obj.row("f", r.faces(f, 0) + 1, r.faces(f, 1) + 1, r.faces(f, 2) + 1);
  });
  for (const auto& column : extras.vertex_columns)
    if (column.second.size() != nv)
      throw Error("result folder: vertices.csv column " + column.first + " has " + std::to_string(column.second.size()) +
                  " values for " + std::to_string(nv) + " vertices");
  stage("vertices.csv", [&](std::ostream& os) {
    CsvWriter csv(os);
    if (extras.vertex_columns.empty()) {
      csv.row("id", "x", "y", "z", "weight", "load", "dual_area", "target_dual_area", "support", "reaction_x",
              "reaction_y", "reaction_z");
      for (auto v : r.shell.vertices()) {
        const int i = v.idx();
        const auto& p = r.shell.point(v);
        csv.row(i, p[0], p[1], p[2], r.weights[i], r.loads[i], r.dual_areas[i], r.targets[i], r.support[i] ? 1 : 0,
                r.reactions(i, 0), r.reactions(i, 1), r.reactions(i, 2));
      }
      return;
    }
    std::vector<std::string> header = {"id", "x", "y", "z", "weight", "load", "dual_area", "target_dual_area",
                                       "support", "reaction_x", "reaction_y", "reaction_z"};
    for (const auto& column : extras.vertex_columns) header.push_back(column.first);
    csv.row(header);
    for (auto v : r.shell.vertices()) {
      const int i = v.idx();
      const auto& p = r.shell.point(v);
      std::vector<std::string> row = {std::to_string(i), formatDouble(p[0]), formatDouble(p[1]), formatDouble(p[2]),
                                      formatDouble(r.weights[i]), formatDouble(r.loads[i]),
                                      formatDouble(r.dual_areas[i]), formatDouble(r.targets[i]),
                                      r.support[i] ? "1" : "0", formatDouble(r.reactions(i, 0)),
                                      formatDouble(r.reactions(i, 1)), formatDouble(r.reactions(i, 2))};
      for (const auto& column : extras.vertex_columns) row.push_back(formatDouble(column.second[i]));
      csv.row(row);
    }
  });
  stage("edges.csv", [&](std::ostream& os) {
    CsvWriter csv(os);
    csv.row("i", "j", "dual_length", "star", "force_density", "axial_force");
    for (int e = 0; e < r.edges.rows(); ++e)
      csv.row(r.edges(e, 0), r.edges(e, 1), r.dual_lengths[e], r.stars[e], r.force_densities[e], r.axial_forces[e]);
  });
  stage("report.json", [&](std::ostream& os) {
    nlohmann::json report = solveReport(r);
    for (auto it = extras.report.begin(); it != extras.report.end(); ++it) report[it.key()] = it.value();
    os << report.dump(2) << "\n";
  });
}

void writeResultFolder(const std::string& dir, const SelfSupportingResult& r) {
  AtomicFileSet files;
  writeResultFolder(files, dir, r);
  files.commit();
}

}  // namespace ff
