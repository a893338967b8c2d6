#pragma once
// The files of a packing and of a packing with re-equilibrium (formfind pack, formfind solve with a
// "packing" section, the GUI, Python): the reports' JSON and packed.obj / spheres.csv.
//   packed.obj   the packed mesh (saveMesh: vertex order and faces of the input)
//   spheres.csv  id,x,y,z,radius: one row per vertex of packed.obj, numbers %.17g (round-trip exact,
//                locale-independent: csv.h's CsvWriter)
// Writers throw ff::Error naming the file that could not be written.
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "formfinding/mesh/mesh.h"
#include "formfinding/packing/sphere_packing.h"
#include "formfinding/shell/reequilibrate.h"

namespace ff {

class AtomicFileSet;

// report.json content: the final shell's solveReport at the top level (converged / message = the
// combined result; solve_converged / solve_message = the solve alone), "rounds" (packing and solve
// figures per round), "final" (both at the end; hausdorff = the last packing against the shell it
// packed), "packing" (packingReport of the last packing).
nlohmann::json reequilibrateReport(const ReequilibrateResult& result, const ReequilibrateOptions& options);
// packing report (packing_report.json / report.json of formfind pack, Python's pack()["report"]) of
// one packing result: the options' names as packing_spec.h spells them ("none" for what Schiftner
// does not use), "pinned" = options.fixed_vertices.size(), the result's figures and "history".
nlohmann::json packingReport(const PackingResult& result, const PackingOptions& options);
// Writes spheres.csv to `path` atomically. radii: #V of mesh (throws ff::Error otherwise).
void writeSpheresCsv(const std::string& path, const TriMesh& mesh, const Eigen::VectorXd& radii);
// Stages DIR/packed.obj (mesh) and DIR/spheres.csv in `files` (the caller commits).
void writePackingFiles(AtomicFileSet& files, const std::string& dir, const TriMesh& mesh, const Eigen::VectorXd& radii);
// Writes DIR/packed.obj and DIR/spheres.csv, both or neither.
void writePackingFiles(const std::string& dir, const TriMesh& mesh, const Eigen::VectorXd& radii);

}  // namespace ff
