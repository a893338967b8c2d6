#pragma once
// Test helpers for the export tests: a dome mesh and a hand-written result folder, so the
// exporters can be tested without formfind solve (shell.obj, vertices.csv, edges.csv,
// report.json with self-consistent values; optionally spheres.csv).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ff::test {

struct DomeMesh {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  std::vector<int> boundary;  // vertices of the outer ring
};

// A disk of radius `a` triangulated in K concentric rings (ring k has 6k vertices; 6K^2 faces,
// ccw seen from +z), lifted onto the sphere of radius R: z = sqrt(R^2 - r^2) - sqrt(R^2 - a^2).
inline DomeMesh makeDome(int K, double a = 5.0, double R = 10.0) {
  const double kPi = 3.14159265358979323846;
  std::vector<Eigen::Vector3d> pts{Eigen::Vector3d(0, 0, 0)};
  std::vector<int> start{0}, count{1};
  for (int k = 1; k <= K; ++k) {
    start.push_back(static_cast<int>(pts.size()));
    count.push_back(6 * k);
    const double r = a * k / K, offset = (k % 2) * kPi / (6 * k);
    for (int j = 0; j < 6 * k; ++j) {
      const double t = offset + 2 * kPi * j / (6 * k);
      pts.emplace_back(r * std::cos(t), r * std::sin(t), 0);
    }
  }
  std::vector<Eigen::Vector3i> faces;
  for (int j = 0; j < 6; ++j) faces.emplace_back(0, 1 + j, 1 + (j + 1) % 6);
  for (int k = 2; k <= K; ++k) {
    const int ni = count[k - 1], no = count[k], si = start[k - 1], so = start[k];
    auto angle = [&](int ring, int idx) {
      const double off = (ring % 2) * kPi / (6 * ring);
      return off + 2 * kPi * idx / (6 * ring);
    };
    int i = 0, j = 0;
    while (i < ni || j < no) {
      const bool advance_outer = (i == ni) || (j < no && angle(k, j + 1) < angle(k - 1, i + 1));
      if (advance_outer) {
        faces.emplace_back(si + i % ni, so + j % no, so + (j + 1) % no);
        ++j;
      } else {
        faces.emplace_back(si + i % ni, so + j % no, si + (i + 1) % ni);
        ++i;
      }
    }
  }
  DomeMesh m;
  m.V.resize(static_cast<Eigen::Index>(pts.size()), 3);
  const double h0 = std::sqrt(R * R - a * a);
  for (size_t v = 0; v < pts.size(); ++v) {
    const double r2 = pts[v].x() * pts[v].x() + pts[v].y() * pts[v].y();
    m.V.row(static_cast<Eigen::Index>(v)) << pts[v].x(), pts[v].y(), std::sqrt(R * R - r2) - h0;
  }
  m.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) m.F.row(static_cast<Eigen::Index>(f)) = faces[f].transpose();
  for (int j = 0; j < count[K]; ++j) m.boundary.push_back(start[K] + j);
  return m;
}

inline double triangleArea(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  double area = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

// Unique undirected edges (i < j) in first-appearance order.
inline std::vector<std::pair<int, int>> meshEdges(const Eigen::MatrixX3i& F) {
  std::vector<std::pair<int, int>> edges;
  std::vector<std::pair<int, int>> seen;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      int i = F(f, c), j = F(f, (c + 1) % 3);
      if (i > j) std::swap(i, j);
      seen.emplace_back(i, j);
    }
  std::vector<std::pair<int, int>> sorted = seen;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  return sorted;
}

inline std::string fmt(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// Writes a complete solve folder for the mesh: supports = `supports`, loads 1 per vertex,
// force density q_e = 1 + 0.001 e, axial force q_e * length, reaction (0.1 i, -0.2 i, 0.5 + i) at
// supports. With spheres, spheres.csv with radius 0.3 * (shortest incident edge).
inline void writeResultFolder(const std::string& dir, const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                              const std::vector<int>& supports, bool spheres = false) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  {
    std::ofstream o(dir + "/shell.obj");
    for (Eigen::Index i = 0; i < V.rows(); ++i) o << "v " << fmt(V(i, 0)) << ' ' << fmt(V(i, 1)) << ' ' << fmt(V(i, 2)) << '\n';
    for (Eigen::Index f = 0; f < F.rows(); ++f) o << "f " << F(f, 0) + 1 << ' ' << F(f, 1) + 1 << ' ' << F(f, 2) + 1 << '\n';
  }
  std::vector<char> is_support(static_cast<size_t>(V.rows()), 0);
  for (int s : supports) is_support[static_cast<size_t>(s)] = 1;
  {
    std::ofstream o(dir + "/vertices.csv");
    o << "id,x,y,z,weight,load,dual_area,target_dual_area,support,reaction_x,reaction_y,reaction_z\n";
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
      const bool s = is_support[static_cast<size_t>(i)];
      o << i << ',' << fmt(V(i, 0)) << ',' << fmt(V(i, 1)) << ',' << fmt(V(i, 2)) << ',' << fmt(0.01 * i) << ",1,"
        << fmt(0.5) << ',' << fmt(0.5) << ',' << (s ? 1 : 0) << ',' << fmt(s ? 0.1 * i : 0) << ','
        << fmt(s ? -0.2 * i : 0) << ',' << fmt(s ? 0.5 + i : 0) << '\n';
    }
  }
  const auto edges = meshEdges(F);
  {
    std::ofstream o(dir + "/edges.csv");
    o << "i,j,dual_length,star,force_density,axial_force\n";
    for (size_t e = 0; e < edges.size(); ++e) {
      const auto [i, j] = edges[e];
      const double len = (V.row(j) - V.row(i)).norm(), q = 1 + 0.001 * static_cast<double>(e);
      o << i << ',' << j << ',' << fmt(0.5 * len) << ',' << fmt(q) << ',' << fmt(q) << ',' << fmt(q * len) << '\n';
    }
  }
  {
    std::ofstream o(dir + "/report.json");
    o << "{\"method\": \"newton\", \"converged\": true, \"H\": 1.0, \"stress_scale\": 1.0}\n";
  }
  if (spheres) {
    std::vector<double> shortest(static_cast<size_t>(V.rows()), 1e300);
    for (const auto& [i, j] : edges) {
      const double len = (V.row(j) - V.row(i)).norm();
      shortest[static_cast<size_t>(i)] = std::min(shortest[static_cast<size_t>(i)], len);
      shortest[static_cast<size_t>(j)] = std::min(shortest[static_cast<size_t>(j)], len);
    }
    std::ofstream o(dir + "/spheres.csv");
    o << "id,x,y,z,radius\n";
    for (Eigen::Index i = 0; i < V.rows(); ++i)
      o << i << ',' << fmt(V(i, 0)) << ',' << fmt(V(i, 1)) << ',' << fmt(V(i, 2)) << ','
        << fmt(0.3 * shortest[static_cast<size_t>(i)]) << '\n';
  }
}

// The folder of this process's test outputs; removed when the test program ends.
inline std::filesystem::path testRoot() {
  return std::filesystem::temp_directory_path() / ("ff_export_test_" + std::to_string(::getpid()));
}

class RemoveTestRoot : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(testRoot(), ec);
  }
};
inline ::testing::Environment* const kRemoveTestRoot = ::testing::AddGlobalTestEnvironment(new RemoveTestRoot);

// A fresh empty folder under testRoot().
inline std::string freshDir(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path p = testRoot() / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

// Files in dir whose name contains ".tmp-" (left-over temporaries).
inline int temporaryFiles(const std::string& dir) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) ++n;
  return n;
}

}  // namespace ff::test
