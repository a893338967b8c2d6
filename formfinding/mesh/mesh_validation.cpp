#include "formfinding/mesh/mesh_validation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "formfinding/base/error.h"
#include "formfinding/mesh/mesh_geometry.h"

namespace ff {

namespace {

const char* const kRepairHint = " (repair the mesh, e.g. in MeshLab)";

std::string faceText(const Eigen::MatrixX3i& F, Eigen::Index f) {
  return "face " + std::to_string(f) + " (" + std::to_string(F(f, 0)) + " " + std::to_string(F(f, 1)) + " " +
         std::to_string(F(f, 2)) + ")";
}

// Finite coordinates; per face: indices in range, three distinct vertices, non-zero area.
void checkFaces(const TriangleSoup& soup) {
  const auto& V = soup.V;
  const auto& F = soup.F;
  const Eigen::Index nv = V.rows();
  for (Eigen::Index i = 0; i < nv; ++i)
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(V(i, c)))
        throw Error("vertex " + std::to_string(i) + " has a non-finite coordinate" + kRepairHint);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int c = 0; c < 3; ++c)
      if (F(f, c) < 0 || F(f, c) >= nv)
        throw Error(faceText(F, f) + " refers to vertex " + std::to_string(F(f, c)) + " but the mesh has " +
                    std::to_string(nv) + " vertices" + kRepairHint);
    if (F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 0) == F(f, 2))
      throw Error(faceText(F, f) + " uses a vertex twice" + kRepairHint);
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const double longest2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    const double twice_area = twiceTriangleArea(a, b, c);
    if (!(twice_area > 1e-14 * longest2))
      throw Error(faceText(F, f) + " is degenerate (zero area: its vertices are collinear or coincide)" + kRepairHint);
  }
}

// Two faces with the same vertex set.
void checkDuplicateFaces(const Eigen::MatrixX3i& F) {
  std::vector<std::pair<std::array<int, 3>, int>> sorted(static_cast<size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    std::array<int, 3> key = {F(f, 0), F(f, 1), F(f, 2)};
    std::sort(key.begin(), key.end());
    sorted[static_cast<size_t>(f)] = {key, static_cast<int>(f)};
  }
  std::sort(sorted.begin(), sorted.end());
  for (size_t k = 1; k < sorted.size(); ++k)
    if (sorted[k].first == sorted[k - 1].first)
      throw Error("faces " + std::to_string(sorted[k - 1].second) + " and " + std::to_string(sorted[k].second) +
                  " are duplicates (both use vertices " + std::to_string(sorted[k].first[0]) + " " +
                  std::to_string(sorted[k].first[1]) + " " + std::to_string(sorted[k].first[2]) + ")" + kRepairHint);
}

// Union-find over the 3F corners (3f + c).
class Corners {
 public:
  explicit Corners(Eigen::Index num_faces) : parent_(static_cast<size_t>(3 * num_faces)) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  int find(int x) {
    while (parent_[static_cast<size_t>(x)] != x) {
      parent_[static_cast<size_t>(x)] = parent_[static_cast<size_t>(parent_[static_cast<size_t>(x)])];
      x = parent_[static_cast<size_t>(x)];
    }
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
  }

 private:
  std::vector<int> parent_;
};

struct HalfEdge {
  uint64_t key;  // min << 32 | max
  int face;
  int corner;    // the edge goes from corner to corner+1 of the face
  bool forward;  // min -> max
  bool operator<(const HalfEdge& o) const { return key != o.key ? key < o.key : face < o.face; }
};

// Every face's three edges, sorted by undirected edge, then face.
std::vector<HalfEdge> sortedHalfEdges(const Eigen::MatrixX3i& F) {
  std::vector<HalfEdge> halfedges(static_cast<size_t>(3 * F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const uint32_t a = static_cast<uint32_t>(F(f, c)), b = static_cast<uint32_t>(F(f, (c + 1) % 3));
      const uint64_t key = a < b ? (uint64_t(a) << 32 | b) : (uint64_t(b) << 32 | a);
      halfedges[static_cast<size_t>(3 * f + c)] = {key, static_cast<int>(f), c, a < b};
    }
  std::sort(halfedges.begin(), halfedges.end());
  return halfedges;
}

// Non-manifold edges and inconsistent orientation; joins the corners across every interior edge
// (for the fan check).
void checkEdges(const Eigen::MatrixX3i& F, Corners& corners) {
  const std::vector<HalfEdge> halfedges = sortedHalfEdges(F);
  for (size_t k = 0; k < halfedges.size();) {
    size_t end = k + 1;
    while (end < halfedges.size() && halfedges[end].key == halfedges[k].key) ++end;
    if (end - k > 2) {
      std::string faces;
      for (size_t j = k; j < end && j < k + 6; ++j) faces += (j > k ? ", " : "") + std::to_string(halfedges[j].face);
      if (end - k > 6) faces += ", ...";
      throw Error("non-manifold edge between vertices " + std::to_string(halfedges[k].key >> 32) + " and " +
                  std::to_string(halfedges[k].key & 0xFFFFFFFFu) + ": it is shared by " + std::to_string(end - k) +
                  " faces (" + faces + ")" + kRepairHint);
    }
    if (end - k == 2) {
      const HalfEdge& h0 = halfedges[k];
      const HalfEdge& h1 = halfedges[k + 1];
      if (h0.forward == h1.forward) {
        const uint64_t from = h0.forward ? h0.key >> 32 : h0.key & 0xFFFFFFFFu;
        const uint64_t to = h0.forward ? h0.key & 0xFFFFFFFFu : h0.key >> 32;
        throw Error("inconsistent orientation: faces " + std::to_string(h0.face) + " and " + std::to_string(h1.face) +
                    " both use edge " + std::to_string(from) + "->" + std::to_string(to) +
                    " in the same direction (flip one of them so that all faces are ordered the same way)" +
                    kRepairHint);
      }
      // h0 goes a->b at corners (c0, c0+1) of face f0; h1 goes b->a at corners (c1, c1+1) of f1.
      corners.unite(3 * h0.face + h0.corner, 3 * h1.face + (h1.corner + 1) % 3);
      corners.unite(3 * h0.face + (h0.corner + 1) % 3, 3 * h1.face + h1.corner);
    }
    k = end;
  }
}

// Unreferenced vertices, and vertices whose faces form more than one fan (their corners are not
// all joined across edges).
void checkVertexFans(const Eigen::MatrixX3i& F, Eigen::Index nv, Corners& corners) {
  std::vector<int> fan(static_cast<size_t>(nv), -1);  // a root corner of the vertex, -1 if unused
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int root = corners.find(static_cast<int>(3 * f + c));
      int& seen = fan[static_cast<size_t>(F(f, c))];
      if (seen < 0) {
        seen = root;
      } else if (seen != root) {
        throw Error("vertex " + std::to_string(F(f, c)) + " is non-manifold: its faces form more than one fan (faces " +
                    std::to_string(seen / 3) + " and " + std::to_string(f) +
                    " touch only at this vertex; split the vertex or remove one fan)" + kRepairHint);
      }
    }
  for (Eigen::Index i = 0; i < nv; ++i)
    if (fan[static_cast<size_t>(i)] < 0)
      throw Error("vertex " + std::to_string(i) + " is not used by any face (remove unreferenced vertices)" +
                  kRepairHint);
}

}  // namespace

void validateTriangles(const TriangleSoup& soup) {
  if (soup.F.rows() == 0) throw Error(std::string("the mesh has no faces") + kRepairHint);
  checkFaces(soup);
  checkDuplicateFaces(soup.F);
  Corners corners(soup.F.rows());
  checkEdges(soup.F, corners);
  checkVertexFans(soup.F, soup.V.rows(), corners);
}

}  // namespace ff
