// formfind capacity MESH --targets FILE -o DIR: weights with prescribed dual cell areas (§5.1).
// DIR/laplacian.mtx, vertices.csv, edges.csv and report.json are written all or nothing. Exit 0
// when Newton met the targets; 2 when it did not (the best iterate written, "converged": false);
// 1 on errors (bad input, unwritable folder: nothing written, an earlier result untouched).
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/atomic_file_set.h"
#include "formfinding/weights/capacity_weights.h"
#include "formfinding/cli/command_registry.h"
#include "formfinding/base/csv.h"
#include "formfinding/base/error.h"
#include "formfinding/mesh/mesh_io.h"
#include "formfinding/io/operator_files.h"

namespace {

struct CapacityArgs {
  std::string mesh, targets, out;
  int max_iterations = 100;
  bool no_dual_metric = false;
};

ff::cli::CommandRegistrar registrar(
    "capacity", "Solve weights whose dual cells have prescribed areas (Newton on C, Eq. 16)", [](CLI::App& sub) {
      auto args = std::make_shared<CapacityArgs>();
      sub.add_option("MESH", args->mesh, "triangle mesh (OBJ, OFF, PLY, STL)")->required();
      sub.add_option("--targets", args->targets, "CSV id,target_dual_area, summing to the mesh area")->required();
      sub.add_option("-o,--output", args->out, "output folder")->required();
      sub.add_option("--max-iterations", args->max_iterations, "Newton iteration limit")->check(CLI::PositiveNumber);
      sub.add_flag("--no-dual-metric", args->no_dual_metric,
                   "let the line search leave the dual metric polytope (Eq. 8)");
      sub.footer(
          "Exit codes: 0 the targets were met; 2 Newton did not meet them (iteration limit or stalled line search):\n"
          "the best iterate is written with \"converged\": false and the reason on stderr; 1 bad input or an\n"
          "unwritable output folder: nothing is written. The four files are replaced all or nothing.");
      return [args]() {
        const ff::TriMesh mesh = ff::loadMesh(args->mesh);
        const ff::WeightedTriangulation wt(mesh);
        const Eigen::VectorXd targets = ff::readVertexValues(args->targets, "target_dual_area", wt.numVertices());
        if (targets.minCoeff() <= 0)
          std::printf("note: some targets are not positive; Theorem 13 guarantees a solution only for positive "
                      "dual cell areas\n");
        ff::CapacityOptions options;
        options.max_iterations = args->max_iterations;
        options.enforce_dual_metric = !args->no_dual_metric;
        auto progress = [](const ff::NewtonIterate& it) {
          std::printf("  newton %2d  area error %.3e  step %.3g\n", it.iteration, it.gradient_norm, it.step);
          std::fflush(stdout);
          return true;
        };
        ff::CapacityResult r = ff::solveCapacityWeights(wt, targets, {}, {}, options, progress);
        bool left_dual_metric = false;
        if (!r.converged && r.status == ff::NewtonStatus::LineSearchStalled && options.enforce_dual_metric) {
          // The targets may belong to weights outside Eq. 8 (C is then not convex there): go on
          // from the best iterate without the domain restriction, and say so.
          std::printf("  the dual metric condition (Eq. 8) blocks the solve; continuing outside it\n");
          options.enforce_dual_metric = false;
          const int first_iterations = r.iterations;
          const double first_seconds = r.seconds;
          r = ff::solveCapacityWeights(wt, targets, {}, r.weights, options, progress);
          r.iterations += first_iterations;
          r.seconds += first_seconds;
          left_dual_metric = true;
        }
        ff::prepareOutputFolder(args->out);
        ff::AtomicFileSet files;  // the three operator files and report.json, all or nothing
        ff::writeOperatorFiles(files, args->out, wt, r.weights);
        nlohmann::json report = {{"iterations", r.iterations},
                                 {"converged", r.converged},
                                 {"status", ff::toString(r.status)},
                                 {"message", r.message},
                                 {"max_abs_area_error", r.max_abs_area_error},
                                 {"max_rel_area_error", r.max_rel_area_error},
                                 {"dual_metric_margin", wt.dualMetricMargin(r.weights)},
                                 {"left_dual_metric", left_dual_metric},
                                 {"vertices", wt.numVertices()},
                                 {"seconds", r.seconds}};
        files.write(args->out + "/report.json", [&](const std::string& path) {
          ff::writeFileAtomically(path, [&](std::ostream& o) { o << report.dump(2) << "\n"; });
        });
        files.commit();
        std::printf("capacity: %s in %d iterations, max |a* - target| = %.3e, %.3f s -> %s\n",
                    r.converged ? "converged" : "NOT converged", r.iterations, r.max_abs_area_error, r.seconds,
                    args->out.c_str());
        if (!r.converged) {
          std::fprintf(stderr, "formfind capacity: %s (capacity error %.3g; best iterate written, \"converged\": false)%s\n",
                       r.message.c_str(), r.max_rel_area_error,
                       r.status == ff::NewtonStatus::MaxIterations ? "; raise --max-iterations" : "");
          return 2;
        }
        return 0;
      };
    });

}  // namespace
