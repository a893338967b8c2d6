#include "formfinding/io/result_folder.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <utility>
#include <vector>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/atomic_file_set.h"
#include "formfinding/base/error.h"

namespace ff {

namespace {

// Appends printf-formatted text to a buffer (fast for millions of rows).
class Buffer {
 public:
  template <typename... Args>
  void add(const char* fmt, Args... args) {
    char tmp[512];
    const int n = std::snprintf(tmp, sizeof tmp, fmt, args...);
    if (n > 0) data_.append(tmp, static_cast<size_t>(std::min<int>(n, sizeof tmp - 1)));
    if (data_.size() > (1u << 22)) flush();
  }
  void attach(std::ostream& os) { os_ = &os; }
  void flush() {
    if (os_) os_->write(data_.data(), static_cast<std::streamsize>(data_.size()));
    data_.clear();
  }

 private:
  std::string data_;
  std::ostream* os_ = nullptr;
};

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
  const int nv = static_cast<int>(r.heights.size());
  if (nv == 0 || r.shell.n_vertices() != static_cast<size_t>(nv))
    throw Error("result folder: the result has no shell to write");
  // Each file is staged next to its final name; the set renames them only once all were written,
  // so a failure (e.g. a full disk at the third file) keeps an earlier result whole.
  auto stage = [&](const std::string& name, const std::function<void(std::ostream&)>& write) {
    files.write(join(dir, name), [&](const std::string& staging) { writeFileAtomically(staging, write); });
  };
  stage("shell.obj", [&](std::ostream& os) {
    Buffer b;
    b.attach(os);
    b.add("# self-supporting shell (formfind solve): %d vertices, %d faces\n", nv, static_cast<int>(r.faces.rows()));
    for (auto v : r.shell.vertices()) {
      const auto& p = r.shell.point(v);
      b.add("v %.17g %.17g %.17g\n", p[0], p[1], p[2]);
    }
    for (int f = 0; f < r.faces.rows(); ++f) b.add("f %d %d %d\n", r.faces(f, 0) + 1, r.faces(f, 1) + 1, r.faces(f, 2) + 1);
    b.flush();
  });
  stage("vertices.csv", [&](std::ostream& os) {
    Buffer b;
    b.attach(os);
    b.add("id,x,y,z,weight,load,dual_area,target_dual_area,support,reaction_x,reaction_y,reaction_z\n");
    for (auto v : r.shell.vertices()) {
      const int i = v.idx();
      const auto& p = r.shell.point(v);
      b.add("%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%.17g,%.17g,%.17g\n", i, p[0], p[1], p[2], r.weights[i],
            r.loads[i], r.dual_areas[i], r.targets[i], r.support[i] ? 1 : 0, r.reactions(i, 0), r.reactions(i, 1),
            r.reactions(i, 2));
    }
    b.flush();
  });
  stage("edges.csv", [&](std::ostream& os) {
    Buffer b;
    b.attach(os);
    b.add("i,j,dual_length,star,force_density,axial_force\n");
    for (int e = 0; e < r.edges.rows(); ++e)
      b.add("%d,%d,%.17g,%.17g,%.17g,%.17g\n", r.edges(e, 0), r.edges(e, 1), r.dual_lengths[e], r.stars[e],
            r.force_densities[e], r.axial_forces[e]);
    b.flush();
  });
  stage("report.json", [&](std::ostream& os) { os << solveReport(r).dump(2) << "\n"; });
}

void writeResultFolder(const std::string& dir, const SelfSupportingResult& r) {
  AtomicFileSet files;
  writeResultFolder(files, dir, r);
  files.commit();
}

}  // namespace ff
