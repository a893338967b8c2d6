// Plan outlines and their CGAL meshing (outline.h, plan_mesher.h).
#include "formfinding/plan/plan_mesher.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "formfinding/base/error.h"
#include "formfinding/plan/outline.h"

namespace {

namespace fs = std::filesystem;

ff::Polygon2 square(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

ff::Polygon2 circle(double cx, double cy, double r, int n) {
  ff::Polygon2 p;
  for (int i = 0; i < n; ++i) p.emplace_back(cx + r * std::cos(2 * M_PI * i / n), cy + r * std::sin(2 * M_PI * i / n));
  return p;
}

bool inside(const ff::Polygon2& poly, const Eigen::Vector2d& p) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    if ((poly[i].y() > p.y()) != (poly[j].y() > p.y()) &&
        p.x() < (poly[j].x() - poly[i].x()) * (p.y() - poly[i].y()) / (poly[j].y() - poly[i].y()) + poly[i].x())
      in = !in;
  return in;
}

std::string validationError(const ff::Outline& o) {
  try {
    ff::validateOutline(o);
  } catch (const ff::Error& e) {
    return e.what();
  }
  return "";
}

void checkMesh(const ff::Outline& outline, double max_edge) {
  ff::PlanMeshOptions options;
  options.max_edge = max_edge;
  const ff::PlanMeshResult r = ff::meshPlan(outline, options);
  const ff::TriMesh& m = r.mesh;
  EXPECT_GE(r.min_angle_deg, 25.0);
  EXPECT_NEAR(r.min_angle_deg, ff::minAngleDegrees(m), 1e-12);
  EXPECT_LE(r.max_edge_length, max_edge * (1 + 1e-9));
  EXPECT_GT(r.max_edge_length, 0.5 * max_edge);  // refined up to the bound, not far below it
  EXPECT_NEAR(r.area, ff::outlineArea(outline), 1e-10 * ff::outlineArea(outline));
  // Outline vertices first, in order; z = 0; faces ccw; no face inside a hole.
  size_t k = 0;
  for (const ff::Polygon2* poly : [&] {
         std::vector<const ff::Polygon2*> all{&outline.outer};
         for (const auto& h : outline.holes) all.push_back(&h);
         return all;
       }())
    for (const auto& p : *poly) {
      const auto& q = m.point(m.vertex_handle(static_cast<int>(k++)));
      EXPECT_EQ(q[0], p.x());
      EXPECT_EQ(q[1], p.y());
    }
  for (const auto& v : m.vertices()) EXPECT_EQ(m.point(v)[2], 0.0);
  for (const auto& f : m.faces()) {
    Eigen::Vector3d p[3];
    int c = 0;
    for (const auto& v : m.fv_range(f)) p[c++] = ff::toEigen(m.point(v));
    EXPECT_GT((p[1] - p[0]).cross(p[2] - p[0]).z(), 0.0);
    const Eigen::Vector3d centroid = (p[0] + p[1] + p[2]) / 3;
    for (const auto& h : outline.holes) EXPECT_FALSE(inside(h, centroid.head<2>()));
    EXPECT_TRUE(inside(outline.outer, centroid.head<2>()));
  }
  // One boundary loop per polygon.
  int loops = 0;
  std::vector<bool> seen(m.n_halfedges(), false);
  for (const auto& h : m.halfedges()) {
    if (!m.is_boundary(h) || seen[h.idx()]) continue;
    ++loops;
    auto g = h;
    do {
      seen[g.idx()] = true;
      g = m.next_halfedge_handle(g);
    } while (g != h);
  }
  EXPECT_EQ(loops, 1 + static_cast<int>(outline.holes.size()));
}

TEST(PlanMesher, SquareWithSquareHole) {
  ff::Outline o{square(0, 0, 10, 10), {square(3, 3, 7, 7)}};
  EXPECT_DOUBLE_EQ(ff::outlineArea(o), 84.0);
  checkMesh(o, 0.5);
}

TEST(PlanMesher, DiskWithTwoHolesClockwiseInput) {
  ff::Outline o{circle(0, 0, 5, 80), {circle(-2, 0, 1, 20), circle(2, 0.5, 0.8, 16)}};
  std::reverse(o.outer.begin(), o.outer.end());  // orientation of the input does not matter
  checkMesh(o, 0.3);
}

TEST(PlanMesher, InteriorPointsBecomeVertices) {
  ff::Outline o{square(0, 0, 10, 10), {square(6, 6, 8, 8)}, {{2.5, 2.5}, {7.3, 3.1}, {1.0, 9.0}}};
  ff::PlanMeshOptions options;
  options.max_edge = 0.6;
  const ff::PlanMeshResult r = ff::meshPlan(o, options);
  // Vertex ids: outer (4), hole (4), then the points.
  for (size_t k = 0; k < o.points.size(); ++k) {
    const auto& q = r.mesh.point(r.mesh.vertex_handle(static_cast<int>(8 + k)));
    EXPECT_EQ(q[0], o.points[k].x());
    EXPECT_EQ(q[1], o.points[k].y());
  }
  EXPECT_GE(r.min_angle_deg, 25.0);
  EXPECT_NEAR(r.area, 96.0, 1e-10);
  for (auto bad : {Eigen::Vector2d(11, 5), Eigen::Vector2d(7, 7), Eigen::Vector2d(0, 5), Eigen::Vector2d(6, 7)}) {
    ff::Outline b = o;
    b.points.push_back(bad);
    EXPECT_NE(validationError(b).find("is not strictly inside the plan"), std::string::npos) << bad.transpose();
  }
  ff::Outline twice = o;
  twice.points.push_back(o.points[1]);
  EXPECT_NE(validationError(twice).find("repeats points[1]"), std::string::npos);
}

TEST(PlanMesher, SharpInputCornersStillMesh) {
  // A 10-degree corner: CGAL keeps the input angle there (and may not reach 25 degrees next to it),
  // but terminates and covers the domain exactly.
  const double t = std::tan(10 * M_PI / 180);
  const ff::Outline o{{{0, 0}, {6, 0}, {6, 6 * t}}, {}};
  ff::PlanMeshOptions options;
  options.max_edge = 0.2;
  const ff::PlanMeshResult r = ff::meshPlan(o, options);
  EXPECT_GT(r.mesh.n_faces(), 20u);
  EXPECT_NEAR(r.area, ff::outlineArea(o), 1e-12 * ff::outlineArea(o));
  EXPECT_LE(r.max_edge_length, 0.2 * (1 + 1e-9));
  EXPECT_GT(r.min_angle_deg, 5.0);
}

TEST(PlanMesher, RefusesBadOutlines) {
  EXPECT_NE(validationError({{{0, 0}, {1, 0}}, {}}).find("outer has 2 points; a polygon needs at least 3"),
            std::string::npos);
  const std::string bow = validationError({{{0, 0}, {1, 0}, {0, 1}, {1, 1}}, {}});
  EXPECT_NE(bow.find("self-intersecting: segment 1"), std::string::npos) << bow;
  EXPECT_NE(bow.find("crosses segment 3"), std::string::npos) << bow;
  const std::string hole_bow = validationError({square(0, 0, 10, 10), {{{2, 2}, {4, 2}, {2, 4}, {4, 4}}}});
  EXPECT_NE(hole_bow.find("hole 0 is self-intersecting"), std::string::npos) << hole_bow;
  EXPECT_NE(validationError({square(0, 0, 1, 1), {square(2, 2, 3, 3)}}).find("hole 0 is outside the outer polygon"),
            std::string::npos);
  EXPECT_NE(validationError({square(0, 0, 1, 1), {square(0.5, 0.5, 1.5, 1.5)}}).find("crosses or touches"),
            std::string::npos);
  EXPECT_NE(validationError({square(0, 0, 10, 10), {square(1, 1, 5, 5), square(2, 2, 3, 3)}}).find("inside hole"),
            std::string::npos);
  EXPECT_NE(validationError({{{0, 0}, {1, 0}, {1, 0}, {0, 1}}, {}}).find("repeats point 1"), std::string::npos);
  EXPECT_NE(validationError({{{0, 0}, {2, 0}, {1, 0}}, {}}).find("folds back"), std::string::npos);
  ff::PlanMeshOptions options;
  options.max_edge = 1e-4;
  try {
    ff::meshPlan({square(0, 0, 10, 10), {}}, options);
    FAIL();
  } catch (const ff::Error& e) {
    EXPECT_NE(std::string(e.what()).find("would give about"), std::string::npos) << e.what();
  }
  options.max_edge = -1;
  EXPECT_THROW(ff::meshPlan({square(0, 0, 10, 10), {}}, options), ff::Error);
}

// A long thin outline has few interior vertices but perimeter / max_edge on its boundary: the
// estimate counts them (before, 1e6 x 1e-3 with max_edge 0.1 passed the check with an estimate
// of 2.4e5 and the mesher set out to put 2e7 vertices on the outline). The suggested size bound is
// one the estimate accepts: about perimeter / limit here.
TEST(PlanMesher, RefusesLongThinOutlinesByTheirPerimeter) {
  ff::PlanMeshOptions options;
  options.max_edge = 0.1;
  try {
    ff::meshPlan({square(0, 0, 1e6, 1e-3), {}}, options);
    FAIL() << "a 1e6 long outline with max_edge 0.1 was meshed";
  } catch (const ff::Error& e) {
    const std::string m = e.what();
    ASSERT_NE(m.find("would give about 2.0"), std::string::npos) << m;
    const double suggested = std::stod(m.substr(m.find("use max_edge >= ") + 16));
    const double perimeter_bound = 2e6 / static_cast<double>(options.max_vertices);
    EXPECT_GE(suggested, perimeter_bound) << m;
    EXPECT_LE(suggested, 1.01 * perimeter_bound) << m;
  }
}

TEST(PlanMesher, ReadsJsonAndDxfOutlines) {
  const fs::path dir = fs::path(FF_BINARY_DIR) / "test_tmp" / "plan_mesher_files";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const ff::Outline o{square(0, 0, 10, 10), {square(3, 3, 7, 7)}};
  std::ofstream(dir / "o.json") << ff::toJson(o).dump();
  const ff::Outline j = ff::readOutline((dir / "o.json").string());
  EXPECT_EQ(j.outer, o.outer);
  ASSERT_EQ(j.holes.size(), 1u);
  // DXF: the hole as LWPOLYLINE first, then the outer boundary as an old-style POLYLINE.
  {
    std::ofstream dxf(dir / "o.dxf");
    dxf << "0\nSECTION\n2\nENTITIES\n0\nLWPOLYLINE\n8\n0\n90\n4\n70\n1\n";
    for (const auto& p : o.holes[0]) dxf << "10\n" << p.x() << "\n20\n" << p.y() << "\n";
    dxf << "0\nPOLYLINE\n8\n0\n66\n1\n70\n1\n";
    for (const auto& p : o.outer) dxf << "0\nVERTEX\n8\n0\n10\n" << p.x() << "\n20\n" << p.y() << "\n";
    dxf << "0\nSEQEND\n0\nENDSEC\n0\nEOF\n";
  }
  const ff::Outline d = ff::readOutline((dir / "o.dxf").string());
  EXPECT_EQ(d.outer, o.outer);
  ASSERT_EQ(d.holes.size(), 1u);
  EXPECT_EQ(d.holes[0], o.holes[0]);
  {
    std::ofstream dxf(dir / "open.dxf");
    dxf << "0\nSECTION\n2\nENTITIES\n0\nLWPOLYLINE\n8\n0\n90\n3\n70\n0\n10\n0\n20\n0\n10\n1\n20\n0\n10\n1\n20\n1\n"
        << "0\nENDSEC\n0\nEOF\n";
  }
  try {
    ff::readOutline((dir / "open.dxf").string());
    FAIL();
  } catch (const ff::Error& e) {
    EXPECT_NE(std::string(e.what()).find("is open"), std::string::npos) << e.what();
  }
  // Bulges and circles: a disk of radius 2 from two half-circle bulges, with a CIRCLE hole.
  {
    std::ofstream dxf(dir / "round.dxf");
    dxf << "0\nSECTION\n2\nENTITIES\n0\nLWPOLYLINE\n8\n0\n90\n2\n70\n1\n"
        << "10\n-2\n20\n0\n42\n1\n10\n2\n20\n0\n42\n1\n"
        << "0\nCIRCLE\n8\n0\n10\n0.5\n20\n0.25\n30\n0\n40\n0.5\n0\nENDSEC\n0\nEOF\n";
  }
  const ff::Outline round = ff::readOutline((dir / "round.dxf").string());
  ASSERT_EQ(round.holes.size(), 1u);
  const double ngon = 0.5 * 72 * std::sin(2 * M_PI / 72);  // area of the unit 72-gon
  EXPECT_NEAR(std::abs(ff::signedArea(round.outer)), 4 * ngon, 1e-12);
  EXPECT_NEAR(std::abs(ff::signedArea(round.holes[0])), 0.25 * ngon, 1e-12);
  for (const auto& p : round.outer) EXPECT_NEAR(p.norm(), 2.0, 1e-12);
  EXPECT_LT(std::abs(ff::signedArea(round.outer)), 4 * M_PI);
  std::ofstream(dir / "bad.json") << "{\"outer\": [[0, 0], [1, 0], [1]]}";
  EXPECT_THROW(ff::readOutline((dir / "bad.json").string()), ff::Error);
  std::ofstream(dir / "extra.json") << "{\"outer\": [[0, 0], [1, 0], [1, 1]], \"hole\": []}";
  try {
    ff::readOutline((dir / "extra.json").string());
    FAIL();
  } catch (const ff::Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key \"hole\""), std::string::npos) << e.what();
  }
  EXPECT_THROW(ff::readOutline((dir / "nothing.json").string()), ff::Error);
}

}  // namespace
