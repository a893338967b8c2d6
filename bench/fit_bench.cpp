// Benchmark of `formfind fit` (issue 15): the bench disks of bench_support.h (1e3 .. 1e5 vertices,
// radius 10, supported on the rim, unit load per area) fitted to a hemisphere of radius 10. Per size:
// one CHOLMOD analyse+factorise+solve of the cotan Laplacian (the unit of cost, as in solve_bench),
// one solve (method ipopt, H auto), and the fit: its wall and CPU seconds, first step and refinement
// (seconds, iterations or steps, RMS deviation relative to the diameter), the residual and tension
// edges of the result, and the ratios fit / reference and fit / solve (wall), with the load average
// (/proc/loadavg) after the row. Every measurement runs in a forked child (bench_support.h). Not a timed test:
//   fit_bench                sizes 1e3 1e4 1e5
//   fit_bench 1201           one size
// and copy the printed table into bench/README.md.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "bench/bench_support.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/shell/self_supporting.h"
#include "formfinding/shell/shell_fit.h"

namespace {

using ffbench::Clock;
using ffbench::since;

struct Row {
  double total = 0, cpu = 0, first_s = 0, refine_s = 0, first_rms = 0, refined_rms = 0, rms = 0, residual = 0, peak_mb = 0;
  int first_it = 0, refine_it = 0, tension = 0, kept_refined = 0, converged = 0, ok = 0;
  char status[96] = {0};
};

std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

Row reference(const ff::TriMesh& plan) {
  const ffbench::ReferenceSolve s = ffbench::referenceSolve(plan, ff::WeightedTriangulation(plan).isBoundaryVertex());
  Row r;
  r.total = s.seconds;
  r.residual = s.residual;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<long> sizes = ffbench::vertexCounts(argc, argv, {1000, 10000, 100000});
  std::printf("| vertices | reference s | solve s | fit s (CPU s) | fit / reference | fit / solve | first step s (it) | "
              "refine s (it) | RMS / diameter first, refined | kept | residual | tension | load average | status |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---|---|---:|---:|---|---|\n");
  std::fflush(stdout);
  for (long n : sizes) {
    const ff::TriMesh plan = ffbench::benchDisk(n);
    const ff::ShellProblem problem = ffbench::uniformProblem(plan);
    const Row ref = ffbench::forkedRow<Row>([&] { return reference(plan); });
    const Row solve = ffbench::forkedRow<Row>([&] {
      ff::ShellProblem p = problem;
      p.method = ff::CompressionMethod::Ipopt;
      Row r;
      r.total = ff::solveSelfSupporting(p).seconds_total;
      return r;
    });
    const Row fit = ffbench::forkedRow<Row>([&] {
      ff::FitProblem fp{problem, Eigen::VectorXd(plan.n_vertices())};
      for (auto v : plan.vertices()) {
        const auto& q = plan.point(v);
        fp.target[v.idx()] = std::sqrt(std::max(0.0, 100 - q[0] * q[0] - q[1] * q[1]));
      }
      const double cpu0 = ffbench::cpuSeconds();
      const ff::FitResult f = ff::fitShell(fp);
      Row r;
      r.total = f.seconds;
      r.cpu = ffbench::cpuSeconds() - cpu0;
      r.first_s = f.first_step.seconds;
      r.refine_s = f.refined.seconds;
      r.first_it = f.first_step.iterations;
      r.refine_it = f.refined.iterations;
      r.first_rms = f.first_step.rms / f.diameter;
      r.refined_rms = f.refined.rms / f.diameter;
      r.kept_refined = f.refined_kept;
      r.residual = f.shell.equilibrium_residual;
      r.tension = f.shell.tension_edges;
      r.converged = f.converged;
      std::snprintf(r.status, sizeof r.status, "%s%s%s%s", f.converged ? "converged" : "NOT converged",
                    f.refine_method ? ", " : "",
                    f.refine_method ? ff::toString(*f.refine_method) : "",
                    f.refine_converged ? (*f.refine_converged ? " converged" : " stopped") : "");
      return r;
    });
    if (!fit.ok) {
      std::printf("| %zu | %.3f | %.3f | - | - | - | - | - | - | - | - | - | %s | failed: %s |\n", plan.n_vertices(),
                  ref.total, solve.total, loadAverage().c_str(), fit.status);
    } else {
      std::printf("| %zu | %.3f | %.3f | %.3f (%.3f) | %.0f | %.1f | %.3f (%d) | %.3f (%d) | %.2e, %.2e | %s | %.1e | %d | %s | %s |\n",
                  plan.n_vertices(), ref.total, solve.total, fit.total, fit.cpu, fit.total / ref.total, fit.total / solve.total,
                  fit.first_s, fit.first_it, fit.refine_s, fit.refine_it, fit.first_rms, fit.refined_rms,
                  fit.kept_refined ? "refined" : "first", fit.residual, fit.tension, loadAverage().c_str(), fit.status);
    }
    std::fflush(stdout);
  }
  return 0;
}
