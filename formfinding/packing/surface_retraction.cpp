#include "formfinding/packing/surface_retraction.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include <Eigen/Geometry>

#include "formfinding/base/error.h"
#include "formfinding/base/format_number.h"

namespace ff {

const char* toString(BoundaryMode m) {
  switch (m) {
    case BoundaryMode::Slide: return "slide";
    case BoundaryMode::Fixed: return "fixed";
    case BoundaryMode::Free: return "free";
  }
  return "unknown";
}

std::vector<VertexFreedom> vertexFreedoms(const std::vector<bool>& boundary_vertex, BoundaryMode boundary,
                                          const std::vector<int>& pins, const std::vector<int>& surface) {
  const int nv = static_cast<int>(boundary_vertex.size());
  std::vector<VertexFreedom> freedom(nv, VertexFreedom::Surface);
  for (int v = 0; v < nv; ++v)
    if (boundary_vertex[v]) {
      if (boundary == BoundaryMode::Slide) freedom[v] = VertexFreedom::Curve;
      if (boundary == BoundaryMode::Fixed) freedom[v] = VertexFreedom::Fixed;
    }
  const auto check = [nv](int v, const char* what) {
    if (v < 0 || v >= nv)
      throw Error(std::string(what) + " vertex id " + std::to_string(v) + " is out of range (the mesh has " +
                  std::to_string(nv) + " vertices, ids from 0)");
  };
  for (int v : surface) {
    check(v, "free-edge");
    freedom[v] = VertexFreedom::Surface;
  }
  for (int v : pins) {
    check(v, "pinned");
    freedom[v] = VertexFreedom::Fixed;
  }
  return freedom;
}

void tangentBasis(const Eigen::Vector3d& n, Eigen::Vector3d& t1, Eigen::Vector3d& t2) {
  const Eigen::Vector3d a = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  t1 = (a - a.dot(n) * n).normalized();
  t2 = n.cross(t1);
}

SurfaceRetraction::SurfaceRetraction(const SurfaceProjector& projector, std::vector<VertexFreedom> freedom)
    : projector_(projector), freedom_(std::move(freedom)), first_(freedom_.size(), 0) {
  for (size_t v = 0; v < freedom_.size(); ++v) {
    first_[v] = coordinates_;
    coordinates_ += freedom_[v] == VertexFreedom::Surface ? 2 : freedom_[v] == VertexFreedom::Curve ? 1 : 0;
  }
  const bool any_curve =
      std::any_of(freedom_.begin(), freedom_.end(), [](VertexFreedom d) { return d == VertexFreedom::Curve; });
  if (any_curve && !projector_.hasBoundary())
    throw Error("the mesh has a boundary but the reference has none, so boundary vertices cannot slide on it; "
                "give a reference with the same boundary");
}

int SurfaceRetraction::numFixed() const {
  return static_cast<int>(std::count(freedom_.begin(), freedom_.end(), VertexFreedom::Fixed));
}

void SurfaceRetraction::start(const Eigen::MatrixX3d& X, double max_distance, Eigen::MatrixX3d& projected,
                              ReferenceLinearization& at_projected) const {
  const int nv = numVertices();
  const double diag = projector_.boundingBoxDiagonal();
  at_projected.normal = Eigen::MatrixX3d::Zero(nv, 3);
  at_projected.tangent = Eigen::MatrixX3d::Zero(nv, 3);
  projected = X;
  for (int v = 0; v < nv; ++v) {
    const SurfaceProjector::SurfaceHit hit = projector_.closestPoint(X.row(v).transpose());
    const double d = hit.distance;
    if (d > max_distance * diag)
      throw Error("the reference does not cover the mesh: vertex " + std::to_string(v) + " is " + formatNumber(d, 3) +
                  " away from it (" + formatNumber(d / diag, 3) + " of its diagonal, limit " +
                  formatNumber(max_distance, 3) + "); give a reference of the same surface");
    at_projected.normal.row(v) = hit.normal.transpose();
    if (freedom_[v] == VertexFreedom::Surface) projected.row(v) = hit.point.transpose();
    if (freedom_[v] == VertexFreedom::Curve) {
      const SurfaceProjector::CurveHit ch = projector_.closestBoundaryPoint(X.row(v).transpose());
      const double dc = ch.distance;
      if (dc > max_distance * diag)
        throw Error("boundary vertex " + std::to_string(v) + " is " + formatNumber(dc, 3) +
                    " away from the reference's boundary; give a reference with the same boundary");
      projected.row(v) = ch.point.transpose();
      at_projected.tangent.row(v) = ch.tangent.transpose();
    }
  }
}

void SurfaceRetraction::project(Eigen::MatrixX3d& P) const {
  for (int v = 0; v < numVertices(); ++v) {
    if (freedom_[v] == VertexFreedom::Surface) P.row(v) = projector_.closestPoint(P.row(v).transpose()).point.transpose();
    if (freedom_[v] == VertexFreedom::Curve)
      P.row(v) = projector_.closestBoundaryPoint(P.row(v).transpose()).point.transpose();
  }
}

void SurfaceRetraction::linearize(const Eigen::MatrixX3d& X, ReferenceLinearization& at_X) const {
  for (int v = 0; v < numVertices(); ++v) {
    if (freedom_[v] == VertexFreedom::Surface)
      at_X.normal.row(v) = projector_.closestPoint(X.row(v).transpose()).normal.transpose();
    if (freedom_[v] == VertexFreedom::Curve)
      at_X.tangent.row(v) = projector_.closestBoundaryPoint(X.row(v).transpose()).tangent.transpose();
  }
}

void SurfaceRetraction::frames(const ReferenceLinearization& lin, TangentFrames& out) const {
  const int nv = numVertices();
  out.t1.resize(nv, 3);
  out.t2.resize(nv, 3);
  out.normal.resize(nv, 3);
  for (int v = 0; v < nv; ++v) {
    out.normal.row(v).setZero();
    if (freedom_[v] == VertexFreedom::Surface) {
      const Eigen::Vector3d n = lin.normal.row(v).transpose();
      Eigen::Vector3d t1, t2;
      tangentBasis(n, t1, t2);
      out.t1.row(v) = t1.transpose();
      out.t2.row(v) = t2.transpose();
      out.normal.row(v) = n.transpose();
    } else if (freedom_[v] == VertexFreedom::Curve) {
      out.t1.row(v) = lin.tangent.row(v);
      out.t2.row(v).setZero();
    } else {
      out.t1.row(v).setZero();
      out.t2.row(v).setZero();
    }
  }
}

void SurfaceRetraction::displace(const Eigen::MatrixX3d& X, const TangentFrames& frames, const Eigen::VectorXd& u,
                                 double h, Eigen::MatrixX3d& P) const {
  P = X;
  for (int v = 0; v < numVertices(); ++v) {
    if (freedom_[v] == VertexFreedom::Surface)
      P.row(v) += h * (u[first_[v]] * frames.t1.row(v) + u[first_[v] + 1] * frames.t2.row(v));
    else if (freedom_[v] == VertexFreedom::Curve)
      P.row(v) += h * u[first_[v]] * frames.t1.row(v);
  }
}

void SurfaceRetraction::retract(const Eigen::MatrixX3d& P, const TangentFrames& frames, const Eigen::VectorXd& u,
                                double h, Eigen::MatrixX3d& moved, TangentFrames& moved_frames) const {
  const int nv = numVertices();
  moved.resize(nv, 3);
  moved_frames.t1.resize(nv, 3);
  moved_frames.t2.resize(nv, 3);
  moved_frames.normal.resize(nv, 3);
  for (int v = 0; v < nv; ++v) {
    const int s = first_[v];
    moved_frames.normal.row(v).setZero();
    if (freedom_[v] == VertexFreedom::Surface) {
      const Eigen::Vector3d q =
          P.row(v).transpose() + h * (u[s] * frames.t1.row(v) + u[s + 1] * frames.t2.row(v)).transpose();
      const SurfaceProjector::SurfaceHit hit = projector_.closestPoint(q);
      Eigen::Vector3d t1, t2;
      tangentBasis(hit.normal, t1, t2);
      moved.row(v) = hit.point.transpose();
      moved_frames.t1.row(v) = t1.transpose();
      moved_frames.t2.row(v) = t2.transpose();
      moved_frames.normal.row(v) = hit.normal.transpose();
    } else if (freedom_[v] == VertexFreedom::Curve) {
      const Eigen::Vector3d q = P.row(v).transpose() + h * u[s] * frames.t1.row(v).transpose();
      const SurfaceProjector::CurveHit hit = projector_.closestBoundaryPoint(q);
      moved.row(v) = hit.point.transpose();
      moved_frames.t1.row(v) = hit.tangent.transpose();
      moved_frames.t2.row(v).setZero();
    } else {
      moved.row(v) = P.row(v);
      moved_frames.t1.row(v).setZero();
      moved_frames.t2.row(v).setZero();
    }
  }
}

}  // namespace ff
