#include "formfinding/packing/sphere_packing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "formfinding/base/error.h"
#include "formfinding/base/stopwatch.h"
#include "formfinding/mesh/mesh_geometry.h"
#include "formfinding/packing/face_orientation.h"
#include "formfinding/packing/normal_equations_assembly.h"
#include "formfinding/packing/packing_least_squares.h"
#include "formfinding/packing/packing_residuals.h"
#include "formfinding/packing/packing_verdict.h"
#include "formfinding/packing/surface_projector.h"
#include "formfinding/packing/surface_retraction.h"
#include "formfinding/packing/tangency.h"
#include "solver/lbfgs_minimizer.h"
#include "solver/levenberg_marquardt.h"

namespace ff {

const char* toString(PackingMethod m) { return m == PackingMethod::DeGoes ? "degoes" : "schiftner"; }
const char* toString(InnerSolver s) { return s == InnerSolver::Lbfgs ? "lbfgs" : "gauss-newton"; }
const char* toString(WeightUpdate u) { return u == WeightUpdate::EveryEvaluation ? "every" : "alternate"; }

const char* toString(PackingStatus s) {
  switch (s) {
    case PackingStatus::Packed: return "packed";
    case PackingStatus::Folded: return "folded";
    case PackingStatus::TimeLimit: return "time limit";
    case PackingStatus::Cancelled: return "cancelled";
    case PackingStatus::NotConverged: return "not converged";
  }
  return "unknown";
}

void PackingOptions::validate() const {
  if (max_outer_iterations < 1) throw Error("packing: iterations must be at least 1");
  if (max_inner_iterations < 1) throw Error("packing: inner iterations must be at least 1");
  if (lbfgs_memory < 1) throw Error("packing: L-BFGS memory must be at least 1");
  if (!(tolerance > 0)) throw Error("packing: tolerance must be positive");
  if (!(sliver_angle_deg >= 0 && sliver_angle_deg < 60)) throw Error("packing: sliver angle must be in [0, 60) degrees");
  if (inner_solver == InnerSolver::GaussNewton && weight_update == WeightUpdate::Alternate &&
      method == PackingMethod::DeGoes)
    throw Error("packing: the alternating weight update needs the lbfgs inner solver");
  if (!(max_seconds >= 0)) throw Error("packing: max seconds must be >= 0");
  if (!(max_reference_distance > 0)) throw Error("packing: max reference distance must be positive");
  if (center == TriangleCenter::Barycenter && method != PackingMethod::DeGoes)
    throw Error("packing: well-centring (barycentres) needs the degoes method");
  if (!free_edges.empty() && inner_solver != InnerSolver::GaussNewton)
    throw Error("packing: free edges are packed by the gauss-newton position step, not lbfgs; drop the lbfgs solver");
}

double minimumAngleDeg(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F) { return minimumAngleDegrees(X, F); }

namespace {

// Every vertex of the free edges (supports at their ends included: pins win over them).
std::vector<int> freeEdgeVertices(const std::vector<FreeEdgeChain>& chains) {
  std::vector<int> vertices;
  for (const FreeEdgeChain& c : chains) vertices.insert(vertices.end(), c.vertices.begin(), c.vertices.end());
  return vertices;
}

// A normalised energy (see PackingResult::energy) this small is zero to rounding.
constexpr double kZeroEnergy = 1e-24;

// The mesh's positions; throws ff::Error for a mesh without faces, a non-finite coordinate or an
// unused vertex.
Eigen::MatrixX3d checkedPositions(const TriMesh& mesh) {
  if (mesh.n_faces() == 0) throw Error("the mesh to pack has no faces; give a triangle mesh");
  Eigen::MatrixX3d X = vertexMatrix(mesh);
  for (Eigen::Index v = 0; v < X.rows(); ++v)
    if (!X.row(v).allFinite())
      throw Error("vertex " + std::to_string(v) + " has a non-finite coordinate; fix the mesh");
  for (auto v : mesh.vertices())
    if (mesh.is_isolated(v))
      throw Error("vertex " + std::to_string(v.idx()) + " is used by no face; remove unused vertices");
  return X;
}

// Face areas (#F) at X; throws ff::Error naming a degenerate face.
Eigen::VectorXd checkedFaceAreas(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F) {
  const Eigen::VectorXd areas = faceAreas(X, F);
  if (!(areas.minCoeff() > 0)) {
    Eigen::Index worst;
    areas.minCoeff(&worst);
    throw Error("face " + std::to_string(worst) + " is degenerate (zero area) on the reference; re-mesh it");
  }
  return areas;
}

// How an inner (position) solve ended.
struct InnerRound {
  bool cancelled = false;
  std::string note;          // its own reason for stopping
  Eigen::VectorXd u;         // L-BFGS: the tangential step from the round's start
  bool on_reference = false; // Gauss-Newton: `positions` are on the reference already
  Eigen::MatrixX3d positions;
};

// One packMesh run: the set-up shared by every outer iteration, and the state that moves.
class Packer {
 public:
  Packer(const TriMesh& mesh, const TriMesh& reference, const PackingOptions& options, const PackingProgress& progress);
  PackingResult run();

 private:
  double elapsed() const { return watch_.seconds(); }
  void setUpGaussNewton();
  void extendBeyondFreeBoundary();
  void beginRound();
  InnerRound lbfgsRound(int outer);
  InnerRound gaussNewtonRound(int outer);
  double tangentObjective(const Eigen::VectorXd& u, Eigen::VectorXd& grad);
  bool endRound(int outer, const InnerRound& inner);  // true: stop the outer iterations
  double energyNow();                                  // (re-solves the weights, de Goes)
  Eigen::Vector3d referenceNormalAt(const Eigen::MatrixX3d& P, Eigen::Index f) const;
  PackingResult finish();

  const TriMesh& mesh_;
  const PackingOptions& o_;
  const PackingProgress& progress_;
  const Stopwatch watch_;
  Eigen::MatrixX3d X_;
  const MeshTopology topo_;
  const Eigen::MatrixX3i& F_;
  const int nv_, nf_;
  SurfaceProjector projector_;  // extended beyond free boundary vertices in the constructor
  const SurfaceRetraction retraction_;
  const bool degoes_;
  ReferenceLinearization lin_;  // describes X_ when lin_valid_
  bool lin_valid_ = true;
  double ref_sign_ = 1;
  double h_ = 0, scale_ = 0;
  std::optional<IncircleEnergy> energy_;
  std::optional<OptimalWeights> weight_solver_;
  TangentFrames frames_;      // of the current round, at X_
  Eigen::MatrixX3d face_n0_;  // unit face normals at the round's start (the L-BFGS fold test)
  Eigen::MatrixX3d Xu_, G_;   // L-BFGS evaluation buffers
  Eigen::VectorXd w_;
  int evaluations_ = 0;
  PackingStop stop_;
  double last_tangency_ = -1;
  double last_energy_ = std::numeric_limits<double>::infinity();
  int stall_ = 0;
  bool gauss_newton_ = false;
  PackingUnknowns unknowns_;
  std::optional<FreeEdgeShape> shape_;
  std::optional<PackingResiduals> residuals_;
  std::optional<NormalEquationsAssembly> assembly_;
  std::optional<LevenbergMarquardt> lm_;
  PackingResult result_;
};

Packer::Packer(const TriMesh& mesh, const TriMesh& reference, const PackingOptions& options,
               const PackingProgress& progress)
    : mesh_(mesh),
      o_(options),
      progress_(progress),
      X_(checkedPositions(mesh)),
      topo_(MeshTopology::fromMesh(mesh)),
      F_(topo_.faces),
      nv_(static_cast<int>(X_.rows())),
      nf_(static_cast<int>(F_.rows())),
      projector_(reference),
      retraction_(projector_, vertexFreedoms(topo_.boundary_vertex, options.boundary, options.fixed_vertices,
                                             freeEdgeVertices(options.free_edges))),
      degoes_(options.method == PackingMethod::DeGoes),
      w_(Eigen::VectorXd::Zero(nv_)) {
  // The reference must cover the mesh. The closest points found here are also the initial
  // projection and linearisation.
  Eigen::MatrixX3d X_projected;
  retraction_.start(X_, o_.max_reference_distance, X_projected, lin_);
  // Reference orientation relative to the mesh (for counting folded faces): face normals against
  // the reference normals at their corners' closest points.
  ref_sign_ = referenceOrientation(X_, F_, lin_.normal);
  X_ = X_projected;

  h_ = measureTangency(X_, F_).mean_edge_length;
  extendBeyondFreeBoundary();
  if (!o_.free_edges.empty()) shape_.emplace(o_.free_edges, X_, F_, retraction_.freedoms(), h_);
  const Eigen::VectorXd areas0 = checkedFaceAreas(X_, F_);
  Eigen::VectorXd beta;
  if (o_.weighting == TriangleWeighting::Fixed) beta = areas0;
  if (o_.weighting == TriangleWeighting::Uniform) beta = Eigen::VectorXd::Constant(1, areas0.mean());
  energy_.emplace(topo_, o_.center, o_.weighting, beta);
  weight_solver_.emplace(*energy_);
  scale_ = degoes_ ? 1.0 / (h_ * h_ * areas0.mean()) : 1.0 / (h_ * h_);
  Xu_.resize(nv_, 3);
  G_.resize(nv_, 3);
  gauss_newton_ = o_.inner_solver == InnerSolver::GaussNewton && retraction_.numCoordinates() > 0;
  if (gauss_newton_) setUpGaussNewton();
}

// The skirt beyond the reference boundary near boundary vertices that move on the surface, so
// that they can move outward in its tangent plane (sphere_packing.h).
void Packer::extendBeyondFreeBoundary() {
  constexpr double kReach = 1.5, kWidth = 2.0;  // in mean edge lengths
  std::vector<Eigen::Vector3d> free_boundary;
  for (int v = 0; v < nv_; ++v)
    if (topo_.boundary_vertex[v] && retraction_.freedom(v) == VertexFreedom::Surface)
      free_boundary.push_back(X_.row(v).transpose());
  if (!free_boundary.empty() && projector_.hasBoundary()) projector_.extendNear(free_boundary, kReach * h_, kWidth * h_);
}

// Gauss-Newton unknowns (tangential coordinates, then the de Goes weights), residual blocks (a face
// for de Goes, an interior quad for Schiftner) and the fixed pattern of J^T J.
void Packer::setUpGaussNewton() {
  unknowns_ = packingUnknowns(retraction_, topo_, degoes_);
  residuals_.emplace(topo_, degoes_ ? &*energy_ : nullptr, unknowns_, h_, scale_, shape_ ? &*shape_ : nullptr);
  const PackingResiduals& residuals = *residuals_;
  assembly_.emplace(unknowns_.size, residuals.numBlocks(),
                    [&residuals](int e, int* idx) { return residuals.blockUnknowns(e, idx); });
  lm_.emplace(assembly_->pattern());
}

// Linearises the reference at X (unless the last round left its linearisation there), takes the
// tangent frames, and the fold-test normals.
void Packer::beginRound() {
  if (!lin_valid_) retraction_.linearize(X_, lin_);
  lin_valid_ = false;
  retraction_.frames(lin_, frames_);
  unitFaceNormals(X_, F_, face_n0_);
  weight_solver_->refresh();
  if (degoes_ && o_.weight_update == WeightUpdate::Alternate) w_ = weight_solver_->solve(X_);
}

// The normalised energy at X_ + the tangential step u, and its gradient in u; +inf when a face
// turns by 90 degrees or more in the step or the weights cannot be solved.
double Packer::tangentObjective(const Eigen::VectorXd& u, Eigen::VectorXd& grad) {
  ++evaluations_;
  const double h = h_, scale = scale_;
  retraction_.displace(X_, frames_, u, h, Xu_);
  for (int f = 0; f < nf_; ++f) {
    const Eigen::Vector3d n = faceNormal(Xu_, F_, f);
    if (!(n.dot(face_n0_.row(f).transpose()) > 1e-12 * h * h)) return std::numeric_limits<double>::infinity();
  }
  double e;
  if (degoes_) {
    if (o_.weight_update == WeightUpdate::EveryEvaluation) {
      try {
        w_ = weight_solver_->solve(Xu_);
      } catch (const Error&) {
        return std::numeric_limits<double>::infinity();
      }
    }
    e = energy_->valueAndGradient(Xu_, w_, G_);
  } else {
    e = schiftnerEnergy(topo_, Xu_, &G_);
  }
  for (int v = 0; v < nv_; ++v) {
    const int s = retraction_.firstCoordinate(v);
    if (retraction_.freedom(v) == VertexFreedom::Surface) {
      grad[s] = scale * h * G_.row(v).dot(frames_.t1.row(v));
      grad[s + 1] = scale * h * G_.row(v).dot(frames_.t2.row(v));
    } else if (retraction_.freedom(v) == VertexFreedom::Curve) {
      grad[s] = scale * h * G_.row(v).dot(frames_.t1.row(v));
    }
  }
  return scale * e;
}

// L-BFGS on the energy over the tangential coordinates at X_ (projected by endRound).
InnerRound Packer::lbfgsRound(int outer) {
  LbfgsOptions lo;
  lo.memory = o_.lbfgs_memory;
  lo.max_iterations = o_.max_inner_iterations;
  lo.gradient_tolerance = degoes_ && o_.center == TriangleCenter::Barycenter ? 1e-12 : 1e-4 * o_.tolerance;
  auto lbfgs_progress = [&](int, double best) {
    if (o_.max_seconds > 0 && elapsed() > o_.max_seconds) {
      stop_.timed_out = true;
      return false;
    }
    if (!progress_) return true;
    return progress_(PackingIterate{outer, evaluations_, best, last_tangency_, elapsed(), false});
  };
  const LbfgsResult lr = minimizeLbfgs([this](const Eigen::VectorXd& u, Eigen::VectorXd& g) { return tangentObjective(u, g); },
                                       Eigen::VectorXd::Zero(retraction_.numCoordinates()), lo, lbfgs_progress);
  if (lr.status == LbfgsStatus::NotFinite)
    throw Error("the packing energy is not finite on the start mesh (degenerate triangles); re-mesh the input");
  InnerRound inner;
  inner.cancelled = lr.status == LbfgsStatus::Cancelled;
  inner.note = lr.message;
  inner.u = lr.x;
  return inner;
}

// Levenberg-Marquardt on the residual form over (tangential coordinates, weights) jointly, on the
// reference itself (packing_least_squares.h).
InnerRound Packer::gaussNewtonRound(int outer) {
  const Eigen::VectorXd wv = degoes_ ? weight_solver_->solve(X_) : Eigen::VectorXd::Zero(nv_);
  auto proceed = [this, outer](double value) {
    if (o_.max_seconds > 0 && elapsed() > o_.max_seconds) {
      stop_.timed_out = true;
      return false;
    }
    return !progress_ || progress_(PackingIterate{outer, evaluations_, value, last_tangency_, elapsed(), false});
  };
  PackingLeastSquares problem(retraction_, *residuals_, *assembly_, unknowns_, F_, h_, o_.center, o_.tolerance,
                              evaluations_, proceed);
  NormalEquations current;
  if (!problem.start(X_, frames_, wv, FoldBarrier(X_, F_, frames_.normal, ref_sign_), current))
    throw Error("the packing energy is not finite on the start mesh (degenerate triangles); re-mesh the input");
  LevenbergMarquardtOptions lo;
  lo.max_iterations = o_.max_inner_iterations;
  // Free edges: the first round holds them where they are (anchor rows), later rounds let them move
  // as far as the packing needs (free_edge_shape.h).
  // The anchored round ends at 30 steps or at a step that gains less than 5%.
  constexpr int kAnchoredIterations = 30;
  constexpr double kAnchoredStall = 0.05;
  if (shape_) shape_->setAnchorWeight(outer == 1 ? 1.0 : 0.0);
  if (shape_ && outer == 1) {
    lo.max_iterations = std::min(lo.max_iterations, kAnchoredIterations);
    problem.stopAtDecreaseBelow(kAnchoredStall);
  }
  problem.checkFreeEdges(shape_ ? &*shape_ : nullptr);
  // Normalised residual at which a step can gain nothing (well-centring: S_b is then zero to
  // rounding; incircles: tangency far below the tolerance).
  lo.value_tolerance = o_.center == TriangleCenter::Incenter ? 1e-6 * o_.tolerance * o_.tolerance : kZeroEnergy;
  const LevenbergMarquardtResult r = lm_->minimize(problem, current, lo);
  InnerRound inner;
  inner.cancelled = r.status == LevenbergMarquardtStatus::Stopped && !stop_.timed_out;
  switch (r.status) {
    case LevenbergMarquardtStatus::ValueBelowTolerance: inner.note = "residual below tolerance"; break;
    case LevenbergMarquardtStatus::Solved:
      inner.note = o_.center == TriangleCenter::Incenter ? "tangency below tolerance" : "no further decrease";
      break;
    case LevenbergMarquardtStatus::StepRejected: inner.note = "Gauss-Newton step rejected at every damping"; break;
    case LevenbergMarquardtStatus::MaxIterations:
    case LevenbergMarquardtStatus::NotPositiveDefinite:
    case LevenbergMarquardtStatus::Stopped: inner.note = "Gauss-Newton iteration limit"; break;
  }
  inner.on_reference = true;
  inner.positions = problem.positions();
  // The round's last linearisation is the next round's (the positions do not move in between).
  for (int v = 0; v < nv_; ++v) {
    if (retraction_.freedom(v) == VertexFreedom::Surface) lin_.normal.row(v) = problem.frames().normal.row(v);
    if (retraction_.freedom(v) == VertexFreedom::Curve) lin_.tangent.row(v) = problem.frames().t1.row(v);
  }
  lin_valid_ = true;
  return inner;
}

double Packer::energyNow() {
  if (!degoes_) return scale_ * schiftnerEnergy(topo_, X_, nullptr);
  w_ = weight_solver_->solve(X_);
  return scale_ * energy_->value(X_, w_);
}

bool Packer::endRound(int outer, const InnerRound& inner) {
  Eigen::MatrixX3d Xn;
  double moved = 0;
  if (inner.on_reference) {
    Xn = inner.positions;  // already on the reference
    for (int v = 0; v < nv_; ++v) moved = std::max(moved, (Xn.row(v) - X_.row(v)).norm() / h_);
  } else {
    retraction_.displace(X_, frames_, inner.u, h_, Xn);
    moved = retraction_.numCoordinates() > 0 ? inner.u.cwiseAbs().maxCoeff() : 0.0;
    retraction_.project(Xn);
  }
  X_ = Xn;
  result_.iterations = outer;
  const TangencyMeasure tm = measureTangency(X_, F_);
  const double e_now = energyNow();
  const PackingIterate it{outer, evaluations_, e_now, tm.max, elapsed(), true};
  result_.history.push_back(it);
  stop_.inner_note = inner.note;
  if (stop_.timed_out) return true;
  if (inner.cancelled || (progress_ && !progress_(it))) {
    stop_.cancelled = true;
    return true;
  }
  if (o_.center == TriangleCenter::Incenter) {
    if (tm.max <= o_.tolerance && (!shape_ || shape_->maxResidual(X_) <= o_.tolerance)) {
      stop_.reached = true;
      return true;
    }
    stall_ = (last_tangency_ >= 0 && tm.max > 0.5 * last_tangency_) ? stall_ + 1 : 0;
    last_tangency_ = tm.max;
    return stall_ >= 3;
  }
  if (std::abs(last_energy_ - e_now) <= o_.tolerance * std::max(e_now, 1e-300) || moved < 1e-12 ||
      e_now <= kZeroEnergy) {
    stop_.reached = true;
    return true;
  }
  stall_ = e_now > 0.999 * last_energy_ ? stall_ + 1 : 0;
  last_energy_ = e_now;
  last_tangency_ = tm.max;
  return stall_ >= 3;
}

// Normal of the reference at the closest point to face f's centroid.
Eigen::Vector3d Packer::referenceNormalAt(const Eigen::MatrixX3d& P, Eigen::Index f) const {
  const Eigen::Vector3d c = (P.row(F_(f, 0)) + P.row(F_(f, 1)) + P.row(F_(f, 2))).transpose() / 3.0;
  return projector_.closestPoint(c).normal;
}

PackingResult Packer::finish() {
  PackingResult& result = result_;
  result.evaluations = evaluations_;
  result.factorizations = lm_ ? lm_->factorizations() : 0;
  result.cancelled = stop_.cancelled;
  const TangencyMeasure tm = measureTangency(X_, F_);
  result.tangency_max = tm.max;
  result.tangency_rms = tm.rms;
  result.radii = tm.radius;
  if (degoes_) {
    w_ = weight_solver_->solve(X_);
    result.energy = scale_ * energy_->value(X_, w_);
  } else {
    w_ = Eigen::VectorXd::Zero(nv_);
    result.energy = scale_ * schiftnerEnergy(topo_, X_, nullptr);
  }
  result.weights = w_;
  double hd = 0;
  for (int v = 0; v < nv_; ++v) hd = std::max(hd, projector_.closestReferencePoint(X_.row(v).transpose()).distance);
  result.hausdorff = hd / projector_.boundingBoxDiagonal();
  result.pinned = retraction_.numFixed();
  result.free_edges = static_cast<int>(o_.free_edges.size());
  result.free_edge_shape = shape_ ? shape_->maxResidual(X_) : 0.0;
  result.free_edge_offset = shape_ ? shape_->maxOffset(X_) : 0.0;
  result.min_angle_deg = minimumAngleDeg(X_, F_);
  for (int f = 0; f < nf_; ++f)
    if (!(ref_sign_ * faceNormal(X_, F_, f).dot(referenceNormalAt(X_, f)) > 0)) ++result.folded_faces;
  result.mesh = mesh_;
  for (auto v : result.mesh.vertices()) result.mesh.set_point(v, toOpenMesh(X_.row(v.idx()).transpose()));
  const PackingVerdict verdict =
      packingVerdict(stop_, result, o_, retraction_.numFixed(), largestClosedGenus(topo_));
  result.status = verdict.status;
  result.converged = verdict.converged;
  result.message = verdict.message;
  result.seconds = elapsed();
  return std::move(result_);
}

PackingResult Packer::run() {
  for (int outer = 1; outer <= o_.max_outer_iterations; ++outer) {
    beginRound();
    InnerRound inner;  // no tangential coordinates: nothing to solve
    if (retraction_.numCoordinates() > 0)
      inner = o_.inner_solver == InnerSolver::Lbfgs ? lbfgsRound(outer) : gaussNewtonRound(outer);
    if (endRound(outer, inner)) break;
  }
  return finish();
}

}  // namespace

PackingResult packMesh(const TriMesh& mesh, const TriMesh& reference, const PackingOptions& options,
                       const PackingProgress& progress) {
  options.validate();
  return Packer(mesh, reference, options, progress).run();
}

}  // namespace ff
