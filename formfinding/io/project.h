#pragma once
// A form-finding project file (JSON) and the ShellProblem it describes.
//
//   {
//     "name": "dome", "description": "...",                  optional strings
//     "plan": "plan.obj",                                      a planar mesh (OBJ/OFF/PLY/STL), or
//     "plan": {"outline": "outline.json" | "x.dxf", "max_edge": 0.5},   meshed at load time
//     "supports": "boundary",                                  default; see supports.h for
//                 {"vertices": [ids], "heights": {"id": z}}    pinned vertices (heights default 0)
//                 {"boundary": true, "vertices": [...], ...}   boundary plus pillars
//                 {"boundary": true, "points": [[x, y, z]]}    pillars by position (snapped)
//                 {"boundary": "outer"}, {"corners": true}     outer loop only / the corners; every
//                                                              boundary vertex not named is free
//                 {"segments": [0, 2], "holes": [0]}           outline plans: outer segments k (point k
//                                                              to k + 1) and holes supported whole
//     "loads": {                                               default {"uniform": 1}
//        "uniform": q,                                         force per plan area, or
//        "image": "map.png", "min": a, "max": b,               PNG load map (load_map.h), or
//        "image": {"path": "map.png", "min": a, "max": b},     the same, nested
//        "csv": "loads.csv",                                   vertex loads "id,load" (force)
//        "point_loads": [{"vertex": i, "load": p}],            optional, added to the above
//        "self_weight": {"density": rho, "thickness": t}       optional, force / length^3, length
//     },
//     "H": 1.2 | "auto",                                       default "auto" (DESIGN.md)
//     "rise": 2.0,                                             optional target max height
//     "method": "newton" | "ipopt" | "flips",                  default "newton"
//     "ipopt_dual_metric": false,                              Eq. 8 as Ipopt constraints
//     "max_iterations": 300,                                   optional limit of each weight solve
//                                                              (Newton on C, Ipopt; default 100 / 1000)
//     "free_edges": {"sag": 0.1},                              optional: every free edge between two
//                                                              supports arches inward by sag x chord
//                                                              (0 < sag < 0.5); outline plans are meshed
//                                                              on the arched outline, mesh plans are
//                                                              deformed harmonically (shell/free_edge_arching.h)
//     "units": "m" | "mm" | "cm" | "ft" | "in",                default "m": the plan's length unit
//     "packing": {...},  "export": [...]                       passed through untouched
//   }
// Relative paths are relative to the project file's folder. Units only label lengths (exports,
// GUI); nothing is rescaled: loads are in force per plan unit^2, H in 1/plan unit.
//
// Failure behaviour: every problem is an ff::Error with one line naming the JSON path:
// unknown keys ("unknown key \"loads.unifrom\" in project.json; known keys: ..."), wrong types
// ("loads.image.min must be a number"), bad values (negative loads, H <= 0, unknown method),
// malformed JSON (file, line and column), missing files.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formfinding/shell/load_map.h"
#include "formfinding/shell/shell_problem.h"
#include "formfinding/shell/supports.h"

namespace ff {

struct PlanSpec {
  std::string mesh_path;      // resolved path of a plan mesh; empty when an outline is given
  std::string outline_path;   // resolved path of an outline (.json or .dxf); empty otherwise
  double max_edge = 0;        // outline meshing size bound (plan units), > 0 with an outline
  bool isOutline() const { return !outline_path.empty(); }
};

struct Project {
  std::string path;           // the project file (empty if parsed from memory)
  std::string base_dir;       // folder relative paths were resolved against
  std::string name, description;
  PlanSpec plan;
  SupportSpec supports;
  LoadSpec loads;
  SelfWeight self_weight;     // loads.self_weight
  std::optional<double> H;    // nullopt = "auto"
  std::optional<double> rise;
  CompressionMethod method = CompressionMethod::Newton;
  bool ipopt_dual_metric = false;
  std::optional<int> max_iterations;  // nullopt = the solver defaults
  std::optional<double> free_edge_sag;  // "free_edges": {"sag": s}: arch the free edges (issue 14)
  std::string units = "m";
  nlohmann::json packing = nlohmann::json::object();  // pass-through for sphere packing
  nlohmann::json exports = nlohmann::json::array();   // the "export" section, pass-through
  nlohmann::json raw;         // the JSON exactly as parsed (paths as written)
};

// Reads and parses a project file; paths are resolved against its folder.
Project loadProject(const std::string& path);
// Parses a project JSON; relative paths are resolved against base_dir (absolute paths are kept).
Project parseProject(const nlohmann::json& json, const std::string& base_dir);
// The project as JSON, paths written relative to `base_dir` (default: project.base_dir), every
// key with its value (defaults included). parseProject(toJson(p), p.base_dir) gives p back.
nlohmann::json toJson(const Project& project, const std::string& base_dir = "");
// Writes toJson(project, folder of path) atomically, pretty-printed (relative paths re-based on
// the new folder).
void saveProject(const Project& project, const std::string& path);

// Metres per plan unit for "m", "mm", "cm", "ft", "in"; throws ff::Error otherwise.
double metresPerUnit(const std::string& units);

// Loads (or meshes) the plan, checks it is planar and its faces are ccw seen from +z (a plan
// whose faces are all clockwise is re-oriented: faces (i,j,k) -> (i,k,j), vertex order kept; a
// plan that folds over itself is refused), computes the vertex loads (without self weight),
// resolves the supports. Refuses a non-planar plan: "plan is not planar: z ranges from a to b; a
// plan must have all z equal" (z equal up to 1e-12 of the plan's size counts as planar and is
// made exactly equal). Refuses a plan with no load at all.
ShellProblem buildShellProblem(const Project& project);
// The plan mesh alone (loaded or meshed, checked and oriented as above). An outline is meshed
// with extra_points (and its own "points") as vertices: buildShellProblem passes the supports'
// "points", so pillars given by position sit exactly on a vertex.
TriMesh loadPlan(const PlanSpec& plan, const std::vector<Eigen::Vector2d>& extra_points = {});

// Deep merge of project keys, for studies: objects merge key by key (recursively), any other
// value replaces the base's, null deletes the key (RFC 7386 merge patch). One exception: in
// "loads", setting one intensity source ("uniform", "image", "csv") removes the others (and
// "min"/"max") from the base, so a load case can switch from a load map to a uniform load.
// The result is not validated: parse it with parseProject.
void applyOverrides(nlohmann::json& base, const nlohmann::json& overrides);

}  // namespace ff
