// formfind solve PROJECT -o DIR: a self-supporting shell from a project file (§6.1, issue 3).
// Outputs (DIR/shell.obj, vertices.csv, edges.csv, report.json, and with a "packing" section
// packed.obj, spheres.csv, packing_report.json) and the files of the project's "export" list are
// written all or nothing (one AtomicFileSet: the exports are written from the staged result before
// the commit). Exit codes (also in --help and the README):
//   0  the shell is in equilibrium (ipopt/flips: also compression-only), and packed if asked;
//   1  refused: bad input, infeasible H, unwritable folder, a failed export; nothing written, DIR
//      and the export files untouched;
//   2  not converged: a weight solver failed (iteration limit, stalled line search, Eq. 8 lost,
//      an Ipopt status), or ipopt/flips left tension edges, or the self weight did not settle:
//      the best iterate is written with "converged": false, "failure" and "message";
//   3  the shell converged but its packing did not (packing_report.json "converged": false).
// On 1, 2 and 3 the reason is on stderr in at most three lines.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <memory>
#include <vector>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/atomic_file_set.h"
#include "formfinding/cli/command_registry.h"
#include "formfinding/base/error.h"
#include "formfinding/base/json_file.h"
#include "formfinding/export/export.h"
#include "formfinding/io/packing_spec.h"
#include "formfinding/io/project.h"
#include "formfinding/io/packing_files.h"
#include "formfinding/shell/reequilibrate.h"
#include "formfinding/io/result_folder.h"
#include "formfinding/io/result_folder_reader.h"
#include "formfinding/shell/self_supporting.h"

namespace {

namespace fs = std::filesystem;

// The files of a result folder (with its packing), which the export list must not overwrite.
const char* const kResultFiles[] = {"shell.obj", "vertices.csv", "edges.csv", "report.json",
                                    "packed.obj", "spheres.csv", "packing_report.json"};

// Refuses, before the solve, an export list whose files collide with the result's files or with
// each other (one set cannot write a file twice), or that asks for spheres without a packing.
void checkExportFiles(const std::string& dir, const std::vector<ff::ExportRequest>& exports, bool pack) {
  auto key = [](const std::string& path) { return fs::absolute(path).lexically_normal().string(); };
  std::vector<std::pair<std::string, std::string>> taken;  // (normalised path, who writes it)
  for (const char* f : kResultFiles) taken.emplace_back(key(dir + "/" + f), "the result");
  for (size_t k = 0; k < exports.size(); ++k) {
    const std::string where = "export[" + std::to_string(k) + "]";
    if (exports[k].options.spheres && !pack)
      throw ff::Error(where + ".spheres needs the packing's spheres.csv: add a \"packing\" section to the project");
    for (const std::string& file : ff::exportFiles(dir, exports[k])) {
      for (const auto& t : taken)
        if (t.first == key(file))
          throw ff::Error(where + " would write " + file + ", a file of " + t.second + ": give it another \"file\"");
      taken.emplace_back(key(file), where);
    }
  }
}

// [packing, issue 4] The solved shell packed with the project's "packing" section (`pack`: the
// project has one). A shell that did not converge is not packed.
std::optional<ff::PackingResult> packShell(const ff::SelfSupportingResult& r, const ff::PackingSpec& packing, bool pack) {
  if (!pack) return std::nullopt;
  if (!r.converged) {
    std::printf("  packing: skipped, the shell did not converge\n");
    return std::nullopt;
  }
  ff::PackingResult pr = ff::packSolvedShell(r, packing.options);
  std::printf("  packing: %s, tangency_max %.3e, hausdorff %.3e, min angle %.2f deg, %d folded, %.2f s%s\n",
              pr.converged ? "packed" : "NOT packed", pr.tangency_max, pr.hausdorff, pr.min_angle_deg, pr.folded_faces,
              pr.seconds, packing.reequilibrate ? " (re-equilibrium: formfind pack --project PROJECT --reequilibrate)" : "");
  return pr;
}

// Stages DIR/packed.obj, spheres.csv and packing_report.json of the packing, or, without one, removes
// those of an earlier result (they belong to another shell) with the set's commit.
void stagePacking(ff::AtomicFileSet& files, const std::string& dir, const ff::SelfSupportingResult& r,
                  const ff::PackingSpec& packing, const std::optional<ff::PackingResult>& pr) {
  if (!pr) {
    for (const char* f : {"packed.obj", "spheres.csv", "packing_report.json"}) files.remove(dir + "/" + f);
    return;
  }
  ff::PackingOptions used = packing.options;  // the report counts the pins as packed
  const std::vector<int> pins = ff::solvedShellPins(r);
  used.fixed_vertices.insert(used.fixed_vertices.end(), pins.begin(), pins.end());
  const nlohmann::json report = ff::packingReport(*pr, used);
  ff::writePackingFiles(files, dir, pr->mesh, pr->radii);
  files.write(dir + "/packing_report.json", [&](const std::string& path) { ff::writeJsonFile(path, report); });
}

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
                     "iteration limit of each weight solve (Newton on C, Ipopt); overrides the project's "
                     "\"max_iterations\"; default 100 Newton / 1000 Ipopt")
          ->check(CLI::PositiveNumber);
      sub.footer(
          "Exit codes:\n"
          "  0  in equilibrium (ipopt/flips: also compression-only), and packed if the project asks for it\n"
          "  1  refused (bad input, infeasible H, unwritable output folder): nothing written, DIR untouched\n"
          "  2  not converged (iteration limit, stalled line search, Ipopt failure, tension edges left by\n"
          "     ipopt/flips, self weight not settled): the best iterate is written, report.json has\n"
          "     \"converged\": false, \"failure\" and \"message\"; the reason and its fix are on stderr\n"
          "  3  the shell converged but its packing did not (packing_report.json \"converged\": false)\n"
          "The result files, the packing and the files of the project's \"export\" list (written also when not\n"
          "converged) are replaced all or nothing, so an earlier result or export never mixes with a new one.");
      return [args]() {
        using Clock = std::chrono::steady_clock;
        const auto start = Clock::now();
        ff::prepareOutputFolder(args->out);  // fail fast, before any work
        const ff::Project project = ff::loadProject(args->project);
        // The project's "export" list is checked before the solve so a bad entry fails fast.
        const std::vector<ff::ExportRequest> exports = ff::parseExportList(project.exports, project.units);
        // [packing, issue 4] The optional "packing" section: checked here, packs the solved shell after the solve.
        const bool pack = project.raw.is_object() && project.raw.contains("packing");
        checkExportFiles(args->out, exports, pack);
        const ff::PackingSpec packing = ff::parsePackingSection(project.packing);
        ff::ShellProblem problem = ff::buildShellProblem(project);
        if (!args->method.empty()) problem.method = ff::parseCompressionMethod(args->method);
        if (args->max_iterations > 0) problem.max_iterations = args->max_iterations;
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
            std::printf("  %-11s %4d  error %.3e  (%.1f s)\n", ff::toString(p.stage), p.iteration, p.error,
                        std::chrono::duration<double>(now - start).count());
            std::fflush(stdout);
            last = now;
          }
          return true;
        };
        const ff::SelfSupportingResult r = ff::solveSelfSupporting(problem, ff::SelfSupportingOptions{}, progress);

        std::printf("  H %.6g, stress scale %.6g, max height %.6g, %d iteration(s)", r.H, r.stress_scale, r.max_height,
                    r.iterations);
        if (problem.method == ff::CompressionMethod::Flips) std::printf(", %d flip(s)", r.flips);
        if (problem.method == ff::CompressionMethod::Ipopt) std::printf(", Ipopt %s", r.ipopt_status ? ff::toString(*r.ipopt_status) : "");
        if (r.self_weight_iterations) std::printf(", %d self-weight iteration(s)", r.self_weight_iterations);
        std::printf("\n  equilibrium residual %.3e, min dual length %.3e, tension edges %d, capacity residual %.3e\n",
                    r.equilibrium_residual, r.min_dual_length, r.tension_edges, r.capacity_residual);
        std::printf("  total load %.6g, total reaction %.6g; %.3f s (weights %.3f, heights %.3f)\n", r.total_load,
                    r.total_reaction, r.seconds_total, r.seconds_weights, r.seconds_heights);
        if (r.ipopt_active_constraints > 0 && r.converged)
          std::printf("  %d dual lengths are held at 0 by Ipopt's constraints, so the target dual areas rho/H are missed\n"
                      "  by up to %.3g%% (capacity residual): a constrained optimum, still exactly in equilibrium\n",
                      r.ipopt_active_constraints, 100 * r.capacity_residual);

        // [packing, issue 4] Packed before anything is written, so that the solve's and the packing's
        // files go into DIR as one set.
        const std::optional<ff::PackingResult> pr = packShell(r, packing, pack);
        ff::AtomicFileSet files;
        ff::writeResultFolder(files, args->out, r);
        stagePacking(files, args->out, r, packing, pr);
        // The export list, written from the staged result into the same set: a failed export
        // (full disk, unwritable file) throws here, before the commit, and nothing changes.
        std::vector<std::string> exported;
        if (!exports.empty()) {
          const ff::ResultFolder staged = ff::readResultFolder(
              args->out, [&](const std::string& name) { return files.staged(args->out + "/" + name); });
          std::vector<ff::ExportRequest> now;
          for (const ff::ExportRequest& request : exports) {
            if (request.options.spheres && !pr) {  // not packed: an earlier export with spheres is stale
              for (const std::string& file : ff::exportFiles(args->out, request)) {
                files.remove(file);
                std::printf("  export %s skipped: the shell was not packed\n", file.c_str());
              }
            } else {
              now.push_back(request);
            }
          }
          exported = ff::stageExports(files, staged, now);
        }
        files.commit();
        std::printf("  -> %s\n", args->out.c_str());
        for (const std::string& file : exported) std::printf("  exported %s\n", file.c_str());

        if (!r.converged) {
          std::printf("solve: NOT converged: %s\n", r.message.c_str());
          std::fprintf(stderr, "formfind solve: not converged (%s): %s\n", ff::toString(r.failure), r.message.c_str());
          std::fprintf(stderr, "formfind solve: the best iterate is written to %s with \"converged\": false\n",
                       args->out.c_str());
          return 2;
        }
        std::printf("solve: %s\n", r.message.c_str());
        if (pr && !pr->converged) {
          std::fprintf(stderr, "formfind solve: packing: %s\n", pr->message.c_str());
          return 3;
        }
        return 0;
      };
    });

}  // namespace
