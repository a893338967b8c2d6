#include "gui/solve_outcome.h"

#include "formfinding/io/result_folder.h"
#include "formfinding/io/result_force_diagram.h"
#include "formfinding/mesh/mesh.h"

namespace ffgui {

ff::ResultFolder resultFolderOf(const ff::SelfSupportingResult& result) {
  ff::ResultFolder r;
  r.shell = result.shell;
  r.positions = ff::vertexMatrix(result.shell);
  r.faces = result.faces;
  r.heights = r.positions.col(2);
  r.has_solve_data = true;
  r.support = result.support;
  r.weights = result.weights;
  r.loads = result.loads;
  r.targets = result.targets;
  r.dual_areas = result.dual_areas;
  r.reactions = result.reactions;
  r.edges = result.edges;
  r.dual_lengths = result.dual_lengths;
  r.stars = result.stars;
  r.force_densities = result.force_densities;
  r.axial_forces = result.axial_forces;
  r.report = ff::solveReport(result);
  r.converged = result.converged;
  return r;
}

ForceDiagram computeForceDiagram(const ff::ResultFolder& result) {
  ForceDiagram diagram;
  if (!result.has_solve_data || result.numFaces() == 0) return diagram;
  const ff::ResultForceDiagram d = ff::resultForceDiagram(result);
  const Eigen::Index E = d.from.rows();
  diagram.segments.reserve(E);
  diagram.negative.reserve(E);
  for (Eigen::Index e = 0; e < E; ++e) {
    diagram.segments.emplace_back(QPointF(d.from(e, 0), d.from(e, 1)), QPointF(d.to(e, 0), d.to(e, 1)));
    diagram.negative.push_back(d.tension[e]);
  }
  diagram.negative_count = d.tension_count;
  diagram.chain = d.chain;
  diagram.chain_tension.assign(d.free_edges.size(), 0);
  for (Eigen::Index e = 0; e < E; ++e)
    if (diagram.chain[e] >= 0 && diagram.negative[e]) ++diagram.chain_tension[diagram.chain[e]];
  for (const ff::FreeEdgeFigures& f : d.free_edges) diagram.dual_points.emplace_back(f.dual_point.x(), f.dual_point.y());
  return diagram;
}

}  // namespace ffgui
