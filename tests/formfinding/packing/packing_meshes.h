#pragma once
// Small meshes of smooth surfaces for the packing and well-centring tests and benchmarks:
// icospheres, spherical caps with an exactly circular boundary ring, planar meshes that are exact
// incircle packings, and "bad" meshes made by sliding vertices along the surface (connectivity
// kept) or pushing them off it.
#include <Eigen/Core>
#include <cmath>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "formfinding/mesh/mesh.h"

namespace fftest {

// Icosphere of the given subdivision level (10*4^level + 2 vertices), radius r, outward ccw faces.
inline ff::TriMesh icosphere(int level, double r = 1.0) {
  const double p = (1 + std::sqrt(5.0)) / 2;
  std::vector<Eigen::Vector3d> V = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0}, {0, -1, p}, {0, 1, p},
                                    {0, -1, -p}, {0, 1, -p}, {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  std::vector<Eigen::Vector3i> F = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                    {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                                    {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (auto& v : V) v.normalize();
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      V.push_back((V[a] + V[b]).normalized());
      return mid[key] = static_cast<int>(V.size()) - 1;
    };
    std::vector<Eigen::Vector3i> G;
    for (const auto& f : F) {
      const int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      G.push_back({f[0], a, c});
      G.push_back({f[1], b, a});
      G.push_back({f[2], c, b});
      G.push_back({a, b, c});
    }
    F = G;
  }
  Eigen::MatrixX3d X(V.size(), 3);
  for (size_t i = 0; i < V.size(); ++i) X.row(i) = r * V[i].transpose();
  Eigen::MatrixX3i Fm(F.size(), 3);
  for (size_t i = 0; i < F.size(); ++i) {
    Fm.row(i) = F[i].transpose();
    const Eigen::Vector3d a = X.row(F[i][0]), b = X.row(F[i][1]), c = X.row(F[i][2]);
    if ((b - a).cross(c - a).dot(a + b + c) < 0) std::swap(Fm(i, 1), Fm(i, 2));
  }
  return ff::buildMesh(X, Fm);
}

// Spherical cap of the unit sphere around +z with polar opening angle theta: a hexagonal-disk
// connectivity with `rings` rings (ring k has 6k vertices at polar angle k*theta/rings, evenly
// spaced in azimuth). The outer ring lies exactly on the circle; a cap with rings = m * rings has
// the coarse boundary vertices among its own. Faces ccw seen from outside.
inline ff::TriMesh sphericalCap(int rings, double theta = 1.0) {
  std::vector<Eigen::Vector3d> V = {{0, 0, 1}};
  std::vector<int> start = {0};
  for (int k = 1; k <= rings; ++k) {
    start.push_back(static_cast<int>(V.size()));
    const double polar = k * theta / rings;
    for (int m = 0; m < 6 * k; ++m) {
      const double az = 2 * M_PI * m / (6 * k);
      V.push_back({std::sin(polar) * std::cos(az), std::sin(polar) * std::sin(az), std::cos(polar)});
    }
  }
  auto ring = [&](int k, int idx) {
    if (k == 0) return 0;
    const int n = 6 * k;
    return start[k] + ((idx % n) + n) % n;
  };
  std::vector<Eigen::Vector3i> F;
  for (int k = 1; k <= rings; ++k)
    for (int s = 0; s < 6; ++s)
      for (int t = 0; t < k; ++t) {
        const int a = ring(k, s * k + t), b = ring(k, s * k + t + 1), c = ring(k - 1, s * (k - 1) + t);
        F.push_back({a, b, c});
        if (t < k - 1) F.push_back({c, b, ring(k - 1, s * (k - 1) + t + 1)});
      }
  Eigen::MatrixX3d X(V.size(), 3);
  for (size_t i = 0; i < V.size(); ++i) X.row(i) = V[i].transpose();
  Eigen::MatrixX3i Fm(F.size(), 3);
  for (size_t i = 0; i < F.size(); ++i) {
    Fm.row(i) = F[i].transpose();
    const Eigen::Vector3d a = X.row(F[i][0]), b = X.row(F[i][1]), c = X.row(F[i][2]);
    if ((b - a).cross(c - a).dot(a + b + c) < 0) std::swap(Fm(i, 1), Fm(i, 2));
  }
  return ff::buildMesh(X, Fm);
}

// Torus (major radius R, minor r) as an n x m grid of quads split along one diagonal; faces ccw
// seen from outside.
inline ff::TriMesh torus(int n, int m, double R = 1.0, double r = 0.4, double jitter = 0.0, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixX3d X(n * m, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double a = 2 * M_PI * (i + jitter * u(rng)) / n, b = 2 * M_PI * (j + jitter * u(rng)) / m;
      X.row(i * m + j) << (R + r * std::cos(b)) * std::cos(a), (R + r * std::cos(b)) * std::sin(a), r * std::sin(b);
    }
  Eigen::MatrixX3i F(2 * n * m, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const int a = i * m + j, b = ((i + 1) % n) * m + j, c = ((i + 1) % n) * m + (j + 1) % m, d = i * m + (j + 1) % m;
      F.row(2 * (i * m + j)) << a, b, c;
      F.row(2 * (i * m + j) + 1) << a, c, d;
    }
  return ff::buildMesh(X, F);
}

// n values drawn uniformly from [-scale, scale] (std::mt19937 seeded with `seed`).
inline Eigen::VectorXd uniformRandomVector(Eigen::Index n, double scale, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

inline double meanEdgeLength(const ff::TriMesh& m) {
  double s = 0;
  for (auto e : m.edges()) s += m.calc_edge_length(e);
  return s / m.n_edges();
}

// Slides every vertex of a mesh lying on the unit sphere along the sphere by `amount` mean edge
// lengths in a random tangent direction; boundary vertices (on a circle z = const) slide along
// their circle. Connectivity kept.
inline ff::TriMesh slideOnUnitSphere(const ff::TriMesh& m, double amount, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(0, 2 * M_PI), sign(-1, 1);
  const double h = meanEdgeLength(m);
  ff::TriMesh out = m;
  for (auto v : out.vertices()) {
    const Eigen::Vector3d p = ff::toEigen(out.point(v));
    Eigen::Vector3d q;
    if (out.is_boundary(v)) {
      const double rho = std::hypot(p.x(), p.y());
      const double az = std::atan2(p.y(), p.x()) + sign(rng) * amount * h / rho;
      q = {rho * std::cos(az), rho * std::sin(az), p.z()};
    } else {
      const Eigen::Vector3d n = p.normalized();
      Eigen::Vector3d a = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
      const Eigen::Vector3d t1 = (a - a.dot(n) * n).normalized(), t2 = n.cross(t1);
      const double phi = angle(rng);
      q = (p + amount * h * (std::cos(phi) * t1 + std::sin(phi) * t2)).normalized() * p.norm();
    }
    out.set_point(v, ff::toOpenMesh(q));
  }
  return out;
}

// Moves interior vertices radially by a uniform random amount in [-amount, amount] * mean edge length.
inline ff::TriMesh radialNoise(const ff::TriMesh& m, double amount, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const double h = meanEdgeLength(m);
  ff::TriMesh out = m;
  for (auto v : out.vertices()) {
    if (out.is_boundary(v)) continue;
    const Eigen::Vector3d p = ff::toEigen(out.point(v));
    out.set_point(v, ff::toOpenMesh(p + amount * h * u(rng) * p.normalized()));
  }
  return out;
}

// A planar triangle strip that is an exact incircle packing for the given vertex radii: vertex n
// (n >= 2) touches vertices n-1 and n-2, so l_ij = r_i + r_j on every edge.
inline ff::TriMesh packedStrip(const std::vector<double>& r) {
  const int n = static_cast<int>(r.size());
  Eigen::MatrixX3d X = Eigen::MatrixX3d::Zero(n, 3);
  X(1, 0) = r[0] + r[1];
  Eigen::MatrixX3i F(n - 2, 3);
  for (int k = 2; k < n; ++k) {
    // Triangle (k-2, k-1, k), alternating sides so the strip runs along x.
    const int a = k - 2, b = k - 1;
    const double la = r[a] + r[k], lb = r[b] + r[k], lab = r[a] + r[b];
    const Eigen::Vector3d pa = X.row(a), pb = X.row(b);
    const Eigen::Vector3d ex = (pb - pa) / lab;
    Eigen::Vector3d ey(-ex.y(), ex.x(), 0);
    const double x = (la * la - lb * lb + lab * lab) / (2 * lab);
    const double y = std::sqrt(std::max(0.0, la * la - x * x));
    const double side = (k % 2 == 0) ? 1.0 : -1.0;
    X.row(k) = (pa + x * ex + side * y * ey).transpose();
    F.row(k - 2) << a, b, k;
    const Eigen::Vector3d p0 = X.row(a), p1 = X.row(b), p2 = X.row(k);
    if ((p1 - p0).cross(p2 - p0).z() < 0) std::swap(F(k - 2, 1), F(k - 2, 2));
  }
  return ff::buildMesh(X, F);
}

// Equilateral triangle grid (nx x ny vertices, unit edge), an exact packing with r = 1/2.
inline ff::TriMesh equilateralGrid(int nx, int ny) {
  Eigen::MatrixX3d X(nx * ny, 3);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) X.row(j * nx + i) << i + 0.5 * (j % 2), j * std::sqrt(3.0) / 2, 0;
  std::vector<Eigen::Vector3i> F;
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const int a = j * nx + i, b = a + 1, c = a + nx, d = c + 1;
      if (j % 2 == 0) {
        F.push_back({a, b, c});
        F.push_back({b, d, c});
      } else {
        F.push_back({a, d, c});
        F.push_back({a, b, d});
      }
    }
  Eigen::MatrixX3i Fm(F.size(), 3);
  for (size_t i = 0; i < F.size(); ++i) Fm.row(i) = F[i].transpose();
  return ff::buildMesh(X, Fm);
}

}  // namespace fftest
