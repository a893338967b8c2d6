#include "formfinding/io/operator_files.h"

#include <cstdio>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/atomic_file_set.h"
#include "formfinding/base/csv.h"

namespace ff {

void writeOperatorFiles(AtomicFileSet& files, const std::string& dir, const WeightedTriangulation& wt,
                        const Eigen::VectorXd& weights) {
  Eigen::VectorXd dual_lengths, dual_areas;
  wt.dualLengthsAndAreas(weights, dual_lengths, dual_areas);
  const Eigen::VectorXd stars = dual_lengths.cwiseQuotient(wt.edgeLengths());
  const Eigen::SparseMatrix<double> L = wt.laplacian(weights);
  char buf[128];

  files.write(dir + "/laplacian.mtx", [&](const std::string& path) { writeFileAtomically(path, [&](std::ostream& out) {
    out << "%%MatrixMarket matrix coordinate real general\n";
    out << "% weighted Laplacian Delta^w = d0^T star_1 d0 (de Goes et al. 2014), 1-based vertex ids\n";
    out << L.rows() << " " << L.cols() << " " << L.nonZeros() << "\n";
    for (int c = 0; c < L.outerSize(); ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(L, c); it; ++it) {
        std::snprintf(buf, sizeof buf, "%d %d %.17g\n", static_cast<int>(it.row()) + 1, static_cast<int>(it.col()) + 1,
                      it.value());
        out << buf;
      }
  }); });
  files.write(dir + "/vertices.csv", [&](const std::string& path) { writeFileAtomically(path, [&](std::ostream& out) {
    CsvWriter csv(out);
    csv.row("id", "weight", "dual_area");
    for (int v = 0; v < wt.numVertices(); ++v) csv.row(v, weights[v], dual_areas[v]);
  }); });
  files.write(dir + "/edges.csv", [&](const std::string& path) { writeFileAtomically(path, [&](std::ostream& out) {
    CsvWriter csv(out);
    csv.row("i", "j", "dual_length", "star");
    for (int e = 0; e < wt.numEdges(); ++e) csv.row(wt.edges()(e, 0), wt.edges()(e, 1), dual_lengths[e], stars[e]);
  }); });
}

void writeOperatorFiles(const std::string& dir, const WeightedTriangulation& wt, const Eigen::VectorXd& weights) {
  AtomicFileSet files;
  writeOperatorFiles(files, dir, wt, weights);
  files.commit();
}

}  // namespace ff
