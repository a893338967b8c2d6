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
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/atomic_file_set.h"
#include "formfinding/cli/command_registry.h"
#include "formfinding/base/error.h"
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
  std::string method = "degoes", weighting = "fixed", weight_update = "every", boundary = "slide";
  std::string solver = "gauss-newton";
  int iterations = 30;
  double tolerance = 1e-8;
  std::vector<int> pins;
  bool quiet = false;
  std::string project;  // --project: pack the project's solved shell
  bool reequilibrate = false;
  std::string reequilibrate_method;  // empty: the project's packing.reequilibrate_method
  int rounds = 0;       // 0: the project's packing.rounds (default 3)
};

// formfind pack --project: the project's "packing" section, overridden by options given here.
int packProject(const PackArgs& a, const std::map<std::string, bool>& given) {
  const ff::Project project = ff::loadProject(a.project);
  ff::PackingSpec spec = ff::parsePackingSection(project.packing);
  ff::PackingOptions& o = spec.options;
  if (given.at("method")) o.method = a.method == "degoes" ? ff::PackingMethod::DeGoes : ff::PackingMethod::Schiftner;
  if (given.at("weighting"))
    o.weighting = a.weighting == "fixed"     ? ff::TriangleWeighting::Fixed
                  : a.weighting == "uniform" ? ff::TriangleWeighting::Uniform
                                             : ff::TriangleWeighting::CurrentArea;
  if (given.at("solver")) o.inner_solver = a.solver == "lbfgs" ? ff::InnerSolver::Lbfgs : ff::InnerSolver::GaussNewton;
  if (given.at("weight_update") && a.weight_update == "alternate") {
    o.weight_update = ff::WeightUpdate::Alternate;
    o.inner_solver = ff::InnerSolver::Lbfgs;
  }
  if (given.at("iterations")) o.max_outer_iterations = a.iterations;
  if (given.at("tolerance")) o.tolerance = a.tolerance;
  o.fixed_vertices.insert(o.fixed_vertices.end(), a.pins.begin(), a.pins.end());
  if (a.rounds > 0) spec.rounds = a.rounds;
  const bool reequilibrate = a.reequilibrate || spec.reequilibrate;

  ff::ReequilibrateOptions ro;
  ro.method = ff::parseReequilibrateMethod(a.reequilibrate_method.empty() ? spec.reequilibrate_method
                                                                          : a.reequilibrate_method);
  ro.packing = o;
  ro.rounds = reequilibrate ? spec.rounds : 1;
  ro.validate();
  const ff::ShellProblem problem = ff::buildShellProblem(project);
  const ff::SelfSupportingResult initial = ff::solveSelfSupporting(problem, ro.solve);
  std::printf("pack --project: %s, %zu vertices, solved (%s), initial tangency_max %.3e\n", a.project.c_str(),
              problem.plan.n_vertices(), initial.converged ? "converged" : "NOT converged",
              ff::measureTangency(initial.shell).max);
  if (!reequilibrate) {
    const ff::PackingResult r = ff::packSolvedShell(initial, o);
    ff::writeResultFolder(a.out, initial);
    ff::writePackingFiles(a.out, r.mesh, r.radii);
    nlohmann::json report = ff::packingReport(r, o);
    report["solve"] = ff::solveReport(initial);
    ff::writeFileAtomically(a.out + "/report.json", [&](std::ostream& s) { s << report.dump(2) << "\n"; });
    std::printf("pack: %s, tangency_max %.3e, hausdorff %.3e, min angle %.2f deg, %d folded, %d outer, %.2f s -> %s\n",
                r.converged ? "packed" : "NOT packed", r.tangency_max, r.hausdorff, r.min_angle_deg, r.folded_faces,
                r.iterations, r.seconds, a.out.c_str());
    if (!r.converged) {
      std::fprintf(stderr, "formfind pack: %s\n", r.message.c_str());
      return 2;
    }
    return 0;
  }
  const ff::LoadSpec load_spec = project.loads;
  const auto print_round = [&](const ff::ReequilibrateRound& k) {
    if (!a.quiet && !k.solved)
      std::printf("  round %d  packing: tangency_max %.3e, hausdorff %.3e, %d folded  ->  no re-solve\n", k.round,
                  k.pack_tangency_max, k.pack_hausdorff, k.pack_folded_faces);
    else if (!a.quiet)
      std::printf("  round %d  packing: tangency_max %.3e, hausdorff %.3e, %d folded  ->  %s: tangency_max %.3e, "
                  "equilibrium residual %.2e, min dual length %.3e, %d tension edge(s), max height %.6g%s\n",
                  k.round, k.pack_tangency_max, k.pack_hausdorff, k.pack_folded_faces,
                  k.weights_solver.empty() ? "re-solve" : "weights of the packed shell", k.tangency_max,
                  k.equilibrium_residual, k.min_dual_length, k.tension_edges, k.max_height,
                  k.compression_residual >= 0
                      ? (", compression-only weights leave residual " + std::to_string(k.compression_residual)).c_str()
                      : "");
    std::fflush(stdout);
  };
  const ff::ReequilibrateResult r = ff::packAndReequilibrate(
      problem, initial, [&](const ff::TriMesh& plan) { return ff::computeVertexLoads(plan, load_spec); }, ro,
      print_round);
  // packed.obj and spheres.csv describe the final shell (= shell.obj), whose tangency is reported.
  ff::writeResultFolder(a.out, r.shell);
  ff::writePackingFiles(a.out, r.shell.shell, r.radii);
  const nlohmann::json report = ff::reequilibrateReport(r, ro);
  ff::writeFileAtomically(a.out + "/report.json", [&](std::ostream& s) { s << report.dump(2) << "\n"; });
  std::printf("pack --reequilibrate: %s, final tangency_max %.3e, equilibrium residual %.2e, min angle %.2f deg, "
              "%d folded, %.2f s -> %s\n",
              r.converged ? "packed and self-supporting" : "NOT both met", r.tangency_max,
              r.shell.equilibrium_residual, r.min_angle_deg, r.folded_faces, r.seconds, a.out.c_str());
  if (!r.converged) {
    std::fprintf(stderr, "formfind pack: %s\n", r.message.c_str());
    return 2;
  }
  return 0;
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
      auto* opt_method = sub.add_option("--method", a->method, "degoes (S_i + Poisson weights, default) or schiftner (tangential quads)")
          ->check(CLI::IsMember({"degoes", "schiftner"}));
      auto* opt_weighting = sub.add_option("--weighting", a->weighting,
                     "triangle weights of S_i: fixed (initial areas, default), uniform, current (Eq. 29 as printed)")
          ->check(CLI::IsMember({"fixed", "uniform", "current"}));
      auto* opt_weight_update = sub.add_option("--weight-update", a->weight_update,
                     "every: weights re-solved at every evaluation (default); alternate: the paper's alternation (implies lbfgs)")
          ->check(CLI::IsMember({"every", "alternate"}));
      sub.add_option("--boundary", a->boundary, "boundary vertices: slide along the reference boundary (default), fixed, free")
          ->check(CLI::IsMember({"slide", "fixed", "free"}));
      auto* opt_iterations = sub.add_option("--iterations", a->iterations, "outer iterations (linearise, L-BFGS, project)")
          ->check(CLI::PositiveNumber);
      auto* opt_tolerance = sub.add_option("--tolerance", a->tolerance, "target tangency_max (spread of corner tangent lengths / mean edge)")
          ->check(CLI::PositiveNumber);
      sub.add_option("--pin", a->pins, "vertex ids that must not move (comma separated, from 0)")->delimiter(',');
      auto* opt_solver = sub.add_option("--solver", a->solver,
                     "position step: gauss-newton (Levenberg-Marquardt on positions and weights, default) or lbfgs")
          ->check(CLI::IsMember({"gauss-newton", "lbfgs"}));
      sub.add_option("-o,--output", a->out, "output folder")->required();
      sub.add_flag("-q,--quiet", a->quiet, "no per-iteration lines");
      return [=]() {
        if (a->mesh.empty() == a->project.empty())
          throw ff::Error("formfind pack: give either MESH or --project PROJECT.json (not both)");
        if (a->project.empty() && (a->reequilibrate || a->rounds > 0 || !a->reequilibrate_method.empty()))
          throw ff::Error("formfind pack: --reequilibrate, --reequilibrate-method and --rounds need --project PROJECT.json");
        ff::prepareOutputFolder(a->out);
        if (!a->project.empty()) {
          const std::map<std::string, bool> given = {
              {"method", opt_method->count() > 0},       {"weighting", opt_weighting->count() > 0},
              {"weight_update", opt_weight_update->count() > 0}, {"iterations", opt_iterations->count() > 0},
              {"tolerance", opt_tolerance->count() > 0}, {"solver", opt_solver->count() > 0}};
          return packProject(*a, given);
        }
        const ff::TriMesh mesh = ff::loadMesh(a->mesh);
        const ff::TriMesh reference = a->reference.empty() ? mesh : ff::loadMesh(a->reference);
        ff::PackingOptions o;
        o.method = a->method == "degoes" ? ff::PackingMethod::DeGoes : ff::PackingMethod::Schiftner;
        o.weighting = a->weighting == "fixed"     ? ff::TriangleWeighting::Fixed
                      : a->weighting == "uniform" ? ff::TriangleWeighting::Uniform
                                                  : ff::TriangleWeighting::CurrentArea;
        o.weight_update = a->weight_update == "every" ? ff::WeightUpdate::EveryEvaluation : ff::WeightUpdate::Alternate;
        o.boundary = a->boundary == "slide" ? ff::BoundaryMode::Slide
                     : a->boundary == "fixed" ? ff::BoundaryMode::Fixed
                                              : ff::BoundaryMode::Free;
        o.max_outer_iterations = a->iterations;
        o.inner_solver = a->solver == "lbfgs" ? ff::InnerSolver::Lbfgs : ff::InnerSolver::GaussNewton;
        if (o.weight_update == ff::WeightUpdate::Alternate) {  // the paper's alternation is an L-BFGS scheme
          o.inner_solver = ff::InnerSolver::Lbfgs;
          a->solver = "lbfgs";
        }
        o.tolerance = a->tolerance;
        o.fixed_vertices = a->pins;
        const bool quiet = a->quiet;
        const ff::PackingResult r = ff::packMesh(mesh, reference, o, [quiet](const ff::PackingIterate& it) {
          if (!quiet && it.end_of_round) {
            std::printf("  outer %2d  evaluations %5d  energy %.3e  tangency_max %.3e  %.2f s\n", it.outer,
                        it.evaluations, it.energy, it.tangency_max, it.seconds);
            std::fflush(stdout);
          }
          return true;
        });
        ff::AtomicFileSet files;  // all three files or none: an earlier result survives a failure
        files.write(a->out + "/packed.obj", [&](const std::string& path) { ff::saveMesh(r.mesh, path); });
        files.write(a->out + "/spheres.csv", [&](const std::string& path) { ff::writeFileAtomically(path, [&](std::ostream& s) {
          s << "id,x,y,z,radius\n";
          char line[160];
          for (auto v : r.mesh.vertices()) {
            const auto p = r.mesh.point(v);
            std::snprintf(line, sizeof line, "%d,%.17g,%.17g,%.17g,%.17g\n", v.idx(), p[0], p[1], p[2], r.radii[v.idx()]);
            s << line;
          }
        }); });
        nlohmann::json report = ff::packingReport(r, o);  // the same report as a solve's packing
        report["boundary"] = a->boundary;
        files.write(a->out + "/report.json", [&](const std::string& path) {
          ff::writeFileAtomically(path, [&](std::ostream& s) { s << report.dump(2) << "\n"; });
        });
        files.commit();
        std::printf("pack: %s, tangency_max %.3e, hausdorff %.3e, min angle %.2f deg, %d folded, %d outer, %.2f s -> %s\n",
                    r.converged ? "packed" : "NOT packed", r.tangency_max, r.hausdorff, r.min_angle_deg,
                    r.folded_faces, r.iterations, r.seconds, a->out.c_str());
        if (!r.converged) {
          std::fprintf(stderr, "formfind pack: %s\n", r.message.c_str());
          return 2;
        }
        return 0;
      };
    });

}  // namespace
