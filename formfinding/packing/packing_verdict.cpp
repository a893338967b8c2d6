#include "formfinding/packing/packing_verdict.h"

#include <algorithm>
#include <vector>

#include "formfinding/base/format_number.h"

namespace ff {

int largestClosedGenus(const MeshTopology& t) {
  std::vector<int> v(t.num_components, 0), e(t.num_components, 0), f(t.num_components, 0);
  std::vector<bool> open(t.num_components, false);
  for (int i = 0; i < t.numVertices(); ++i) {
    ++v[t.component[i]];
    if (t.boundary_vertex[i]) open[t.component[i]] = true;
  }
  for (Eigen::Index i = 0; i < t.edges.rows(); ++i) ++e[t.component[t.edges(i, 0)]];
  for (Eigen::Index i = 0; i < t.faces.rows(); ++i) ++f[t.component[t.faces(i, 0)]];
  int genus = 0;
  for (int c = 0; c < t.num_components; ++c)
    if (!open[c]) genus = std::max(genus, (2 - (v[c] - e[c] + f[c])) / 2);
  return genus;
}

namespace {

std::string num(double x) { return formatNumber(x, 3); }

// "failed: ..." of a result with folded faces or slivers.
std::string foldedMessage(const PackingResult& r, const PackingOptions& o, int genus) {
  const bool incircle = o.center == TriangleCenter::Incenter;
  const std::string what = incircle ? "incircle packing" : "well-centring";
  std::string m = "failed: " + std::to_string(r.folded_faces) + " folded faces, minimum angle " + num(r.min_angle_deg) +
                  " deg (tangency_max " + num(r.tangency_max) + "): no embedded " + what +
                  " found for this connectivity from this start";
  if (incircle && genus > 0) m += " (a genus-" + std::to_string(genus) + " surface: one may not exist)";
  if (o.weighting == TriangleWeighting::CurrentArea && o.method == PackingMethod::DeGoes)
    m += " (current-area weighting collapses triangles; try --weighting fixed)";
  return m;
}

std::string notConvergedMessage(const PackingStop& stop, const PackingResult& r, const PackingOptions& o, int pinned,
                                int genus) {
  const bool incircle = o.center == TriangleCenter::Incenter;
  std::string m = "not converged: tangency_max " + num(r.tangency_max) + " > tolerance " + num(o.tolerance) +
                  " after " + std::to_string(r.iterations) + " outer iterations";
  if (!incircle) m = "not converged: energy still changing after " + std::to_string(r.iterations) + " outer iterations";
  if (incircle && pinned > 0)
    m += " with " + std::to_string(pinned) +
         " fixed vertices: an exact packing has about as many conditions as unknowns, so pinning makes "
         "it impossible here; pin fewer vertices or let boundary vertices slide";
  else if (incircle && genus > 0)
    m += ": no embedded packing found for this connectivity on a genus-" + std::to_string(genus) +
         " surface (one may not exist); try another connectivity";
  else
    m += " (" + stop.inner_note + "); try more --iterations or a smoother reference";
  return m;
}

}  // namespace

PackingVerdict packingVerdict(const PackingStop& stop, const PackingResult& r, const PackingOptions& o, int pinned,
                              int genus) {
  PackingVerdict v;
  const bool sliver = r.min_angle_deg < o.sliver_angle_deg;
  if (stop.timed_out) {
    v.status = PackingStatus::TimeLimit;
    v.message = "time limit of " + num(o.max_seconds) + " s reached after " + std::to_string(r.iterations) +
                " outer iterations: tangency_max " + num(r.tangency_max);
  } else if (stop.cancelled) {
    v.status = PackingStatus::Cancelled;
    v.message = "cancelled after " + std::to_string(r.iterations) + " outer iterations";
  } else if (r.folded_faces > 0 || sliver) {
    v.status = PackingStatus::Folded;
    v.message = foldedMessage(r, o, genus);
  } else if (stop.reached) {
    v.status = PackingStatus::Packed;
    v.message = std::string(o.center == TriangleCenter::Incenter ? "incircle packing" : "well-centring") +
                " reached: tangency_max " + num(r.tangency_max) + " after " + std::to_string(r.iterations) +
                " outer iterations";
  } else {
    v.status = PackingStatus::NotConverged;
    v.message = notConvergedMessage(stop, r, o, pinned, genus);
  }
  v.converged = v.status == PackingStatus::Packed;
  return v;
}

}  // namespace ff
