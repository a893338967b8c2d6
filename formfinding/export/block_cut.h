#pragma once
// Cutting a result folder's shell into masonry blocks (issue 17): the entry point of `formfind
// blocks` and the GUI. Reads what the cells need from the folder (result_folder_reader.h),
// builds the cells (block_cells.h) and the blocks (voussoirs.h).
//
//   --cells dual     a solve folder (shell.obj with its weights in vertices.csv): the power cells
//                    of the force diagram on the shell; supports get springer blocks.
//   --cells packing  a folder with a packing (spheres.csv and packed.obj: a packing folder, or a
//                    solve folder with its packing beside it): the incircle-tangent cells on the
//                    packed shell (packed.obj); a solve folder's supports get springers.
// The thickness is one number (result length unit) or a CSV file with columns id,thickness (one
// row per vertex, csv.h's readVertexValues). The member forces of the joint angles are along the
// edges of the surface that is cut.
#include <string>

#include <Eigen/Core>

#include "formfinding/export/voussoirs.h"

namespace ff {

struct ResultFolder;

struct BlockOptions {
  BlockCells cells = BlockCells::Dual;
  double thickness = 0;        // > 0: the same at every vertex (ignored when thickness_csv is set)
  std::string thickness_csv;   // per-vertex thickness file
  double friction_deg = 30;    // friction angle of the joints, in (0, 90) degrees
  double density = 1;          // > 0: mass = density * volume (the unit of the density)
  // Throws ff::Error naming the option: a thickness <= 0 or not a number (without a file), a
  // friction angle outside (0, 90), a density <= 0 or not a number.
  void validate() const;
};

// "dual", "packing"; throws ff::Error listing them otherwise.
BlockCells parseBlockCells(const std::string& name);

struct BlockCut {
  Voussoirs blocks;
  Eigen::VectorXd thickness;  // #V, the thickness used at each vertex
  JointAngleSummary joints;   // against options.friction_deg
  std::string surface_file;   // the OBJ of the middle surface that was cut
};

// Throws ff::Error (one line) for options that do not validate, a folder that is not a shell
// (readResultFolder's errors), dual cells on a packing folder (no force diagram) or of a shell with
// a tension member (an edge with a free endpoint whose dual length in edges.csv is negative: the
// cells overlap; names the edge), packing cells on a folder without a packing, a thickness file
// that does not fit the shell, and every error of dualBlockCells / packingBlockCells /
// buildVoussoirs (cells that do not tile, a thickness that makes a block's surfaces cross, naming
// the vertex).
BlockCut cutIntoBlocks(const ResultFolder& result, const BlockOptions& options);

}  // namespace ff
