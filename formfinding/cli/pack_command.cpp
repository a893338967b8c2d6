// formfind pack MESH [--reference REF] [--method degoes|schiftner] ... -o DIR: incircle / sphere
// packing on a reference surface (§6.3). Writes DIR/packed.obj, DIR/spheres.csv, DIR/report.json.
// Exit 0: packed; 2: no packing within tolerance without folds/slivers (report written, message on
// stderr); 1: bad input or options.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "formfinding/atomic_file.h"
#include "formfinding/cli/command_registry.h"
#include "formfinding/error.h"
#include "formfinding/mesh_io.h"
#include "formfinding/sphere_packing.h"

namespace {

struct PackArgs {
  std::string mesh, reference, out;
  std::string method = "degoes", weighting = "fixed", weight_update = "every", boundary = "slide";
  std::string solver = "gauss-newton";
  int iterations = 30;
  double tolerance = 1e-8;
  std::vector<int> pins;
  bool quiet = false;
};

ff::cli::CommandRegistrar registrar(
    "pack", "Incircle / sphere packing of a mesh on a reference surface (de Goes et al. 2014, §6.3)",
    [](CLI::App& sub) {
      auto a = std::make_shared<PackArgs>();
      sub.add_option("MESH", a->mesh, "triangle mesh to pack (OBJ, OFF, PLY, STL)")->required();
      sub.add_option("--reference", a->reference, "surface the vertices must stay on (default: MESH itself)");
      sub.add_option("--method", a->method, "degoes (S_i + Poisson weights, default) or schiftner (tangential quads)")
          ->check(CLI::IsMember({"degoes", "schiftner"}));
      sub.add_option("--weighting", a->weighting,
                     "triangle weights of S_i: fixed (initial areas, default), uniform, current (Eq. 29 as printed)")
          ->check(CLI::IsMember({"fixed", "uniform", "current"}));
      sub.add_option("--weight-update", a->weight_update,
                     "every: weights re-solved at every evaluation (default); alternate: the paper's alternation (implies lbfgs)")
          ->check(CLI::IsMember({"every", "alternate"}));
      sub.add_option("--boundary", a->boundary, "boundary vertices: slide along the reference boundary (default), fixed, free")
          ->check(CLI::IsMember({"slide", "fixed", "free"}));
      sub.add_option("--iterations", a->iterations, "outer iterations (linearise, L-BFGS, project)")
          ->check(CLI::PositiveNumber);
      sub.add_option("--tolerance", a->tolerance, "target tangency_max (spread of corner tangent lengths / mean edge)")
          ->check(CLI::PositiveNumber);
      sub.add_option("--pin", a->pins, "vertex ids that must not move (comma separated, from 0)")->delimiter(',');
      sub.add_option("--solver", a->solver,
                     "position step: gauss-newton (Levenberg-Marquardt on positions and weights, default) or lbfgs")
          ->check(CLI::IsMember({"gauss-newton", "lbfgs"}));
      sub.add_option("-o,--output", a->out, "output folder")->required();
      sub.add_flag("-q,--quiet", a->quiet, "no per-iteration lines");
      return [a]() {
        ff::prepareOutputFolder(a->out);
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
        ff::saveMesh(r.mesh, a->out + "/packed.obj");
        ff::writeFileAtomically(a->out + "/spheres.csv", [&](std::ostream& s) {
          s << "id,x,y,z,radius\n";
          char line[160];
          for (auto v : r.mesh.vertices()) {
            const auto p = r.mesh.point(v);
            std::snprintf(line, sizeof line, "%d,%.17g,%.17g,%.17g,%.17g\n", v.idx(), p[0], p[1], p[2], r.radii[v.idx()]);
            s << line;
          }
        });
        nlohmann::json history = nlohmann::json::array();
        for (const auto& it : r.history)
          history.push_back({{"outer", it.outer}, {"evaluations", it.evaluations}, {"energy", it.energy},
                             {"tangency_max", it.tangency_max}, {"seconds", it.seconds}});
        nlohmann::json report = {{"method", a->method},
                                 {"weighting", a->method == "degoes" ? a->weighting : std::string("none")},
                                 {"weight_update", a->method == "degoes" ? a->weight_update : std::string("none")},
                                 {"solver", a->solver},
                                 {"boundary", a->boundary},
                                 {"pinned", a->pins.size()},
                                 {"iterations", r.iterations},
                                 {"evaluations", r.evaluations},
                                 {"energy", r.energy},
                                 {"tangency_max", r.tangency_max},
                                 {"tangency_rms", r.tangency_rms},
                                 {"tolerance", a->tolerance},
                                 {"hausdorff", r.hausdorff},
                                 {"min_angle_deg", r.min_angle_deg},
                                 {"folded_faces", r.folded_faces},
                                 {"vertices", r.mesh.n_vertices()},
                                 {"faces", r.mesh.n_faces()},
                                 {"seconds", r.seconds},
                                 {"converged", r.converged},
                                 {"message", r.message},
                                 {"history", history}};
        ff::writeFileAtomically(a->out + "/report.json", [&](std::ostream& s) { s << report.dump(2) << "\n"; });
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
