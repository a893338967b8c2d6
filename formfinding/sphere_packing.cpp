#include "formfinding/sphere_packing.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include <Eigen/SparseCore>

#include "formfinding/error.h"
#include "formfinding/surface_projector.h"
#include "formfinding/tangency.h"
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

  // Input check: the reference must cover the mesh.
  for (int v = 0; v < nv; ++v) {
    const double d = projector.closestPoint(X.row(v).transpose()).distance;
    if (d > options.max_reference_distance * diag)
      throw Error("the reference does not cover the mesh: vertex " + std::to_string(v) + " is " + fmt(d) +
                  " away from it (" + fmt(d / diag) + " of its diagonal, limit " + fmt(options.max_reference_distance) +
                  "); give a reference of the same surface");
    if (kind[v] == Dof::Curve) {
      const double dc = projector.closestBoundaryPoint(X.row(v).transpose()).distance;
      if (dc > options.max_reference_distance * diag)
        throw Error("boundary vertex " + std::to_string(v) + " is " + fmt(dc) +
                    " away from the reference's boundary; give a reference with the same boundary");
    }
  }

  // Reference orientation relative to the mesh (for counting folded faces).
  const Eigen::MatrixX3d X_input = X;
  auto referenceNormalAt = [&](const Eigen::MatrixX3d& P, Eigen::Index f) {
    const Eigen::Vector3d c = (P.row(F(f, 0)) + P.row(F(f, 1)) + P.row(F(f, 2))).transpose() / 3.0;
    return projector.closestPoint(c).normal;
  };
  double orientation = 0;
  for (int f = 0; f < nf; ++f) orientation += faceNormalRaw(X, F, f).dot(referenceNormalAt(X, f));
  const double ref_sign = orientation >= 0 ? 1.0 : -1.0;

  auto project = [&](Eigen::MatrixX3d& P) {
    for (int v = 0; v < nv; ++v) {
      if (kind[v] == Dof::Surface) P.row(v) = projector.closestPoint(P.row(v).transpose()).point.transpose();
      if (kind[v] == Dof::Curve) P.row(v) = projector.closestBoundaryPoint(P.row(v).transpose()).point.transpose();
    }
  };
  project(X);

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
  std::vector<Eigen::Triplet<double>> trip;
  const double sq = std::sqrt(scale);

  Eigen::MatrixX3d Xu(nv, 3), G(nv, 3);
  for (int outer = 1; outer <= options.max_outer_iterations; ++outer) {
    // Linearise the reference at X.
    for (int v = 0; v < nv; ++v) {
      if (kind[v] == Dof::Surface) {
        const Eigen::Vector3d n = projector.closestPoint(X.row(v).transpose()).normal;
        Eigen::Vector3d a = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
        const Eigen::Vector3d t1 = (a - a.dot(n) * n).normalized();
        T1.row(v) = t1.transpose();
        T2.row(v) = n.cross(t1).transpose();
      } else if (kind[v] == Dof::Curve) {
        T1.row(v) = projector.closestBoundaryPoint(X.row(v).transpose()).tangent.transpose();
        T2.row(v).setZero();
      } else {
        T1.row(v).setZero();
        T2.row(v).setZero();
      }
    }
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
      // Levenberg-Marquardt on the residual form (sum of squares) over (u, w) jointly.
      Eigen::VectorXd wz_full = Eigen::VectorXd::Zero(nv);
      auto evalGN = [&](const Eigen::VectorXd& z, double& F, Eigen::VectorXd& g,
                        Eigen::SparseMatrix<double>& H) -> bool {
        ++evaluations;
        positions(z.head(ndof), Xu);
        for (int f = 0; f < nf; ++f)
          if (!(faceNormalRaw(Xu, F_, f).dot(face_n0.row(f).transpose()) > 1e-12 * h * h)) return false;
        for (int v = 0; v < nv; ++v) wz_full[v] = wrow[v] >= 0 ? z[ndof + wrow[v]] : 0.0;
        F = 0;
        g.setZero(nz);
        trip.clear();
        int idx[12];
        Eigen::Matrix<double, 3, 12> Jl;
        auto accumulate = [&](const Eigen::Vector3d& r, int nl, int rows) {
          for (int a = 0; a < nl; ++a) {
            g[idx[a]] += Jl.col(a).head(rows).dot(r.head(rows));
            for (int b = 0; b < nl; ++b)
              if (idx[a] >= idx[b]) trip.emplace_back(idx[a], idx[b], Jl.col(a).head(rows).dot(Jl.col(b).head(rows)));
          }
        };
        if (degoes) {
          Eigen::Vector3d r;
          Eigen::Matrix<double, 3, 9> Jx;
          Eigen::Matrix3d Jw;
          for (int f = 0; f < nf; ++f) {
            if (!energy.faceResidual(Xu, wz_full, f, r, Jx, Jw)) return false;
            r *= sq;
            int nl = 0;
            for (int c = 0; c < 3; ++c) {
              const int v = F_(f, c);
              if (kind[v] != Dof::Fixed) {
                Jl.col(nl).head<3>() = sq * h * Jx.block<3, 3>(0, 3 * c) * T1.row(v).transpose();
                idx[nl++] = dof_start[v];
              }
              if (kind[v] == Dof::Surface) {
                Jl.col(nl).head<3>() = sq * h * Jx.block<3, 3>(0, 3 * c) * T2.row(v).transpose();
                idx[nl++] = dof_start[v] + 1;
              }
              if (wrow[v] >= 0) {
                Jl.col(nl).head<3>() = sq * Jw.col(c);
                idx[nl++] = ndof + wrow[v];
              }
            }
            F += r.squaredNorm();
            accumulate(r, nl, 3);
          }
        } else {
          for (const auto& q : topo.interior_quads) {
            const int pairs[4][2] = {{q[0], q[3]}, {q[1], q[2]}, {q[3], q[1]}, {q[2], q[0]}};
            const double sign[4] = {1, 1, -1, -1};
            double res = 0;
            Eigen::Vector3d gv[4] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                     Eigen::Vector3d::Zero()};  // d res / d x of q[0..3]
            auto slot = [&](int v) { return v == q[0] ? 0 : v == q[1] ? 1 : v == q[2] ? 2 : 3; };
            for (int p = 0; p < 4; ++p) {
              const Eigen::Vector3d e = Xu.row(pairs[p][1]) - Xu.row(pairs[p][0]);
              const double l = e.norm();
              if (!(l > 0)) return false;
              res += sign[p] * l;
              gv[slot(pairs[p][1])] += sign[p] * e / l;
              gv[slot(pairs[p][0])] -= sign[p] * e / l;
            }
            int nl = 0;
            for (int c = 0; c < 4; ++c) {
              const int v = q[c];
              if (kind[v] != Dof::Fixed) {
                Jl(0, nl) = sq * h * gv[c].dot(T1.row(v).transpose());
                idx[nl++] = dof_start[v];
              }
              if (kind[v] == Dof::Surface) {
                Jl(0, nl) = sq * h * gv[c].dot(T2.row(v).transpose());
                idx[nl++] = dof_start[v] + 1;
              }
            }
            const Eigen::Vector3d r(sq * res, 0, 0);
            F += r[0] * r[0];
            accumulate(r, nl, 1);
          }
        }
        for (int i = 0; i < nz; ++i) trip.emplace_back(i, i, 0.0);  // keep every diagonal in the pattern
        H.resize(nz, nz);
        H.setFromTriplets(trip.begin(), trip.end());
        return true;
      };
      Eigen::VectorXd z = Eigen::VectorXd::Zero(nz);
      if (degoes) {
        const Eigen::VectorXd w0 = weight_solver.solve(X);
        for (int v = 0; v < nv; ++v)
          if (wrow[v] >= 0) z[ndof + wrow[v]] = w0[v];
      }
      double Fz, Ft;
      Eigen::VectorXd g, gt;
      Eigen::SparseMatrix<double> H, Ht, A;
      if (!evalGN(z, Fz, g, H)) {
        lr.status = LbfgsStatus::NotFinite;
      } else {
        double lambda = 1e-6;
        const double stop_f = options.center == TriangleCenter::Incenter ? 1e-6 * options.tolerance * options.tolerance : 0.0;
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
          A = H;
          for (int i = 0; i < nz; ++i) A.coeffRef(i, i) += lambda * H.coeff(i, i) + 1e-14;
          if (!gn_chol.analyzed()) gn_chol.analyze(A);
          if (!gn_chol.factorize(A)) {
            lambda *= 10;
            if (lambda > 1e12) break;
            continue;
          }
          const Eigen::VectorXd dz = gn_chol.solve(Eigen::VectorXd(-g));
          ++it;
          const Eigen::VectorXd zt = z + dz;
          const bool ok = evalGN(zt, Ft, gt, Ht);
          if (ok && Ft < Fz) {
            const double decrease = (Fz - Ft) / Fz;
            z = zt;
            Fz = Ft;
            g.swap(gt);
            H.swap(Ht);
            lambda = std::max(lambda / 5, 1e-12);
            if (options.center == TriangleCenter::Barycenter && decrease < 1e-12) {
              lr.status = LbfgsStatus::Converged;
              lr.message = "no further decrease";
              break;
            }
          } else {
            lambda *= 8;
            if (lambda > 1e12 || dz.lpNorm<Eigen::Infinity>() < 1e-15) {
              lr.status = LbfgsStatus::LineSearchFailed;
              lr.message = "Gauss-Newton step rejected at every damping";
              break;
            }
          }
        }
        lr.iterations = it;
      }
      lr.x = z.head(ndof);
      lr.value = Fz;
    }
    if (lr.status == LbfgsStatus::NotFinite)
      throw Error("the packing energy is not finite on the start mesh (degenerate triangles); re-mesh the input");
    Eigen::MatrixX3d Xn;
    positions(lr.x, Xn);
    const double moved = ndof > 0 ? lr.x.cwiseAbs().maxCoeff() : 0.0;
    project(Xn);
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
      if (std::abs(last_energy - e_now) <= options.tolerance * std::max(e_now, 1e-300) || moved < 1e-12) {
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
  (void)X_input;
  return result;
}

}  // namespace ff
