#pragma once
// What the benchmarks share (header only: each bench is one executable):
// - the bench plan: a disk of radius 10 (a 256-gon), CGAL Delaunay refinement to about
//   `target_vertices` vertices, and its uniform problem (unit load per area, lumped to the vertices
//   as area / 3 per triangle corner, every boundary vertex a support at height 0);
// - the irregular plan that users bring: the Delaunay triangulation of seeded random points in the
//   same disk, with evenly spaced points on its rim (short edges and obtuse triangles);
// - forkedRow: one measurement in a forked child process, so that its peak memory (getrusage) and CPU
//   time are its own and a crash ends only the child;
// - vertexCount: a size argument ("1201", "1e4", "2.5e5"), as the benches' usage lines write them.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <random>
#include <string>
#include <utility>
#include <vector>

#include "formfinding/mesh/laplacian.h"
#include "formfinding/mesh/mesh.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/plan/plan_mesher.h"
#include "formfinding/shell/shell_problem.h"
#include "solver/sparse_cholesky.h"

namespace ffbench {

using Clock = std::chrono::steady_clock;

// A vertex count from a command-line argument: an integer or a number in e-notation ("1e5"), at least
// 1. Anything else ends the bench with exit code 2 and one line naming the argument (std::atol read
// "1e4" as 1 and benched the smallest disk).
inline long vertexCount(const char* arg) {
  char* end = nullptr;
  const double v = std::strtod(arg, &end);
  if (end == arg || *end != '\0' || !(v >= 1) || v > 1e9 || v != std::floor(v)) {
    std::fprintf(stderr, "bench: '%s' is not a vertex count (write it as 1201 or 1e4)\n", arg);
    std::exit(2);
  }
  return static_cast<long>(v);
}

// The vertex counts given as arguments argv[1..], or `defaults` when there are none.
inline std::vector<long> vertexCounts(int argc, char** argv, std::vector<long> defaults) {
  std::vector<long> sizes;
  for (int a = 1; a < argc; ++a) sizes.push_back(vertexCount(argv[a]));
  return sizes.empty() ? defaults : sizes;
}
inline double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

inline double peakMb() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

// The 1-minute load average, printed beside each measurement (the machine may be shared).
inline double loadAverage() {
  double load[1] = {0};
  return getloadavg(load, 1) == 1 ? load[0] : -1;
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

// The Delaunay triangulation of `vertices` points in the disk of radius 10: 2 pi sqrt(n / pi) of
// them evenly on the rim, the others uniform at random (std::mt19937 seeded with `seed`) inside
// radius 9.9. Vertex order: rim first, then the random points as drawn.
inline ff::TriMesh randomPointDisk(long vertices, unsigned seed) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
  using Delaunay = CGAL::Delaunay_triangulation_2<K, CGAL::Triangulation_data_structure_2<Vb>>;
  const double radius = 10;
  std::vector<std::pair<K::Point_2, int>> points;
  const long rim = std::lround(2 * M_PI * std::sqrt(vertices / M_PI));
  for (long k = 0; k < rim; ++k) {
    const double t = 2 * M_PI * k / rim;
    points.push_back({K::Point_2(radius * std::cos(t), radius * std::sin(t)), static_cast<int>(points.size())});
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  while (static_cast<long>(points.size()) < vertices) {
    const double x = u(rng), y = u(rng);
    if (x * x + y * y < 0.99 * 0.99)
      points.push_back({K::Point_2(radius * x, radius * y), static_cast<int>(points.size())});
  }
  const Delaunay dt(points.begin(), points.end());
  Eigen::MatrixX3d V(points.size(), 3);
  for (const auto& [p, i] : points) V.row(i) << p.x(), p.y(), 0;
  Eigen::MatrixX3i F(dt.number_of_faces(), 3);
  int f = 0;
  for (auto it = dt.finite_faces_begin(); it != dt.finite_faces_end(); ++it, ++f)
    for (int c = 0; c < 3; ++c) F(f, c) = it->vertex(c)->info();
  return ff::buildMesh(V, F);
}

// The unit of cost of the bench tables: one CHOLMOD analyse + factorise + solve of the plan's cotan
// Laplacian with the `fixed` vertices (#V flags) held, right-hand side 1. seconds: those three
// steps only; residual: |L x - 1|_inf. Throws std::runtime_error if L is not SPD.
struct ReferenceSolve {
  double seconds = 0, residual = 0;
};
inline ReferenceSolve referenceSolve(const ff::TriMesh& plan, const std::vector<bool>& fixed) {
  const ff::WeightedTriangulation wt(plan);
  const Eigen::VectorXd stars = wt.stars(Eigen::VectorXd::Zero(wt.numVertices()));
  std::vector<int> unknown(wt.numVertices(), -1);
  int k = 0;
  for (int v = 0; v < wt.numVertices(); ++v)
    if (!fixed[v]) unknown[v] = k++;
  ff::LaplacianAssembler assembler(wt.edges(), unknown);
  Eigen::SparseMatrix<double> L;
  assembler.assemble(stars, L);
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(k);
  const auto t = Clock::now();
  ff::SparseCholesky chol;
  chol.analyze(L);
  if (!chol.factorize(L)) throw std::runtime_error("reference Laplacian not SPD");
  const Eigen::VectorXd x = chol.solve(b);
  ReferenceSolve r;
  r.seconds = since(t);
  r.residual = (L * x - b).lpNorm<Eigen::Infinity>();
  return r;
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
