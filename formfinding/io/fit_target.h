#pragma once
// The target surface of `formfind fit` (issue 15): the project's "target" and "fit" sections
// (checked by project.cpp's parseProject, which keeps them in Project::raw) and the target heights
// zbar_i over the plan's vertices.
//
//   "target": {"mesh": "shape.obj"}                   a 3D mesh (OBJ/OFF/PLY/STL, mesh_io.h), projected
//                                                     vertically onto the plan's vertices; quads and
//                                                     other polygons (a modelling program's export)
//                                                     are split into fans (Polygons::Fan)
//             {"image": "h.png", "min": a, "max": b}  a height-field PNG: z = a + (b - a) * grey,
//                                                     sampled like a load map (load_map.h: stretched
//                                                     over the plan's bounding box, bilinear)
//             {"csv": "heights.csv"}                  heights per plan vertex, header "id,z"
//   "fit": {"supports": "fixed" | "free_heights",     default "fixed": the supports keep the project's
//           "plan": "fixed" | "free"}                 heights; "free_heights": they are fitted too (from
//                                                     the target's); "plan": "free" (interior vertices
//                                                     moving horizontally) is reserved
// Paths are relative to the project file's folder.
//
// Vertical projection: for each plan vertex (x, y), the vertical line through it is intersected
// with every target triangle (CGAL AABB tree). No intersection: the vertex is not covered. All
// intersections at one height (within 1e-9 of the target's size: shared edges and corners) give
// zbar; intersections at different heights, or a vertical target triangle along the line, mean
// the target folds over the plan (not a height field).
//
// Failure behaviour: one ff::Error line each: a section of the wrong form (an unknown key, not
// exactly one of mesh / image / csv, min or max on a non-image target, an unknown option value); a target that does not cover the plan (names the
// first uncovered vertices and how many there are), a fold (names the vertex and two heights), a
// target mesh with NaN coordinates or a bad file (the mesh readers' messages), an image target
// without "min" and "max", a CSV without a row for every vertex or with a non-finite height
// (csv.h's readVertexValues), a project without "target".
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "formfinding/mesh/mesh.h"
#include "formfinding/mesh/triangle_soup.h"

namespace ff {

struct TargetSpec {
  enum class Kind { None, Mesh, Image, Csv };
  Kind kind = Kind::None;
  std::string path;          // resolved path of the mesh, image or CSV
  double min = 0, max = 1;   // Image: z = min + (max - min) * grey
};

enum class FitSupports { Fixed, FreeHeights };
enum class FitPlan { Fixed, Free };
const char* toString(FitSupports s);
const char* toString(FitPlan p);

struct FitSettings {
  FitSupports supports = FitSupports::Fixed;
  FitPlan plan = FitPlan::Fixed;
};

// The sections, relative paths resolved against base_dir; and back to JSON, paths relative to
// base_dir (parseTargetSection(targetToJson(t, d), d) gives t back).
TargetSpec parseTargetSection(const nlohmann::json& section, const std::string& base_dir);
FitSettings parseFitSection(const nlohmann::json& section);
nlohmann::json targetToJson(const TargetSpec& target, const std::string& base_dir);
nlohmann::json fitToJson(const FitSettings& fit);

// #V target heights of the plan's vertices (see above). Throws ff::Error as above.
Eigen::VectorXd targetHeights(const TriMesh& plan, const TargetSpec& target);
// The vertical projection alone; `what` names the target in messages (e.g. "target.mesh shape.obj").
Eigen::VectorXd projectVertically(const TriMesh& plan, const TriangleSoup& target, const std::string& what);

}  // namespace ff
