// Masonry blocks of a solved shell: closed, sharing their joints exactly, filling the shell's
// offset solid (export --thickness) to round-off, springers cut in their support planes, joint
// angles measured against the members.
#include "formfinding/export/voussoirs.h"

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>
#include <vector>

#include "formfinding/base/error.h"
#include "formfinding/export/block_cells.h"
#include "formfinding/export/step_export.h"
#include "formfinding/mesh/mesh_geometry.h"
#include "formfinding/packing/tangency.h"
#include "formfinding/shell/self_supporting.h"
#include "support/disk_dome.h"
#include "support/fixtures.h"

namespace {

struct Solved {
  ff::SelfSupportingResult result;
  Eigen::MatrixX3d X;
};

const Solved& solvedDome() {
  static const Solved s = [] {
    Solved out;
    out.result = ff::solveSelfSupporting(fftest::diskDome(0.6, ff::CompressionMethod::Flips));
    out.X = ff::vertexMatrix(out.result.shell);
    return out;
  }();
  return s;
}

ff::VoussoirInput inputFor(const Solved& s, double t) {
  ff::VoussoirInput in;
  in.X = s.X;
  in.F = s.result.faces;
  in.thickness = Eigen::VectorXd::Constant(s.X.rows(), t);
  in.support = s.result.support;
  return in;
}

double thickenedVolume(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F, double t) {
  const ff::ThickenedShell thick = ff::thickenShell(X, F, t);
  std::vector<Eigen::Vector3d> p;
  for (Eigen::Index i = 0; i < thick.V.rows(); ++i) p.push_back(thick.V.row(i));
  std::vector<std::vector<int>> loops;
  for (Eigen::Index f = 0; f < thick.F.rows(); ++f) loops.push_back({thick.F(f, 0), thick.F(f, 1), thick.F(f, 2)});
  return ff::polyhedronVolume(p, loops, X.colwise().mean().transpose());
}

std::multiset<std::vector<int>> jointFaces(const ff::Block& block, int joint, bool reversed) {
  std::multiset<std::vector<int>> out;
  for (const auto& f : block.faces) {
    if (f.kind != ff::BlockFaceKind::Joint || f.joint != joint) continue;
    std::vector<int> loop = f.loop;
    if (reversed) std::reverse(loop.begin(), loop.end());
    std::rotate(loop.begin(), std::min_element(loop.begin(), loop.end()), loop.end());
    out.insert(loop);
  }
  return out;
}

TEST(Voussoirs, FillTheOffsetSolidAndShareTheirJoints) {
  const Solved& s = solvedDome();
  const double t = 0.12;
  const ff::BlockCellSubdivision cells = ff::dualBlockCells(s.X, s.result.faces, s.result.weights);
  const ff::Voussoirs v = ff::buildVoussoirs(cells, inputFor(s, t));
  EXPECT_EQ(v.blocks.size(), static_cast<size_t>(s.X.rows()));
  double sum = 0;
  for (const auto& b : v.blocks) {
    EXPECT_GT(b.volume, 0);
    sum += b.volume;
  }
  const double solid = thickenedVolume(s.X, s.result.faces, t);
  EXPECT_NEAR(v.shell_solid_volume, solid, 1e-12 * solid);
  EXPECT_NEAR(sum + v.cut_volume, solid, 1e-9 * solid);
  EXPECT_GT(v.cut_volume, 0);
  // Neighbours share their joint faces exactly (reversed), where neither is cut.
  std::map<int, int> block_of;
  for (size_t k = 0; k < v.blocks.size(); ++k) block_of[v.blocks[k].vertex] = static_cast<int>(k);
  int shared = 0;
  for (size_t j = 0; j < v.joints.size(); ++j) {
    const auto& joint = v.joints[j];
    const ff::Block& a = v.blocks[joint.block_a];
    const ff::Block& b = v.blocks[joint.block_b];
    EXPECT_EQ(a.vertex, joint.vertex_a);
    if (a.springer || b.springer) continue;
    const auto fa = jointFaces(a, static_cast<int>(j), false), fb = jointFaces(b, static_cast<int>(j), true);
    EXPECT_FALSE(fa.empty());
    EXPECT_EQ(fa, fb) << "joint " << joint.vertex_a << "-" << joint.vertex_b;
    ++shared;
    EXPECT_GE(joint.angle_deg, 0);
    EXPECT_LE(joint.angle_deg, 90);
  }
  EXPECT_GT(shared, 100);
}

TEST(Voussoirs, SpringersAreCutInTheirSupportPlane) {
  const Solved& s = solvedDome();
  const ff::BlockCellSubdivision cells = ff::dualBlockCells(s.X, s.result.faces, s.result.weights);
  const ff::Voussoirs v = ff::buildVoussoirs(cells, inputFor(s, 0.12));
  int springers = 0;
  for (const auto& b : v.blocks) {
    EXPECT_EQ(b.springer, static_cast<bool>(s.result.support[b.vertex]));
    if (!b.springer) continue;
    ++springers;
    int cut_faces = 0;
    for (const auto& f : b.faces) {
      for (int p : f.loop) EXPECT_GE(v.points[p].z(), b.support_height - 1e-12);
      if (f.kind != ff::BlockFaceKind::Cut) continue;
      ++cut_faces;
      for (int p : f.loop) EXPECT_EQ(v.points[p].z(), b.support_height);
    }
    EXPECT_GE(cut_faces, 1) << "springer " << b.vertex;
    EXPECT_GT(b.cut_volume, 0);
  }
  EXPECT_EQ(springers, std::count(s.result.support.begin(), s.result.support.end(), true));
}

TEST(Voussoirs, JointsAreSquareToTheMembersInPlan) {
  // A dual edge is orthogonal to its member in plan: on a flat shell (vertical rulings) every
  // joint's normal is its member's direction; lifting the same cells onto steeper shells turns
  // the joints away from the members (the dual edge climbs with the slope), so the angles grow.
  const Solved& s = solvedDome();
  const ff::BlockCellSubdivision cells = ff::dualBlockCells(s.X, s.result.faces, s.result.weights);
  double previous_p95 = -1;
  for (const double rise : {0.0, 0.1, 0.5, 1.0}) {
    Solved scaled = s;
    scaled.X.col(2) *= rise;
    const ff::Voussoirs v = ff::buildVoussoirs(cells, inputFor(scaled, 0.12));
    const ff::JointAngleSummary sum = ff::summarizeJointAngles(v, 30);
    EXPECT_GT(sum.count, 0);
    EXPECT_LE(sum.p95_deg, sum.max_deg);
    if (rise == 0) EXPECT_LT(sum.max_deg, 1e-6);
    EXPECT_GT(sum.p95_deg, previous_p95) << "rise factor " << rise;
    previous_p95 = sum.p95_deg;
    for (const auto& b : v.blocks) EXPECT_LE(b.max_joint_angle_deg, sum.max_deg);
    for (const auto& j : v.joints) {
      EXPECT_GE(j.angle_deg, 0);
      EXPECT_LE(j.angle_deg, 90);
    }
  }
}

TEST(Voussoirs, PackingCellsFillTheSolidToo) {
  const ff::TriMesh cap = fftest::openCap();
  const Eigen::MatrixX3d X = ff::vertexMatrix(cap);
  const Eigen::MatrixX3i F = ff::faceMatrix(cap);
  const ff::BlockCellSubdivision cells = ff::packingBlockCells(X, F, ff::measureTangency(X, F).radius);
  ff::VoussoirInput in;
  in.X = X;
  in.F = F;
  in.thickness = Eigen::VectorXd::Constant(X.rows(), 0.05);
  for (Eigen::Index i = 0; i < X.rows(); ++i) in.thickness[i] += 0.02 * std::sin(3.0 * i);  // per-vertex
  const ff::Voussoirs v = ff::buildVoussoirs(cells, in);
  double sum = 0;
  for (const auto& b : v.blocks) sum += b.volume;
  EXPECT_EQ(v.cut_volume, 0);
  EXPECT_NEAR(sum, v.shell_solid_volume, 1e-12 * v.shell_solid_volume);
}

TEST(Voussoirs, FreeBoundaryBlocksKeepTheSolidsSide) {
  // No supports: every boundary block ends on the side of the shell solid (bent rulings on the
  // side's diagonal), and the blocks still fill the solid exactly.
  const ff::TriMesh plan = fftest::delaunayDisk(6);
  const ff::BlockCellSubdivision cells =
      ff::dualBlockCells(ff::vertexMatrix(plan), ff::faceMatrix(plan), Eigen::VectorXd::Zero(plan.n_vertices()));
  ff::VoussoirInput in;
  in.X = ff::vertexMatrix(plan);
  for (Eigen::Index i = 0; i < in.X.rows(); ++i) in.X(i, 2) = 0.3 * (1 - in.X.row(i).head<2>().squaredNorm()) + 0.1 * in.X(i, 0);
  in.F = ff::faceMatrix(plan);
  in.thickness = Eigen::VectorXd::Constant(in.X.rows(), 0.08);
  const ff::Voussoirs v = ff::buildVoussoirs(cells, in);
  double sum = 0;
  int sides = 0;
  for (const auto& b : v.blocks) {
    sum += b.volume;
    for (const auto& f : b.faces) sides += f.kind == ff::BlockFaceKind::Side ? 1 : 0;
  }
  EXPECT_GT(sides, 0);
  EXPECT_EQ(v.cut_volume, 0);
  EXPECT_NEAR(sum, thickenedVolume(in.X, in.F, 0.08), 1e-12 * sum);
}

TEST(Voussoirs, TooThickNamesTheVertex) {
  const Solved& s = solvedDome();
  const ff::BlockCellSubdivision cells = ff::dualBlockCells(s.X, s.result.faces, s.result.weights);
  try {
    ff::buildVoussoirs(cells, inputFor(s, 40.0));
    FAIL() << "a thickness of 40 on a 5 m dome was accepted";
  } catch (const ff::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("at vertex "), std::string::npos) << m;
    EXPECT_NE(m.find("cross"), std::string::npos) << m;
  }
}

}  // namespace
