// formfind pack MESH [--reference REF] [--method degoes|schiftner] ... -o DIR: incircle / sphere
// packing on a reference surface (§6.3). Writes DIR/packed.obj, DIR/spheres.csv, DIR/report.json.
// formfind pack --project PROJECT.json [--reequilibrate] [--rounds N] -o DIR: solves the project,
// packs the solved shell (supports kept, reequilibrate.h) with the project's "packing" section
// (packing_spec.h; options given on the command line override it) and, with --reequilibrate (or
// "reequilibrate": true), alternates packing and re-solve on the packed plan. Writes the final
// shell's solve result folder (shell.obj, vertices.csv, edges.csv), packed.obj + spheres.csv of that
// same final shell, and report.json with both the packing and the solve figures (exit 2 when both
// cannot be met). Each round is printed when it ends.
// Exit 0: packed; 2: no packing within tolerance without folds/slivers (report written, message on
// stderr); 1: bad input or options.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/atomic_file_set.h"
#include "formfinding/cli/command_registry.h"
#include "formfinding/cli/packing_flags.h"
#include "formfinding/base/error.h"
#include "formfinding/base/json_file.h"
#include "formfinding/mesh/mesh_io.h"
#include "formfinding/io/packing_spec.h"
#include "formfinding/io/project.h"
#include "formfinding/io/packing_files.h"
#include "formfinding/shell/reequilibrate.h"
#include "formfinding/io/result_folder.h"
#include "formfinding/packing/sphere_packing.h"
#include "formfinding/packing/tangency.h"
#include "formfinding/shell/load_map.h"

namespace {

struct PackArgs {
  std::string mesh, reference, out;
  // The packing options given on the command line, by their names in packing_spec.h.
  std::shared_ptr<nlohmann::json> options = std::make_shared<nlohmann::json>(nlohmann::json::object());
  bool quiet = false;
  std::string project;  // --project: pack the project's solved shell
  bool reequilibrate = false;
  std::string reequilibrate_method;  // empty: the project's packing.reequilibrate_method
  int rounds = 0;       // 0: the project's packing.rounds (default 3)
};

int packVerdict(bool converged, const std::string& message) {
  if (converged) return 0;
  std::fprintf(stderr, "formfind pack: %s\n", message.c_str());
  return 2;
}

// formfind pack --project without --reequilibrate: the solved shell packed once.
int packSolvedProject(const PackArgs& a, const ff::SelfSupportingResult& initial, const ff::PackingOptions& o) {
  const ff::PackingResult r = ff::packSolvedShell(initial, o);
  ff::writeResultFolder(a.out, initial);
  ff::writePackingFiles(a.out, r.mesh, r.radii);
  nlohmann::json report = ff::packingReport(r, o);
  report["solve"] = ff::solveReport(initial);
  ff::writeJsonFile(a.out + "/report.json", report);
  std::printf("pack: %s, tangency_max %.3e, hausdorff %.3e, min angle %.2f deg, %d folded, %d outer, %.2f s -> %s\n",
              r.converged ? "packed" : "NOT packed", r.tangency_max, r.hausdorff, r.min_angle_deg, r.folded_faces,
              r.iterations, r.seconds, a.out.c_str());
  if (r.free_edges > 0)
    std::printf("pack: %d free edge(s) moved as a whole, by up to %.4g in plan\n", r.free_edges, r.free_edge_offset);
  return packVerdict(r.converged, r.message);
}

void printRound(const ff::ReequilibrateRound& k) {
  if (!k.solved)
    std::printf("  round %d  packing: tangency_max %.3e, hausdorff %.3e, %d folded  ->  no re-solve\n", k.round,
                k.pack_tangency_max, k.pack_hausdorff, k.pack_folded_faces);
  else
    std::printf("  round %d  packing: tangency_max %.3e, hausdorff %.3e, %d folded  ->  %s: tangency_max %.3e, "
                "equilibrium residual %.2e, min dual length %.3e, %d tension edge(s), max height %.6g%s\n",
                k.round, k.pack_tangency_max, k.pack_hausdorff, k.pack_folded_faces,
                k.weights_solver.empty() ? "re-solve" : "weights of the packed shell", k.tangency_max,
                k.equilibrium_residual, k.min_dual_length, k.tension_edges, k.max_height,
                k.compression_residual >= 0
                    ? (", compression-only weights leave residual " + std::to_string(k.compression_residual)).c_str()
                    : "");
  std::fflush(stdout);
}

// formfind pack --project: the project's "packing" section, overridden by options given here.
int packProject(const PackArgs& a) {
  const ff::Project project = ff::loadProject(a.project);
  ff::PackingSpec spec = ff::parsePackingSection(project.packing);
  const ff::PackingOptions o = ff::parsePackingOptions(*a.options, spec.options);
  if (a.rounds > 0) spec.rounds = a.rounds;
  const bool reequilibrate = a.reequilibrate || spec.reequilibrate;

  ff::ReequilibrateOptions ro;
  ro.method = a.reequilibrate_method.empty() ? spec.reequilibrate_method
                                             : ff::parseReequilibrateMethod(a.reequilibrate_method);
  ro.packing = o;
  ro.rounds = reequilibrate ? spec.rounds : 1;
  ro.validate();
  const ff::ShellProblem problem = ff::buildShellProblem(project);
  const ff::SelfSupportingResult initial = ff::solveSelfSupporting(problem, ro.solve);
  std::printf("pack --project: %s, %zu vertices, solved (%s), initial tangency_max %.3e\n", a.project.c_str(),
              problem.plan.n_vertices(), initial.converged ? "converged" : "NOT converged",
              ff::measureTangency(initial.shell).max);
  if (!reequilibrate) return packSolvedProject(a, initial, o);
  const ff::LoadSpec load_spec = project.loads;
  const bool quiet = a.quiet;
  const ff::ReequilibrateResult r = ff::packAndReequilibrate(
      problem, initial, [&](const ff::TriMesh& plan) { return ff::computeVertexLoads(plan, load_spec); }, ro,
      [quiet](const ff::ReequilibrateRound& k) {
        if (!quiet) printRound(k);
      });
  // packed.obj and spheres.csv describe the final shell (= shell.obj), whose tangency is reported.
  ff::writeResultFolder(a.out, r.shell);
  ff::writePackingFiles(a.out, r.shell.shell, r.radii);
  ff::writeJsonFile(a.out + "/report.json", ff::reequilibrateReport(r, ro));
  std::printf("pack --reequilibrate: %s, final tangency_max %.3e, equilibrium residual %.2e, min angle %.2f deg, "
              "%d folded, %.2f s -> %s\n",
              r.converged ? "packed and self-supporting" : "NOT both met", r.tangency_max,
              r.shell.equilibrium_residual, r.min_angle_deg, r.folded_faces, r.seconds, a.out.c_str());
  return packVerdict(r.converged, r.message);
}

// formfind pack MESH: packed.obj, spheres.csv and report.json, all three or none.
int packMeshFile(const PackArgs& a) {
  const ff::TriMesh mesh = ff::loadMesh(a.mesh);
  const ff::TriMesh reference = a.reference.empty() ? mesh : ff::loadMesh(a.reference);
  const ff::PackingOptions o = ff::parsePackingOptions(*a.options);
  const bool quiet = a.quiet;
  const ff::PackingResult r = ff::packMesh(mesh, reference, o, [quiet](const ff::PackingIterate& it) {
    if (!quiet && it.end_of_round) {
      std::printf("  outer %2d  evaluations %5d  energy %.3e  tangency_max %.3e  %.2f s\n", it.outer, it.evaluations,
                  it.energy, it.tangency_max, it.seconds);
      std::fflush(stdout);
    }
    return true;
  });
  ff::AtomicFileSet files;  // all three files or none: an earlier result survives a failure
  ff::writePackingFiles(files, a.out, r.mesh, r.radii);
  nlohmann::json report = ff::packingReport(r, o);  // the same report as a solve's packing
  report["boundary"] = ff::toString(o.boundary);
  files.write(a.out + "/report.json", [&](const std::string& path) { ff::writeJsonFile(path, report); });
  files.commit();
  std::printf("pack: %s, tangency_max %.3e, hausdorff %.3e, min angle %.2f deg, %d folded, %d outer, %.2f s -> %s\n",
              r.converged ? "packed" : "NOT packed", r.tangency_max, r.hausdorff, r.min_angle_deg, r.folded_faces,
              r.iterations, r.seconds, a.out.c_str());
  return packVerdict(r.converged, r.message);
}

ff::cli::CommandRegistrar registrar(
    "pack", "Incircle / sphere packing of a mesh on a reference surface (de Goes et al. 2014, §6.3)",
    [](CLI::App& sub) {
      auto a = std::make_shared<PackArgs>();
      sub.add_option("MESH", a->mesh, "triangle mesh to pack (OBJ, OFF, PLY, STL); or give --project");
      sub.add_option("--project", a->project,
                                         "project file: pack its solved shell (supports kept; its \"packing\" section)");
      sub.add_flag("--reequilibrate", a->reequilibrate,
                   "with --project: alternate packing and re-solve on the packed plan (same loads, supports, method)");
      sub.add_option("--reequilibrate-method", a->reequilibrate_method,
                     "with --reequilibrate: capacity (re-solve weights + heights on the packed plan with the project's "
                     "method, default) or equilibrium-weights (keep the packed shell, solve the weights that balance it)")
          ->check(CLI::IsMember({"equilibrium-weights", "capacity"}));
      sub.add_option("--rounds", a->rounds, "with --reequilibrate: packing / re-solve rounds (default: packing.rounds or 20; stops when met)")
          ->check(CLI::PositiveNumber);
      sub.add_option("--reference", a->reference, "surface the vertices must stay on (default: MESH itself)");
      ff::cli::addPackingFlag<std::string>(sub, a->options, "--method", "method",
                                 "degoes (S_i + Poisson weights, default) or schiftner (tangential quads)")
          ->check(CLI::IsMember({"degoes", "schiftner"}));
      ff::cli::addPackingFlag<std::string>(sub, a->options, "--weighting", "weighting",
                                 "triangle weights of S_i: fixed (initial areas, default), uniform, current (Eq. 29 as printed)")
          ->check(CLI::IsMember({"fixed", "uniform", "current"}));
      ff::cli::addPackingFlag<std::string>(sub, a->options, "--weight-update", "weight_update",
                                 "every: weights re-solved at every evaluation (default); alternate: the paper's alternation (implies lbfgs)")
          ->check(CLI::IsMember({"every", "alternate"}));
      ff::cli::addPackingFlag<std::string>(sub, a->options, "--boundary", "boundary",
                                 "boundary vertices: slide along the reference boundary (default), fixed, free")
          ->check(CLI::IsMember({"slide", "fixed", "free"}));
      ff::cli::addPackingFlag<int>(sub, a->options, "--iterations", "iterations", "outer iterations (linearise, L-BFGS, project)")
          ->check(CLI::PositiveNumber);
      ff::cli::addPackingFlag<double>(sub, a->options, "--tolerance", "tolerance",
                            "target tangency_max (spread of corner tangent lengths / mean edge)")
          ->check(CLI::PositiveNumber);
      ff::cli::addPackingFlag<std::vector<int>>(sub, a->options, "--pin", "pins", "vertex ids that must not move (comma separated, from 0)")
          ->delimiter(',');
      ff::cli::addPackingFlag<std::string>(sub, a->options, "--solver", "solver",
                                 "position step: gauss-newton (Levenberg-Marquardt on positions and weights, default) or lbfgs")
          ->check(CLI::IsMember({"gauss-newton", "lbfgs"}));
      sub.add_option("-o,--output", a->out, "output folder")->required();
      sub.add_flag("-q,--quiet", a->quiet, "no per-iteration lines");
      return [a]() {
        if (a->mesh.empty() == a->project.empty())
          throw ff::Error("formfind pack: give either MESH or --project PROJECT.json (not both)");
        if (a->project.empty() && (a->reequilibrate || a->rounds > 0 || !a->reequilibrate_method.empty()))
          throw ff::Error("formfind pack: --reequilibrate, --reequilibrate-method and --rounds need --project PROJECT.json");
        ff::prepareOutputFolder(a->out);
        return a->project.empty() ? packMeshFile(*a) : packProject(*a);
      };
    });

}  // namespace
