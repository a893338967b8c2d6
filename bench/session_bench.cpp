// Benchmark of warm re-solves in a ShellSession (issue 16, item 1: live updates while a designer drags
// H, the rise or the load brush). On the solve bench's quality disks (benchDisk, uniform load 1,
// H auto, rise 3, method newton; or `random` for the random-point plans): one cold solve, then
// alternating updates of each kind, each a full solveSelfSupporting with the figures:
//   H      H alternating between 1.00 and 1.05 x auto
//   rise   rise alternating between 3.0 and 3.3
//   brush  the load inside a disk of radius 3 around (2, 0) alternating between 1.0 and 1.3
// Reported per kind: the median wall time over `repeats` updates, their Newton iterations and CHOLMOD
// factorisations (medians; ShellSession::lastFactorizations),
// the ratio to one CHOLMOD analyse+factorise+solve of the plan's cotan Laplacian in the same run
// (ffbench::referenceSolve), updates per second and the worst equilibrium residual; the load average.
// Not a timed test: run by hand (`session_bench [random] [SIZES...]`, default 1e3 1e4 1e5) and copy
// the table into bench/README.md.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench/bench_support.h"
#include "formfinding/shell/shell_session.h"

namespace {

using ffbench::Clock;
using ffbench::since;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<long> sizes;
  bool random_points = false;
  const int repeats = 7;
  for (int a = 1; a < argc; ++a) {
    if (std::string(argv[a]) == "random")
      random_points = true;
    else
      sizes.push_back(ffbench::vertexCount(argv[a]));
  }
  if (sizes.empty()) sizes = {1000, 10000, 100000};
  std::printf("| plan | vertices | update | seconds (median) | Newton iterations | factorisations | / reference | updates/s | "
              "residual (worst) | reference s | load |\n|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (long n : sizes) {
    ff::ShellProblem p = ffbench::uniformProblem(random_points ? ffbench::randomPointDisk(n, 1) : ffbench::benchDisk(n));
    p.rise = 3.0;
    const double reference = ffbench::referenceSolve(p.plan, p.support).seconds;
    const char* plan = random_points ? "random" : "quality";
    const long nv = static_cast<long>(p.plan.n_vertices());
    ff::ShellSession session;
    auto t = Clock::now();
    const ff::SelfSupportingResult& cold = session.solve(p);
    const double cold_s = since(t);
    const double H_auto = cold.H;
    std::printf("| %s | %ld | cold | %.4f | %d | %d | %.1f | %.1f | %.1e | %.4f | %.1f |\n", plan, nv, cold_s,
                cold.iterations, session.lastFactorizations(), cold_s / reference, 1 / cold_s, cold.equilibrium_residual, reference, ffbench::loadAverage());
    const Eigen::VectorXd loads = p.loads;
    for (const std::string kind : {"H", "rise", "brush"}) {
      std::vector<double> seconds, iterations, factorizations;
      double worst = 0;
      for (int k = 1; k <= repeats; ++k) {
        const bool odd = k % 2 == 1;
        if (kind == "H") p.H = (odd ? 1.05 : 1.0) * H_auto;
        if (kind == "rise") p.rise = odd ? 3.3 : 3.0;
        if (kind == "brush") {
          p.loads = loads;
          for (auto v : p.plan.vertices()) {
            const auto q = p.plan.point(v);
            if ((q[0] - 2) * (q[0] - 2) + q[1] * q[1] < 9 && odd) p.loads[v.idx()] *= 1.3;
          }
        }
        t = Clock::now();
        const ff::SelfSupportingResult& r = session.solve(p);
        seconds.push_back(since(t));
        iterations.push_back(r.iterations);
        factorizations.push_back(session.lastFactorizations());
        worst = std::max(worst, r.converged ? r.equilibrium_residual : 1.0);
        if (!session.lastWasWarm()) std::fprintf(stderr, "warning: update %d of %s was cold\n", k, kind.c_str());
      }
      const double s = median(seconds);
      std::printf("| %s | %ld | %s (warm) | %.4f | %.0f | %.0f | %.1f | %.1f | %.1e | %.4f | %.1f |\n", plan, nv,
                  kind.c_str(), s, median(iterations), median(factorizations), s / reference, 1 / s, worst, reference, ffbench::loadAverage());
      p.H = std::nullopt;
      p.rise = 3.0;
      p.loads = loads;
      session.solve(p);
    }
    std::fflush(stdout);
  }
  return 0;
}
