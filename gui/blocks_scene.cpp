#include "gui/blocks_scene.h"

#include <QCoreApplication>

#include <algorithm>
#include <cstdint>
#include <unordered_map>

#include "formfinding/export/polygon_triangulation.h"

namespace ffgui {

namespace {

using Vec3 = Eigen::Vector3d;

SceneVertex vertex(const Vec3& p, const Vec3& n, const QColor& c) {
  SceneVertex v;
  for (int k = 0; k < 3; ++k) {
    v.p[k] = static_cast<float>(p[k]);
    v.n[k] = static_cast<float>(n[k]);
  }
  v.c[0] = static_cast<float>(c.redF());
  v.c[1] = static_cast<float>(c.greenF());
  v.c[2] = static_cast<float>(c.blueF());
  return v;
}

std::uint64_t edgeKey(int a, int b) { return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b); }

// The block's faces in triangles, and its outline edges: where faces of different kinds meet.
void addBlock(const ff::Voussoirs& v, const ff::Block& block, const QColor& colour, double lift, ShellScene& scene) {
  std::unordered_map<std::uint64_t, std::pair<ff::BlockFaceKind, Vec3>> edges;  // directed edge -> its face
  for (const ff::BlockFace& f : block.faces) {
    std::vector<Vec3> loop;
    for (int p : f.loop) loop.push_back(v.points[p]);
    Vec3 n = ff::newellNormal(loop);
    n = n.norm() > 0 ? n.normalized() : Vec3(0, 0, 1);
    for (const auto& t : ff::triangulatePolygon(loop))
      for (int k : t) scene.triangles.push_back(vertex(loop[k], n, colour));
    for (size_t k = 0; k < f.loop.size(); ++k) edges[edgeKey(f.loop[k], f.loop[(k + 1) % f.loop.size()])] = {f.kind, n};
  }
  const QColor dark(40, 40, 46);
  for (const auto& [key, face] : edges) {
    const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
    auto other = edges.find(edgeKey(b, a));
    if (a > b || other == edges.end() || other->second.first == face.first) continue;
    Vec3 out = face.second + other->second.second;
    out = out.norm() > 0 ? out.normalized() : Vec3(0, 0, 1);
    scene.lines.push_back(vertex(v.points[a] + lift * out, Vec3(0, 0, 1), dark));
    scene.lines.push_back(vertex(v.points[b] + lift * out, Vec3(0, 0, 1), dark));
  }
}

}  // namespace

ShellScene buildBlocksScene(const BlocksDisplay& display) {
  ShellScene scene;
  const ff::Voussoirs& v = display.blocks;
  if (v.blocks.empty()) return scene;
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const ff::Block& b : v.blocks)
    for (const ff::BlockFace& f : b.faces)
      for (int p : f.loop) {
        lo = lo.cwiseMin(v.points[p]);
        hi = hi.cwiseMax(v.points[p]);
      }
  const double lift = 1e-3 * (hi - lo).norm();
  scene.has_scale = true;
  scene.scale = ColourScale::fromRange(Ramp::Sequential, 0, std::max(display.friction_deg, display.joints.max_deg),
                                       QCoreApplication::translate("BlocksScene", "joint angle [°]"));
  for (const ff::Block& b : v.blocks) addBlock(v, b, scene.scale.colour(b.max_joint_angle_deg), lift, scene);
  return scene;
}

}  // namespace ffgui
