// formfind mesh-plan OUTLINE -o plan.obj --max-edge L: a planar triangle mesh of a polygon with
// holes (outline JSON or DXF), CGAL conforming Delaunay refinement (minimum angle >= 25 degrees).
#include <chrono>
#include <cstdio>
#include <memory>

#include "formfinding/cli/command_registry.h"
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
};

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
      return [args]() {
        const auto t0 = std::chrono::steady_clock::now();
        const ff::Outline outline = ff::readOutline(args->outline);
        ff::PlanMeshOptions options;
        options.max_edge = args->max_edge;
        options.min_angle_deg = args->min_angle;
        options.max_vertices = args->max_vertices;
        options.lattice_seed = !args->no_lattice;
        const ff::PlanMeshResult r = ff::meshPlan(outline, options);
        ff::saveMesh(r.mesh, args->out);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::printf("mesh-plan: %zu vertices, %zu faces, %zu holes, area %.6g (outline %.6g), min angle %.2f deg, "
                    "max edge %.4g (bound %.4g), %.2f s -> %s\n",
                    r.mesh.n_vertices(), r.mesh.n_faces(), outline.holes.size(), r.area, ff::outlineArea(outline),
                    r.min_angle_deg, r.max_edge_length, args->max_edge, seconds, args->out.c_str());
        return 0;
      };
    });

}  // namespace
