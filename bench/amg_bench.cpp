// Algebraic multigrid against CHOLMOD for the Newton systems and the height lift (issue 16, item 4).
// Two steps, so that /usr/bin/time -v measures one solver's peak memory at a time:
//   amg_bench dump quality|random N DIR   mesh the bench plan (bench_support.h), solve it (newton),
//                                         and write DIR/{newton0,lift,indefinite}.bin: the free-free
//                                         block of Delta^w and a right-hand side (see below)
//   amg_bench solve FILE cholmod          analyse + factorise + solve, one refinement step
//   amg_bench solve FILE amg [hmis|pmis] [theta] [aggressive levels] [interpolation] [pmax] [tol]
//                                         CG preconditioned by one BoomerAMG V-cycle to the relative
//                                         residual tol (2-norm; default 1e-14), plus one refinement
//                                         step (AMG-CG on the residual)
// The matrices: newton0 = 1/2 L_FF(stars(w = 0)), Newton's first Hessian, with -grad C(0) (H auto);
// lift = L_FF of the solved shell's stars (method newton: tension edges allowed) with the loads;
// indefinite = L_FF of the stars of k x the solved weights, the smallest k in 2, 4, 8, ... for which
// CHOLMOD's LL^T fails. Printed: one table row (setup s, iterations, solve s, residual
// |b - A x|_inf / |b|_inf, the process's peak MB and its MB before the solve).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/bench_support.h"
#include "bench/boomer_amg.h"
#include "formfinding/mesh/laplacian.h"
#include "formfinding/shell/self_supporting.h"
#include "solver/conjugate_gradient.h"
#include "solver/sparse_cholesky.h"

namespace {

using ffbench::Clock;
using ffbench::since;
using SpMat = Eigen::SparseMatrix<double>;

void write(const std::string& path, const SpMat& A, const Eigen::VectorXd& b) {
  std::ofstream f(path, std::ios::binary);
  const long n = A.rows(), nnz = A.nonZeros();
  f.write(reinterpret_cast<const char*>(&n), sizeof n);
  f.write(reinterpret_cast<const char*>(&nnz), sizeof nnz);
  f.write(reinterpret_cast<const char*>(A.outerIndexPtr()), sizeof(int) * (n + 1));
  f.write(reinterpret_cast<const char*>(A.innerIndexPtr()), sizeof(int) * nnz);
  f.write(reinterpret_cast<const char*>(A.valuePtr()), sizeof(double) * nnz);
  f.write(reinterpret_cast<const char*>(b.data()), sizeof(double) * n);
  if (!f) throw std::runtime_error("cannot write " + path);
}

void read(const std::string& path, SpMat& A, Eigen::VectorXd& b) {
  std::ifstream f(path, std::ios::binary);
  long n = 0, nnz = 0;
  f.read(reinterpret_cast<char*>(&n), sizeof n);
  f.read(reinterpret_cast<char*>(&nnz), sizeof nnz);
  std::vector<int> outer(n + 1), inner(nnz);
  std::vector<double> values(nnz);
  b.resize(n);
  f.read(reinterpret_cast<char*>(outer.data()), sizeof(int) * (n + 1));
  f.read(reinterpret_cast<char*>(inner.data()), sizeof(int) * nnz);
  f.read(reinterpret_cast<char*>(values.data()), sizeof(double) * nnz);
  f.read(reinterpret_cast<char*>(b.data()), sizeof(double) * n);
  if (!f) throw std::runtime_error("cannot read " + path);
  A = Eigen::Map<const SpMat>(n, n, nnz, outer.data(), inner.data(), values.data());
}

int dump(const std::string& plan_kind, long n, const std::string& dir) {
  const auto t = Clock::now();
  const ff::ShellProblem problem =
      ffbench::uniformProblem(plan_kind == "random" ? ffbench::randomPointDisk(n, 1) : ffbench::benchDisk(n));
  const ff::WeightedTriangulation wt(problem.plan);
  std::fprintf(stderr, "%d vertices, meshed in %.1f s\n", wt.numVertices(), since(t));
  std::vector<int> unknown(wt.numVertices(), -1);
  std::vector<int> free_vertices;
  for (int v = 0; v < wt.numVertices(); ++v)
    if (!problem.support[v]) {
      unknown[v] = static_cast<int>(free_vertices.size());
      free_vertices.push_back(v);
    }
  const ff::LaplacianAssembler assembler(wt.edges(), unknown);
  SpMat L;
  // Newton's first system: 1/2 L_FF at w = 0, right-hand side -(a*(0) - rho / H).
  const double H = ff::automaticH(problem.plan, problem.loads, problem.support);
  const Eigen::VectorXd w0 = Eigen::VectorXd::Zero(wt.numVertices());
  const Eigen::VectorXd a0 = wt.dualAreas(w0);
  Eigen::VectorXd g(free_vertices.size()), rho(free_vertices.size());
  for (size_t k = 0; k < free_vertices.size(); ++k) {
    g[k] = -(a0[free_vertices[k]] - problem.loads[free_vertices[k]] / H);
    rho[k] = problem.loads[free_vertices[k]];
  }
  assembler.assemble(wt.stars(w0), L, 0.5);
  write(dir + "/newton0.bin", L, g);
  const auto t_solve = Clock::now();
  const ff::SelfSupportingResult s = ff::solveSelfSupporting(problem);
  std::fprintf(stderr, "solved (newton) in %.1f s: %d tension edges, residual %.1e\n", since(t_solve),
               s.tension_edges, s.equilibrium_residual);
  assembler.assemble(s.stars, L);
  write(dir + "/lift.bin", L, rho);
  for (double k = 2; k <= 1024; k *= 2) {
    const Eigen::VectorXd stars = wt.stars(k * s.weights);
    assembler.assemble(stars, L);
    ff::SparseCholesky chol;
    chol.analyze(L);
    const bool spd = chol.factorize(L);
    std::fprintf(stderr, "weights x %g: %ld negative stars, CHOLMOD LL^T %s\n", k,
                 static_cast<long>((stars.array() < 0).count()), spd ? "ok" : "fails (not positive definite)");
    if (!spd) {
      write(dir + "/indefinite.bin", L, rho);
      break;
    }
  }
  return 0;
}

double relativeResidual(const SpMat& A, const Eigen::VectorXd& x, const Eigen::VectorXd& b) {
  const Eigen::VectorXd r = b - A.selfadjointView<Eigen::Lower>() * x;
  return r.lpNorm<Eigen::Infinity>() / b.lpNorm<Eigen::Infinity>();
}

struct Solved {
  double setup = 0, solve = 0, residual = 0, cpu = 0;  // cpu: setup + solve CPU seconds
  int iterations = 0;
  std::string status = "ok";
};

Solved solveCholmod(const SpMat& A, const Eigen::VectorXd& b) {
  Solved out;
  const auto t = Clock::now();
  ff::SparseCholesky chol;
  chol.analyze(A);
  if (!chol.factorize(A)) {
    out.setup = since(t);
    out.status = "not positive definite";
    return out;
  }
  out.setup = since(t);
  const auto t_solve = Clock::now();
  Eigen::VectorXd x = chol.solve(b);
  const Eigen::VectorXd r = b - A.selfadjointView<Eigen::Lower>() * x;
  x += chol.solve(r);
  out.solve = since(t_solve);
  out.residual = relativeResidual(A, x, b);
  return out;
}

Solved solveAmg(const SpMat& A, const Eigen::VectorXd& b, const ffbench::BoomerAmgOptions& options, double tolerance,
                int* levels) {
  Solved out;
  const auto t = Clock::now();
  ffbench::BoomerAmg amg;
  if (!amg.setup(A, options)) {
    out.status = "setup failed";
    return out;
  }
  out.setup = since(t);
  *levels = amg.levels();
  const ff::Preconditioner M = [&amg](const Eigen::VectorXd& r) { return amg.apply(r); };
  const auto t_solve = Clock::now();
  Eigen::VectorXd x, dx;
  const ff::ConjugateGradientResult cg = ff::preconditionedConjugateGradient(A, M, b, tolerance, 500, x);
  out.iterations = cg.iterations;
  if (!cg.converged) {
    out.solve = since(t_solve);
    out.residual = relativeResidual(A, x, b);
    out.status = cg.indefinite ? "CG: p^T A p <= 0 (indefinite)" : "CG: not converged in 500";
    return out;
  }
  const Eigen::VectorXd r = b - A.selfadjointView<Eigen::Lower>() * x;
  const ff::ConjugateGradientResult refine = ff::preconditionedConjugateGradient(A, M, r, tolerance, 500, dx);
  out.iterations += refine.iterations;
  if (refine.converged) x += dx;
  out.solve = since(t_solve);
  out.residual = relativeResidual(A, x, b);
  return out;
}

int solve(int argc, char** argv) {
  const std::string file = argv[2], method = argv[3];
  SpMat A;
  Eigen::VectorXd b;
  read(file, A, b);
  const double mb_before = ffbench::peakMb();
  std::string label = method;
  Solved s;
  int levels = 0;
  if (method != "cholmod") {
    const auto t_init = Clock::now();
    ffbench::BoomerAmg::initialize();  // not counted: once per process
    std::fprintf(stderr, "MPI + hypre initialised in %.3f s\n", since(t_init));
  }
  const double cpu_before = ffbench::cpuSeconds();
  if (method == "cholmod") {
    s = solveCholmod(A, b);
  } else {
    ffbench::BoomerAmgOptions o;
    if (argc > 4) o.coarsening = std::string(argv[4]) == "pmis" ? ffbench::BoomerAmgOptions::Coarsening::PMIS
                                                                : ffbench::BoomerAmgOptions::Coarsening::HMIS;
    if (argc > 5) o.strong_threshold = std::atof(argv[5]);
    if (argc > 6) o.aggressive_levels = std::atoi(argv[6]);
    if (argc > 7) o.interpolation = std::atoi(argv[7]);
    if (argc > 8) o.max_interpolation_elements = std::atoi(argv[8]);
    const double tolerance = argc > 9 ? std::atof(argv[9]) : 1e-14;
    char buf[160];
    std::snprintf(buf, sizeof buf, "amg %s theta %g agg %d interp %d pmax %d tol %g",
                  o.coarsening == ffbench::BoomerAmgOptions::Coarsening::PMIS ? "pmis" : "hmis", o.strong_threshold,
                  o.aggressive_levels, o.interpolation, o.max_interpolation_elements, tolerance);
    label = buf;
    s = solveAmg(A, b, o, tolerance, &levels);
  }
  s.cpu = ffbench::cpuSeconds() - cpu_before;
  std::printf("| %s | %ld | %s | %.3f | %d | %d | %.3f | %.3f | %.3f | %.1e | %.0f | %.0f | %.1f | %s |\n",
              file.c_str(), static_cast<long>(A.rows()), label.c_str(), s.setup, levels, s.iterations, s.solve,
              s.setup + s.solve, s.cpu,
              s.residual, ffbench::peakMb(), mb_before, ffbench::loadAverage(), s.status.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "dump" && argc == 5) return dump(argv[2], ffbench::vertexCount(argv[3]), argv[4]);
  if (mode == "solve" && argc >= 4) return solve(argc, argv);
  std::fprintf(stderr,
               "usage: amg_bench dump quality|random N DIR\n"
               "       amg_bench solve FILE cholmod|amg [hmis|pmis] [theta] [aggressive] [interp] [pmax] [tol]\n");
  return 2;
}
