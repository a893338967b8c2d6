#include "formfinding/io/result_folder_reader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "formfinding/base/csv.h"
#include "formfinding/base/error.h"
#include "formfinding/base/json_file.h"
#include "formfinding/mesh/mesh_io.h"

namespace ff {

namespace fs = std::filesystem;

namespace {

const char* kRerun = "run formfind solve again to rewrite the folder";

std::string join(const std::string& dir, const char* name) { return (fs::path(dir) / name).string(); }

bool isFile(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

std::string rowWhere(const CsvTable& t, size_t row) { return t.path + ":" + std::to_string(t.line_numbers[row]); }

void readVertices(const std::string& path, ResultFolder& r) {
  const CsvTable t = readCsv(path);
  const int n = r.numVertices();
  if (static_cast<int>(t.rows.size()) != n)
    throw Error(path + " has " + std::to_string(t.rows.size()) + " rows but " + r.shell_file + " has " +
                std::to_string(n) + " vertices; " + kRerun);
  const int c_id = t.column("id"), c_x = t.column("x"), c_y = t.column("y"), c_z = t.column("z");
  const int c_w = t.column("weight"), c_load = t.column("load"), c_a = t.column("dual_area");
  const int c_ta = t.column("target_dual_area"), c_s = t.column("support");
  const int c_rx = t.column("reaction_x"), c_ry = t.column("reaction_y"), c_rz = t.column("reaction_z");
  r.weights.resize(n);
  r.loads.resize(n);
  r.dual_areas.resize(n);
  r.targets.resize(n);
  r.support.assign(static_cast<size_t>(n), false);
  r.reactions.resize(n, 3);
  const double diag = n > 0 ? (r.positions.colwise().maxCoeff() - r.positions.colwise().minCoeff()).norm() : 0.0;
  const double tol = 1e-9 * std::max(diag, 1e-300);
  for (int i = 0; i < n; ++i) {
    const size_t row = static_cast<size_t>(i);
    if (t.integer(row, c_id) != i)
      throw Error(rowWhere(t, row) + ": id " + t.rows[row][c_id] + " where " + std::to_string(i) +
                  " was expected (rows must be in vertex order 0.." + std::to_string(n - 1) + "); " + kRerun);
    const Eigen::Vector3d p(t.number(row, c_x), t.number(row, c_y), t.number(row, c_z));
    if ((p - r.positions.row(i).transpose()).norm() > tol)
      throw Error(rowWhere(t, row) + ": vertex " + std::to_string(i) + " is not where " + r.shell_file +
                  " puts it (the CSV and the OBJ come from different solves); " + kRerun);
    r.weights[i] = t.number(row, c_w);
    r.loads[i] = t.number(row, c_load);
    r.dual_areas[i] = t.number(row, c_a);
    r.targets[i] = t.number(row, c_ta);
    const long s = t.integer(row, c_s);
    if (s != 0 && s != 1)
      throw Error(rowWhere(t, row) + ": support must be 0 or 1, not " + t.rows[row][c_s] + "; " + kRerun);
    r.support[i] = s == 1;
    r.reactions.row(i) << t.number(row, c_rx), t.number(row, c_ry), t.number(row, c_rz);
  }
}

void readEdges(const std::string& path, ResultFolder& r) {
  const CsvTable t = readCsv(path);
  const int ne = static_cast<int>(r.shell.n_edges());
  if (static_cast<int>(t.rows.size()) != ne)
    throw Error(path + " has " + std::to_string(t.rows.size()) + " rows but " + r.shell_file + " has " +
                std::to_string(ne) + " edges; " + kRerun);
  const int c_i = t.column("i"), c_j = t.column("j"), c_dl = t.column("dual_length"), c_st = t.column("star");
  const int c_q = t.column("force_density"), c_f = t.column("axial_force");
  r.edges.resize(ne, 2);
  r.dual_lengths.resize(ne);
  r.stars.resize(ne);
  r.force_densities.resize(ne);
  r.axial_forces.resize(ne);
  std::vector<char> seen(static_cast<size_t>(ne), 0);
  const long nv = r.numVertices();
  for (int e = 0; e < ne; ++e) {
    const size_t row = static_cast<size_t>(e);
    const long i = t.integer(row, c_i), j = t.integer(row, c_j);
    if (i < 0 || j < 0 || i >= nv || j >= nv)
      throw Error(rowWhere(t, row) + ": vertex index out of range [0, " + std::to_string(nv) + "); " + kRerun);
    const auto h = r.shell.find_halfedge(TriMesh::VertexHandle(static_cast<int>(i)),
                                         TriMesh::VertexHandle(static_cast<int>(j)));
    if (!h.is_valid())
      throw Error(rowWhere(t, row) + ": " + std::to_string(i) + "-" + std::to_string(j) + " is not an edge of " +
                  r.shell_file + "; " + kRerun);
    const int idx = r.shell.edge_handle(h).idx();
    if (seen[static_cast<size_t>(idx)])
      throw Error(rowWhere(t, row) + ": edge " + std::to_string(i) + "-" + std::to_string(j) + " is listed twice; " +
                  kRerun);
    seen[static_cast<size_t>(idx)] = 1;
    r.edges.row(e) << static_cast<int>(i), static_cast<int>(j);
    r.dual_lengths[e] = t.number(row, c_dl);
    r.stars[e] = t.number(row, c_st);
    r.force_densities[e] = t.number(row, c_q);
    r.axial_forces[e] = t.number(row, c_f);
  }
}

void readSpheres(const std::string& path, ResultFolder& r) {
  const CsvTable t = readCsv(path);
  const int n = r.numVertices();
  if (static_cast<int>(t.rows.size()) != n)
    throw Error(path + " has " + std::to_string(t.rows.size()) + " spheres but " + r.shell_file + " has " +
                std::to_string(n) + " vertices (the packing belongs to another shell); run formfind pack again");
  const int c_id = t.column("id"), c_x = t.column("x"), c_y = t.column("y"), c_z = t.column("z");
  const int c_r = t.column("radius");
  r.sphere_center.resize(n, 3);
  r.sphere_radius.resize(n);
  for (int i = 0; i < n; ++i) {
    const size_t row = static_cast<size_t>(i);
    if (t.integer(row, c_id) != i)
      throw Error(rowWhere(t, row) + ": id " + t.rows[row][c_id] + " where " + std::to_string(i) +
                  " was expected (rows must be in vertex order); run formfind pack again");
    r.sphere_center.row(i) << t.number(row, c_x), t.number(row, c_y), t.number(row, c_z);
    r.sphere_radius[i] = t.number(row, c_r);
    if (!(r.sphere_radius[i] > 0))
      throw Error(rowWhere(t, row) + ": sphere radius " + t.rows[row][c_r] +
                  " is not positive (a collapsed packing); run formfind pack again");
  }
  r.has_spheres = true;
}

void readReport(const std::string& path, ResultFolder& r) {
  try {
    r.report = readJsonFile(path, "report");
  } catch (const Error& e) {  // unreadable, or not JSON (an interrupted write?)
    throw Error(std::string(e.what()) + "; " + kRerun);
  }
  if (!r.report.is_object()) throw Error(path + " is not a JSON object; " + kRerun);
  if (r.report.contains("converged")) {
    if (!r.report["converged"].is_boolean()) throw Error(path + ": \"converged\" is not true/false; " + kRerun);
    r.converged = r.report["converged"].get<bool>();
  }
}

void readShell(const std::string& path, ResultFolder& r) {
  TriangleSoup soup = readTriangleSoup(path);
  if (soup.F.rows() == 0) throw Error(path + " has no faces; " + std::string(kRerun));
  r.shell = meshFromSoup(soup);
  r.positions = std::move(soup.V);
  r.faces = std::move(soup.F);
  r.heights = r.positions.col(2);
  r.shell_file = path;
}

}  // namespace

ResultFolder readResultFolder(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) throw Error("result folder " + dir + " does not exist: run formfind solve first");
  if (!fs::is_directory(dir, ec)) throw Error(dir + " is a file, not a result folder: pass the folder given to -o");
  return readResultFolder(dir, [&](const std::string& name) {
    const std::string path = join(dir, name.c_str());
    return isFile(path) ? path : std::string();
  });
}

ResultFolder readResultFolder(const std::string& dir, const std::function<std::string(const std::string&)>& locate) {
  ResultFolder r;
  r.dir = dir;
  const std::string shell = locate("shell.obj"), packed = locate("packed.obj");
  const std::string spheres = locate("spheres.csv"), report = locate("report.json");
  auto require = [&](const std::string& path, const char* name) {
    if (path.empty())
      throw Error("result folder " + dir + " is incomplete: " + name + " is missing; " + kRerun);
    return path;
  };
  if (!shell.empty()) {
    const std::string vertices = require(locate("vertices.csv"), "vertices.csv");
    const std::string edges = require(locate("edges.csv"), "edges.csv");
    require(report, "report.json");
    readShell(shell, r);
    readVertices(vertices, r);
    readEdges(edges, r);
    r.has_solve_data = true;
  } else if (!packed.empty()) {
    require(spheres, "spheres.csv");
    require(report, "report.json");
    readShell(packed, r);
  } else {
    throw Error("result folder " + dir + " has neither shell.obj (a solve) nor packed.obj (a packing): " +
                "pass the folder written by formfind solve or formfind pack");
  }
  readReport(report, r);
  if (!spheres.empty()) readSpheres(spheres, r);
  return r;
}

}  // namespace ff
