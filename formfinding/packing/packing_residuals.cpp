#include "formfinding/packing/packing_residuals.h"

namespace ff {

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

bool schiftnerResidual(const Eigen::MatrixX3d& X, const std::array<int, 4>& q, double& r,
                       std::array<Eigen::Vector3d, 4>& dr_dx) {
  const int pairs[4][2] = {{q[0], q[3]}, {q[1], q[2]}, {q[3], q[1]}, {q[2], q[0]}};
  const double sign[4] = {1, 1, -1, -1};
  auto slot = [&](int v) { return v == q[0] ? 0 : v == q[1] ? 1 : v == q[2] ? 2 : 3; };
  r = 0;
  for (auto& d : dr_dx) d.setZero();
  for (int p = 0; p < 4; ++p) {
    const Eigen::Vector3d d = X.row(pairs[p][1]) - X.row(pairs[p][0]);
    const double l = d.norm();
    if (!(l > 0)) return false;
    r += sign[p] * l;
    dr_dx[slot(pairs[p][1])] += sign[p] * d / l;
    dr_dx[slot(pairs[p][0])] -= sign[p] * d / l;
  }
  return true;
}

PackingUnknowns packingUnknowns(const SurfaceRetraction& retraction, const MeshTopology& topology, bool with_weights) {
  const int nv = retraction.numVertices();
  PackingUnknowns u;
  u.freedom.resize(nv);
  u.coordinate.resize(nv);
  for (int v = 0; v < nv; ++v) {
    u.freedom[v] = retraction.freedom(v);
    u.coordinate[v] = retraction.firstCoordinate(v);
  }
  u.coordinates = retraction.numCoordinates();
  u.weight.assign(nv, -1);
  int nw = 0;
  if (with_weights) {
    std::vector<bool> root(topology.num_components, false);
    for (int v = 0; v < nv; ++v) {
      if (!root[topology.component[v]]) {
        root[topology.component[v]] = true;
        continue;
      }
      u.weight[v] = u.coordinates + nw++;
    }
  }
  u.size = u.coordinates + nw;
  return u;
}

PackingResiduals::PackingResiduals(const MeshTopology& topology, const IncircleEnergy* energy,
                                   const PackingUnknowns& unknowns, double h, double scale, const FreeEdgeShape* shape)
    : topo_(topology),
      energy_(energy),
      unknowns_(unknowns),
      shape_(shape),
      energy_blocks_(energy ? static_cast<int>(topology.faces.rows()) : static_cast<int>(topology.interior_quads.size())),
      h_(h),
      sq_(std::sqrt(scale)) {}

int PackingResiduals::numBlocks() const { return energy_blocks_ + (shape_ ? shape_->numRows() : 0); }

int PackingResiduals::blockUnknowns(int e, int* idx) const {
  int nl = 0;
  if (e >= energy_blocks_) {
    int vs[2];
    const int n = shape_->rowVertices(e - energy_blocks_, vs);
    for (int i = 0; i < n; ++i) {
      const int v = vs[i];
      if (unknowns_.freedom[v] != VertexFreedom::Fixed) idx[nl++] = unknowns_.coordinate[v];
      if (unknowns_.freedom[v] == VertexFreedom::Surface) idx[nl++] = unknowns_.coordinate[v] + 1;
    }
    return nl;
  }
  const int corners = energy_ ? 3 : 4;
  for (int c = 0; c < corners; ++c) {
    const int v = energy_ ? topo_.faces(e, c) : topo_.interior_quads[e][c];
    if (unknowns_.freedom[v] != VertexFreedom::Fixed) idx[nl++] = unknowns_.coordinate[v];
    if (unknowns_.freedom[v] == VertexFreedom::Surface) idx[nl++] = unknowns_.coordinate[v] + 1;
    if (unknowns_.weight[v] >= 0) idx[nl++] = unknowns_.weight[v];
  }
  return nl;
}

bool PackingResiduals::block(int e, const Eigen::MatrixX3d& X, const Eigen::MatrixX3d& T1, const Eigen::MatrixX3d& T2,
                             const Eigen::VectorXd& w, ResidualBlock& out) const {
  if (e >= energy_blocks_) {
    shape_->row(e - energy_blocks_, X, T1, T2, unknowns_.freedom, unknowns_.coordinate, out);
    return true;
  }
  return energy_ ? incircleBlock(e, X, T1, T2, w, out) : schiftnerBlock(e, X, T1, T2, out);
}

bool PackingResiduals::incircleBlock(int f, const Eigen::MatrixX3d& X, const Eigen::MatrixX3d& R1,
                                     const Eigen::MatrixX3d& R2, const Eigen::VectorXd& w, ResidualBlock& out) const {
  Eigen::Matrix<double, 3, 9> Jx;
  Eigen::Matrix3d Jw;
  if (!energy_->faceResidual(X, w, f, out.r, Jx, Jw)) return false;
  const double sq = sq_, h = h_;
  out.r *= sq;
  int nl = 0;
  for (int c = 0; c < 3; ++c) {
    const int v = topo_.faces(f, c);
    if (unknowns_.freedom[v] != VertexFreedom::Fixed) {
      out.J.col(nl).head<3>() = sq * h * Jx.block<3, 3>(0, 3 * c) * R1.row(v).transpose();
      out.idx[nl++] = unknowns_.coordinate[v];
    }
    if (unknowns_.freedom[v] == VertexFreedom::Surface) {
      out.J.col(nl).head<3>() = sq * h * Jx.block<3, 3>(0, 3 * c) * R2.row(v).transpose();
      out.idx[nl++] = unknowns_.coordinate[v] + 1;
    }
    if (unknowns_.weight[v] >= 0) {
      out.J.col(nl).head<3>() = sq * Jw.col(c);
      out.idx[nl++] = unknowns_.weight[v];
    }
  }
  out.rows = 3;
  out.unknowns = nl;
  out.value = out.r.squaredNorm();
  return true;
}

bool PackingResiduals::schiftnerBlock(int e, const Eigen::MatrixX3d& X, const Eigen::MatrixX3d& R1,
                                      const Eigen::MatrixX3d& R2, ResidualBlock& out) const {
  const auto& q = topo_.interior_quads[e];
  double res = 0;
  std::array<Eigen::Vector3d, 4> gv;  // d res / d x of q[0..3]
  if (!schiftnerResidual(X, q, res, gv)) return false;
  const double sq = sq_, h = h_;
  int nl = 0;
  for (int c = 0; c < 4; ++c) {
    const int v = q[c];
    if (unknowns_.freedom[v] != VertexFreedom::Fixed) {
      out.J(0, nl) = sq * h * gv[c].dot(R1.row(v).transpose());
      out.idx[nl++] = unknowns_.coordinate[v];
    }
    if (unknowns_.freedom[v] == VertexFreedom::Surface) {
      out.J(0, nl) = sq * h * gv[c].dot(R2.row(v).transpose());
      out.idx[nl++] = unknowns_.coordinate[v] + 1;
    }
  }
  out.r = Eigen::Vector3d(sq * res, 0, 0);
  out.rows = 1;
  out.unknowns = nl;
  out.value = out.r[0] * out.r[0];
  return true;
}

}  // namespace ff
