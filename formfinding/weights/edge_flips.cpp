#include "formfinding/weights/edge_flips.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <deque>
#include <sstream>

#include "formfinding/base/error.h"
#include "formfinding/base/stopwatch.h"
#include "formfinding/mesh/mesh_geometry.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/weights/capacity_stages.h"
#include "formfinding/weights/space_capacity.h"
#include "formfinding/weights/tension_rule.h"

namespace ff {

void EdgeFlipOptions::validate() const {
  capacity.validate();
  if (max_rounds < 1) throw Error("edge flips: max_rounds must be at least 1");
}

namespace {

double cotAt(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& r) {
  const Eigen::Vector3d u = q - p, v = r - p;
  return u.dot(v) / u.cross(v).norm();
}

// h of edge ab in triangle abc (Eq. 3), positive towards c.
double faceHeight(const TriMesh& mesh, OpenMesh::HalfedgeHandle h, const Eigen::VectorXd& w) {
  const auto va = mesh.from_vertex_handle(h), vb = mesh.to_vertex_handle(h);
  const auto vc = mesh.to_vertex_handle(mesh.next_halfedge_handle(h));
  const Eigen::Vector3d a = toEigen(mesh.point(va)), b = toEigen(mesh.point(vb)), c = toEigen(mesh.point(vc));
  const double l = (b - a).norm();
  const double wa = w[va.idx()], wb = w[vb.idx()], wc = w[vc.idx()];
  return 0.5 * l * cotAt(c, a, b) + (cotAt(a, b, c) * (wb - wc) + cotAt(b, c, a) * (wa - wc)) / (2 * l);
}

double meanEdgeLength(const TriMesh& mesh) {
  double sum = 0;
  for (auto e : mesh.edges()) sum += mesh.calc_edge_length(e);
  return mesh.n_edges() ? sum / mesh.n_edges() : 1.0;
}

double orient(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& r, const Eigen::Vector3d& n) {
  return triangleNormal(p, q, r).dot(n);
}

// A flip of interior edge e is valid when the quad a c b d is strictly convex (both new triangles
// keep a fair area and the orientation) and the edge c d does not exist yet.
bool flipIsValid(const TriMesh& mesh, OpenMesh::EdgeHandle e) {
  if (mesh.is_boundary(e) || !mesh.is_flip_ok(e)) return false;
  const auto h0 = mesh.halfedge_handle(e, 0), h1 = mesh.halfedge_handle(e, 1);
  const Eigen::Vector3d a = toEigen(mesh.point(mesh.from_vertex_handle(h0)));
  const Eigen::Vector3d b = toEigen(mesh.point(mesh.to_vertex_handle(h0)));
  const Eigen::Vector3d c = toEigen(mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h0))));
  const Eigen::Vector3d d = toEigen(mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h1))));
  const Eigen::Vector3d n = unitTriangleNormal(a, b, c);  // face a b c is counter-clockwise about n
  // New faces: c d b... orientation of (d, c, a)? Faces after flip: (c, a, d) and (d, b, c).
  const double scale = (c - d).squaredNorm() + (a - b).squaredNorm();
  const double o1 = orient(c, a, d, n), o2 = orient(d, b, c, n);
  return o1 > 1e-10 * scale && o2 > 1e-10 * scale;
}

}  // namespace

double edgeDualLength(const TriMesh& mesh, OpenMesh::EdgeHandle e, const Eigen::VectorXd& w) {
  double ls = 0;
  for (int s = 0; s < 2; ++s) {
    const auto h = mesh.halfedge_handle(e, s);
    if (!mesh.is_boundary(h)) ls += faceHeight(mesh, h, w);
  }
  return ls;
}

int flipNegativeEdges(TriMesh& mesh, const Eigen::VectorXd& w) {
  const double tol = tensionAllowance(meanEdgeLength(mesh));
  std::deque<OpenMesh::EdgeHandle> queue;
  std::vector<char> queued(mesh.n_edges(), 0);
  for (auto e : mesh.edges())
    if (!mesh.is_boundary(e) && isNegativeDualLength(edgeDualLength(mesh, e, w), tol)) {
      queue.push_back(e);
      queued[e.idx()] = 1;
    }
  int flips = 0;
  const long max_flips = 50L * static_cast<long>(mesh.n_edges()) + 100;  // Lawson terminates; guard anyway
  while (!queue.empty() && flips < max_flips) {
    const auto e = queue.front();
    queue.pop_front();
    queued[e.idx()] = 0;
    if (edgeDualLength(mesh, e, w) >= -tol || !flipIsValid(mesh, e)) continue;
    mesh.flip(e);
    ++flips;
    // The four edges of the quad may have turned negative.
    for (int s = 0; s < 2; ++s) {
      const auto h = mesh.halfedge_handle(e, s);
      for (auto hh : {mesh.next_halfedge_handle(h), mesh.prev_halfedge_handle(h)}) {
        const auto ee = mesh.edge_handle(hh);
        if (!queued[ee.idx()] && !mesh.is_boundary(ee) && isNegativeDualLength(edgeDualLength(mesh, ee, w), tol)) {
          queue.push_back(ee);
          queued[ee.idx()] = 1;
        }
      }
    }
  }
  return flips;
}

namespace {

// Newton on C over the free weights, or over the closure's space when the plan has free chains.
CapacityResult flipRoundNewton(const WeightedTriangulation& wt, const Eigen::VectorXd& targets,
                               const std::vector<bool>& fixed, const ChainClosure* closure, const Eigen::VectorXd& w0,
                               const CapacityOptions& options) {
  if (closure && closure->hasChains())
    return solveCapacityInSpace(wt, targets, closure->space, closure->space.coordinates(w0), options);
  return solveCapacityWeights(wt, targets, fixed, w0, options);
}

}  // namespace

EdgeFlipResult solveWithEdgeFlips(const TriMesh& plan, const Eigen::VectorXd& targets, const std::vector<bool>& fixed,
                                  const Eigen::VectorXd& initial, const EdgeFlipOptions& options,
                                  const EdgeFlipCallback& progress, const ChainClosure* closure) {
  options.validate();
  const Stopwatch stopwatch;
  const int nv = static_cast<int>(plan.n_vertices());
  if (targets.size() != nv || static_cast<int>(fixed.size()) != nv)
    throw Error("edge flips: targets and fixed flags need one entry per vertex (" + std::to_string(nv) + ")");
  EdgeFlipResult result;
  result.mesh = plan;
  result.weights = initial.size() ? initial : Eigen::VectorXd::Zero(nv);
  const double tol = tensionAllowance(meanEdgeLength(plan));

  for (int round = 1; round <= options.max_rounds; ++round) {
    result.rounds = round;
    const WeightedTriangulation wt(result.mesh);
    // A flip may leave the previous weights outside Eq. 8 of the new edges: Newton then starts
    // (and stays) outside the convex domain, which it can, as C is smooth there (capacity_stages.h).
    const CapacityNewton newton = [&](const Eigen::VectorXd& start, const CapacityOptions& o) {
      return flipRoundNewton(wt, targets, fixed, closure, start, o);
    };
    result.capacity = solveCapacityAcrossEq8(wt, newton, result.weights, options.capacity).result;
    result.newton_iterations += result.capacity.iterations;
    result.weights = result.capacity.weights;
    result.newton_converged = result.capacity.converged;
    if (!result.capacity.converged) {
      result.message = "Newton on the capacity energy failed in flip round " + std::to_string(round) + ": " +
                       result.capacity.message;
      break;
    }
    Eigen::VectorXd ls = wt.dualLengths(result.weights);
    if (closure && closure->hasChains()) {
      result.closure_lengths = closure->ghost(closure->space.coordinates(result.weights));
      ls += result.closure_lengths;
    }
    result.negative_edges.clear();
    int negative_interior = 0;
    for (int e = 0; e < wt.numEdges(); ++e) {
      if (!isNegativeDualLength(ls[e], tol)) continue;
      const int i = wt.edges()(e, 0), j = wt.edges()(e, 1);
      if (!wt.isBoundaryEdge()[e]) ++negative_interior;
      if (isTensionEdge(ls[e], !fixed[i] || !fixed[j], tol)) result.negative_edges.push_back({i, j});
    }
    if (progress && !progress({round, result.flips, static_cast<int>(result.negative_edges.size()),
                               result.capacity.error})) {
      result.cancelled = true;
      result.message = "cancelled by the user";
      break;
    }
    if (negative_interior == 0 && result.negative_edges.empty()) {
      result.compression_only = true;
      break;
    }
    const int flipped = negative_interior ? flipNegativeEdges(result.mesh, result.weights) : 0;
    result.flips += flipped;
    if (flipped == 0) {
      result.compression_only = result.negative_edges.empty();
      if (!result.compression_only) {
        std::ostringstream msg;
        msg << result.negative_edges.size() << " edge(s) keep a negative dual length and cannot be flipped "
            << "(boundary edges or non-convex quads):";
        for (size_t k = 0; k < std::min<size_t>(result.negative_edges.size(), 10); ++k)
          msg << " " << result.negative_edges[k][0] << "-" << result.negative_edges[k][1];
        if (result.negative_edges.size() > 10) msg << " ...";
        msg << "; refine the plan near them or make their vertices supports";
        result.message = msg.str();
      }
      break;
    }
    if (round == options.max_rounds) {
      result.message = "edge flips: " + std::to_string(result.negative_edges.size()) +
                       " negative edge(s) left after " + std::to_string(round) + " rounds";
      // a final Newton was not run on the last flips: the weights belong to the previous mesh
      const WeightedTriangulation wt_last(result.mesh);
      CapacityOptions c2 = options.capacity;
      c2.enforce_dual_metric = false;
      result.capacity = flipRoundNewton(wt_last, targets, fixed, closure, result.weights, c2);
      result.weights = result.capacity.weights;
      if (closure && closure->hasChains())
        result.closure_lengths = closure->ghost(closure->space.coordinates(result.weights));
      result.newton_converged = result.capacity.converged;
    }
  }
  if (result.compression_only && result.message.empty())
    result.message = "no negative dual length left after " + std::to_string(result.flips) + " flips in " +
                     std::to_string(result.rounds) + " round(s)";
  result.seconds = stopwatch.seconds();
  return result;
}

}  // namespace ff
