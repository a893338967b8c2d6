#pragma once
// The files of a packing and of a packing with re-equilibrium (formfind pack, formfind solve with a
// "packing" section, the GUI, Python): the report's JSON and packed.obj / spheres.csv.
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "formfinding/mesh/mesh.h"
#include "formfinding/packing/sphere_packing.h"
#include "formfinding/shell/reequilibrate.h"

namespace ff {

// report.json content: the final shell's solveReport at the top level (converged / message = the
// combined result; solve_converged / solve_message = the solve alone), "rounds" (packing and solve
// figures per round), "final" (both at the end; hausdorff = the last packing against the shell it
// packed), "packing" (packingReport of the last packing).
nlohmann::json reequilibrateReport(const ReequilibrateResult& result, const ReequilibrateOptions& options);
// packing report (packing_report.json / report.json of formfind pack) of one packing result.
nlohmann::json packingReport(const PackingResult& result, const PackingOptions& options);
// Writes DIR/packed.obj (mesh) and DIR/spheres.csv (id,x,y,z,radius) atomically.
void writePackingFiles(const std::string& dir, const TriMesh& mesh, const Eigen::VectorXd& radii);

}  // namespace ff
