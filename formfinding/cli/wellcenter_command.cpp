// formfind wellcenter MESH [--reference REF] -o DIR: well-centred mesh (§6.2): dual vertices moved
// towards the barycentres by weights (Eq. 28) and positions (L-BFGS on S_b), vertices kept on the
// reference. Writes DIR/wellcentered.obj, DIR/weights.csv (id,weight), DIR/report.json with the
// number of dual vertices outside their triangles before and after.
// Exit 0: converged without folds; 2: not converged or folded (files written); 1: bad input.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/atomic_file_set.h"
#include "formfinding/cli/command_registry.h"
#include "formfinding/cli/packing_flags.h"
#include "formfinding/base/csv.h"
#include "formfinding/base/error.h"
#include "formfinding/base/json_file.h"
#include "formfinding/io/packing_spec.h"
#include "formfinding/mesh/mesh_io.h"
#include "formfinding/packing/well_centering.h"

namespace {

struct WellArgs {
  std::string mesh, reference, out;
  // The packing options given on the command line, by their names in packing_spec.h.
  std::shared_ptr<nlohmann::json> options = std::make_shared<nlohmann::json>(nlohmann::json::object());
};

ff::cli::CommandRegistrar registrar(
    "wellcenter", "Well-centred mesh: dual vertices inside their triangles (de Goes et al. 2014, §6.2)",
    [](CLI::App& sub) {
      auto a = std::make_shared<WellArgs>();
      sub.add_option("MESH", a->mesh, "triangle mesh (OBJ, OFF, PLY, STL)")->required();
      sub.add_option("--reference", a->reference, "surface the vertices must stay on (default: MESH itself)");
      ff::cli::addPackingFlag<std::string>(sub, a->options, "--weighting", "weighting",
                                           "triangle weights of S_b: fixed (default), uniform, current")
          ->check(CLI::IsMember({"fixed", "uniform", "current"}));
      ff::cli::addPackingFlag<std::string>(sub, a->options, "--boundary", "boundary",
                                           "boundary vertices: slide (default), fixed, free")
          ->check(CLI::IsMember({"slide", "fixed", "free"}));
      ff::cli::addPackingFlag<int>(sub, a->options, "--iterations", "iterations", "outer iterations")
          ->check(CLI::PositiveNumber);
      ff::cli::addPackingFlag<double>(sub, a->options, "--tolerance", "tolerance",
                                      "relative energy change between outer iterations that stops")
          ->check(CLI::PositiveNumber);
      ff::cli::addPackingFlag<std::vector<int>>(sub, a->options, "--pin", "pins",
                                                "vertex ids that must not move (comma separated)")
          ->delimiter(',');
      ff::cli::addPackingFlag<std::string>(
          sub, a->options, "--solver", "solver",
          "position step: gauss-newton (Levenberg-Marquardt on positions and weights, default) or lbfgs")
          ->check(CLI::IsMember({"gauss-newton", "lbfgs"}));
      sub.add_option("-o,--output", a->out, "output folder")->required();
      return [a]() {
        ff::prepareOutputFolder(a->out);
        const ff::TriMesh mesh = ff::loadMesh(a->mesh);
        const ff::TriMesh reference = a->reference.empty() ? mesh : ff::loadMesh(a->reference);
        const ff::PackingOptions o = ff::parsePackingOptions(*a->options);
        const ff::WellCenteringResult w = ff::wellCenterMesh(mesh, reference, o);
        const ff::PackingResult& r = w.optimization;
        ff::AtomicFileSet files;  // all three files or none: an earlier result survives a failure
        files.write(a->out + "/wellcentered.obj", [&](const std::string& path) { ff::saveMesh(r.mesh, path); });
        files.write(a->out + "/weights.csv", [&](const std::string& path) { ff::writeFileAtomically(path, [&](std::ostream& out) {
          ff::CsvWriter csv(out);
          csv.row("id", "weight");
          for (Eigen::Index v = 0; v < r.weights.size(); ++v) csv.row(static_cast<int>(v), r.weights[v]);
        }); });
        const bool ok = r.converged;
        nlohmann::json report = {{"method", "wellcenter"},
                                 {"weighting", ff::toString(o.weighting)},
                                 {"solver", ff::toString(o.inner_solver)},
                                 {"iterations", r.iterations},
                                 {"evaluations", r.evaluations},
                                 {"energy", r.energy},
                                 {"faces", r.mesh.n_faces()},
                                 {"outside_before_circumcentric", w.outside_circumcentric},
                                 {"outside_before_weights_only", w.outside_weights_only},
                                 {"outside_after", w.outside_after},
                                 {"hausdorff", r.hausdorff},
                                 {"min_angle_deg", r.min_angle_deg},
                                 {"folded_faces", r.folded_faces},
                                 {"seconds", r.seconds},
                                 {"converged", ok},
                                 {"message", r.message}};
        files.write(a->out + "/report.json", [&](const std::string& path) { ff::writeJsonFile(path, report); });
        files.commit();
        std::printf("wellcenter: %s, dual vertices outside their triangles: %d circumcentric, %d weights only, %d after "
                    "(of %zu), min angle %.2f deg, %d folded, %.2f s -> %s\n",
                    ok ? "converged" : "NOT converged", w.outside_circumcentric, w.outside_weights_only,
                    w.outside_after, r.mesh.n_faces(), r.min_angle_deg, r.folded_faces, r.seconds, a->out.c_str());
        if (!ok) {
          std::fprintf(stderr, "formfind wellcenter: %s\n", r.message.c_str());
          return 2;
        }
        return 0;
      };
    });

}  // namespace
