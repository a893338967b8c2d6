#pragma once
// What the benchmarks share (header only: each bench is one executable):
// - the bench plan: a disk of radius 10 (a 256-gon), CGAL Delaunay refinement to about
//   `target_vertices` vertices, and its uniform problem (unit load per area, lumped to the vertices
//   as area / 3 per triangle corner, every boundary vertex a support at height 0);
// - forkedRow: one measurement in a forked child process, so that its peak memory (getrusage) and CPU
//   time are its own and a crash ends only the child.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/plan/plan_mesher.h"
#include "formfinding/shell/shell_problem.h"

namespace ffbench {

using Clock = std::chrono::steady_clock;
inline double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

inline double peakMb() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

inline double cpuSeconds() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Runs make() -> Row in a child process and returns its Row, with peak_mb the child's peak RSS.
// Row is trivially copyable with `int ok`, `double peak_mb` and `char status[N]`: ok = 1 when make()
// returned; when it threw, status holds the message; when the child died, status names the signal.
template <typename Row, typename F>
Row forkedRow(F make) {
  int fd[2];
  if (pipe(fd) != 0) std::abort();
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    Row r;
    try {
      r = make();
      r.ok = 1;
    } catch (const std::exception& e) {
      std::snprintf(r.status, sizeof r.status, "%s", e.what());
    }
    r.peak_mb = peakMb();
    if (write(fd[1], &r, sizeof r) != sizeof r) _exit(2);
    _exit(0);
  }
  close(fd[1]);
  Row r;
  const ssize_t n = read(fd[0], &r, sizeof r);
  close(fd[0]);
  int st = 0;
  waitpid(pid, &st, 0);
  if (n != sizeof r) {
    r = Row();
    std::snprintf(r.status, sizeof r.status, "child died (signal %d)", WIFSIGNALED(st) ? WTERMSIG(st) : 0);
  }
  return r;
}

// The bench plan of about target_vertices vertices; mesh_seconds receives the meshing time.
inline ff::TriMesh benchDisk(long target_vertices, double* mesh_seconds = nullptr) {
  ff::Outline o;
  const int sides = 256;
  for (int k = 0; k < sides; ++k) {
    const double t = 2 * M_PI * k / sides;
    o.outer.emplace_back(10 * std::cos(t), 10 * std::sin(t));
  }
  ff::PlanMeshOptions m;
  m.lattice_seed = false;
  // Delaunay refinement with a size bound h gives ~ 2.2 * area / h^2 vertices here (calibrated).
  m.max_edge = std::sqrt(2.2 * M_PI * 100 / target_vertices);
  const auto t = Clock::now();
  ff::PlanMeshResult r = ff::meshPlan(o, m);
  if (mesh_seconds) *mesh_seconds = since(t);
  return std::move(r.mesh);
}

// The uniform problem on a plan: unit load per area, every boundary vertex a support at height 0.
inline ff::ShellProblem uniformProblem(const ff::TriMesh& plan) {
  ff::ShellProblem p;
  p.plan = plan;
  const ff::WeightedTriangulation wt(plan);
  p.loads = Eigen::VectorXd::Zero(wt.numVertices());
  for (int f = 0; f < wt.numFaces(); ++f)
    for (int c = 0; c < 3; ++c) p.loads[wt.faces()(f, c)] += wt.faceAreas()[f] / 3;
  p.support = wt.isBoundaryVertex();
  p.support_height = Eigen::VectorXd::Zero(wt.numVertices());
  return p;
}

}  // namespace ffbench
