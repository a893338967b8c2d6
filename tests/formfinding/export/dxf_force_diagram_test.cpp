// The force diagram in the DXF export (issue 14): solved shells with free chains written as result
// folders, exported with force_diagram and read back with dxflib. One LINE per edge, each orthogonal
// to its edge and as long as edges.csv's |l*|; the chain edges' lines on FORCE_CLOSING end at the
// chain's p_c, which is one POINT per chain at the solve's own dual point; tension on FORCE_TENSION
// as report.json counts it. Bad inputs: a non-dxf format, a packing folder.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include <dl_creationadapter.h>
#include <dl_dxf.h>

#include "formfinding/base/error.h"
#include "formfinding/export/export.h"
#include "formfinding/io/result_folder.h"
#include "formfinding/shell/force_diagram.h"
#include "formfinding/shell/self_supporting.h"
#include "formfinding/shell/supports.h"
#include "support/arched_plans.h"
#include "support/test_files.h"

namespace ff {
namespace {

struct Collector : DL_CreationAdapter {
  std::map<std::string, std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>> lines;
  std::vector<Eigen::Vector3d> points;
  std::vector<std::string> texts;
  void addLine(const DL_LineData& d) override {
    lines[attributes.getLayer()].emplace_back(Eigen::Vector3d(d.x1, d.y1, d.z1), Eigen::Vector3d(d.x2, d.y2, d.z2));
  }
  void addPoint(const DL_PointData& d) override {
    if (attributes.getLayer() == "FORCE_POINTS") points.emplace_back(d.x, d.y, d.z);
  }
  void addText(const DL_TextData& d) override {
    if (attributes.getLayer() == "FORCE_POINTS") texts.push_back(d.text);
  }
};

ExportOptions forceDiagramDxf() {
  ExportOptions o;
  o.format = ExportFormat::Dxf;
  o.force_diagram = true;
  return o;
}

// Solves, writes, exports and checks the DXF against the solve's own figures.
void expectForceDiagramDxf(const TriMesh& plan, const std::vector<bool>& support, const std::string& name) {
  const SelfSupportingResult r = solveSelfSupporting(fftest::uniformProblemOn(plan, support));
  ASSERT_FALSE(r.free_edges.empty());
  const std::string dir = fftest::freshTestDir(name);
  writeResultFolder(dir, r);
  const std::string file = dir + "/force.dxf";
  exportResult(dir, forceDiagramDxf(), file);
  Collector c;
  DL_Dxf dxf;
  ASSERT_TRUE(dxf.in(file, &c));

  const Eigen::Index E = r.edges.rows();
  const auto& closing = c.lines["FORCE_CLOSING"];
  const auto& tension = c.lines["FORCE_TENSION"];
  const size_t total = c.lines["FORCE_DIAGRAM"].size() + closing.size() + tension.size();
  ASSERT_EQ(static_cast<Eigen::Index>(total), E);
  EXPECT_EQ(static_cast<int>(tension.size()), r.tension_edges);
  // Inward chains carry compression: every chain edge is on FORCE_CLOSING.
  size_t chain_edges = 0;
  for (const FreeEdgeFigures& f : r.free_edges) {
    chain_edges += f.closed ? f.vertices.size() : f.vertices.size() - 1;
    ASSERT_GT(f.min_axial_force, 0);
  }
  EXPECT_EQ(closing.size(), chain_edges);

  // Every line: orthogonal to an edge and as long as its |l*|; matched by length and direction.
  const double scale = r.dual_lengths.cwiseAbs().maxCoeff();
  std::vector<bool> used(E, false);
  for (const auto& [layer, list] : c.lines) {
    if (layer.rfind("FORCE_", 0) != 0) continue;
    for (const auto& [a, b] : list) {
      EXPECT_EQ(a.z(), 0.0);
      EXPECT_EQ(b.z(), 0.0);
      const Eigen::Vector2d s = (b - a).head<2>();
      bool found = false;
      for (Eigen::Index e = 0; e < E && !found; ++e) {
        if (used[e]) continue;
        const auto pi = r.shell.point(TriMesh::VertexHandle(r.edges(e, 0)));
        const auto pj = r.shell.point(TriMesh::VertexHandle(r.edges(e, 1)));
        const Eigen::Vector2d d = Eigen::Vector2d(pj[0] - pi[0], pj[1] - pi[1]).normalized();
        if (std::abs(s.norm() - std::abs(r.dual_lengths[e])) <= 1e-9 * scale && std::abs(s.dot(d)) <= 1e-9 * scale)
          used[e] = found = true;
      }
      EXPECT_TRUE(found) << layer << " line of length " << s.norm() << " matches no edge";
    }
  }

  // One point per chain at the solve's p_c, labelled p1, p2, ...; every closing line ends there.
  ASSERT_EQ(c.points.size(), r.free_edges.size());
  for (size_t k = 0; k < c.points.size(); ++k) {
    EXPECT_LT((c.points[k].head<2>() - r.free_edges[k].dual_point).norm(), 1e-9 * scale) << k;
    EXPECT_EQ(c.texts.at(k), "p" + std::to_string(k + 1));
  }
  for (const auto& [a, b] : closing) {
    double nearest = INFINITY;
    for (const Eigen::Vector3d& p : c.points) nearest = std::min(nearest, (b - p).norm());
    EXPECT_LT(nearest, 1e-9 * scale);
  }
}

TEST(DxfForceDiagram, AVaultOnItsCornersWithItsFourDualPoints) {
  const TriMesh plan = fftest::archedSquare(10, 0.1, 0.6);
  std::vector<bool> support(plan.n_vertices(), false);
  for (const auto& [x, y] : {std::pair{0.0, 0.0}, {10.0, 0.0}, {10.0, 10.0}, {0.0, 10.0}})
    support[nearestVertex(plan, x, y)] = true;
  expectForceDiagramDxf(plan, support, "dxf_force_vault");
}

TEST(DxfForceDiagram, AnOculusWithItsOneDualPoint) {
  const TriMesh plan = fftest::diskWithOculus(5, 1, 0.6);
  expectForceDiagramDxf(plan, outerBoundaryVertices(plan), "dxf_force_oculus");
}

TEST(DxfForceDiagram, TheChainsDualPointsFollowFromTheWeightsAlone) {
  const TriMesh plan = fftest::archedSquare(10, 0.15, 0.5);
  std::vector<bool> support(plan.n_vertices(), false);
  for (const auto& [x, y] : {std::pair{0.0, 0.0}, {10.0, 0.0}, {10.0, 10.0}, {0.0, 10.0}})
    support[nearestVertex(plan, x, y)] = true;
  const SelfSupportingResult r = solveSelfSupporting(fftest::uniformProblemOn(plan, support));
  const std::vector<FreeEdgeFigures> recovered = chainDualPoints(plan, support, r.weights);
  ASSERT_EQ(recovered.size(), r.free_edges.size());
  for (size_t k = 0; k < recovered.size(); ++k) {
    EXPECT_EQ(recovered[k].vertices, r.free_edges[k].vertices);
    EXPECT_EQ(recovered[k].closed, r.free_edges[k].closed);
    EXPECT_LT((recovered[k].dual_point - r.free_edges[k].dual_point).norm(), 1e-9 * 10) << k;
  }
  // Every boundary vertex supported: no chain.
  std::vector<bool> all(plan.n_vertices(), false);
  for (auto v : plan.vertices()) all[v.idx()] = plan.is_boundary(v);
  EXPECT_TRUE(chainDualPoints(plan, all, Eigen::VectorXd::Zero(plan.n_vertices())).empty());
  EXPECT_THROW(chainDualPoints(plan, support, Eigen::VectorXd::Zero(3)), Error);
}

TEST(DxfForceDiagram, OnlyForDxf) {
  ExportOptions o = forceDiagramDxf();
  o.format = ExportFormat::Step;
  EXPECT_THROW(o.validate(), Error);
  const std::vector<ExportRequest> list =
      parseExportList(nlohmann::json::parse(R"([{"file": "f.dxf", "force_diagram": true}])"));
  ASSERT_EQ(list.size(), 1u);
  EXPECT_TRUE(list[0].options.force_diagram);
  EXPECT_THROW(parseExportList(nlohmann::json::parse(R"([{"file": "f.dxf", "force_diagram": 1}])")), Error);
  EXPECT_THROW(parseExportList(nlohmann::json::parse(R"([{"file": "f.obj", "force_diagram": true}])")), Error);
}

}  // namespace
}  // namespace ff
