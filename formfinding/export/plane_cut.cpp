#include "formfinding/export/plane_cut.h"

#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <utility>

#include "formfinding/base/error.h"

namespace ff {

namespace {

std::uint64_t edgeKey(int a, int b) { return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b); }

// Closed loops from directed edges (each point starts at most one edge, except at pinches, where
// the loops are split at the point).
std::vector<std::vector<int>> chainLoops(const std::vector<std::pair<int, int>>& edges) {
  std::unordered_multimap<int, size_t> starting;
  for (size_t k = 0; k < edges.size(); ++k) starting.emplace(edges[k].first, k);
  std::vector<char> used(edges.size(), 0);
  std::vector<std::vector<int>> loops;
  for (size_t k = 0; k < edges.size(); ++k) {
    if (used[k]) continue;
    std::vector<int> loop;
    size_t e = k;
    while (!used[e]) {
      used[e] = 1;
      loop.push_back(edges[e].first);
      const int next = edges[e].second;
      if (next == edges[k].first) break;
      auto range = starting.equal_range(next);
      size_t found = edges.size();
      for (auto it = range.first; it != range.second; ++it)
        if (!used[it->second]) found = it->second;
      if (found == edges.size()) throw Error("the cut of a block by its support plane does not close");
      e = found;
    }
    if (loop.size() >= 3) loops.push_back(std::move(loop));
  }
  return loops;
}

}  // namespace

int PlaneCutter::side(int p, double height) const {
  const double z = points_[p].z();
  return z > height + on_plane_ ? 1 : z < height - on_plane_ ? -1 : 0;
}

int PlaneCutter::crossing(int a, int b, double height) {
  const auto key = std::make_tuple(std::min(a, b), std::max(a, b), height);
  auto it = crossings_.find(key);
  if (it != crossings_.end()) return it->second;
  const Eigen::Vector3d p = points_[std::get<0>(key)], q = points_[std::get<1>(key)];
  const double t = (height - p.z()) / (q.z() - p.z());
  Eigen::Vector3d x = p + t * (q - p);
  x.z() = height;
  points_.push_back(x);
  const int id = static_cast<int>(points_.size()) - 1;
  crossings_.emplace(key, id);
  return id;
}

std::vector<CutFace> PlaneCutter::keepAbove(const std::vector<std::vector<int>>& faces, double height) {
  for (const auto& loop : faces)
    for (int p : loop)
      if (side(p, height) == 0) points_[p].z() = height;
  std::vector<CutFace> out;
  for (size_t f = 0; f < faces.size(); ++f) {
    const std::vector<int>& loop = faces[f];
    CutFace part{{}, static_cast<int>(f)};
    bool above = false;
    for (size_t k = 0; k < loop.size(); ++k) {
      const int p = loop[k], q = loop[(k + 1) % loop.size()];
      const int sp = side(p, height), sq = side(q, height);
      if (sp >= 0) part.loop.push_back(p);
      if (sp > 0) above = true;
      if ((sp > 0 && sq < 0) || (sp < 0 && sq > 0)) part.loop.push_back(crossing(p, q, height));
    }
    if (above && part.loop.size() >= 3) out.push_back(std::move(part));
  }
  // The cut: the edges of the kept parts that no kept part runs the other way, reversed.
  std::unordered_map<std::uint64_t, int> count;
  for (const CutFace& face : out)
    for (size_t k = 0; k < face.loop.size(); ++k) ++count[edgeKey(face.loop[k], face.loop[(k + 1) % face.loop.size()])];
  std::vector<std::pair<int, int>> open;
  for (const CutFace& face : out)
    for (size_t k = 0; k < face.loop.size(); ++k) {
      const int a = face.loop[k], b = face.loop[(k + 1) % face.loop.size()];
      if (count.count(edgeKey(b, a))) continue;
      if (side(a, height) != 0 || side(b, height) != 0)
        throw Error("a block to cut at its support plane is not closed (edge " + std::to_string(a) + "-" +
                    std::to_string(b) + " has no opposite)");
      open.emplace_back(b, a);
    }
  for (std::vector<int>& loop : chainLoops(open)) {
    double area = 0;  // seen from above; the cut faces down, so its loops run clockwise
    for (size_t k = 0; k < loop.size(); ++k) {
      const Eigen::Vector3d& p = points_[loop[k]];
      const Eigen::Vector3d& q = points_[loop[(k + 1) % loop.size()]];
      area += p.x() * q.y() - p.y() * q.x();
    }
    if (area > 0) throw Error("the support plane cuts a block around a hole, which one bearing face cannot carry");
    if (area < 0) out.push_back({std::move(loop), -1});
  }
  return out;
}

}  // namespace ff
