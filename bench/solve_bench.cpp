// Benchmark of `formfind solve` (issue 3): disk plans of 1e3 .. 1e6 vertices (CGAL Delaunay
// refinement of a 256-gon of radius 10, supported on its boundary, uniform load 1, H auto), or with
// --vault PROJECT the plan of that project (projects/cross_vault: free edges, issue 14) meshed at
// each size (its max_edge scaled), with its own supports, loads, H and rise.
// Per method: weights, heights and total seconds, iterations, flips, peak memory, and the ratio
// to one CHOLMOD analyse+factorise+solve of the same mesh's cotan Laplacian with a fixed boundary
// (the unit of cost). Every measurement runs in a forked child, so its peak RSS (getrusage) is
// its own. Not a timed test: run by hand, e.g.
//   solve_bench                  sizes 1e3 1e4 1e5, all methods
//   solve_bench 1000000 newton   one size, some methods
//   solve_bench random 100000    the random-point Delaunay plan (ffbench::randomPointDisk, seed 1)
//   solve_bench --vault projects/cross_vault/project.json 10000 100000
// and copy the printed table into bench/README.md.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/bench_support.h"
#include "formfinding/io/project.h"
#include "formfinding/plan/plan_mesher.h"
#include "formfinding/shell/self_supporting.h"
#include "formfinding/mesh/weighted_triangulation.h"

namespace {

using ffbench::Clock;
using ffbench::since;

struct Row {
  double weights = 0, heights = 0, total = 0, residual = 0, min_dual = 0, peak_mb = 0;
  int iterations = 0, flips = 0, tension = 0, converged = 0, ok = 0;
  char status[96] = {0};
};

template <typename F>
Row forked(F f) {
  return ffbench::forkedRow<Row>(f);
}

// The project's problem with its outline meshed for about target_vertices vertices (benchDisk's
// calibration: ~2.2 * area / h^2 vertices for the size bound h; the area from the project's own mesh).
ff::ShellProblem vaultProblem(const std::string& project_path, long target_vertices, double* mesh_seconds) {
  ff::Project project = ff::loadProject(project_path);
  if (!project.plan.isOutline()) throw std::runtime_error("--vault needs a project with an outline plan");
  const double area = ff::meshArea(ff::buildShellProblem(project).plan);
  project.plan.max_edge = std::sqrt(2.2 * area / static_cast<double>(target_vertices));
  const auto t = Clock::now();
  ff::ShellProblem p = ff::buildShellProblem(project);
  if (mesh_seconds) *mesh_seconds = since(t);
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<long> sizes;
  std::vector<ff::CompressionMethod> methods;
  bool random_points = false;
  std::string vault;
  for (int a = 1; a < argc; ++a) {
    const std::string s = argv[a];
    if (s == "random")
      random_points = true;
    else if (s == "--vault" && a + 1 < argc)
      vault = argv[++a];
    else if (s == "newton" || s == "ipopt" || s == "flips")
      methods.push_back(ff::parseCompressionMethod(s));
    else
      sizes.push_back(ffbench::vertexCount(argv[a]));
  }
  if (sizes.empty()) sizes = {1000, 10000, 100000};
  if (methods.empty()) methods = {ff::CompressionMethod::Newton, ff::CompressionMethod::Flips, ff::CompressionMethod::Ipopt};

  std::printf("| plan | vertices | method | weights s | heights s | total s | iterations | flips | peak MB | "
              "reference s | total / reference | residual | min l* | tension | load | status |\n");
  std::printf("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n");
  const char* plan_name = !vault.empty() ? "vault" : random_points ? "random" : "quality";
  std::fflush(stdout);
  for (long n : sizes) {
    const auto t_mesh = Clock::now();
    double mesh_s = 0;
    const ff::ShellProblem problem =
        !vault.empty() ? vaultProblem(vault, n, &mesh_s)
                       : ffbench::uniformProblem(random_points ? ffbench::randomPointDisk(n, 1) : ffbench::benchDisk(n));
    if (vault.empty()) mesh_s = since(t_mesh);
    const ff::TriMesh& plan = problem.plan;
    // Reference: one CHOLMOD analyse + factorise + solve of the cotan Laplacian, supports fixed
    // (the disks': their boundary).
    const Row ref = forked([&] {
      const ffbench::ReferenceSolve s = ffbench::referenceSolve(plan, problem.support);
      Row r;
      r.total = s.seconds;
      r.residual = s.residual;
      return r;
    });
    std::fprintf(stderr, "n = %zu vertices (meshed in %.2f s), reference %.4f s, %.0f MB\n", plan.n_vertices(), mesh_s,
                 ref.total, ref.peak_mb);
    for (auto method : methods) {
      ff::ShellProblem p = problem;
      p.method = method;
      const Row r = forked([&] {
        const ff::SelfSupportingResult s = ff::solveSelfSupporting(p);
        Row row;
        row.weights = s.seconds_weights;
        row.heights = s.seconds_heights;
        row.total = s.seconds_total;
        row.iterations = s.iterations;
        row.flips = s.flips;
        row.residual = s.equilibrium_residual;
        row.min_dual = s.min_dual_length;
        row.tension = s.tension_edges;
        row.converged = s.converged;
        std::snprintf(row.status, sizeof row.status, "%s%s%s", s.converged ? "converged" : "NOT converged",
                      s.ipopt_status ? ", " : "", s.ipopt_status ? ff::toString(*s.ipopt_status) : "");
        return row;
      });
      if (!r.ok) {
        std::printf("| %s | %zu | %s | - | - | - | - | - | %.0f | %.3f | - | - | - | - | %.1f | failed: %s |\n",
                    plan_name, plan.n_vertices(), ff::toString(method), r.peak_mb, ref.total, ffbench::loadAverage(),
                    r.status);
      } else {
        std::printf("| %s | %zu | %s | %.3f | %.3f | %.3f | %d | %d | %.0f | %.3f | %.1f | %.1e | %.1e | %d | %.1f | %s |\n",
                    plan_name, plan.n_vertices(), ff::toString(method), r.weights, r.heights, r.total, r.iterations,
                    r.flips, r.peak_mb, ref.total, r.total / ref.total, r.residual, r.min_dual, r.tension,
                    ffbench::loadAverage(), r.status);
      }
      std::fflush(stdout);
    }
  }
  return 0;
}
