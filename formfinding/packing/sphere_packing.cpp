#include "formfinding/packing/sphere_packing.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include <Eigen/SparseCore>

#include "formfinding/base/error.h"
#include "formfinding/packing/surface_projector.h"
#include "formfinding/packing/tangency.h"
#include "solver/lbfgs_minimizer.h"
#include "solver/sparse_cholesky.h"

namespace ff {

const char* toString(PackingMethod m) { return m == PackingMethod::DeGoes ? "degoes" : "schiftner"; }
const char* toString(InnerSolver s) { return s == InnerSolver::Lbfgs ? "lbfgs" : "gauss-newton"; }
const char* toString(WeightUpdate u) { return u == WeightUpdate::EveryEvaluation ? "every-evaluation" : "alternate"; }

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
}

double minimumAngleDeg(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F) {
  double best = 180;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d u = X.row(F(f, (c + 1) % 3)) - X.row(F(f, c));
      const Eigen::Vector3d v = X.row(F(f, (c + 2) % 3)) - X.row(F(f, c));
      const double a = std::atan2(u.cross(v).norm(), u.dot(v));
      best = std::min(best, a * 180.0 / M_PI);
    }
  return best;
}

namespace {

enum class Dof { Surface, Curve, Fixed };

Eigen::Vector3d faceNormalRaw(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F, Eigen::Index f) {
  const Eigen::Vector3d a = X.row(F(f, 0)), b = X.row(F(f, 1)), c = X.row(F(f, 2));
  return (b - a).cross(c - a);
}

// sum over interior quads of (l_im + l_jk - l_mj - l_ki)^2 and its gradient.
double schiftnerEnergy(const MeshTopology& t, const Eigen::MatrixX3d& X, Eigen::MatrixX3d* grad) {
  if (grad) grad->setZero(X.rows(), 3);
  double s = 0;
  for (const auto& q : t.interior_quads) {
    const int i = q[0], j = q[1], k = q[2], m = q[3];
    const int pairs[4][2] = {{i, m}, {j, k}, {m, j}, {k, i}};
    const double sign[4] = {1, 1, -1, -1};
    Eigen::Vector3d dir[4];
    double r = 0;
    for (int p = 0; p < 4; ++p) {
      const Eigen::Vector3d e = X.row(pairs[p][1]) - X.row(pairs[p][0]);
      const double l = e.norm();
      r += sign[p] * l;
      dir[p] = l > 0 ? Eigen::Vector3d(e / l) : Eigen::Vector3d::Zero();
    }
    s += r * r;
    if (grad)
      for (int p = 0; p < 4; ++p) {
        const Eigen::Vector3d g = 2 * r * sign[p] * dir[p];
        grad->row(pairs[p][1]) += g.transpose();
        grad->row(pairs[p][0]) -= g.transpose();
      }
  }
  return s;
}

int eulerGenusHint(const MeshTopology& t) {
  // Largest genus over closed components (0 when open or spherical).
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

// A normalised energy (see PackingResult::energy) this small is zero to rounding.
constexpr double kZeroEnergy = 1e-24;

// Gauss-Newton steps solved by conjugate gradients with a stale Cholesky factor: relative
// residual and iteration limit before falling back to a new factorisation (one CG iteration costs
// one pair of triangular solves, about 1/15 of a factorisation at 1e5 vertices).
constexpr double kStepTolerance = 1e-6;
constexpr int kStepCgIterations = 8;
constexpr double kPcgAfterRatio = 1e-4;

// Solves A x = b (A: lower triangle stored, SPD) by conjugate gradients preconditioned by
// `factor` (a factorisation of a nearby matrix). True when |b - A x| <= tol |b| within max_it.
bool preconditionedCg(const Eigen::SparseMatrix<double>& A, const SparseCholesky& factor, const Eigen::VectorXd& b,
                      double tol, int max_it, Eigen::VectorXd& x, int& iterations) {
  const double bn = b.norm();
  x.setZero(b.size());
  if (!(bn > 0)) return true;
  Eigen::VectorXd r = b, z = factor.solve(r), p = z, Ap(b.size());
  double rz = r.dot(z);
  for (int it = 0; it < max_it; ++it) {
    Ap.noalias() = A.selfadjointView<Eigen::Lower>() * p;
    const double pAp = p.dot(Ap);
    if (!(pAp > 0)) return false;
    const double alpha = rz / pAp;
    x += alpha * p;
    r -= alpha * Ap;
    ++iterations;
    if (r.norm() <= tol * bn) return true;
    z = factor.solve(r);
    const double rz_new = r.dot(z);
    p = z + (rz_new / rz) * p;
    rz = rz_new;
  }
  return false;
}

std::string fmt(double x) {
  std::ostringstream s;
  s.precision(3);
  s << x;
  return s.str();
}

}  // namespace

PackingResult packMesh(const TriMesh& mesh, const TriMesh& reference, const PackingOptions& options,
                       const PackingProgress& progress) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };

  if (mesh.n_faces() == 0) throw Error("the mesh to pack has no faces; give a triangle mesh");
  Eigen::MatrixX3d X = vertexMatrix(mesh);
  const int nv = static_cast<int>(X.rows());
  for (int v = 0; v < nv; ++v)
    if (!X.row(v).allFinite())
      throw Error("vertex " + std::to_string(v) + " has a non-finite coordinate; fix the mesh");
  for (auto v : mesh.vertices())
    if (mesh.is_isolated(v))
      throw Error("vertex " + std::to_string(v.idx()) + " is used by no face; remove unused vertices");
  const MeshTopology topo = MeshTopology::fromMesh(mesh);
  const Eigen::MatrixX3i& F = topo.faces;
  const Eigen::MatrixX3i& F_ = topo.faces;
  const int nf = static_cast<int>(F.rows());

  SurfaceProjector projector(reference);
  const double diag = projector.boundingBoxDiagonal();

  std::vector<Dof> kind(nv, Dof::Surface);
  for (int v = 0; v < nv; ++v)
    if (topo.boundary_vertex[v]) {
      if (options.boundary == BoundaryMode::Slide) kind[v] = Dof::Curve;
      if (options.boundary == BoundaryMode::Fixed) kind[v] = Dof::Fixed;
    }
  for (int v : options.fixed_vertices) {
    if (v < 0 || v >= nv)
      throw Error("pinned vertex id " + std::to_string(v) + " is out of range (the mesh has " + std::to_string(nv) +
                  " vertices, ids from 0)");
    kind[v] = Dof::Fixed;
  }
  const bool any_curve = std::any_of(kind.begin(), kind.end(), [](Dof d) { return d == Dof::Curve; });
  if (any_curve && !projector.hasBoundary())
    throw Error("the mesh has a boundary but the reference has none, so boundary vertices cannot slide on it; "
                "give a reference with the same boundary");

  // Input check: the reference must cover the mesh. The closest points found here are also the
  // initial projection and linearisation (lin_normal / lin_tangent: reference normal at each
  // vertex's closest face, tangent of a sliding vertex's closest boundary segment).
  Eigen::MatrixX3d lin_normal = Eigen::MatrixX3d::Zero(nv, 3), lin_tangent = Eigen::MatrixX3d::Zero(nv, 3);
  Eigen::MatrixX3d X_projected = X;
  bool lin_valid = true;  // lin_* describe the current X
  for (int v = 0; v < nv; ++v) {
    const SurfaceProjector::SurfaceHit hit = projector.closestPoint(X.row(v).transpose());
    const double d = hit.distance;
    if (d > options.max_reference_distance * diag)
      throw Error("the reference does not cover the mesh: vertex " + std::to_string(v) + " is " + fmt(d) +
                  " away from it (" + fmt(d / diag) + " of its diagonal, limit " + fmt(options.max_reference_distance) +
                  "); give a reference of the same surface");
    lin_normal.row(v) = hit.normal.transpose();
    if (kind[v] == Dof::Surface) X_projected.row(v) = hit.point.transpose();
    if (kind[v] == Dof::Curve) {
      const SurfaceProjector::CurveHit ch = projector.closestBoundaryPoint(X.row(v).transpose());
      const double dc = ch.distance;
      if (dc > options.max_reference_distance * diag)
        throw Error("boundary vertex " + std::to_string(v) + " is " + fmt(dc) +
                    " away from the reference's boundary; give a reference with the same boundary");
      X_projected.row(v) = ch.point.transpose();
      lin_tangent.row(v) = ch.tangent.transpose();
    }
  }

  // Reference orientation relative to the mesh (for counting folded faces): face normals against
  // the reference normals at their corners' closest points.
  auto referenceNormalAt = [&](const Eigen::MatrixX3d& P, Eigen::Index f) {
    const Eigen::Vector3d c = (P.row(F(f, 0)) + P.row(F(f, 1)) + P.row(F(f, 2))).transpose() / 3.0;
    return projector.closestPoint(c).normal;
  };
  double orientation = 0;
  for (int f = 0; f < nf; ++f)
    orientation += faceNormalRaw(X, F, f).dot(
        (lin_normal.row(F(f, 0)) + lin_normal.row(F(f, 1)) + lin_normal.row(F(f, 2))).transpose());
  const double ref_sign = orientation >= 0 ? 1.0 : -1.0;

  auto project = [&](Eigen::MatrixX3d& P) {
    for (int v = 0; v < nv; ++v) {
      if (kind[v] == Dof::Surface) P.row(v) = projector.closestPoint(P.row(v).transpose()).point.transpose();
      if (kind[v] == Dof::Curve) P.row(v) = projector.closestBoundaryPoint(P.row(v).transpose()).point.transpose();
    }
  };
  X = X_projected;

  const TangencyMeasure tan0 = measureTangency(X, F);
  const double h = tan0.mean_edge_length;
  Eigen::VectorXd areas0(nf);
  for (int f = 0; f < nf; ++f) areas0[f] = 0.5 * faceNormalRaw(X, F, f).norm();
  if (!(areas0.minCoeff() > 0)) {
    Eigen::Index worst;
    areas0.minCoeff(&worst);
    throw Error("face " + std::to_string(worst) + " is degenerate (zero area) on the reference; re-mesh it");
  }
  Eigen::VectorXd beta;
  if (options.weighting == TriangleWeighting::Fixed) beta = areas0;
  if (options.weighting == TriangleWeighting::Uniform) beta = Eigen::VectorXd::Constant(1, areas0.mean());
  const IncircleEnergy energy(topo, options.center, options.weighting, beta);
  OptimalWeights weight_solver(energy);
  const bool degoes = options.method == PackingMethod::DeGoes;
  const double scale = degoes ? 1.0 / (h * h * areas0.mean()) : 1.0 / (h * h);

  // Tangential coordinates: dof_start[v], count 2 (surface), 1 (curve), 0 (fixed).
  std::vector<int> dof_start(nv, 0);
  int ndof = 0;
  for (int v = 0; v < nv; ++v) {
    dof_start[v] = ndof;
    ndof += kind[v] == Dof::Surface ? 2 : kind[v] == Dof::Curve ? 1 : 0;
  }
  Eigen::MatrixX3d T1(nv, 3), T2(nv, 3);
  Eigen::MatrixX3d face_n0(nf, 3);

  PackingResult result;
  Eigen::VectorXd w = Eigen::VectorXd::Zero(nv);
  int evaluations = 0;
  bool cancelled = false, timed_out = false;
  double last_tangency = -1;
  double last_energy = std::numeric_limits<double>::infinity();
  int stall = 0;
  bool reached = false;
  std::string inner_note;

  // Gauss-Newton unknowns: the tangential coordinates, then (DeGoes) the weights of all vertices
  // but the first of each component (w = 0 there).
  std::vector<int> wrow(nv, -1);
  int nw = 0;
  if (degoes) {
    std::vector<bool> root(topo.num_components, false);
    for (int v = 0; v < nv; ++v) {
      if (!root[topo.component[v]]) {
        root[topo.component[v]] = true;
        continue;
      }
      wrow[v] = nw++;
    }
  }
  const int nz = ndof + nw;
  SparseCholesky gn_chol;
  const double sq = std::sqrt(scale);
  const bool gauss_newton = options.inner_solver == InnerSolver::GaussNewton && ndof > 0;

  // Tangent frame of the reference at a vertex: interior vertices move in the plane of their
  // closest reference face (T1, T2), boundary vertices along their closest boundary segment (T1).
  auto frameFromNormal = [](const Eigen::Vector3d& n, Eigen::Vector3d& t1, Eigen::Vector3d& t2) {
    const Eigen::Vector3d a = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    t1 = (a - a.dot(n) * n).normalized();
    t2 = n.cross(t1);
  };

  // Gauss-Newton: the local unknowns of each residual element (a face for DeGoes, an interior
  // quad for Schiftner) in a fixed order, and the fixed sparsity pattern of J^T J (lower
  // triangle plus the full diagonal) with, per element, the value slot of each local pair in
  // assembly order. Assembling a step then only adds into the value array (no triplets, no
  // allocation), and the pattern (so CHOLMOD's symbolic analysis) is the same for every step.
  const int n_elements = gauss_newton ? (degoes ? nf : static_cast<int>(topo.interior_quads.size())) : 0;
  auto elementDofs = [&](int e, int* idx) {
    int nl = 0;
    const int corners = degoes ? 3 : 4;
    for (int c = 0; c < corners; ++c) {
      const int v = degoes ? F(e, c) : topo.interior_quads[e][c];
      if (kind[v] != Dof::Fixed) idx[nl++] = dof_start[v];
      if (kind[v] == Dof::Surface) idx[nl++] = dof_start[v] + 1;
      if (degoes && wrow[v] >= 0) idx[nl++] = ndof + wrow[v];
    }
    return nl;
  };
  Eigen::SparseMatrix<double> gn_pattern;
  bool gn_factor_valid = false, try_pcg = true;
  int gn_factorizations = 0, gn_cg_iterations = 0;
  std::vector<int> slot_begin, slots, diag_slot;
  if (gauss_newton) {
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(static_cast<size_t>(n_elements) * 45 + nz);
    int idx[12];
    for (int e = 0; e < n_elements; ++e) {
      const int nl = elementDofs(e, idx);
      for (int a = 0; a < nl; ++a)
        for (int b = 0; b < nl; ++b)
          if (idx[a] >= idx[b]) trip.emplace_back(idx[a], idx[b], 1.0);
    }
    for (int i = 0; i < nz; ++i) trip.emplace_back(i, i, 1.0);
    gn_pattern.resize(nz, nz);
    gn_pattern.setFromTriplets(trip.begin(), trip.end());
    gn_pattern.makeCompressed();
    std::vector<Eigen::Triplet<double>>().swap(trip);
    const int* outer_ptr = gn_pattern.outerIndexPtr();
    const int* inner_ptr = gn_pattern.innerIndexPtr();
    auto slotOf = [&](int row, int col) {
      const int* p = std::lower_bound(inner_ptr + outer_ptr[col], inner_ptr + outer_ptr[col + 1], row);
      return static_cast<int>(p - inner_ptr);
    };
    slot_begin.assign(n_elements + 1, 0);
    for (int e = 0; e < n_elements; ++e) {
      const int nl = elementDofs(e, idx);
      slot_begin[e + 1] = slot_begin[e] + nl * (nl + 1) / 2;
    }
    slots.resize(slot_begin[n_elements]);
    for (int e = 0; e < n_elements; ++e) {
      const int nl = elementDofs(e, idx);
      int s = slot_begin[e];
      for (int a = 0; a < nl; ++a)
        for (int b = 0; b < nl; ++b)
          if (idx[a] >= idx[b]) slots[s++] = slotOf(idx[a], idx[b]);
    }
    diag_slot.resize(nz);
    for (int i = 0; i < nz; ++i) diag_slot[i] = slotOf(i, i);
  }

  Eigen::MatrixX3d Xu(nv, 3), G(nv, 3);
  Eigen::MatrixX3d ref_vertex_normal(nv, 3), ref_face_normal(nf, 3), gn_positions;
  std::vector<char> ref_face_ok(nf, 0);
  for (int outer = 1; outer <= options.max_outer_iterations; ++outer) {
    // Linearise the reference at X.
    if (!lin_valid)
      for (int v = 0; v < nv; ++v) {
        if (kind[v] == Dof::Surface) lin_normal.row(v) = projector.closestPoint(X.row(v).transpose()).normal.transpose();
        if (kind[v] == Dof::Curve)
          lin_tangent.row(v) = projector.closestBoundaryPoint(X.row(v).transpose()).tangent.transpose();
      }
    lin_valid = false;
    for (int v = 0; v < nv; ++v) {
      ref_vertex_normal.row(v).setZero();
      if (kind[v] == Dof::Surface) {
        const Eigen::Vector3d n = lin_normal.row(v).transpose();
        Eigen::Vector3d t1, t2;
        frameFromNormal(n, t1, t2);
        T1.row(v) = t1.transpose();
        T2.row(v) = t2.transpose();
        ref_vertex_normal.row(v) = n.transpose();
      } else if (kind[v] == Dof::Curve) {
        T1.row(v) = lin_tangent.row(v);
        T2.row(v).setZero();
      } else {
        T1.row(v).setZero();
        T2.row(v).setZero();
      }
    }
    // Faces oriented like the reference at their interior vertices stay so during a
    // Gauss-Newton round (a fold barrier against the reference, besides the per-step one).
    for (int f = 0; f < nf; ++f) {
      ref_face_normal.row(f) =
          ref_vertex_normal.row(F(f, 0)) + ref_vertex_normal.row(F(f, 1)) + ref_vertex_normal.row(F(f, 2));
      ref_face_ok[f] = ref_face_normal.row(f).squaredNorm() > 0 &&
                       ref_sign * faceNormalRaw(X, F, f).dot(ref_face_normal.row(f).transpose()) > 0;
    }
    gn_positions.resize(0, 3);
    bool gn_linearised = false;
    for (int f = 0; f < nf; ++f) face_n0.row(f) = faceNormalRaw(X, F, f).normalized().transpose();
    weight_solver.refresh();
    if (degoes && options.weight_update == WeightUpdate::Alternate) w = weight_solver.solve(X);

    auto positions = [&](const Eigen::VectorXd& u, Eigen::MatrixX3d& P) {
      P = X;
      for (int v = 0; v < nv; ++v) {
        if (kind[v] == Dof::Surface)
          P.row(v) += h * (u[dof_start[v]] * T1.row(v) + u[dof_start[v] + 1] * T2.row(v));
        else if (kind[v] == Dof::Curve)
          P.row(v) += h * u[dof_start[v]] * T1.row(v);
      }
    };
    auto objective = [&](const Eigen::VectorXd& u, Eigen::VectorXd& grad) -> double {
      ++evaluations;
      positions(u, Xu);
      for (int f = 0; f < nf; ++f) {
        const Eigen::Vector3d n = faceNormalRaw(Xu, F, f);
        if (!(n.dot(face_n0.row(f).transpose()) > 1e-12 * h * h)) return std::numeric_limits<double>::infinity();
      }
      double e;
      if (degoes) {
        if (options.weight_update == WeightUpdate::EveryEvaluation) {
          try {
            w = weight_solver.solve(Xu);
          } catch (const Error&) {
            return std::numeric_limits<double>::infinity();
          }
        }
        e = energy.valueAndGradient(Xu, w, G);
      } else {
        e = schiftnerEnergy(topo, Xu, &G);
      }
      for (int v = 0; v < nv; ++v) {
        if (kind[v] == Dof::Surface) {
          grad[dof_start[v]] = scale * h * G.row(v).dot(T1.row(v));
          grad[dof_start[v] + 1] = scale * h * G.row(v).dot(T2.row(v));
        } else if (kind[v] == Dof::Curve) {
          grad[dof_start[v]] = scale * h * G.row(v).dot(T1.row(v));
        }
      }
      return scale * e;
    };
    LbfgsOptions lo;
    lo.memory = options.lbfgs_memory;
    lo.max_iterations = options.max_inner_iterations;
    lo.gradient_tolerance = degoes && options.center == TriangleCenter::Barycenter ? 1e-12 : 1e-4 * options.tolerance;
    auto lbfgs_progress = [&](int, double best) {
      if (options.max_seconds > 0 && elapsed() > options.max_seconds) {
        timed_out = true;
        return false;
      }
      if (!progress) return true;
      PackingIterate it{outer, evaluations, best, last_tangency, elapsed(), false};
      return progress(it);
    };
    LbfgsResult lr;
    if (ndof == 0) {
      lr.status = LbfgsStatus::Converged;
    } else if (options.inner_solver == InnerSolver::Lbfgs) {
      lr = minimizeLbfgs(objective, Eigen::VectorXd::Zero(ndof), lo, lbfgs_progress);
    } else {
      // Levenberg-Marquardt on the residual form (sum of squares) over (u, w) jointly, on the
      // reference itself: every trial step is projected onto the reference (surface / boundary
      // curves) and the residual is evaluated there, and an accepted step re-linearises (new
      // tangent frames from the faces the vertices landed on). The round thus converges to a
      // packing of the vertices on the reference, not of their tangent-plane images.
      // State: positions P (on the reference), frames Q1/Q2, weights wv (#V, 0 at the roots).
      Eigen::MatrixX3d P = X, Q1 = T1, Q2 = T2, Pt(nv, 3), Q1t(nv, 3), Q2t(nv, 3);
      Eigen::MatrixX3d N = ref_vertex_normal, Nt = Eigen::MatrixX3d::Zero(nv, 3);  // reference normals
      Eigen::VectorXd wv = degoes ? weight_solver.solve(X) : Eigen::VectorXd::Zero(nv);
      Eigen::VectorXd wt(nv);
      Eigen::MatrixX3d n_step(nf, 3);  // unit face normals at P (the per-step fold barrier)
      auto setStepNormals = [&](const Eigen::MatrixX3d& Q) {
        for (int f = 0; f < nf; ++f) n_step.row(f) = faceNormalRaw(Q, F_, f).normalized().transpose();
      };
      setStepNormals(P);
      // Evaluate F = |r|^2, g = J^T r and the values of J^T J (pattern gn_pattern) at positions Q
      // with frames (R1, R2) and weights ww. False when a face folds (turns by more than 90 deg
      // in the step, or against the reference at its vertices) or degenerates.
      auto evalGN = [&](const Eigen::MatrixX3d& Q, const Eigen::MatrixX3d& R1, const Eigen::MatrixX3d& R2,
                        const Eigen::VectorXd& ww, double& Fv, Eigen::VectorXd& g, Eigen::VectorXd& hv) -> bool {
        ++evaluations;
        for (int f = 0; f < nf; ++f) {
          const Eigen::Vector3d n = faceNormalRaw(Q, F_, f);
          if (!(n.dot(n_step.row(f).transpose()) > 1e-12 * h * h)) return false;
          if (ref_face_ok[f] && !(ref_sign * n.dot(ref_face_normal.row(f).transpose()) > 0)) return false;
        }
        Fv = 0;
        g.setZero(nz);
        hv.setZero(gn_pattern.nonZeros());
        int idx[12];
        Eigen::Matrix<double, 3, 12> Jl;
        auto accumulate = [&](int e, const Eigen::Vector3d& r, int nl, int rows) {
          const int* sl = slots.data() + slot_begin[e];
          for (int a = 0; a < nl; ++a) {
            g[idx[a]] += Jl.col(a).head(rows).dot(r.head(rows));
            for (int b = 0; b < nl; ++b)
              if (idx[a] >= idx[b]) hv[*sl++] += Jl.col(a).head(rows).dot(Jl.col(b).head(rows));
          }
        };
        if (degoes) {
          Eigen::Vector3d r;
          Eigen::Matrix<double, 3, 9> Jx;
          Eigen::Matrix3d Jw;
          for (int f = 0; f < nf; ++f) {
            if (!energy.faceResidual(Q, ww, f, r, Jx, Jw)) return false;
            r *= sq;
            int nl = 0;
            for (int c = 0; c < 3; ++c) {
              const int v = F_(f, c);
              if (kind[v] != Dof::Fixed) {
                Jl.col(nl).head<3>() = sq * h * Jx.block<3, 3>(0, 3 * c) * R1.row(v).transpose();
                idx[nl++] = dof_start[v];
              }
              if (kind[v] == Dof::Surface) {
                Jl.col(nl).head<3>() = sq * h * Jx.block<3, 3>(0, 3 * c) * R2.row(v).transpose();
                idx[nl++] = dof_start[v] + 1;
              }
              if (wrow[v] >= 0) {
                Jl.col(nl).head<3>() = sq * Jw.col(c);
                idx[nl++] = ndof + wrow[v];
              }
            }
            Fv += r.squaredNorm();
            accumulate(f, r, nl, 3);
          }
        } else {
          for (int e = 0; e < n_elements; ++e) {
            const auto& q = topo.interior_quads[e];
            const int pairs[4][2] = {{q[0], q[3]}, {q[1], q[2]}, {q[3], q[1]}, {q[2], q[0]}};
            const double sign[4] = {1, 1, -1, -1};
            double res = 0;
            Eigen::Vector3d gv[4] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                     Eigen::Vector3d::Zero()};  // d res / d x of q[0..3]
            auto slot = [&](int v) { return v == q[0] ? 0 : v == q[1] ? 1 : v == q[2] ? 2 : 3; };
            for (int p = 0; p < 4; ++p) {
              const Eigen::Vector3d d = Q.row(pairs[p][1]) - Q.row(pairs[p][0]);
              const double l = d.norm();
              if (!(l > 0)) return false;
              res += sign[p] * l;
              gv[slot(pairs[p][1])] += sign[p] * d / l;
              gv[slot(pairs[p][0])] -= sign[p] * d / l;
            }
            int nl = 0;
            for (int c = 0; c < 4; ++c) {
              const int v = q[c];
              if (kind[v] != Dof::Fixed) {
                Jl(0, nl) = sq * h * gv[c].dot(R1.row(v).transpose());
                idx[nl++] = dof_start[v];
              }
              if (kind[v] == Dof::Surface) {
                Jl(0, nl) = sq * h * gv[c].dot(R2.row(v).transpose());
                idx[nl++] = dof_start[v] + 1;
              }
            }
            const Eigen::Vector3d r(sq * res, 0, 0);
            Fv += r[0] * r[0];
            accumulate(e, r, nl, 1);
          }
        }
        return true;
      };
      // Trial point of a step dz from (P, Q1, Q2, wv): move in the tangent frames, project onto
      // the reference, take the new frames there.
      auto retract = [&](const Eigen::VectorXd& dz) {
        for (int v = 0; v < nv; ++v) {
          if (kind[v] == Dof::Surface) {
            const Eigen::Vector3d q =
                P.row(v).transpose() + h * (dz[dof_start[v]] * Q1.row(v) + dz[dof_start[v] + 1] * Q2.row(v)).transpose();
            const SurfaceProjector::SurfaceHit hit = projector.closestPoint(q);
            Eigen::Vector3d t1, t2;
            frameFromNormal(hit.normal, t1, t2);
            Pt.row(v) = hit.point.transpose();
            Q1t.row(v) = t1.transpose();
            Q2t.row(v) = t2.transpose();
            Nt.row(v) = hit.normal.transpose();
          } else if (kind[v] == Dof::Curve) {
            const Eigen::Vector3d q = P.row(v).transpose() + h * dz[dof_start[v]] * Q1.row(v).transpose();
            const SurfaceProjector::CurveHit hit = projector.closestBoundaryPoint(q);
            Pt.row(v) = hit.point.transpose();
            Q1t.row(v) = hit.tangent.transpose();
            Q2t.row(v).setZero();
          } else {
            Pt.row(v) = P.row(v);
            Q1t.row(v).setZero();
            Q2t.row(v).setZero();
          }
          wt[v] = wrow[v] >= 0 ? wv[v] + dz[ndof + wrow[v]] : 0.0;
        }
      };
      double Fz = 0, Ft = 0;
      Eigen::VectorXd g(nz), gt(nz), hv(gn_pattern.nonZeros()), hvt(gn_pattern.nonZeros());
      Eigen::SparseMatrix<double>& A = gn_pattern;  // values overwritten with J^T J + damping
      if (!evalGN(P, Q1, Q2, wv, Fz, g, hv)) {
        lr.status = LbfgsStatus::NotFinite;
      } else {
        double lambda = 1e-6;
        // Normalised residual at which a step can gain nothing (well-centring: S_b is then zero
        // to rounding; incircles: tangency far below the tolerance).
        const double stop_f = options.center == TriangleCenter::Incenter ? 1e-6 * options.tolerance * options.tolerance
                                                                         : kZeroEnergy;
        int it = 0;
        lr.status = LbfgsStatus::MaxIterations;
        lr.message = "Gauss-Newton iteration limit";
        while (it < options.max_inner_iterations) {
          if (Fz <= stop_f) {
            lr.status = LbfgsStatus::Converged;
            lr.message = "residual below tolerance";
            break;
          }
          if (options.max_seconds > 0 && elapsed() > options.max_seconds) {
            timed_out = true;
            break;
          }
          if (progress && !progress(PackingIterate{outer, evaluations, Fz, last_tangency, elapsed(), false})) {
            lr.status = LbfgsStatus::Cancelled;
            break;
          }
          double* av = A.valuePtr();
          std::copy(hv.data(), hv.data() + hv.size(), av);
          for (int i = 0; i < nz; ++i) av[diag_slot[i]] += lambda * hv[diag_slot[i]] + 1e-14;
          // The step: conjugate gradients preconditioned by the last factor when one exists (the
          // matrix changes little between late steps), else (or when that does not reach the
          // tolerance in a few iterations) a new numeric factorisation.
          Eigen::VectorXd dz;
          bool solved = false;
          if (gn_factor_valid && try_pcg) {
            solved = preconditionedCg(A, gn_chol, -g, kStepTolerance, kStepCgIterations, dz, gn_cg_iterations);
            try_pcg = solved;
          }
          if (!solved) {
            if (!gn_chol.analyzed()) gn_chol.analyze(A);
            ++gn_factorizations;
            gn_factor_valid = gn_chol.factorize(A);
            if (!gn_factor_valid) {
              lambda *= 10;
              if (lambda > 1e12) break;
              continue;
            }
            dz = gn_chol.solve(Eigen::VectorXd(-g));
          }
          ++it;
          retract(dz);
          const bool ok = evalGN(Pt, Q1t, Q2t, wt, Ft, gt, hvt);
          if (ok && Ft < Fz) {
            const double decrease = (Fz - Ft) / Fz;
            P.swap(Pt);
            Q1.swap(Q1t);
            Q2.swap(Q2t);
            N.swap(Nt);
            wv.swap(wt);
            setStepNormals(P);
            Fz = Ft;
            g.swap(gt);
            hv.swap(hvt);
            lambda = std::max(lambda / 5, 1e-12);
            // Only in the fast local phase (F fell by 1e4 or more) is the last factor a good
            // preconditioner for the next matrix; measured: 5 CG iterations to 1e-8 there, no
            // progress in 30 iterations after a step that gained 1e2-1e3.
            try_pcg = decrease >= 1 - kPcgAfterRatio;
            // The iterate lies on the reference: once its tangency meets the tolerance the round
            // (and the packing) is done, whatever F's own stopping level.
            if (options.center == TriangleCenter::Incenter && measureTangency(P, F_).max <= options.tolerance) {
              lr.status = LbfgsStatus::Converged;
              lr.message = "tangency below tolerance";
              break;
            }
            if (options.center == TriangleCenter::Barycenter && decrease < 1e-12) {
              lr.status = LbfgsStatus::Converged;
              lr.message = "no further decrease";
              break;
            }
          } else {
            lambda *= 8;
            try_pcg = true;  // same J^T J, more damping: the last factor preconditions it well
            if (lambda > 1e12 || dz.lpNorm<Eigen::Infinity>() < 1e-15) {
              lr.status = LbfgsStatus::LineSearchFailed;
              lr.message = "Gauss-Newton step rejected at every damping";
              break;
            }
          }
        }
        lr.iterations = it;
      }
      gn_positions = P;
      // The round's last linearisation is the next round's (the positions do not move in between).
      for (int v = 0; v < nv; ++v) {
        if (kind[v] == Dof::Surface) lin_normal.row(v) = N.row(v);
        if (kind[v] == Dof::Curve) lin_tangent.row(v) = Q1.row(v);
      }
      gn_linearised = true;
      lr.x = Eigen::VectorXd::Zero(ndof);
      lr.value = Fz;
    }
    if (lr.status == LbfgsStatus::NotFinite)
      throw Error("the packing energy is not finite on the start mesh (degenerate triangles); re-mesh the input");
    Eigen::MatrixX3d Xn;
    double moved = 0;
    if (gauss_newton && gn_positions.rows() == nv) {
      Xn = gn_positions;  // already on the reference
      lin_valid = gn_linearised;
      for (int v = 0; v < nv; ++v) moved = std::max(moved, (Xn.row(v) - X.row(v)).norm() / h);
    } else {
      positions(lr.x, Xn);
      moved = ndof > 0 ? lr.x.cwiseAbs().maxCoeff() : 0.0;
      project(Xn);
    }
    X = Xn;
    result.iterations = outer;
    const TangencyMeasure tm = measureTangency(X, F);
    double e_now;
    {
      Eigen::MatrixX3d dummy;
      if (degoes) {
        w = weight_solver.solve(X);
        e_now = scale * energy.value(X, w);
      } else {
        e_now = scale * schiftnerEnergy(topo, X, nullptr);
      }
    }
    PackingIterate it{outer, evaluations, e_now, tm.max, elapsed(), true};
    result.history.push_back(it);
    inner_note = lr.message;
    if (timed_out) break;
    if (lr.status == LbfgsStatus::Cancelled || (progress && !progress(it))) {
      cancelled = true;
      break;
    }
    if (options.center == TriangleCenter::Incenter) {
      if (tm.max <= options.tolerance) {
        reached = true;
        break;
      }
      stall = (last_tangency >= 0 && tm.max > 0.5 * last_tangency) ? stall + 1 : 0;
      last_tangency = tm.max;
      if (stall >= 3) break;
    } else {
      if (std::abs(last_energy - e_now) <= options.tolerance * std::max(e_now, 1e-300) || moved < 1e-12 ||
          e_now <= kZeroEnergy) {
        reached = true;
        break;
      }
      stall = e_now > 0.999 * last_energy ? stall + 1 : 0;
      last_energy = e_now;
      last_tangency = tm.max;
      if (stall >= 3) break;
    }
  }

  // Final figures.
  result.evaluations = evaluations;
  result.factorizations = gn_factorizations;
  result.cancelled = cancelled;
  const TangencyMeasure tm = measureTangency(X, F);
  result.tangency_max = tm.max;
  result.tangency_rms = tm.rms;
  result.radii = tm.radius;
  if (degoes) {
    w = weight_solver.solve(X);
    result.energy = scale * energy.value(X, w);
  } else {
    w = Eigen::VectorXd::Zero(nv);
    result.energy = scale * schiftnerEnergy(topo, X, nullptr);
  }
  result.weights = w;
  double hd = 0;
  for (int v = 0; v < nv; ++v) hd = std::max(hd, projector.closestPoint(X.row(v).transpose()).distance);
  result.hausdorff = hd / diag;
  result.min_angle_deg = minimumAngleDeg(X, F);
  for (int f = 0; f < nf; ++f)
    if (!(ref_sign * faceNormalRaw(X, F, f).dot(referenceNormalAt(X, f)) > 0)) ++result.folded_faces;
  result.mesh = mesh;
  for (auto v : result.mesh.vertices()) result.mesh.set_point(v, toOpenMesh(X.row(v.idx()).transpose()));

  const int pinned = static_cast<int>(std::count(kind.begin(), kind.end(), Dof::Fixed));
  const bool sliver = result.min_angle_deg < options.sliver_angle_deg;
  const bool incircle = options.center == TriangleCenter::Incenter;
  result.converged = reached && !cancelled && !timed_out && result.folded_faces == 0 && !sliver;
  std::string what = incircle ? "incircle packing" : "well-centring";
  if (timed_out) {
    result.message = "time limit of " + fmt(options.max_seconds) + " s reached after " +
                     std::to_string(result.iterations) + " outer iterations: tangency_max " + fmt(result.tangency_max);
  } else if (cancelled) {
    result.message = "cancelled after " + std::to_string(result.iterations) + " outer iterations";
  } else if (result.folded_faces > 0 || sliver) {
    result.message = "failed: " + std::to_string(result.folded_faces) + " folded faces, minimum angle " +
                     fmt(result.min_angle_deg) + " deg (tangency_max " + fmt(result.tangency_max) +
                     "): no embedded " + what + " found for this connectivity from this start";
    if (incircle && eulerGenusHint(topo) > 0)
      result.message += " (a genus-" + std::to_string(eulerGenusHint(topo)) + " surface: one may not exist)";
    if (options.weighting == TriangleWeighting::CurrentArea && degoes)
      result.message += " (current-area weighting collapses triangles; try --weighting fixed)";
  } else if (reached) {
    result.message = what + " reached: tangency_max " + fmt(result.tangency_max) + " after " +
                     std::to_string(result.iterations) + " outer iterations";
  } else {
    result.message = "not converged: tangency_max " + fmt(result.tangency_max) + " > tolerance " +
                     fmt(options.tolerance) + " after " + std::to_string(result.iterations) + " outer iterations";
    if (!incircle) result.message = "not converged: energy still changing after " + std::to_string(result.iterations) + " outer iterations";
    const int genus = eulerGenusHint(topo);
    if (incircle && pinned > 0)
      result.message += " with " + std::to_string(pinned) +
                        " fixed vertices: an exact packing has about as many conditions as unknowns, so pinning makes "
                        "it impossible here; pin fewer vertices or let boundary vertices slide";
    else if (incircle && genus > 0)
      result.message += ": no embedded packing found for this connectivity on a genus-" + std::to_string(genus) +
                        " surface (one may not exist); try another connectivity";
    else
      result.message += " (" + inner_note + "); try more --iterations or a smoother reference";
  }
  result.seconds = elapsed();
  return result;
}

}  // namespace ff
