// Benchmark of the fit's first step (fit_first_step.h, issue 15): its convex QP on fit_bench's
// problem (the bench disks of bench_support.h, rim supported, unit load per area, the hemisphere of
// radius 10 as the target, s0 as the fit starts) solved by the interior point
// (solver/inequality_least_squares.h, through fitFirstStep) and by Ipopt (MUMPS; the solver of the
// step before, with the options the fit gave it: tol 1e-8, dual_inf_tol 1e-6), against one CHOLMOD
// analyse + factorise + solve of the cotan Laplacian (the unit of cost). Per solver: wall and CPU
// seconds (the interior point's: the whole step, with its LU try of exact weights, and its QP
// alone, timed again), iterations and the objective; the relative difference of the objectives; the load average.
// Every measurement runs in a forked child (bench_support.h). Not a timed test:
//   fit_first_step_bench            sizes 1e3 1e4 1e5
//   fit_first_step_bench 1201       one size
// and copy the printed table into bench/README.md.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "bench/bench_support.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/shell/fit_deviation.h"
#include "formfinding/shell/fit_first_step.h"
#include "formfinding/shell/shell_equilibrium_weights.h"
#include "solver/inequality_least_squares.h"
#include "solver/inequality_least_squares_ipopt.h"
#include "solver/ipopt_problem.h"

namespace {

using ffbench::Clock;
using ffbench::since;

struct Row {
  double seconds = 0, cpu = 0, qp_seconds = 0, value = 0, peak_mb = 0;
  int iterations = 0, ok = 0;
  char status[96] = {0};
};

struct Setup {
  ff::TriMesh shell;  // plan with the target's heights
  ff::ShellProblem problem;
  double s0 = 1;
};

Setup setup(const ff::TriMesh& plan) {
  Setup S;
  S.problem = ffbench::uniformProblem(plan);
  Eigen::VectorXd z(plan.n_vertices());
  for (auto v : plan.vertices()) {
    const auto& q = plan.point(v);
    z[v.idx()] = S.problem.support[v.idx()] ? 0.0 : std::sqrt(std::max(0.0, 100 - q[0] * q[0] - q[1] * q[1]));
  }
  S.shell = plan;
  for (auto v : S.shell.vertices()) {
    auto p = S.shell.point(v);
    p[2] = z[v.idx()];
    S.shell.set_point(v, p);
  }
  // s0 as shell_fit.cpp's startingT: the w = 0 shell's scale for the target's rise (supports at 0).
  ff::FitDeviation dev(plan, S.problem.support, S.problem.loads, S.problem.support_height, z);
  const Eigen::VectorXd w0 = Eigen::VectorXd::Zero(dev.numFree());
  dev.evaluate(w0, 1.0);
  const double t0 = z.maxCoeff() / dev.heights().maxCoeff();
  S.s0 = 1 / t0;
  return S;
}

Eigen::VectorXd freeLoads(const ff::ShellEquilibriumSystem& sys, const Eigen::VectorXd& loads) {
  Eigen::VectorXd rho(sys.numFree());
  for (int r = 0; r < sys.numFree(); ++r) rho[r] = loads[sys.freeVertices()[r]];
  return rho;
}

// The first step as the fit runs it (exact weights tried first, then the interior point).
Row interiorPoint(const Setup& S) {
  ff::IpoptOptions o;
  o.tolerance = 1e-8;
  const double cpu0 = ffbench::cpuSeconds();
  const ff::FitFirstStep step = ff::fitFirstStep(S.shell, S.problem.support, S.problem.loads, S.s0, 1e-12, o);
  Row r;
  r.cpu = ffbench::cpuSeconds() - cpu0;
  r.seconds = step.seconds;
  r.iterations = step.iterations;
  const ff::ShellEquilibriumSystem sys(S.shell, S.problem.support);
  const ff::FitFirstStepQP qp = ff::fitFirstStepQP(sys, freeLoads(sys, S.problem.loads), S.s0);
  const int nf = sys.numFree();
  Eigen::VectorXd x(nf + 1);
  x << sys.gather(step.weights) * (step.stress_scale / (S.s0 * qp.weight_scale)), step.stress_scale / S.s0;
  r.value = 0.5 * (qp.M * x - qp.c).squaredNorm();
  std::snprintf(r.status, sizeof r.status, "%s", step.status ? ff::toString(*step.status) : "exact");
  ff::InequalityLeastSquaresOptions io;  // the QP alone, as fitFirstStep calls it
  io.tolerance = o.tolerance;
  const auto t = Clock::now();
  ff::solveInequalityLeastSquares(qp.M, qp.c, qp.K, qp.b, qp.x0, io);
  r.qp_seconds = since(t);
  return r;
}

// The QP alone by Ipopt (the step's previous solver).
Row ipopt(const Setup& S) {
  const auto t = Clock::now();
  const double cpu0 = ffbench::cpuSeconds();
  const ff::ShellEquilibriumSystem sys(S.shell, S.problem.support);
  const ff::FitFirstStepQP qp = ff::fitFirstStepQP(sys, freeLoads(sys, S.problem.loads), S.s0);
  ff::IpoptOptions o;  // the fit's options for it before the interior point
  o.tolerance = 1e-8;
  o.dual_infeasibility = 1e-6;
  const ff::IpoptResult ir = ff::solveInequalityLeastSquaresByIpopt(qp.M, qp.c, qp.K, qp.b, qp.x0, o);
  Row r;
  r.seconds = since(t);
  r.cpu = ffbench::cpuSeconds() - cpu0;
  r.iterations = ir.iterations;
  r.value = 0.5 * (qp.M * ir.x - qp.c).squaredNorm();
  std::snprintf(r.status, sizeof r.status, "%s", ff::toString(ir.status));
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<long> sizes = ffbench::vertexCounts(argc, argv, {1000, 10000, 100000});
  std::printf("| vertices | reference s | interior point s (CPU s) | QP alone s | it | Ipopt s (CPU s) | it | IP / reference | "
              "Ipopt / IP | objective IP | (f_IP - f_Ipopt) / f_Ipopt | load average | status IP, Ipopt |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|\n");
  std::fflush(stdout);
  for (long n : sizes) {
    const ff::TriMesh plan = ffbench::benchDisk(n);
    const Row ref = ffbench::forkedRow<Row>([&] {
      Row r;
      r.seconds = ffbench::referenceSolve(plan, ff::WeightedTriangulation(plan).isBoundaryVertex()).seconds;
      return r;
    });
    const Row ip = ffbench::forkedRow<Row>([&] { return interiorPoint(setup(plan)); });
    const Row ipo = ffbench::forkedRow<Row>([&] { return ipopt(setup(plan)); });
    std::printf("| %zu | %.3f | %.3f (%.3f) | %.3f | %d | %.3f (%.3f) | %d | %.1f | %.1f | %.10e | %.1e | %.2f | %s, %s |\n",
                plan.n_vertices(), ref.seconds, ip.seconds, ip.cpu, ip.qp_seconds, ip.iterations, ipo.seconds, ipo.cpu,
                ipo.iterations, ip.seconds / ref.seconds, ipo.seconds / ip.seconds, ip.value,
                (ip.value - ipo.value) / ipo.value, ffbench::loadAverage(), ip.ok ? ip.status : "failed",
                ipo.ok ? ipo.status : "failed");
    std::fflush(stdout);
  }
  return 0;
}
