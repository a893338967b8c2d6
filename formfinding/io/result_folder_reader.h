#pragma once
// Reading a result folder back for export (and for anything else that consumes results).
//
// A solve folder (issue 3) holds
//   shell.obj     the 3D shell, vertex order = plan order
//   vertices.csv  id,x,y,z,weight,load,dual_area,target_dual_area,support,reaction_x,reaction_y,reaction_z
//   edges.csv     i,j,dual_length,star,force_density,axial_force  (one row per edge of shell.obj)
//   report.json   a JSON object ("converged" is read when present)
// and optionally a packing of that shell beside it: spheres.csv (id,x,y,z,radius, one row per
// vertex) and packed.obj.
// A packing folder (issue 4) holds packed.obj, spheres.csv and report.json only; it is read
// with has_solve_data = false (no loads, forces or reactions).
//
// Consistency is checked, never assumed: every required file must exist and parse; vertices.csv
// must have one row per OBJ vertex with ids 0..#V-1 in order and x,y,z equal to the OBJ's (to
// 1e-9 of the bounding-box diagonal); edges.csv must list every OBJ edge exactly once; support
// is 0 or 1; spheres.csv must have one row per vertex with a positive radius. Any violation
// throws ff::Error naming the folder or file and what to do ("run formfind solve again").
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "formfinding/mesh/mesh.h"

namespace ff {

// The fields a solve folder shares with SelfSupportingResult (self_supporting.h) have its names
// and meanings, so that a folder read back looks like the result it was written from: shell,
// faces, heights, support, weights, loads, targets, dual_areas, reactions, edges, dual_lengths,
// stars, force_densities, axial_forces and converged (the other figures are in `report`).
struct ResultFolder {
  std::string dir;
  std::string shell_file;   // the OBJ the shell came from (shell.obj, or packed.obj in a packing folder)
  TriMesh shell;            // vertex i / face f = line order of the OBJ
  Eigen::MatrixX3d positions;  // #V x 3, the shell's points
  Eigen::MatrixX3i faces;      // #F x 3, ccw, the shell's faces
  Eigen::VectorXd heights;     // #V, z (positions' third column)

  bool has_solve_data = false;  // vertices.csv and edges.csv were read
  // Per vertex (#V), from vertices.csv.
  std::vector<bool> support;       // #V
  Eigen::VectorXd weights;         // #V (0 at supports)
  Eigen::VectorXd loads;           // #V, rho
  Eigen::VectorXd targets;         // #V, target dual areas (rho / H at free vertices, 0 at supports)
  Eigen::VectorXd dual_areas;      // #V, a*(w)
  Eigen::MatrixX3d reactions;      // #V x 3, zero at free vertices
  // Per edges.csv row (#E rows, in file order = the result's edge order).
  Eigen::MatrixX2i edges;          // #E x 2 vertex ids i, j
  Eigen::VectorXd dual_lengths, stars, force_densities, axial_forces;  // #E each

  nlohmann::json report;        // report.json as read
  bool converged = true;        // report["converged"] when present

  bool has_spheres = false;     // spheres.csv was read
  Eigen::MatrixX3d sphere_center;  // #V x 3
  Eigen::VectorXd sphere_radius;   // #V, > 0

  int numVertices() const { return static_cast<int>(positions.rows()); }
  int numFaces() const { return static_cast<int>(faces.rows()); }
};

// Reads DIR as described above. Throws ff::Error when DIR is missing, is neither a solve nor a
// packing folder, or a file is missing, malformed or inconsistent with the others.
ResultFolder readResultFolder(const std::string& dir);
// The same for a result whose files are not (all) in DIR under their names yet, e.g. staged in
// an AtomicFileSet before its commit: locate(name) gives the path to read for "shell.obj",
// "vertices.csv", ... or "" when the result has no such file. Errors name the paths read.
ResultFolder readResultFolder(const std::string& dir, const std::function<std::string(const std::string& name)>& locate);

}  // namespace ff
