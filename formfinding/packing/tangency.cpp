#include "formfinding/packing/tangency.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "formfinding/mesh/mesh_geometry.h"

namespace ff {

TangencyMeasure measureTangency(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F) {
  const Eigen::Index nv = X.rows();
  TangencyMeasure m;
  Eigen::VectorXd tmin = Eigen::VectorXd::Constant(nv, std::numeric_limits<double>::infinity());
  Eigen::VectorXd tmax = Eigen::VectorXd::Constant(nv, -std::numeric_limits<double>::infinity());
  Eigen::VectorXd tsum = Eigen::VectorXd::Zero(nv);
  Eigen::VectorXi count = Eigen::VectorXi::Zero(nv);
  double length_sum = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    double l[3];  // l[c]: length of the side opposite corner c
    for (int c = 0; c < 3; ++c) l[c] = (X.row(F(f, (c + 2) % 3)) - X.row(F(f, (c + 1) % 3))).norm();
    const double s = 0.5 * (l[0] + l[1] + l[2]);
    length_sum += 2 * s;  // each interior edge counted twice, boundary edges once: a face-weighted mean
    for (int c = 0; c < 3; ++c) {
      const int v = F(f, c);
      const double t = s - l[c];
      tmin[v] = std::min(tmin[v], t);
      tmax[v] = std::max(tmax[v], t);
      tsum[v] += t;
      ++count[v];
    }
  }
  m.mean_edge_length = F.rows() > 0 ? length_sum / (3.0 * F.rows()) : 0.0;
  m.spread = Eigen::VectorXd::Zero(nv);
  m.radius = Eigen::VectorXd::Zero(nv);
  double sq = 0;
  for (Eigen::Index v = 0; v < nv; ++v) {
    if (count[v] == 0) continue;
    m.spread[v] = (tmax[v] - tmin[v]) / m.mean_edge_length;
    m.radius[v] = tsum[v] / count[v];
    sq += m.spread[v] * m.spread[v];
  }
  m.max = nv > 0 ? m.spread.maxCoeff() : 0.0;
  m.rms = nv > 0 ? std::sqrt(sq / nv) : 0.0;
  return m;
}

TangencyMeasure measureTangency(const TriMesh& mesh) { return measureTangency(vertexMatrix(mesh), faceMatrix(mesh)); }

Incircles faceIncircles(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F) {
  Incircles circles;
  circles.centre.resize(F.rows(), 3);
  circles.radius.resize(F.rows());
  circles.normal.resize(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d A = X.row(F(f, 0)), B = X.row(F(f, 1)), C = X.row(F(f, 2));
    const double a = (B - C).norm(), b = (C - A).norm(), c = (A - B).norm(), s = a + b + c;
    const Eigen::Vector3d n = triangleNormal(A, B, C);
    if (!(s > 0) || !(n.norm() > 0) || !std::isfinite(n.norm() / s)) {
      circles.centre.row(f) = ((A + B + C) / 3).transpose();
      circles.radius[f] = 0;
      circles.normal.row(f).setZero();
      continue;
    }
    circles.centre.row(f) = ((a * A + b * B + c * C) / s).transpose();
    circles.radius[f] = n.norm() / s;  // 2 area / perimeter
    circles.normal.row(f) = n.normalized().transpose();
  }
  return circles;
}

}  // namespace ff
