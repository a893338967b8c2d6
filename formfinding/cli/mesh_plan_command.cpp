// formfind mesh-plan OUTLINE -o plan.obj --max-edge L: a planar triangle mesh of a polygon with
// holes (outline JSON or DXF), CGAL conforming Delaunay refinement (minimum angle >= 25 degrees).
// --sag S meshes the outline with its free edges arched (issue 14): the runs between the outline's
// corners bulge inward by S x chord, as a project with "supports": {"corners": true} and
// "free_edges": {"sag": S} meshes it (io/outline_supports.h: outlineToMesh).
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>

#include "formfinding/base/error.h"
#include "formfinding/base/format_number.h"
#include "formfinding/cli/command_registry.h"
#include "formfinding/io/outline_supports.h"
#include "formfinding/mesh/mesh_io.h"
#include "formfinding/plan/outline.h"
#include "formfinding/plan/plan_mesher.h"

namespace {

struct MeshPlanArgs {
  std::string outline, out;
  double max_edge = 0;
  double min_angle = 25;
  long max_vertices = 5'000'000;
  bool no_lattice = false;
  std::optional<double> sag;
};

// The outline to mesh: as read, or with the runs between its corners arched by `sag`.
ff::Outline outlineFor(const ff::Outline& outline, std::optional<double> sag, double max_edge, int* runs) {
  *runs = 0;
  if (!sag) return outline;
  if (!(*sag > 0 && *sag < 0.5))
    throw ff::Error("--sag " + ff::formatNumber(*sag) +
                    " must be in (0, 0.5): the rise of each free edge's arc as a fraction of its chord (0.1 is usual)");
  ff::SupportSpec corners;
  corners.boundary = ff::BoundarySupports::None;
  corners.corners = true;
  ff::OutlineToMesh m = ff::outlineToMesh(outline, corners, sag, max_edge);
  *runs = m.arched.runs;
  if (*runs == 0)
    throw ff::Error("--sag: the outline has no two corners (turns > 30 degrees) with a free edge between them to arch");
  return std::move(m.arched.outline);
}

ff::cli::CommandRegistrar registrar(
    "mesh-plan", "Mesh a plan outline (JSON or DXF polygon with holes) into a planar triangle mesh",
    [](CLI::App& sub) {
      auto args = std::make_shared<MeshPlanArgs>();
      sub.add_option("OUTLINE", args->outline,
                     "outline: JSON {\"outer\": [[x,y],...], \"holes\": [[[x,y],...]]} or DXF with closed polylines")
          ->required();
      sub.add_option("-o,--output", args->out, "output mesh (.obj, .off, .ply, .stl)")->required();
      sub.add_option("--max-edge", args->max_edge, "largest edge length (plan units)")->required();
      sub.add_option("--min-angle", args->min_angle, "minimum angle bound in degrees, at most 30 (default 25)");
      sub.add_flag("--no-lattice", args->no_lattice,
                   "refine from the outline alone (graded, edges ~0.7 max-edge) instead of seeding a lattice");
      sub.add_option("--max-vertices", args->max_vertices, "refuse size bounds that would exceed this many vertices");
      sub.add_option("--sag", args->sag,
                     "arch the free edges: the outline between its corners (turns > 30 degrees) bulges inward by "
                     "SAG x chord, 0 < SAG < 0.5 (as \"free_edges\": {\"sag\": SAG} with supports at the corners)");
      return [args]() {
        const auto t0 = std::chrono::steady_clock::now();
        ff::PlanMeshOptions options;
        options.max_edge = args->max_edge;
        options.min_angle_deg = args->min_angle;
        options.max_vertices = args->max_vertices;
        options.lattice_seed = !args->no_lattice;
        options.validate();
        int runs = 0;
        const ff::Outline outline = outlineFor(ff::readOutline(args->outline), args->sag, args->max_edge, &runs);
        const ff::PlanMeshResult r = ff::meshPlan(outline, options);
        ff::saveMesh(r.mesh, args->out);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::printf("mesh-plan: %zu vertices, %zu faces, %zu holes, area %.6g (outline %.6g), min angle %.2f deg, "
                    "max edge %.4g (bound %.4g)",
                    r.mesh.n_vertices(), r.mesh.n_faces(), outline.holes.size(), r.area, ff::outlineArea(outline),
                    r.min_angle_deg, r.max_edge_length, args->max_edge);
        if (args->sag) std::printf(", %d free edges arched by sag %.4g", runs, *args->sag);
        std::printf(", %.2f s -> %s\n", seconds, args->out.c_str());
        return 0;
      };
    });

}  // namespace
