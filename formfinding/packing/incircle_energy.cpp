#include "formfinding/packing/incircle_energy.h"

#include <unsupported/Eigen/AutoDiff>

#include <cmath>
#include <limits>
#include <string>

#include "formfinding/base/error.h"
#include "formfinding/mesh/laplacian.h"
#include "formfinding/mesh/mesh_geometry.h"
#include "formfinding/packing/weighted_circumcenter.h"
#include "solver/sparse_cholesky.h"

namespace ff {

const char* toString(TriangleWeighting w) {
  switch (w) {
    case TriangleWeighting::Fixed: return "fixed";
    case TriangleWeighting::Uniform: return "uniform";
    case TriangleWeighting::CurrentArea: return "current";
  }
  return "unknown";
}

const char* toString(TriangleCenter c) { return c == TriangleCenter::Incenter ? "incenter" : "barycenter"; }

MeshTopology MeshTopology::fromMesh(const TriMesh& mesh) {
  MeshTopology t;
  const int nv = static_cast<int>(mesh.n_vertices()), nf = static_cast<int>(mesh.n_faces());
  t.faces.resize(nf, 3);
  t.face_edges.resize(nf, 3);
  for (auto f : mesh.faces()) {
    auto h0 = mesh.halfedge_handle(f);
    auto h1 = mesh.next_halfedge_handle(h0);
    auto h2 = mesh.next_halfedge_handle(h1);
    t.faces(f.idx(), 0) = mesh.from_vertex_handle(h0).idx();
    t.faces(f.idx(), 1) = mesh.to_vertex_handle(h0).idx();
    t.faces(f.idx(), 2) = mesh.to_vertex_handle(h1).idx();
    t.face_edges(f.idx(), 2) = mesh.edge_handle(h0).idx();
    t.face_edges(f.idx(), 0) = mesh.edge_handle(h1).idx();
    t.face_edges(f.idx(), 1) = mesh.edge_handle(h2).idx();
  }
  t.edges = edgeMatrix(mesh);
  for (auto e : mesh.edges()) {
    auto h = mesh.halfedge_handle(e, 0);
    if (!mesh.is_boundary(e)) {
      auto g = mesh.opposite_halfedge_handle(h);
      const int i = mesh.from_vertex_handle(h).idx(), j = mesh.to_vertex_handle(h).idx();
      const int k = mesh.to_vertex_handle(mesh.next_halfedge_handle(h)).idx();
      const int m = mesh.to_vertex_handle(mesh.next_halfedge_handle(g)).idx();
      t.interior_quads.push_back({i, j, k, m});
    }
  }
  t.boundary_vertex.assign(nv, false);
  for (auto v : mesh.vertices()) t.boundary_vertex[v.idx()] = mesh.is_boundary(v);
  t.component.assign(nv, -1);
  std::vector<int> stack;
  for (int s = 0; s < nv; ++s) {
    if (t.component[s] >= 0) continue;
    const int c = t.num_components++;
    t.component[s] = c;
    stack.push_back(s);
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (auto vv : mesh.vv_range(mesh.vertex_handle(v)))
        if (t.component[vv.idx()] < 0) {
          t.component[vv.idx()] = c;
          stack.push_back(vv.idx());
        }
    }
  }
  return t;
}

namespace {

template <class T>
using Vec3 = Eigen::Matrix<T, 3, 1>;

// beta |p - c|^2 for one triangle; beta < 0 means "current area".
template <class T>
T faceEnergy(const Vec3<T>& xi, const Vec3<T>& xj, const Vec3<T>& xk, double wi, double wj, double wk,
             TriangleCenter center, double beta) {
  using std::sqrt;
  const Vec3<T> a = xj - xi, b = xk - xi;
  const Vec3<T> N = a.cross(b);
  const T nn = N.squaredNorm();
  const Vec3<T> c = xi + weightedCircumcenterOffset(a, b, N, nn, wi, wj, wk);
  Vec3<T> p;
  if (center == TriangleCenter::Incenter) {
    const T la = (xk - xj).norm(), lb = b.norm(), lc = a.norm();
    p = (la * xi + lb * xj + lc * xk) / (la + lb + lc);
  } else {
    p = (xi + xj + xk) / 3.0;
  }
  const T weight = beta < 0 ? T(sqrt(nn) / 2.0) : T(beta);
  return weight * (p - c).squaredNorm();
}

// sqrt(beta) (p - c); beta < 0 means "current area".
template <class T>
Vec3<T> faceResidualT(const Vec3<T>& xi, const Vec3<T>& xj, const Vec3<T>& xk, double wi, double wj, double wk,
                      TriangleCenter center, double beta) {
  using std::sqrt;
  const Vec3<T> a = xj - xi, b = xk - xi;
  const Vec3<T> N = a.cross(b);
  const T nn = N.squaredNorm();
  const Vec3<T> c = weightedCircumcenterOffset(a, b, N, nn, wi, wj, wk);  // relative to x_i
  Vec3<T> p;
  if (center == TriangleCenter::Incenter) {
    const T la = (xk - xj).norm(), lb = b.norm(), lc = a.norm();
    p = (lb * a + lc * b) / (la + lb + lc);
  } else {
    p = (a + b) / 3.0;
  }
  const T weight = beta < 0 ? T(sqrt(sqrt(nn) / 2.0)) : T(std::sqrt(beta));
  return weight * (p - c);
}

bool degenerate(const Eigen::Vector3d& xi, const Eigen::Vector3d& xj, const Eigen::Vector3d& xk) {
  const Eigen::Vector3d a = xj - xi, b = xk - xi;
  const double scale = a.squaredNorm() + b.squaredNorm() + (xk - xj).squaredNorm();
  return !(a.cross(b).norm() > 1e-14 * scale);
}

}  // namespace

IncircleEnergy::IncircleEnergy(const MeshTopology& topology, TriangleCenter center, TriangleWeighting weighting,
                               const Eigen::VectorXd& face_weights)
    : topo_(topology), center_(center), weighting_(weighting) {
  const Eigen::Index nf = topology.faces.rows();
  if (weighting == TriangleWeighting::Fixed) {
    if (face_weights.size() != nf)
      throw Error("fixed triangle weighting needs one weight per face (" + std::to_string(nf) + "), got " +
                  std::to_string(face_weights.size()));
    beta_ = face_weights;
  } else if (weighting == TriangleWeighting::Uniform) {
    if (face_weights.size() != 1) throw Error("uniform triangle weighting needs exactly one weight");
    beta_ = Eigen::VectorXd::Constant(nf, face_weights[0]);
  }
  if (weighting != TriangleWeighting::CurrentArea && !(beta_.size() == 0 || beta_.minCoeff() > 0))
    throw Error("triangle weights of the packing energy must be positive");
}

Eigen::VectorXd IncircleEnergy::faceWeights(const Eigen::MatrixX3d& X) const {
  if (weighting_ != TriangleWeighting::CurrentArea) return beta_;
  return faceAreas(X, topo_.faces);
}

double IncircleEnergy::value(const Eigen::MatrixX3d& X, const Eigen::VectorXd& w) const {
  const auto& F = topo_.faces;
  double s = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int i = F(f, 0), j = F(f, 1), k = F(f, 2);
    const Eigen::Vector3d xi = X.row(i), xj = X.row(j), xk = X.row(k);
    if (degenerate(xi, xj, xk)) return std::numeric_limits<double>::infinity();
    const double beta = weighting_ == TriangleWeighting::CurrentArea ? -1.0 : beta_[f];
    s += faceEnergy<double>(xi, xj, xk, w[i], w[j], w[k], center_, beta);
  }
  return s;
}

double IncircleEnergy::valueAndGradient(const Eigen::MatrixX3d& X, const Eigen::VectorXd& w,
                                        Eigen::MatrixX3d& grad) const {
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 9, 1>>;
  const auto& F = topo_.faces;
  grad.setZero(X.rows(), 3);
  double s = 0;
  bool finite = true;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int v[3] = {F(f, 0), F(f, 1), F(f, 2)};
    if (degenerate(X.row(v[0]).transpose(), X.row(v[1]).transpose(), X.row(v[2]).transpose())) {
      finite = false;
      continue;
    }
    Vec3<AD> x[3];
    for (int c = 0; c < 3; ++c)
      for (int d = 0; d < 3; ++d) x[c][d] = AD(X(v[c], d), 9, 3 * c + d);
    const double beta = weighting_ == TriangleWeighting::CurrentArea ? -1.0 : beta_[f];
    const AD e = faceEnergy<AD>(x[0], x[1], x[2], w[v[0]], w[v[1]], w[v[2]], center_, beta);
    s += e.value();
    for (int c = 0; c < 3; ++c)
      for (int d = 0; d < 3; ++d) grad(v[c], d) += e.derivatives()[3 * c + d];
  }
  return finite ? s : std::numeric_limits<double>::infinity();
}

bool IncircleEnergy::faceResidual(const Eigen::MatrixX3d& X, const Eigen::VectorXd& w, int f, Eigen::Vector3d& r,
                                  Eigen::Matrix<double, 3, 9>& dr_dx, Eigen::Matrix3d& dr_dw) const {
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 9, 1>>;
  const int v[3] = {topo_.faces(f, 0), topo_.faces(f, 1), topo_.faces(f, 2)};
  const Eigen::Vector3d x[3] = {X.row(v[0]), X.row(v[1]), X.row(v[2])};
  if (degenerate(x[0], x[1], x[2])) return false;
  Vec3<AD> xa[3];
  for (int c = 0; c < 3; ++c)
    for (int d = 0; d < 3; ++d) xa[c][d] = AD(x[c][d], 9, 3 * c + d);
  const double beta = weighting_ == TriangleWeighting::CurrentArea ? -1.0 : beta_[f];
  const Vec3<AD> ra = faceResidualT<AD>(xa[0], xa[1], xa[2], w[v[0]], w[v[1]], w[v[2]], center_, beta);
  for (int d = 0; d < 3; ++d) {
    r[d] = ra[d].value();
    dr_dx.row(d) = ra[d].derivatives().transpose();
  }
  // r = sqrt(beta) (p - c), c = c° - 1/2 grad w: dr/dw_v = sqrt(beta)/2 grad psi_v.
  const Eigen::Vector3d N = (x[1] - x[0]).cross(x[2] - x[0]);
  const double nn = N.squaredNorm();
  const double sb = beta < 0 ? std::sqrt(0.5 * std::sqrt(nn)) : std::sqrt(beta);
  for (int c = 0; c < 3; ++c) dr_dw.col(c) = 0.5 * sb * N.cross(x[(c + 2) % 3] - x[(c + 1) % 3]) / nn;
  return true;
}

Eigen::MatrixX3d IncircleEnergy::centers(const Eigen::MatrixX3d& X) const {
  const auto& F = topo_.faces;
  Eigen::MatrixX3d P(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d xi = X.row(F(f, 0)), xj = X.row(F(f, 1)), xk = X.row(F(f, 2));
    if (center_ == TriangleCenter::Incenter) {
      const double la = (xk - xj).norm(), lb = (xk - xi).norm(), lc = (xj - xi).norm();
      P.row(f) = (la * xi + lb * xj + lc * xk) / (la + lb + lc);
    } else {
      P.row(f) = (xi + xj + xk) / 3.0;
    }
  }
  return P;
}

Eigen::MatrixX3d IncircleEnergy::dualVertices(const Eigen::MatrixX3d& X, const Eigen::VectorXd& w) const {
  const auto& F = topo_.faces;
  Eigen::MatrixX3d C(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int i = F(f, 0), j = F(f, 1), k = F(f, 2);
    const Eigen::Vector3d xi = X.row(i), a = X.row(j).transpose() - xi, b = X.row(k).transpose() - xi;
    const Eigen::Vector3d N = a.cross(b);
    C.row(f) = xi + weightedCircumcenterOffset(a, b, N, N.squaredNorm(), w[i], w[j], w[k]);
  }
  return C;
}

namespace {

// grad(psi) of the three corners: N x e_opposite / |N|^2.
void basisGradients(const Eigen::Vector3d x[3], Eigen::Vector3d g[3]) {
  const Eigen::Vector3d N = (x[1] - x[0]).cross(x[2] - x[0]);
  const double nn = N.squaredNorm();
  for (int c = 0; c < 3; ++c) g[c] = N.cross(x[(c + 2) % 3] - x[(c + 1) % 3]) / nn;
}

}  // namespace

Eigen::VectorXd IncircleEnergy::weightGradient(const Eigen::MatrixX3d& X, const Eigen::VectorXd& w) const {
  const auto& F = topo_.faces;
  const Eigen::MatrixX3d P = centers(X), C = dualVertices(X, w);
  const Eigen::VectorXd beta = faceWeights(X);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(X.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d x[3] = {X.row(F(f, 0)), X.row(F(f, 1)), X.row(F(f, 2))};
    Eigen::Vector3d gp[3];
    basisGradients(x, gp);
    const Eigen::Vector3d d = P.row(f) - C.row(f);
    for (int c = 0; c < 3; ++c) g[F(f, c)] += beta[f] * d.dot(gp[c]);
  }
  return g;
}

struct OptimalWeights::Impl {
  const IncircleEnergy& energy;
  std::vector<int> unknown;  // vertex -> row, -1 for the component roots
  std::vector<int> rows;     // row -> vertex
  LaplacianAssembler assembler;
  Eigen::SparseMatrix<double> L;
  SparseCholesky chol;
  Eigen::VectorXd stars, rhs, y;  // y: last reduced solution (warm start)
  Impl(const IncircleEnergy& e, const std::vector<int>& u)
      : energy(e), unknown(u), assembler(e.topology().edges, u) {}
};

namespace {
std::vector<int> unknownIndex(const MeshTopology& t) {
  std::vector<int> idx(t.numVertices(), -1);
  std::vector<bool> root_seen(t.num_components, false);
  int r = 0;
  for (int v = 0; v < t.numVertices(); ++v) {
    if (!root_seen[t.component[v]]) {
      root_seen[t.component[v]] = true;
      continue;
    }
    idx[v] = r++;
  }
  return idx;
}
}  // namespace

OptimalWeights::OptimalWeights(const IncircleEnergy& energy, int max_cg_iterations)
    : impl_(std::make_unique<Impl>(energy, unknownIndex(energy.topology()))), max_cg_(max_cg_iterations) {
  impl_->rows.assign(impl_->assembler.size(), -1);
  for (size_t v = 0; v < impl_->unknown.size(); ++v)
    if (impl_->unknown[v] >= 0) impl_->rows[impl_->unknown[v]] = static_cast<int>(v);
}

OptimalWeights::~OptimalWeights() = default;

Eigen::VectorXd OptimalWeights::solve(const Eigen::MatrixX3d& X) {
  Impl& m = *impl_;
  const MeshTopology& t = m.energy.topology();
  const auto& F = t.faces;
  const Eigen::VectorXd beta = m.energy.faceWeights(X);
  const Eigen::MatrixX3d P = m.energy.centers(X);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(X.rows());
  m.stars.setZero(t.edges.rows());
  Eigen::VectorXd b = Eigen::VectorXd::Zero(X.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d x[3] = {X.row(F(f, 0)), X.row(F(f, 1)), X.row(F(f, 2))};
    const Eigen::Vector3d a = x[1] - x[0], bb = x[2] - x[0];
    const Eigen::Vector3d N = a.cross(bb);
    const double nn = N.squaredNorm();
    if (!(nn > 0)) throw Error("degenerate triangle " + std::to_string(f) + " in the weight solve of the packing");
    const Eigen::Vector3d circ = x[0] + weightedCircumcenterOffset(a, bb, N, nn, 0.0, 0.0, 0.0);  // w = 0
    const Eigen::Vector3d g = circ - P.row(f).transpose();
    Eigen::Vector3d gp[3];
    basisGradients(x, gp);
    for (int c = 0; c < 3; ++c) {
      b[F(f, c)] += beta[f] * gp[c].dot(g);
      // beta/A * cot/2 at corner c for the opposite edge = beta (u.v)/|N|^2.
      const Eigen::Vector3d u = x[(c + 1) % 3] - x[c], v = x[(c + 2) % 3] - x[c];
      m.stars[t.face_edges(f, c)] += beta[f] * u.dot(v) / nn;
    }
  }
  m.assembler.assemble(m.stars, m.L);
  m.rhs.resize(m.assembler.size());
  for (int r = 0; r < m.assembler.size(); ++r) m.rhs[r] = 2.0 * b[m.rows[r]];
  if (!m.chol.analyzed()) m.chol.analyze(m.L);
  bool solved = false;
  const double rhs_norm = m.rhs.norm();
  if (!refresh_ && m.y.size() == m.rhs.size() && rhs_norm > 0) {
    // Preconditioned conjugate gradients with the stale factor.
    Eigen::VectorXd x = m.y;
    Eigen::VectorXd r = m.rhs - m.L * x;
    Eigen::VectorXd z = m.chol.solve(r);
    Eigen::VectorXd p = z;
    double rz = r.dot(z);
    for (int it = 0; it < max_cg_; ++it) {
      if (r.norm() <= 1e-13 * rhs_norm) {
        solved = true;
        break;
      }
      const Eigen::VectorXd Ap = m.L * p;
      const double pAp = p.dot(Ap);
      if (!(pAp > 0)) break;
      const double alpha = rz / pAp;
      x += alpha * p;
      r -= alpha * Ap;
      ++cg_iterations_;
      z = m.chol.solve(r);
      const double rz_new = r.dot(z);
      p = z + (rz_new / rz) * p;
      rz = rz_new;
    }
    if (!solved && r.norm() <= 1e-13 * rhs_norm) solved = true;
    if (solved) m.y = x;
  }
  if (!solved) {
    ++factorizations_;
    if (!m.chol.factorize(m.L)) {
      refresh_ = true;
      throw Error("the weight system of the packing is not positive definite (degenerate triangles)");
    }
    m.y = m.chol.solve(m.rhs);
    refresh_ = false;
  }
  const Eigen::VectorXd& y = m.y;
  Eigen::VectorXd w = Eigen::VectorXd::Zero(X.rows());
  for (int r = 0; r < m.assembler.size(); ++r) w[m.rows[r]] = y[r];
  return w;
}

}  // namespace ff
