// Packing benchmarks (bench/README.md, "Packing"):
//   packing_bench                 Google Benchmark timings: packing a bad spherical cap of ~1e3,
//                                 1e4, 1e5 vertices, outer iterations, time per outer iteration
//                                 against one cotan factorise+solve of the same size.
//   packing_bench --robustness [seeds [--cap|--sphere [filter]]]   the robustness table on the cap
//                                 (127 v) or the sphere (642 v); filter "x" keeps variants whose
//                                 name contains x, "!x" drops them (jitter 0.1/0.2/0.3 mean edge
//                                 lengths, plus off-surface noise), share of runs reaching
//                                 tangency < 1e-8 without folds, median time, per method.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "formfinding/packing/sphere_packing.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "solver/sparse_cholesky.h"
#include "tests/formfinding/packing/packing_meshes.h"

namespace {

int ringsFor(int vertices) {
  int k = 1;
  while (1 + 3 * k * (k + 1) < vertices) ++k;
  return k;
}

struct Variant {
  const char* name;
  ff::PackingMethod method;
  ff::TriangleWeighting weighting;
  ff::WeightUpdate update;
  ff::InnerSolver inner = ff::InnerSolver::Lbfgs;
};
const Variant kVariants[] = {
    {"degoes fixed", ff::PackingMethod::DeGoes, ff::TriangleWeighting::Fixed, ff::WeightUpdate::EveryEvaluation},
    {"degoes uniform", ff::PackingMethod::DeGoes, ff::TriangleWeighting::Uniform, ff::WeightUpdate::EveryEvaluation},
    {"degoes current (Eq. 29)", ff::PackingMethod::DeGoes, ff::TriangleWeighting::CurrentArea,
     ff::WeightUpdate::EveryEvaluation},
    {"degoes current, alternating", ff::PackingMethod::DeGoes, ff::TriangleWeighting::CurrentArea,
     ff::WeightUpdate::Alternate},
    {"degoes fixed, alternating", ff::PackingMethod::DeGoes, ff::TriangleWeighting::Fixed, ff::WeightUpdate::Alternate},
    {"schiftner", ff::PackingMethod::Schiftner, ff::TriangleWeighting::Fixed, ff::WeightUpdate::EveryEvaluation},
    {"degoes fixed, gauss-newton", ff::PackingMethod::DeGoes, ff::TriangleWeighting::Fixed,
     ff::WeightUpdate::EveryEvaluation, ff::InnerSolver::GaussNewton},
    {"degoes uniform, gauss-newton", ff::PackingMethod::DeGoes, ff::TriangleWeighting::Uniform,
     ff::WeightUpdate::EveryEvaluation, ff::InnerSolver::GaussNewton},
    {"schiftner, gauss-newton", ff::PackingMethod::Schiftner, ff::TriangleWeighting::Fixed,
     ff::WeightUpdate::EveryEvaluation, ff::InnerSolver::GaussNewton},
};

double cotanFactorizeSeconds(const ff::TriMesh& mesh) {
  const ff::WeightedTriangulation wt(mesh);
  Eigen::SparseMatrix<double> L = wt.laplacian(Eigen::VectorXd::Zero(wt.numVertices()));
  // Ground one vertex so the matrix is SPD, as the weight solve does.
  const int n = wt.numVertices() - 1;
  Eigen::SparseMatrix<double> A = L.bottomRightCorner(n, n);
  ff::SparseCholesky chol;
  chol.analyze(A);
  const auto t0 = std::chrono::steady_clock::now();
  chol.factorize(A);
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(n);
  Eigen::VectorXd x = chol.solve(ones);
  benchmark::DoNotOptimize(x);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void BM_PackCap(benchmark::State& state) {
  const int target = static_cast<int>(state.range(0));
  const int variant = static_cast<int>(state.range(1));
  const int rings = ringsFor(target);
  const ff::TriMesh reference = fftest::sphericalCap(2 * rings, 1.0);
  const ff::TriMesh start = fftest::slideOnUnitSphere(fftest::sphericalCap(rings, 1.0), 0.2, 1);
  ff::PackingOptions o;
  o.method = kVariants[variant].method;
  o.weighting = kVariants[variant].weighting;
  o.weight_update = kVariants[variant].update;
  o.inner_solver = kVariants[variant].inner;
  o.max_seconds = 600;
  ff::PackingResult r;
  for (auto _ : state) r = ff::packMesh(start, reference, o);
  const double fact = cotanFactorizeSeconds(start);
  state.counters["vertices"] = static_cast<double>(start.n_vertices());
  state.counters["seconds"] = r.seconds;
  state.counters["outer"] = r.iterations;
  state.counters["evals"] = r.evaluations;
  state.counters["factorizations"] = r.factorizations;
  state.counters["s_per_eval"] = r.seconds / std::max(1, r.evaluations);
  state.counters["s_per_outer"] = r.seconds / std::max(1, r.iterations);
  state.counters["cotan_fact_s"] = fact;
  state.counters["outer_per_fact"] = r.seconds / std::max(1, r.iterations) / fact;
  state.counters["tangency"] = r.tangency_max;
  state.counters["folded"] = r.folded_faces;
  state.counters["converged"] = r.converged;
  state.SetLabel(kVariants[variant].name);
}

void robustness(int seeds, bool include_sphere, const char* only) {
  struct Surface {
    const char* name;
    ff::TriMesh coarse, reference;
  };
  std::vector<Surface> surfaces;
  surfaces.push_back({"cap (127 v)", fftest::sphericalCap(6, 1.0), fftest::sphericalCap(24, 1.0)});
  if (include_sphere) surfaces.clear();
  if (include_sphere) surfaces.push_back({"sphere (642 v)", fftest::icosphere(3), fftest::icosphere(5)});
  struct Perturbation {
    const char* name;
    double jitter, noise;
  };
  const Perturbation perturbations[] = {{"jitter 0.1", 0.1, 0}, {"jitter 0.2", 0.2, 0}, {"jitter 0.3", 0.3, 0},
                                        {"jitter 0.2 + off-surface 0.05", 0.2, 0.05}};
  std::printf("| surface | start | method | packed (tangency < 1e-8, no folds) | median s | median outer | "
              "failures: folded / stalled |\n|---|---|---|---|---|---|---|\n");
  for (const auto& s : surfaces)
    for (const auto& p : perturbations)
      for (const auto& v : kVariants) {
        if (only && only[0] != '!' && !std::strstr(v.name, only)) continue;
        if (only && only[0] == '!' && std::strstr(v.name, only + 1)) continue;
        int ok = 0, folded = 0, stalled = 0;
        std::vector<double> times, outers;
        for (int seed = 0; seed < seeds; ++seed) {
          ff::TriMesh start = fftest::slideOnUnitSphere(s.coarse, p.jitter, 1000 + seed);
          if (p.noise > 0) start = fftest::radialNoise(start, p.noise, 2000 + seed);
          ff::PackingOptions o;
          o.method = v.method;
          o.weighting = v.weighting;
          o.weight_update = v.update;
          o.inner_solver = v.inner;
          ff::PackingResult r;
          try {
            r = ff::packMesh(start, s.reference, o);
          } catch (const std::exception& e) {
            std::fprintf(stderr, "%s %s %s seed %d: %s\n", s.name, p.name, v.name, seed, e.what());
            ++stalled;
            continue;
          }
          const bool good = r.tangency_max < 1e-8 && r.folded_faces == 0;
          ok += good;
          if (!good && r.folded_faces > 0) ++folded;
          if (!good && r.folded_faces == 0) ++stalled;
          times.push_back(r.seconds);
          outers.push_back(r.iterations);
        }
        auto median = [](std::vector<double> x) {
          if (x.empty()) return 0.0;
          std::sort(x.begin(), x.end());
          return x[x.size() / 2];
        };
        std::printf("| %s | %s | %s | %d/%d | %.3f | %.0f | %d / %d |\n", s.name, p.name, v.name, ok, seeds,
                    median(times), median(outers), folded, stalled);
        std::fflush(stdout);
      }
}

}  // namespace

BENCHMARK(BM_PackCap)
    ->ArgsProduct({{1000, 10000}, {0, 1, 5, 6, 7, 8}})
    ->Args({100000, 6})
    ->Args({100000, 8})
    ->Args({100000, 0})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

int main(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "--robustness") == 0) {
    const int seeds = argc >= 3 ? std::atoi(argv[2]) : 20;
    const bool sphere = argc >= 4 && std::strcmp(argv[3], "--sphere") == 0;
    const char* only = argc >= 5 ? argv[4] : nullptr;  // only variants containing this ("!x": without x)
    robustness(seeds, sphere, only);
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
