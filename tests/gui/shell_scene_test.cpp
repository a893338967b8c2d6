// buildShellScene (gui/shell_scene.h) without OpenGL, a window or a display: the scene of a small
// hand-made result, checked against the result it was built from.
#include <QtTest/QtTest>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "formfinding/mesh/mesh.h"
#include "gui/shell_scene.h"

using namespace ffgui;

namespace {

using Vec3 = Eigen::Vector3d;

Vec3 point(const SceneVertex& v) { return {v.p[0], v.p[1], v.p[2]}; }
Vec3 normal(const SceneVertex& v) { return {v.n[0], v.n[1], v.n[2]}; }
Vec3 colour(const SceneVertex& v) { return {v.c[0], v.c[1], v.c[2]}; }
Vec3 rgb(const QColor& c) { return {c.redF(), c.greenF(), c.blueF()}; }

// A dome over the unit disk: a centre vertex (height 1), an inner ring of n vertices at radius
// 0.5 (height 0.75) and an outer ring of n at radius 1 (height 0): 1 + 2n vertices, 3n faces. The
// outer ring is supported, and with a pillar also inner vertex 0. Per edge (edges.csv order =
// the mesh's edge order): dual length and force density 1 + e / 10, axial force -0.5 (tension) on
// the first active edge, 1 + e otherwise; each support's reaction points down and outwards.
ff::ResultFolder dome(int n, bool pillar) {
  Eigen::MatrixX3d V(1 + 2 * n, 3);
  V.row(0) = Vec3(0, 0, 1);
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    V.row(1 + k) = Vec3(0.5 * std::cos(a), 0.5 * std::sin(a), 0.75);
    V.row(1 + n + k) = Vec3(std::cos(a), std::sin(a), 0);
  }
  Eigen::MatrixX3i F(3 * n, 3);
  for (int k = 0; k < n; ++k) {
    const int i0 = 1 + k, i1 = 1 + (k + 1) % n, o0 = 1 + n + k, o1 = 1 + n + (k + 1) % n;
    F.row(3 * k) = Eigen::RowVector3i(0, i0, i1);
    F.row(3 * k + 1) = Eigen::RowVector3i(i0, o0, o1);
    F.row(3 * k + 2) = Eigen::RowVector3i(i0, o1, i1);
  }
  ff::ResultFolder r;
  r.shell = ff::buildMesh(V, F);
  r.positions = V;
  r.faces = F;
  r.has_solve_data = true;
  const int nv = static_cast<int>(V.rows());
  r.weights = r.loads = r.dual_areas = r.targets = Eigen::VectorXd::Zero(nv);
  r.support.assign(nv, false);
  r.reactions = Eigen::MatrixX3d::Zero(nv, 3);
  for (int k = 0; k < n; ++k) {
    r.support[1 + n + k] = true;
    r.reactions.row(1 + n + k) = Vec3(V(1 + n + k, 0), V(1 + n + k, 1), -2.0 - (k % 3));
  }
  if (pillar) {
    r.support[1] = true;
    r.reactions.row(1) = Vec3(0, 0, -5);
  }
  const int ne = static_cast<int>(r.shell.n_edges());
  r.edges.resize(ne, 2);
  r.dual_lengths.resize(ne);
  r.force_densities.resize(ne);
  r.axial_forces.resize(ne);
  bool first_active = true;
  for (auto e : r.shell.edges()) {
    const auto h = r.shell.halfedge_handle(e, 0);
    const int i = r.shell.from_vertex_handle(h).idx(), j = r.shell.to_vertex_handle(h).idx();
    r.edges.row(e.idx()) = Eigen::RowVector2i(std::min(i, j), std::max(i, j));
    r.dual_lengths[e.idx()] = r.force_densities[e.idx()] = 1 + e.idx() / 10.0;
    const bool active = !(r.support[i] && r.support[j]);
    r.axial_forces[e.idx()] = active && first_active ? -0.5 : 1.0 + e.idx();
    first_active = first_active && !active;
  }
  return r;
}

ShellSceneSettings nothingButTheShell() {
  ShellSceneSettings s;
  s.members = s.reactions = s.supports = s.spheres = s.incircles = false;
  return s;
}

bool active(const ff::ResultFolder& r, Eigen::Index e) {
  return !(r.support[r.edges(e, 0)] && r.support[r.edges(e, 1)]);
}

double meanFirstEdge(const ff::ResultFolder& r) {
  double sum = 0;
  for (int f = 0; f < r.numFaces(); ++f) sum += (r.positions.row(r.faces(f, 0)) - r.positions.row(r.faces(f, 1))).norm();
  return sum / r.numFaces();
}

double diagonal(const ff::ResultFolder& r) { return (r.positions.colwise().maxCoeff() - r.positions.colwise().minCoeff()).norm(); }

}  // namespace

class ShellSceneTest : public QObject {
  Q_OBJECT

 private slots:
  void emptyResultGivesAnEmptyScene() {
    const ShellScene scene = buildShellScene(ff::ResultFolder{}, nullptr, ShellSceneSettings{});
    QVERIFY(scene.triangles.empty());
    QVERIFY(scene.lines.empty());
    QVERIFY(!scene.has_scale);
  }

  // The shell alone: one triangle per face at the result's points, unit normals, height colours.
  void shellTrianglesFollowTheResult() {
    const ff::ResultFolder r = dome(8, false);
    const ShellScene scene = buildShellScene(r, nullptr, nothingButTheShell());
    QCOMPARE(scene.triangles.size(), size_t(3 * r.numFaces()));
    QVERIFY(scene.lines.empty());
    QVERIFY(scene.has_scale);
    QCOMPARE(scene.scale.min, 0.0);
    QCOMPARE(scene.scale.max, 1.0);
    QCOMPARE(scene.scale.title, QString("height z [m]"));
    for (int f = 0; f < r.numFaces(); ++f)
      for (int k = 0; k < 3; ++k) {
        const SceneVertex& v = scene.triangles[3 * f + k];
        const Vec3 x = r.positions.row(r.faces(f, k));
        QVERIFY((point(v) - x).norm() < 1e-7);
        QVERIFY(std::abs(normal(v).norm() - 1) < 1e-6);
        QVERIFY((colour(v) - rgb(scene.scale.colour(x.z()))).norm() < 1e-6);
      }
    // The apex's normal points up; vertex normals face outwards (positive dot with x - centre).
    QVERIFY((normal(scene.triangles[0]) - Vec3(0, 0, 1)).norm() < 1e-6);
    for (const SceneVertex& v : scene.triangles) QVERIFY(normal(v).dot(point(v) - Vec3(0, 0, -0.5)) > 0);
  }

  // Face colours by force density: the mean over the face's edges with a free endpoint.
  void forceDensityColoursAreTheMeanOverActiveEdges() {
    const ff::ResultFolder r = dome(8, false);
    ShellSceneSettings settings = nothingButTheShell();
    settings.colour_by = ColourBy::ForceDensity;
    settings.length_unit = "ft";
    const ShellScene scene = buildShellScene(r, nullptr, settings);
    QCOMPARE(scene.scale.title, QString("force density q [kN/ft]"));  // < 100 values: the whole range
    double mn = 1e300, mx = -1e300;
    for (Eigen::Index e = 0; e < r.edges.rows(); ++e)
      if (active(r, e)) {
        mn = std::min(mn, r.force_densities[e]);
        mx = std::max(mx, r.force_densities[e]);
      }
    QCOMPARE(scene.scale.min, mn);
    QCOMPARE(scene.scale.max, mx);
    QCOMPARE(scene.scale.ramp, Ramp::Sequential);  // no tension
    for (int f = 0; f < r.numFaces(); ++f) {
      double sum = 0;
      int count = 0;
      for (int k = 0; k < 3; ++k)
        for (Eigen::Index e = 0; e < r.edges.rows(); ++e) {
          const int a = r.faces(f, k), b = r.faces(f, (k + 1) % 3);
          if (r.edges(e, 0) == std::min(a, b) && r.edges(e, 1) == std::max(a, b) && active(r, e)) {
            sum += r.force_densities[e];
            ++count;
          }
        }
      QVERIFY(count > 0);
      for (int k = 0; k < 3; ++k)
        QVERIFY((colour(scene.triangles[3 * f + k]) - rgb(scene.scale.colour(sum / count))).norm() < 1e-6);
    }
    // Negative values (tension): a diverging scale about zero.
    ff::ResultFolder t = r;
    t.force_densities[0] = -3;
    QVERIFY(active(t, 0));
    QCOMPARE(buildShellScene(t, nullptr, settings).scale.ramp, Ramp::Diverging);
    // Without edges.csv the scene falls back to heights.
    ff::ResultFolder bare = r;
    bare.has_solve_data = false;
    QCOMPARE(buildShellScene(bare, nullptr, settings).scale.title, QString("height z [ft]"));
  }

  // Members: a ribbon (2 triangles) per active edge, width 0.3 mean edge x |axial| / max |axial|,
  // lifted 0.004 diagonal off the surface, red for tension.
  void membersAreRibbonsProportionalToTheAxialForce() {
    const ff::ResultFolder r = dome(8, false);
    ShellSceneSettings settings = nothingButTheShell();
    settings.members = true;
    const ShellScene scene = buildShellScene(r, nullptr, settings);
    double amax = 0;
    int members = 0;
    for (Eigen::Index e = 0; e < r.edges.rows(); ++e)
      if (active(r, e)) {
        amax = std::max(amax, std::abs(r.axial_forces[e]));
        ++members;
      }
    QCOMPARE(scene.triangles.size(), size_t(3 * r.numFaces() + 6 * members));
    size_t next = 3 * r.numFaces();
    const double wmax = 0.3 * meanFirstEdge(r), lift = 0.004 * diagonal(r);
    for (Eigen::Index e = 0; e < r.edges.rows(); ++e) {
      if (!active(r, e)) continue;
      const Vec3 xi = r.positions.row(r.edges(e, 0)), xj = r.positions.row(r.edges(e, 1));
      const Vec3 a = point(scene.triangles[next]), b = point(scene.triangles[next + 1]);
      const Vec3 c = point(scene.triangles[next + 2]);
      QVERIFY(std::abs((b - a).norm() - wmax * std::abs(r.axial_forces[e]) / amax) < 1e-6);
      QVERIFY(std::abs((0.5 * (a + b) - xi).norm() - lift) < 1e-6);  // lifted off the end point
      QVERIFY(std::abs((b - a).dot(xj - xi)) < 1e-6);                 // across the edge
      QVERIFY((0.5 * (a + c) - 0.5 * (xi + xj)).norm() < lift + 1e-6);
      const Vec3 expected = r.axial_forces[e] < 0 ? Vec3(0.85, 0.1, 0.1) : Vec3(0.2, 0.22, 0.3);
      QVERIFY((colour(scene.triangles[next]) - expected).norm() < 1e-6);
      next += 6;
    }
  }

  // Supports: 6 faces of a pyramid with its apex at the support point.
  void supportsArePyramidsBelowTheSupportPoints() {
    const ff::ResultFolder r = dome(8, true);
    ShellSceneSettings settings = nothingButTheShell();
    settings.supports = true;
    const ShellScene scene = buildShellScene(r, nullptr, settings);
    const int supports = static_cast<int>(std::count(r.support.begin(), r.support.end(), true));
    QCOMPARE(supports, 9);
    QCOMPARE(scene.triangles.size(), size_t(3 * r.numFaces() + 18 * supports));
    size_t next = 3 * r.numFaces();
    const double s = 0.45 * meanFirstEdge(r);
    for (int i = 0; i < r.numVertices(); ++i) {
      if (!r.support[i]) continue;
      const Vec3 x = r.positions.row(i);
      QVERIFY((point(scene.triangles[next]) - x).norm() < 1e-6);
      for (size_t k = next; k < next + 18; ++k) {
        const Vec3 p = point(scene.triangles[k]);
        QVERIFY(p.z() <= x.z() + 1e-6 && p.z() >= x.z() - 1.4 * s - 1e-6);
      }
      next += 18;
    }
  }

  // Reactions: an arrow (96 vertices) ending at each support along its reaction; with more than
  // 60 supports only every k-th boundary support gets one, but every pillar does.
  void reactionArrowsEndAtTheSupports() {
    for (const int n : {8, 130}) {
      const ff::ResultFolder r = dome(n, true);
      ShellSceneSettings settings = nothingButTheShell();
      settings.reactions = true;
      const ShellScene scene = buildShellScene(r, nullptr, settings);
      const int supports = static_cast<int>(std::count(r.support.begin(), r.support.end(), true));
      const int stride = std::max(1, supports / 60);
      QCOMPARE(scene.reaction_stride, stride);
      std::vector<int> arrows;
      int seen = 0;
      for (int i = 0; i < r.numVertices(); ++i)
        if (r.support[i] && (seen++ % stride == 0 || i == 1)) arrows.push_back(i);
      QCOMPARE(scene.triangles.size(), size_t(3 * r.numFaces() + 96 * arrows.size()));
      double rmax = 0;
      for (int i = 0; i < r.numVertices(); ++i)
        if (r.support[i]) rmax = std::max(rmax, r.reactions.row(i).norm());
      size_t next = 3 * r.numFaces();
      for (int i : arrows) {
        const Vec3 tip = r.positions.row(i), dir = r.reactions.row(i).normalized();
        double back = 0;  // how far the arrow reaches back from its tip, along -dir
        for (size_t k = next; k < next + 96; ++k) {
          const Vec3 p = point(scene.triangles[k]);
          QVERIFY((p - tip).dot(dir) <= 1e-6);
          back = std::max(back, (tip - p).dot(dir));
        }
        const double len = 0.07 * diagonal(r) * r.reactions.row(i).norm() / rmax;
        QVERIFY(std::abs(back - len) < 1e-6);
        QVERIFY((point(scene.triangles[next + 7]) - tip).norm() < 1e-6);  // the first cone triangle's apex
        next += 96;
      }
    }
  }

  // A packing replaces the shell: the packed faces, a sphere per vertex, an incircle per face.
  void packingShowsPackedMeshSpheresAndIncircles() {
    const ff::ResultFolder r = dome(8, false);
    PackingDisplay pk;
    pk.V = r.positions;
    pk.V.col(0) *= 1.01;
    pk.F = r.faces;
    pk.radii = Eigen::VectorXd::Constant(pk.V.rows(), 0.1);
    ShellSceneSettings settings = nothingButTheShell();
    settings.incircles = true;
    const ShellScene circles = buildShellScene(r, &pk, settings);
    QVERIFY(circles.has_scale);
    QCOMPARE(circles.triangles.size(), size_t(3 * pk.F.rows()));
    QCOMPARE(circles.lines.size(), size_t(2 * 24 * pk.F.rows()));
    const double off = 0.002 * diagonal(r);
    for (Eigen::Index f = 0; f < pk.F.rows(); ++f) {
      const Vec3 A = pk.V.row(pk.F(f, 0)), B = pk.V.row(pk.F(f, 1)), C = pk.V.row(pk.F(f, 2));
      QVERIFY((point(circles.triangles[3 * f]) - A).norm() < 1e-6);
      const double a = (B - C).norm(), b = (C - A).norm(), c = (A - B).norm();
      const Vec3 n = (B - A).cross(C - A);
      const Vec3 centre = (a * A + b * B + c * C) / (a + b + c) + off * n.normalized();
      const double radius = n.norm() / (a + b + c);
      for (size_t k = 48 * size_t(f); k < 48 * size_t(f + 1); ++k) {
        const Vec3 p = point(circles.lines[k]);
        QVERIFY(std::abs((p - centre).norm() - radius) < 1e-6);
        QVERIFY(std::abs((p - centre).dot(n.normalized())) < 1e-6);
      }
    }
    settings.incircles = false;
    settings.spheres = true;
    const ShellScene spheres = buildShellScene(r, &pk, settings);
    QVERIFY(spheres.lines.empty());
    const size_t per_sphere = 2 * 3 * 8 * 16;  // 8 rings x 16 segments, 2 triangles each
    QCOMPARE(spheres.triangles.size(), size_t(3 * pk.F.rows() + per_sphere * pk.V.rows()));
    for (Eigen::Index i = 0; i < pk.V.rows(); ++i)
      for (size_t k = 0; k < per_sphere; ++k) {
        const Vec3 p = point(spheres.triangles[3 * pk.F.rows() + per_sphere * i + k]);
        QVERIFY(std::abs((p - Vec3(pk.V.row(i))).norm() - 0.0999) < 1e-6);
      }
  }

  // Free edges: a beam (4 sides, 2 triangles each) per chain edge, coloured on the arch scale,
  // which spans the chain edges' axial forces; none when the arches are off or there is no chain.
  void freeEdgesAreBeamsColouredByAxialForce() {
    const ff::ResultFolder r = dome(8, false);
    ff::FreeEdgeFigures chain;
    chain.vertices = {1, 2, 3, 4};  // along the inner ring: three edges
    ShellSceneSettings settings = nothingButTheShell();
    const ShellScene plain = buildShellScene(r, nullptr, settings);
    QVERIFY(!plain.has_arch_scale);
    settings.arches = true;
    const ShellScene scene = buildShellScene(r, nullptr, settings, {chain});
    QVERIFY(scene.has_arch_scale);
    QCOMPARE(scene.arch_scale.ramp, Ramp::Warm);
    QCOMPARE(scene.triangles.size(), plain.triangles.size() + 3 * 2 * 4 * 3);
    double lo = 1e300, hi = -1e300;
    std::vector<Vec3> colours;
    for (int k = 0; k < 3; ++k)
      for (Eigen::Index e = 0; e < r.edges.rows(); ++e)
        if (r.edges(e, 0) == 1 + k && r.edges(e, 1) == 2 + k) {
          lo = std::min(lo, r.axial_forces[e]);
          hi = std::max(hi, r.axial_forces[e]);
          colours.push_back(rgb(scene.arch_scale.colour(r.axial_forces[e])));
        }
    QCOMPARE(colours.size(), size_t(3));
    QCOMPARE(scene.arch_scale.min, lo);
    QCOMPARE(scene.arch_scale.max, hi);
    for (int k = 0; k < 3; ++k) {  // each beam's 24 vertices carry its edge's colour, near the edge
      const Vec3 a = r.positions.row(1 + k), b = r.positions.row(2 + k);
      for (int q = 0; q < 24; ++q) {
        const SceneVertex& v = scene.triangles[plain.triangles.size() + 24 * k + q];
        QVERIFY((colour(v) - colours[k]).norm() < 1e-6);
        const Vec3 p = point(v);
        const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        // half the diagonal of a section of side <= 0.6 mean edge, lifted 0.006 diagonal
        QVERIFY((p - (a + t * (b - a))).norm() < 0.43 * meanFirstEdge(r) + 0.0061 * diagonal(r));
      }
    }
    settings.arches = false;
    QCOMPARE(buildShellScene(r, nullptr, settings, {chain}).triangles.size(), plain.triangles.size());
  }
  // After a fit: colours by deviation (diverging about 0 over +-max |deviation|, per vertex) and
  // the target as a ghost (the result's faces at the target heights), which the setting hides;
  // without a fit, Deviation falls back to Height and there is no ghost.
  void fitShowsDeviationColoursAndTheTargetGhost() {
    const ff::ResultFolder r = dome(8, false);
    FitDisplay fit;
    fit.target = r.positions.col(2) * 0.9;
    fit.deviation = r.positions.col(2) - fit.target;
    fit.deviation[0] = -0.3;  // one vertex below its target
    ShellSceneSettings settings = nothingButTheShell();
    settings.colour_by = ColourBy::Deviation;
    const ShellScene scene = buildShellScene(r, nullptr, settings, {}, &fit);
    QVERIFY(scene.has_scale);
    QVERIFY(scene.scale.ramp == Ramp::Diverging);
    QCOMPARE(scene.scale.min, -0.3);
    QCOMPARE(scene.scale.max, 0.3);
    QVERIFY(scene.scale.title.startsWith("deviation"));
    for (int f = 0; f < r.numFaces(); ++f)
      for (int k = 0; k < 3; ++k)
        QVERIFY((colour(scene.triangles[3 * f + k]) - rgb(scene.scale.colour(fit.deviation[r.faces(f, k)]))).norm() < 1e-6);
    QCOMPARE(scene.ghost.size(), size_t(3 * r.numFaces()));
    for (int f = 0; f < r.numFaces(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int v = r.faces(f, k);
        const SceneVertex& g = scene.ghost[3 * f + k];
        QVERIFY((point(g) - Vec3(r.positions(v, 0), r.positions(v, 1), fit.target[v])).norm() < 1e-7);
        QVERIFY(std::abs(normal(g).norm() - 1) < 1e-6);
      }
    settings.ghost = false;
    QVERIFY(buildShellScene(r, nullptr, settings, {}, &fit).ghost.empty());
    settings.ghost = true;
    const ShellScene solved = buildShellScene(r, nullptr, settings);
    QVERIFY(solved.ghost.empty());
    QCOMPARE(solved.scale.title, QString("height z [m]"));
  }
};

QTEST_APPLESS_MAIN(ShellSceneTest)

#include "shell_scene_test.moc"
