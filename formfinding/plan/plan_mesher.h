#pragma once
// Meshing a plan outline (outline.h) into a planar triangle mesh: CGAL's constrained Delaunay
// triangulation refined by Delaunay_mesher_2 (Ruppert / Shewchuk refinement) with
// Delaunay_mesh_size_criteria_2: minimum angle bound (default 25 degrees) and longest edge
// <= max_edge. Holes are excluded by seeds; only faces inside the domain are kept.
//
// By default the interior is first seeded with a triangular lattice (see PlanMeshOptions).
//
// Output: vertices with z = 0 (outline vertices first, in outline order: outer, holes, points;
// then Steiner points),
// faces counter-clockwise seen from +z. The mesher may violate the angle bound only next to input
// corners sharper than about 60 degrees (CGAL's cluster handling ensures termination there): the
// achieved minimum angle is reported.
//
// Failure behaviour: an invalid outline throws validateOutline's ff::Error; a size bound that
// would give more than options.max_vertices vertices throws ff::Error with the estimate and the
// smallest max_edge that fits, before any work.
#include "formfinding/mesh/mesh.h"
#include "formfinding/plan/outline.h"

namespace ff {

struct PlanMeshOptions {
  double max_edge = 0;           // upper bound on every edge length (plan units), > 0
  double min_angle_deg = 25;     // angle bound, in (0, 30]; > 30 may not terminate
  long max_vertices = 5'000'000; // refuse size bounds that would exceed this (estimate)
  // Seed the interior with a triangular lattice of spacing lattice_spacing * max_edge before
  // refining (much faster for large meshes; interior triangles equilateral, the mesher grades the
  // boundary band). Off: pure Delaunay refinement from the outline (edges ~0.7 max_edge, graded).
  bool lattice_seed = true;
  double lattice_spacing = 0.9;
  void validate() const;         // throws ff::Error for a bound out of range
};

struct PlanMeshResult {
  TriMesh mesh;
  double min_angle_deg = 0;     // smallest triangle angle achieved
  double max_edge_length = 0;   // longest edge achieved
  double area = 0;              // mesh area (= outlineArea up to rounding)
};

PlanMeshResult meshPlan(const Outline& outline, const PlanMeshOptions& options);

// Smallest interior angle over all faces (degrees) and longest edge of a planar mesh.
double minAngleDegrees(const TriMesh& mesh);
double maxEdgeLength(const TriMesh& mesh);

}  // namespace ff
