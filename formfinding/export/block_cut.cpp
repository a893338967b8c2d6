#include "formfinding/export/block_cut.h"

#include <cmath>
#include <filesystem>

#include "formfinding/base/csv.h"
#include "formfinding/base/error.h"
#include "formfinding/base/format_number.h"
#include "formfinding/io/result_folder_reader.h"
#include "formfinding/mesh/mesh_io.h"

namespace ff {

void BlockOptions::validate() const {
  if (thickness_csv.empty() && (!(thickness > 0) || !std::isfinite(thickness)))
    throw Error("--thickness " + formatNumber(thickness) + ": the thickness must be a positive number");
  if (!(friction_deg > 0 && friction_deg < 90))
    throw Error("--friction-deg " + formatNumber(friction_deg) + ": the friction angle must lie between 0 and 90 degrees");
  if (!(density > 0) || !std::isfinite(density))
    throw Error("--density " + formatNumber(density) + ": the density must be a positive number");
}

BlockCells parseBlockCells(const std::string& name) {
  if (name == "dual") return BlockCells::Dual;
  if (name == "packing") return BlockCells::Packing;
  throw Error("--cells " + name + ": use dual (the force diagram's cells) or packing (the incircle-tangent cells)");
}

namespace {

// The packed shell: the folder's own shell for a packing folder, else packed.obj beside the solve.
TriangleSoup packedSurface(const ResultFolder& r, std::string& file) {
  if (!r.has_spheres)
    throw Error(r.dir + " holds no packing (spheres.csv and packed.obj): run formfind pack on it first, or use --cells dual");
  if (!r.has_solve_data) {
    file = r.shell_file;
    return {r.positions, r.faces};
  }
  file = (std::filesystem::path(r.dir) / "packed.obj").string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw Error(r.dir + " has spheres.csv but no packed.obj: run formfind pack again");
  TriangleSoup soup = readTriangleSoup(file);
  if (soup.V.rows() != r.positions.rows() || soup.F != r.faces)
    throw Error(file + " is not a packing of " + r.shell_file + " (other vertices or faces): run formfind pack again");
  return soup;
}

// A member in tension (negative dual length in edges.csv, an edge with a free endpoint) means
// overlapping cells: refused naming the edge. Edges between two supports carry no force.
void requireCompression(const ResultFolder& r) {
  const double eps = dualCellTolerance(r.positions);
  const auto free_edges = r.report.find("free_edges");
  const bool chains = free_edges != r.report.end() && free_edges->is_array() && !free_edges->empty();
  for (Eigen::Index e = 0; e < r.edges.rows(); ++e) {
    const int i = r.edges(e, 0), j = r.edges(e, 1);
    if (r.dual_lengths[e] < -eps && !(r.support[i] && r.support[j]))
      throw Error("edge " + std::to_string(i) + "-" + std::to_string(j) + " has a negative dual length (" +
                  formatNumber(r.dual_lengths[e]) +
                  ", a tension member): the dual cells of its two vertices overlap, so the shell cannot be cut "
                  "along its force diagram; " +
                  (chains ? "a shell with free edges is solved by method newton only, which keeps it: change the "
                            "plan, the supports or the loads"
                          : "solve with method flips or ipopt (compression-only)"));
  }
}

}  // namespace

BlockCut cutIntoBlocks(const ResultFolder& result, const BlockOptions& options) {
  options.validate();
  BlockCut cut;
  VoussoirInput input;
  BlockCellSubdivision cells;
  if (options.cells == BlockCells::Dual) {
    if (!result.has_solve_data)
      throw Error(result.dir + " is a packing folder: it has no force diagram (weights) to cut along; use --cells packing");
    requireCompression(result);
    input.X = result.positions;
    input.F = result.faces;
    cut.surface_file = result.shell_file;
  } else {
    TriangleSoup soup = packedSurface(result, cut.surface_file);
    input.X = std::move(soup.V);
    input.F = std::move(soup.F);
  }
  if (result.has_solve_data) input.support = result.support;
  const int n = static_cast<int>(input.X.rows());
  if (options.thickness_csv.empty()) {
    cut.thickness = Eigen::VectorXd::Constant(n, options.thickness);
  } else {
    cut.thickness = readVertexValues(options.thickness_csv, "thickness", n);
    for (int i = 0; i < n; ++i)
      if (!(cut.thickness[i] > 0))
        throw Error(options.thickness_csv + ": the thickness of vertex " + std::to_string(i) + " is " +
                    formatNumber(cut.thickness[i]) + "; it must be positive");
  }
  input.thickness = cut.thickness;
  cells = options.cells == BlockCells::Dual ? dualBlockCells(input.X, input.F, result.weights)
                                            : packingBlockCells(input.X, input.F, result.sphere_radius);
  cut.blocks = buildVoussoirs(cells, input);
  cut.joints = summarizeJointAngles(cut.blocks, options.friction_deg);
  return cut;
}

}  // namespace ff
