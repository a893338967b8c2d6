// Benchmark of `formfind blocks` (issue 17) against `formfind export --thickness`: disk plans of
// ~1e3 and ~1e4 vertices (CGAL Delaunay refinement of a 256-gon of radius 10, supported on its
// boundary, uniform load 1, method flips), solved at rise 2 (shallow) and at H auto (a steep dome,
// rise ~25), cut into blocks of thickness 0.2 along the dual cells. Per case: the seconds (wall
// and CPU) of the cut and the joint angles; for the shallow shell also the blocks' STEP file, the
// whole block folder and the shell solid of `export --thickness 0.2` (time, size, peak memory):
// the file sizes and times do not depend on the rise. Every measurement runs in a forked child
// (its CPU time and peak RSS are its own). Not a timed test: run by hand, e.g.
//   blocks_bench              sizes 1e3 1e4
//   blocks_bench 3000         one size
// and copy the printed table into bench/README.md (with the load average).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/bench_support.h"
#include "formfinding/base/format_number.h"
#include "formfinding/export/block_cut.h"
#include "formfinding/export/block_files.h"
#include "formfinding/export/block_step.h"
#include "formfinding/export/export.h"
#include "formfinding/io/result_folder.h"
#include "formfinding/io/result_folder_reader.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/plan/plan_mesher.h"
#include "formfinding/shell/self_supporting.h"

namespace {

namespace fs = std::filesystem;
using ffbench::Clock;
using ffbench::since;

struct Row {
  double wall = 0, cpu = 0, peak_mb = 0, inner = 0;  // inner: the cut's own wall seconds, when measured
  int ok = 0;
  char status[160] = {0};
};

// Runs f(row) in a child process: wall and CPU time of all of f, peak RSS.
template <typename F>
Row forked(F f) {
  return ffbench::forkedRow<Row>([&] {
    Row r;
    const double cpu = ffbench::cpuSeconds();
    const auto t = Clock::now();
    f(r);
    r.wall = since(t);
    r.cpu = ffbench::cpuSeconds() - cpu;
    return r;
  });
}

ff::ShellProblem diskProblem(long target_vertices) {
  ff::ShellProblem p = ffbench::uniformProblem(ffbench::benchDisk(target_vertices));
  p.method = ff::CompressionMethod::Flips;
  return p;
}

double megabytes(const std::string& path) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  return ec ? -1 : static_cast<double>(size) / 1e6;
}

void benchCase(long n, double rise, bool files, const std::string& work) {
  ff::ShellProblem problem = diskProblem(n);
  if (rise > 0) problem.rise = rise;
  const std::string dir = work + "/solve-" + std::to_string(n) + "-" + std::to_string(int(rise));
  const ff::SelfSupportingResult solved = ff::solveSelfSupporting(problem);
  fs::create_directories(dir);
  ff::writeResultFolder(dir, solved);
  ff::BlockOptions options;
  options.thickness = 0.2;
  const Row cut = forked([&](Row&) { ff::cutIntoBlocks(ff::readResultFolder(dir), options); });
  const ff::BlockCut summary = ff::cutIntoBlocks(ff::readResultFolder(dir), options);
  const std::string step = dir + "/blocks.step", folder = dir + "/blocks", solid = dir + "/solid.step";
  Row blocks_step, all, exported;
  if (files) {
    blocks_step = forked([&](Row& r) {
      const auto t = Clock::now();
      const ff::BlockCut c = ff::cutIntoBlocks(ff::readResultFolder(dir), options);
      r.inner = since(t);
      ff::writeBlocksStep(c.blocks, "m", step);
    });
    all = forked([&](Row&) {
      const ff::ResultFolder r = ff::readResultFolder(dir);
      ff::writeBlockFolder(folder, ff::cutIntoBlocks(r, options), options, {dir, r.converged, "m", 0});
    });
    exported = forked([&](Row&) {
      ff::ExportOptions o;
      o.format = ff::ExportFormat::Step;
      o.thickness = 0.2;
      ff::exportResult(dir, o, solid);
    });
  }
  for (const Row* r : std::vector<const Row*>{&cut, &blocks_step, &all, &exported})
    if (!r->ok && (files || r == &cut)) std::fprintf(stderr, "n %ld rise %g: failed: %s\n", n, rise, r->status);
  const std::string rise_text = rise > 0 ? ff::formatNumber(rise) : std::string("auto");
  std::printf("| %zu | %s (%.1f) | %zu | %.2f / %.2f | %.1f | %.1f | %d of %d |", solved.shell.n_vertices(),
              rise_text.c_str(), solved.max_height, summary.blocks.blocks.size(), cut.wall, cut.cpu, summary.joints.max_deg,
              summary.joints.p95_deg, summary.joints.over_friction, summary.joints.count);
  if (files) {
    const double step_mb = megabytes(step), solid_mb = megabytes(solid);
    const double step_wall = blocks_step.wall - blocks_step.inner, step_cpu = blocks_step.cpu - cut.cpu;
    std::printf(" %.1f / %.1f | %.1f | %.0f | %.1f | %.1f / %.1f | %.1f | %.0f | %.1f | %.1f |\n", step_wall, step_cpu,
                step_mb, all.peak_mb, all.wall, exported.wall, exported.cpu, solid_mb, exported.peak_mb,
                step_mb / solid_mb, step_cpu / exported.cpu);
  } else {
    std::printf(" | | | | | | | | | |\n");
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<long> sizes = ffbench::vertexCounts(argc, argv, {1000, 10000});
  const std::string work = (fs::temp_directory_path() / ("blocks_bench_" + std::to_string(getpid()))).string();
  fs::create_directories(work);
  std::printf("| vertices | rise (max height) | blocks | cut s (wall / CPU) | angle max ° | angle p95 ° | over 30° | "
              "blocks STEP s (wall / CPU) | blocks STEP MB | block folder peak MB | block folder s | "
              "export --thickness s (wall / CPU) | solid STEP MB | export peak MB | STEP size ratio | STEP CPU ratio |\n");
  std::printf("|---:|---|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  std::fflush(stdout);
  for (long n : sizes) {
    benchCase(n, 2.0, true, work);
    benchCase(n, 0.0, false, work);
  }
  fs::remove_all(work);
  return 0;
}
