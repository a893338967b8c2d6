// formfind capacity MESH --targets FILE -o DIR: weights with prescribed dual cell areas (§5.1).
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "formfinding/atomic_file.h"
#include "formfinding/capacity_weights.h"
#include "formfinding/cli/command_registry.h"
#include "formfinding/csv.h"
#include "formfinding/error.h"
#include "formfinding/mesh_io.h"
#include "formfinding/operator_files.h"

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
      return [args]() {
        const ff::TriMesh mesh = ff::loadMesh(args->mesh);
        const ff::WeightedTriangulation wt(mesh);
        const Eigen::VectorXd targets = ff::readVertexValues(args->targets, "target_dual_area", wt.numVertices());
        for (int v = 0; v < targets.size(); ++v)
          if (!(targets[v] > 0))
            throw ff::Error(args->targets + ": target of vertex " + std::to_string(v) +
                            " is not positive; dual cell areas must be > 0 (Theorem 13)");
        ff::CapacityOptions options;
        options.max_iterations = args->max_iterations;
        options.enforce_dual_metric = !args->no_dual_metric;
        ff::CapacityResult r = ff::solveCapacityWeights(wt, targets, {}, {}, options, [](const ff::NewtonIterate& it) {
          std::printf("  newton %2d  area error %.3e  step %.3g\n", it.iteration, it.gradient_norm, it.step);
          std::fflush(stdout);
          return true;
        });
        ff::prepareOutputFolder(args->out);
        ff::writeOperatorFiles(args->out, wt, r.weights);
        nlohmann::json report = {{"iterations", r.iterations},
                                 {"converged", r.converged},
                                 {"status", ff::toString(r.status)},
                                 {"message", r.message},
                                 {"max_abs_area_error", r.max_abs_area_error},
                                 {"max_rel_area_error", r.max_rel_area_error},
                                 {"dual_metric_margin", wt.dualMetricMargin(r.weights)},
                                 {"vertices", wt.numVertices()},
                                 {"seconds", r.seconds}};
        ff::writeFileAtomically(args->out + "/report.json", [&](std::ostream& o) { o << report.dump(2) << "\n"; });
        std::printf("capacity: %s in %d iterations, max |a* - target| = %.3e, %.3f s -> %s\n",
                    r.converged ? "converged" : "NOT converged", r.iterations, r.max_abs_area_error, r.seconds,
                    args->out.c_str());
        if (!r.converged) {
          std::fprintf(stderr, "formfind capacity: %s\n", r.message.c_str());
          return 2;
        }
        return 0;
      };
    });

}  // namespace
