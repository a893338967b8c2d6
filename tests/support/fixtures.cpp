#include "support/fixtures.h"

#include <cmath>
#include <cstdint>
#include <map>
#include <stdexcept>

#include <Eigen/Geometry>

namespace fftest {

namespace {

// Cotangent of the angle at `apex` in the triangle (apex, p, q).
double cotAt(const OpenMesh::Vec3d& apex, const OpenMesh::Vec3d& p, const OpenMesh::Vec3d& q) {
  const OpenMesh::Vec3d a = p - apex, b = q - apex;
  return OpenMesh::dot(a, b) / OpenMesh::cross(a, b).norm();
}

// Lawson flips until every interior edge is locally Delaunay (opposite angles sum <= pi), then a
// rebuild so that the mesh has no flip history. Planar meshes only (terminates there).
ff::TriMesh makeDelaunay(ff::TriMesh mesh) {
  for (int sweep = 0; sweep < 1000; ++sweep) {
    int flips = 0;
    for (auto e : mesh.edges()) {
      if (mesh.is_boundary(e)) continue;
      const auto h0 = mesh.halfedge_handle(e, 0), h1 = mesh.halfedge_handle(e, 1);
      const auto& a = mesh.point(mesh.from_vertex_handle(h0));
      const auto& b = mesh.point(mesh.to_vertex_handle(h0));
      const auto& c = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h0)));
      const auto& d = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h1)));
      if (cotAt(c, a, b) + cotAt(d, a, b) < -1e-12 && mesh.is_flip_ok(e)) {
        mesh.flip(e);
        ++flips;
      }
    }
    if (flips == 0) return ff::buildMesh(ff::vertexMatrix(mesh), ff::faceMatrix(mesh));
  }
  throw std::logic_error("fixtures: Delaunay flips did not terminate");
}

// Deterministic value in [-1, 1] (splitmix64 of the key).
double hashUnit(uint64_t key) {
  uint64_t z = key + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) / static_cast<double>(1ull << 52) - 1.0;
}

ff::TriMesh fromLists(const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3i>& faces) {
  Eigen::MatrixX3d V(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i) V.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  Eigen::MatrixX3i F(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) F.row(static_cast<Eigen::Index>(f)) = faces[f].transpose();
  return ff::buildMesh(V, F);
}

}  // namespace

ff::TriMesh delaunayDisk(int rings) {
  if (rings < 1) throw std::invalid_argument("delaunayDisk: rings must be >= 1");
  std::vector<Eigen::Vector3d> points = {Eigen::Vector3d::Zero()};
  std::vector<int> ring_start = {0};
  for (int r = 1; r <= rings; ++r) {
    ring_start.push_back(static_cast<int>(points.size()));
    const int n = 6 * r;
    const double radius = static_cast<double>(r) / rings;
    for (int k = 0; k < n; ++k) {
      const double t = 2 * M_PI * k / n;
      points.emplace_back(radius * std::cos(t), radius * std::sin(t), 0.0);
    }
  }
  std::vector<Eigen::Vector3i> faces;
  for (int r = 1; r <= rings; ++r) {
    const int n0 = r == 1 ? 1 : 6 * (r - 1), n1 = 6 * r;
    const int s0 = ring_start[static_cast<size_t>(r - 1)], s1 = ring_start[static_cast<size_t>(r)];
    if (r == 1) {
      for (int j = 0; j < n1; ++j) faces.emplace_back(0, s1 + j, s1 + (j + 1) % n1);
      continue;
    }
    // Zip the two rings by angle: each triangle advances along one of them (ccw).
    int i = 0, j = 0;
    while (i < n0 || j < n1) {
      const double next_inner = static_cast<double>(i + 1) / n0, next_outer = static_cast<double>(j + 1) / n1;
      if (j < n1 && (i == n0 || next_outer <= next_inner)) {
        faces.emplace_back(s0 + i % n0, s1 + j, s1 + (j + 1) % n1);
        ++j;
      } else {
        faces.emplace_back(s0 + i, s1 + j % n1, s0 + (i + 1) % n0);
        ++i;
      }
    }
  }
  return makeDelaunay(fromLists(points, faces));
}

ff::TriMesh obtuseWithHole() {
  const int n = 8;  // grid cells per side
  const double h = 2.0 / n;
  auto inHole = [](int ci, int cj) { return (ci == 3 || ci == 4) && (cj == 3 || cj == 4); };  // cells
  std::vector<int> id((n + 1) * (n + 1), -1);
  std::vector<Eigen::Vector3d> points;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      if (i == 4 && j == 4) continue;  // the grid point inside the hole
      const bool outer = i == 0 || j == 0 || i == n || j == n;
      const bool hole = std::max(std::abs(i - 4), std::abs(j - 4)) == 1;
      Eigen::Vector3d p(-1 + i * h, -1 + j * h, 0);
      if (!outer && !hole) {
        // Up to 0.2 h in each direction: no triangle can fold, many become obtuse.
        const uint64_t key = static_cast<uint64_t>(j * (n + 1) + i);
        p.x() += 0.2 * h * hashUnit(2 * key);
        p.y() += 0.2 * h * hashUnit(2 * key + 1);
      }
      id[static_cast<size_t>(j * (n + 1) + i)] = static_cast<int>(points.size());
      points.push_back(p);
    }
  auto v = [&](int i, int j) { return id[static_cast<size_t>(j * (n + 1) + i)]; };
  std::vector<Eigen::Vector3i> faces;
  for (int cj = 0; cj < n; ++cj)
    for (int ci = 0; ci < n; ++ci) {
      if (inHole(ci, cj)) continue;
      const int a = v(ci, cj), b = v(ci + 1, cj), c = v(ci + 1, cj + 1), d = v(ci, cj + 1);
      if ((ci + cj) % 2 == 0) {
        faces.emplace_back(a, b, c);
        faces.emplace_back(a, c, d);
      } else {
        faces.emplace_back(a, b, d);
        faces.emplace_back(b, c, d);
      }
    }
  return fromLists(points, faces);
}

ff::TriMesh closedSphere(int subdivisions) {
  if (subdivisions < 0) throw std::invalid_argument("closedSphere: subdivisions must be >= 0");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> points = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : points) p.normalize();
  std::vector<Eigen::Vector3i> faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                        {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                        {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                        {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      const int index = static_cast<int>(points.size());
      points.push_back((points[static_cast<size_t>(a)] + points[static_cast<size_t>(b)]).normalized());
      midpoint.emplace(key, index);
      return index;
    };
    std::vector<Eigen::Vector3i> finer;
    finer.reserve(4 * faces.size());
    for (const auto& f : faces) {
      const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      finer.emplace_back(f[0], ab, ca);
      finer.emplace_back(f[1], bc, ab);
      finer.emplace_back(f[2], ca, bc);
      finer.emplace_back(ab, bc, ca);
    }
    faces.swap(finer);
  }
  return fromLists(points, faces);
}

ff::TriMesh openCap() {
  const ff::TriMesh disk = delaunayDisk(6);
  Eigen::MatrixX3d V = ff::vertexMatrix(disk);
  const double max_polar = M_PI / 3;
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const double r = std::hypot(V(i, 0), V(i, 1));
    const double azimuth = std::atan2(V(i, 1), V(i, 0));
    const double polar = std::min(r, 1.0) * max_polar;
    V.row(i) << std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth), std::cos(polar);
  }
  return ff::buildMesh(V, ff::faceMatrix(disk));
}

ff::TriMesh torus(int n, int m) {
  if (n < 3 || m < 3) throw std::invalid_argument("torus: n and m must be >= 3");
  const double R = 1.0, r = 0.4;
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
      points.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
    }
  auto id = [&](int i, int j) { return ((i % n) * m) + (j % m); };
  std::vector<Eigen::Vector3i> faces;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      // d_u x d_v points outwards, so (i,j) -> (i+1,j) -> (i+1,j+1) is counter-clockwise.
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      faces.emplace_back(a, b, c);
      faces.emplace_back(a, c, d);
    }
  return fromLists(points, faces);
}

std::vector<FixtureMesh> fixtureMeshes() {
  return {{"delaunay_disk", delaunayDisk()},
          {"obtuse_with_hole", obtuseWithHole()},
          {"closed_sphere", closedSphere()},
          {"open_cap", openCap()}};
}

std::string fixtureName(const ::testing::TestParamInfo<FixtureMesh>& info) { return info.param.first; }

}  // namespace fftest

namespace ff {

void PrintTo(const TriMesh& mesh, std::ostream* os) {
  *os << mesh.n_vertices() << " vertices, " << mesh.n_faces() << " faces";
}

}  // namespace ff
