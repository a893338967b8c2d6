// formfind solve PROJECT -o DIR: a self-supporting shell from a project file (§6.1, issue 3).
// Exit 0 when the shell is in equilibrium (and compression-only for ipopt/flips); 2 when a shell
// was produced but is not (written with "converged": false); 1 on errors (nothing written).
// With a "packing" section the solved shell is packed too (DIR/packed.obj, spheres.csv,
// packing_report.json; reequilibrate.h); exit 2 also when it does not pack.
#include <chrono>
#include <cstdio>
#include <memory>

#include "formfinding/atomic_file.h"
#include "formfinding/cli/command_registry.h"
#include "formfinding/error.h"
#include "formfinding/export.h"
#include "formfinding/packing_spec.h"
#include "formfinding/project.h"
#include "formfinding/reequilibrate.h"
#include "formfinding/result_folder.h"
#include "formfinding/self_supporting.h"

namespace {

struct SolveArgs {
  std::string project, out, method;
  bool quiet = false;
  int max_iterations = 0;  // 0: the library defaults
};

ff::cli::CommandRegistrar registrar(
    "solve", "Self-supporting shell from a project (plan, supports, loads, H, method): shell.obj, CSVs, report",
    [](CLI::App& sub) {
      auto args = std::make_shared<SolveArgs>();
      sub.add_option("PROJECT", args->project, "project file (JSON)")->required();
      sub.add_option("-o,--output", args->out, "output folder (created if missing)")->required();
      sub.add_option("--method", args->method, "override the project's method: newton | ipopt | flips");
      sub.add_flag("-q,--quiet", args->quiet, "no progress lines");
      sub.add_option("--max-iterations", args->max_iterations,
                     "iteration limit of each weight solve (Newton on C, Ipopt); default 100 Newton / 1000 Ipopt")
          ->check(CLI::PositiveNumber);
      return [args]() {
        using Clock = std::chrono::steady_clock;
        const auto start = Clock::now();
        ff::prepareOutputFolder(args->out);  // fail fast, before any work
        const ff::Project project = ff::loadProject(args->project);
        // The project's "export" list is checked before the solve so a bad entry fails fast.
        const std::vector<ff::ExportRequest> exports = ff::parseExportList(project.exports, project.units);
        // [packing, issue 4] The optional "packing" section: checked here, packs the solved shell after the solve.
        const bool pack = project.raw.is_object() && project.raw.contains("packing");
        const ff::PackingSpec packing = ff::parsePackingSection(project.packing);
        ff::ShellProblem problem = ff::buildShellProblem(project);
        if (!args->method.empty()) problem.method = ff::parseCompressionMethod(args->method);
        int n_support = 0;
        for (bool s : problem.support) n_support += s;
        std::printf("solve: %s, %zu vertices, %zu faces, %d supports, method %s, H %s\n", args->project.c_str(),
                    problem.plan.n_vertices(), problem.plan.n_faces(), n_support, ff::toString(problem.method),
                    problem.H ? std::to_string(*problem.H).c_str() : "auto");
        std::fflush(stdout);

        // Progress lines for long solves only: after one second, at most twice a second.
        auto last = Clock::now();
        auto progress = [&](const ff::SolveProgress& p) {
          const auto now = Clock::now();
          if (!args->quiet && now - start > std::chrono::seconds(1) && now - last > std::chrono::milliseconds(500)) {
            std::printf("  %-11s %4d  error %.3e  (%.1f s)\n", p.stage.c_str(), p.iteration, p.error,
                        std::chrono::duration<double>(now - start).count());
            std::fflush(stdout);
            last = now;
          }
          return true;
        };
        ff::SelfSupportingOptions options;
        if (args->max_iterations > 0) options.capacity.max_iterations = options.ipopt.max_iterations = args->max_iterations;
        const ff::SelfSupportingResult r = ff::solveSelfSupporting(problem, options, progress);
        ff::writeResultFolder(args->out, r);

        std::printf("  H %.6g, stress scale %.6g, max height %.6g, %d iteration(s)", r.H, r.stress_scale, r.max_height,
                    r.iterations);
        if (problem.method == ff::CompressionMethod::Flips) std::printf(", %d flip(s)", r.flips);
        if (problem.method == ff::CompressionMethod::Ipopt) std::printf(", Ipopt %s", r.ipopt_status.c_str());
        if (r.self_weight_iterations) std::printf(", %d self-weight iteration(s)", r.self_weight_iterations);
        std::printf("\n  equilibrium residual %.3e, min dual length %.3e, tension edges %d, capacity residual %.3e\n",
                    r.equilibrium_residual, r.min_dual_length, r.tension_edges, r.capacity_residual);
        std::printf("  total load %.6g, total reaction %.6g; %.3f s (weights %.3f, heights %.3f) -> %s\n", r.total_load,
                    r.total_reaction, r.seconds_total, r.seconds_weights, r.seconds_heights, args->out.c_str());
        for (const std::string& file : ff::runExports(args->out, exports)) std::printf("  exported %s\n", file.c_str());
        bool packed = true;  // [packing, issue 4] DIR/packed.obj, spheres.csv, packing_report.json
        if (pack) {
          const ff::PackingResult pr = ff::packSolvedShellIntoFolder(args->out, r, packing.options);
          std::printf("  packing: %s, tangency_max %.3e, hausdorff %.3e, min angle %.2f deg, %d folded, %.2f s%s\n",
                      pr.converged ? "packed" : "NOT packed", pr.tangency_max, pr.hausdorff, pr.min_angle_deg,
                      pr.folded_faces, pr.seconds,
                      packing.reequilibrate ? " (re-equilibrium: formfind pack --project PROJECT --reequilibrate)" : "");
          if (!pr.converged) std::fprintf(stderr, "formfind solve: packing: %s\n", pr.message.c_str());
          packed = pr.converged;
        }
        if (!r.converged) {
          std::printf("solve: NOT converged: %s\n", r.message.c_str());
          std::fprintf(stderr, "formfind solve: not converged: %s (results written with \"converged\": false)\n",
                       r.message.c_str());
          return 2;
        }
        std::printf("solve: %s\n", r.message.c_str());
        return packed ? 0 : 2;
      };
    });

}  // namespace
