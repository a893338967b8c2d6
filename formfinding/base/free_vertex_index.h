#pragma once
// Numbering of the free (unknown) vertices of a solve whose other vertices are held fixed.
// unknown[v]: the vertex's index among the unknowns, -1 for a fixed vertex (size #V);
// vertex_of[r]: the vertex of unknown r (size #free), increasing.
#include <vector>

namespace ff {

struct FreeVertexIndex {
  std::vector<int> unknown;
  std::vector<int> vertex_of;

  explicit FreeVertexIndex(const std::vector<bool>& fixed) : unknown(fixed.size(), -1) {
    for (size_t v = 0; v < fixed.size(); ++v)
      if (!fixed[v]) {
        unknown[v] = static_cast<int>(vertex_of.size());
        vertex_of.push_back(static_cast<int>(v));
      }
  }
  int size() const { return static_cast<int>(vertex_of.size()); }
};

}  // namespace ff
