#pragma once
// The files of a block cut (block_cut.h), written into one folder all or nothing (formfind
// blocks -o OUT, the GUI's export):
//   blocks.step   one named solid "block_<k>" per block in an assembly "blocks" (block_step.h)
//   blocks.dxf    outlines as closed 3D POLYLINEs: layer BLOCK_TOP (each block's outline on the
//                 upper surface), BLOCK_BOTTOM (on the lower surface), SUPPORT_CUT (each
//                 springer's bearing face, in its support plane)
//   blocks.obj    every block's faces as planar polygons (outward), one object "o block_<k>" per
//                 block, so each face carries its block id; vertices shared between blocks
//   blocks.ply    the same faces (ASCII), with the face properties block (int) and kind
//                 (0 top, 1 bottom, 2 joint, 3 side, 4 cut)
//   blocks.csv    block,vertex,volume,mass,top_area,max_joint_angle_deg: one row per block
//                 (block = index in the files above, vertex = its mesh vertex; mass = density x
//                 volume; angle in degrees, 0 for a block without joints)
//   report.json   the figures of the cut (blockReport)
// Numbers are written with 17 significant digits (they read back exactly). Lengths are the
// result's; `unit` is only stated in the STEP and DXF files.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ff {

struct BlockCut;
struct BlockOptions;

// Where a cut came from, for its report.
struct BlockSource {
  std::string dir;        // the result folder
  bool converged = true;  // its report.json's "converged"
  std::string unit = "m";
  double seconds = 0;     // time to cut and write
};

// "blocks.step", "blocks.dxf", "blocks.obj", "blocks.ply", "blocks.csv", "report.json".
std::vector<std::string> blockFileNames();

// report.json: {"source", "surface", "source_converged", "cells", "unit", "thickness": {"min",
// "max"[, "file"]}, "friction_deg", "density", "blocks", "springers", "joints" (with a member),
// "joints_without_member" (voussoirs.h),
// "joint_angle_deg": {"max", "p95", "over_friction"}, "volume": {"blocks", "cut_at_supports",
// "shell_solid", "relative_difference" = |blocks + cut_at_supports - shell_solid| / shell_solid},
// "mass", "free_blocks_below_support", "files", "seconds"}.
nlohmann::json blockReport(const BlockCut& cut, const BlockOptions& options, const BlockSource& source);

// Writes the six files into dir (created if missing; not the result folder source.dir itself). The
// STEP writer checks every solid first (BRepCheck). Throws ff::Error (one line) on any failure; then
// no file is left in dir (an earlier cut's files are kept as they were) and a folder this call
// created is removed again.
void writeBlockFolder(const std::string& dir, const BlockCut& cut, const BlockOptions& options, BlockSource source);

}  // namespace ff
