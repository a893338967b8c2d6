#pragma once
// Writing the result folder of a self-supporting solve (issue 3; read back by
// result_folder_reader.h):
//   DIR/shell.obj     the 3D shell, vertex order = plan order, faces after flips (1-based OBJ)
//   DIR/vertices.csv  id,x,y,z,weight,load,dual_area,target_dual_area,support,reaction_x,reaction_y,reaction_z
//   DIR/edges.csv     i,j,dual_length,star,force_density,axial_force   (one row per shell edge)
//   DIR/report.json   method, H, stress_scale, converged, iterations, flips, ipopt_status,
//                     tension_edges, equilibrium_residual, min_dual_length, capacity_residual,
//                     total_load, total_reaction, max_height, seconds {weights, heights, total},
//                     plus message, failure (why not converged: self_supporting.h),
//                     self_weight_iterations, flip_rounds, vertices, faces, edges,
//                     horizontal_residual, free_edges: one object per free chain (self_supporting.h's
//                     FreeEdgeFigures: vertices (count), closed, supports [first, last] when open,
//                     dual_point [x, y], min_axial_force, max_axial_force, sag between two
//                     distinct supports: > 0 inward, a fraction of the chord); [] when every boundary
//                     vertex is a support.
// A result with converged = false (a weight solver's best iterate) is written the same way.
// Numbers are written with %.17g (round-trip exact). The four files are written all or nothing
// (AtomicFileSet): a failed write leaves an earlier result in DIR whole. Callers write nothing
// when the solve threw (bad input). Throws ff::Error naming the file that could not be written.
#include <string>

#include <nlohmann/json.hpp>

#include "formfinding/shell/self_supporting.h"

namespace ff {

class AtomicFileSet;

// The report.json object of a result (also printed by the CLI and used by studies).
nlohmann::json solveReport(const SelfSupportingResult& result);

// Writes the four files into dir (which must exist; see prepareOutputFolder).
void writeResultFolder(const std::string& dir, const SelfSupportingResult& result);
// Stages the four files in `files` (the caller may add more, e.g. the packing, and commits).
void writeResultFolder(AtomicFileSet& files, const std::string& dir, const SelfSupportingResult& result);

}  // namespace ff
