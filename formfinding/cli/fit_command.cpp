// formfind fit PROJECT -o DIR: the self-supporting shell nearest to the project's "target" (issue 15;
// shell/shell_fit.h). Outputs DIR/shell.obj, vertices.csv (plus target_z, deviation), edges.csv and
// report.json (plus "fit"), written all or nothing. Exit codes:
//   0  the fitted shell is in equilibrium (residual <= 1e-12) and compression-only;
//   1  refused: bad input (no target, a target that does not cover the plan or folds, NaN heights,
//      an image target without min/max, a CSV without a height for every vertex, an option not
//      supported yet), unwritable folder; nothing written, DIR untouched;
//   2  not converged (tension edges, equilibrium residual above 1e-12, self weight not settled):
//      the result is written with "converged": false.
#include <chrono>
#include <cstdio>
#include <memory>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/atomic_file_set.h"
#include "formfinding/cli/command_registry.h"
#include "formfinding/io/fit_project.h"
#include "formfinding/io/project.h"
#include "formfinding/shell/shell_fit.h"

namespace {

struct FitArgs {
  std::string project, out;
  bool no_refine = false;
  bool quiet = false;
};

void printStep(const char* name, const ff::FitDeviationFigures& f, double diameter) {
  std::printf("  %-10s deviation max %.3e, RMS %.3e (%.3e of the diameter), %d iteration(s), %d tension "
              "edge(s), %.3f s\n",
              name, f.max_abs, f.rms, f.rms / diameter, f.iterations, f.tension_edges, f.seconds);
}

ff::cli::CommandRegistrar registrar(
    "fit", "Self-supporting shell nearest to the project's \"target\" surface: shell.obj, CSVs, report",
    [](CLI::App& sub) {
      auto args = std::make_shared<FitArgs>();
      sub.add_option("PROJECT", args->project, "project file (JSON) with a \"target\"")->required();
      sub.add_option("-o,--output", args->out, "output folder (created if missing)")->required();
      sub.add_flag("--no-refine", args->no_refine, "only the convex first step (no adjoint refinement)");
      sub.add_flag("-q,--quiet", args->quiet, "no progress lines");
      sub.footer(
          "Exit codes:\n"
          "  0  the fitted shell is in equilibrium (residual <= 1e-12) and compression-only\n"
          "  1  refused (bad input or target, unwritable output folder): nothing written, DIR untouched\n"
          "  2  not converged (tension edges, residual above 1e-12, self weight not settled): the result is\n"
          "     written with \"converged\": false; the reason is on stderr");
      return [args]() {
        using Clock = std::chrono::steady_clock;
        const auto start = Clock::now();
        ff::prepareOutputFolder(args->out);
        const ff::Project project = ff::loadProject(args->project);
        const ff::FitProblem problem = ff::buildFitProblem(project);
        std::printf("fit: %s, %zu vertices, %zu faces\n", args->project.c_str(), problem.shell.plan.n_vertices(),
                    problem.shell.plan.n_faces());
        std::fflush(stdout);
        ff::FitOptions options;
        options.refine = !args->no_refine;
        // Progress lines for long fits only (as `formfind solve`): after one second, at most twice a second.
        auto last = Clock::now();
        auto progress = [&](const ff::FitProgress& p) {
          const auto now = Clock::now();
          if (!args->quiet && now - start > std::chrono::seconds(1) && now - last > std::chrono::milliseconds(500)) {
            std::printf("  %-11s %4d  %s %.3e  (%.1f s)\n", ff::toString(p.stage), p.iteration,
                        p.stage == ff::FitStage::FirstStep ? "objective" : "RMS deviation", p.error,
                        std::chrono::duration<double>(now - start).count());
            std::fflush(stdout);
            last = now;
          }
          return true;
        };
        const ff::FitResult r = ff::fitShell(problem, options, progress);
        const bool free_edges = !r.shell.free_edges.empty();  // no step 1: the start is a solve (shell_fit.h)
        printStep(free_edges ? "start" : "first step", r.first_step, r.diameter);
        if (options.refine) printStep("refined", r.refined, r.diameter);
        std::printf("  target %s self-supporting (residual %.3e under %s)\n", r.target_self_supporting ? "is" : "is not",
                    r.target_residual, free_edges ? "the fitted network" : "compression-only weights");
        if (problem.free_support_heights)
          std::printf("  support heights fitted: within %.3e of the target's at every support\n",
                      r.support_max_deviation);
        std::printf("  equilibrium residual %.3e, tension edges %d, stress scale %.6g; %.3f s\n",
                    r.shell.equilibrium_residual, r.shell.tension_edges, r.shell.stress_scale, r.seconds);
        ff::AtomicFileSet files;
        ff::writeFitFolder(files, args->out, r, project);
        files.commit();
        std::printf("  -> %s\n", args->out.c_str());
        if (!r.converged) {
          std::printf("fit: NOT converged: %s\n", r.message.c_str());
          std::fprintf(stderr, "formfind fit: not converged: %s\n", r.message.c_str());
          return 2;
        }
        std::printf("fit: %s\n", r.message.c_str());
        return 0;
      };
    });

}  // namespace
