// formfind operators MESH [--weights FILE] -o DIR: the weighted-triangulation operators of a mesh.
// DIR/laplacian.mtx, vertices.csv, edges.csv are written all or nothing (an earlier result in DIR
// stays whole when a write fails). Exit 0, or 1 with the reason on stderr (nothing written).
#include <iostream>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/atomic_file_set.h"
#include "formfinding/cli/command_registry.h"
#include "formfinding/base/csv.h"
#include "formfinding/mesh/mesh_io.h"
#include "formfinding/io/operator_files.h"

namespace {

struct OperatorsArgs {
  std::string mesh, weights, out;
};

ff::cli::CommandRegistrar registrar(
    "operators", "Write the weighted Laplacian, dual areas and dual lengths of a mesh", [](CLI::App& sub) {
      auto args = std::make_shared<OperatorsArgs>();
      sub.add_option("MESH", args->mesh, "triangle mesh (OBJ, OFF, PLY, STL)")->required();
      sub.add_option("--weights", args->weights, "CSV id,weight (default: every weight 0)");
      sub.add_option("-o,--output", args->out, "output folder")->required();
      return [args]() {
        // Read and check every input before touching the output folder.
        const ff::TriMesh mesh = ff::loadMesh(args->mesh);
        const ff::WeightedTriangulation wt(mesh);
        Eigen::VectorXd w = Eigen::VectorXd::Zero(wt.numVertices());
        if (!args->weights.empty()) w = ff::readVertexValues(args->weights, "weight", wt.numVertices());
        ff::prepareOutputFolder(args->out);
        ff::AtomicFileSet files;
        ff::writeOperatorFiles(files, args->out, wt, w);
        files.commit();
        int worst = -1;
        const double margin = wt.dualMetricMargin(w, &worst);
        std::cout << "operators: " << wt.numVertices() << " vertices, " << wt.numEdges() << " edges, "
                  << wt.numFaces() << " faces -> " << args->out << "\n";
        if (margin < 0)
          std::cout << "note: the weights violate the dual metric condition (Eq. 8) on edge " << wt.edges()(worst, 0)
                    << "-" << wt.edges()(worst, 1) << "; the Laplacian may be indefinite\n";
        return 0;
      };
    });

}  // namespace
