#include "gui/shell_scene.h"

#include <QCoreApplication>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "formfinding/mesh/mesh_geometry.h"
#include "formfinding/packing/tangency.h"

namespace ffgui {

namespace {

using Vec3 = Eigen::Vector3d;

QString tr(const char* text) { return QCoreApplication::translate("ShellScene", text); }

inline void put(float* dst, const Vec3& v) {
  dst[0] = static_cast<float>(v[0]);
  dst[1] = static_cast<float>(v[1]);
  dst[2] = static_cast<float>(v[2]);
}

inline Vec3 rgb(const QColor& c) { return {c.redF(), c.greenF(), c.blueF()}; }

// Any unit vector perpendicular to a.
Vec3 perpendicular(const Vec3& a) {
  const Vec3 t = std::abs(a[0]) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  return a.cross(t).normalized();
}

// Appends triangles and line segments to a scene.
class SceneWriter {
 public:
  explicit SceneWriter(ShellScene& scene) : scene_(scene) {}
  void triangle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& na, const Vec3& nb, const Vec3& nc,
                const Vec3& ca, const Vec3& cb, const Vec3& cc) {
    SceneVertex v[3];
    put(v[0].p, a); put(v[0].n, na); put(v[0].c, ca);
    put(v[1].p, b); put(v[1].n, nb); put(v[1].c, cb);
    put(v[2].p, c); put(v[2].n, nc); put(v[2].c, cc);
    scene_.triangles.insert(scene_.triangles.end(), v, v + 3);
  }
  // One colour, the face's own normal (+z when degenerate).
  void flat(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& col) {
    Vec3 n = ff::triangleNormal(a, b, c);
    n = n.norm() > 0 ? n.normalized() : Vec3(0, 0, 1);
    triangle(a, b, c, n, n, n, col, col, col);
  }
  void line(const Vec3& a, const Vec3& b, const Vec3& col) {
    SceneVertex v[2];
    put(v[0].p, a); put(v[0].n, Vec3(0, 0, 1)); put(v[0].c, col);
    put(v[1].p, b); put(v[1].n, Vec3(0, 0, 1)); put(v[1].c, col);
    scene_.lines.insert(scene_.lines.end(), v, v + 2);
  }
  void reserveTriangles(size_t vertices) { scene_.triangles.reserve(vertices); }

 private:
  ShellScene& scene_;
};

// Sizes and shading normals of the shell.
struct ShellGeometry {
  double diag = 1;       // bounding-box diagonal
  double mean_edge = 0;  // mean length of each face's first edge
  Eigen::MatrixX3d N;    // #V unit vertex normals, area weighted (+z for an isolated vertex)
};

ShellGeometry shellGeometry(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  const int nv = static_cast<int>(V.rows()), nf = static_cast<int>(F.rows());
  ShellGeometry g;
  const Vec3 lo = V.colwise().minCoeff(), hi = V.colwise().maxCoeff();
  g.diag = std::max((hi - lo).norm(), 1e-12);
  for (int f = 0; f < nf; ++f) g.mean_edge += (V.row(F(f, 0)) - V.row(F(f, 1))).norm();
  g.mean_edge /= std::max(nf, 1);
  g.N = Eigen::MatrixX3d::Zero(nv, 3);
  for (int f = 0; f < nf; ++f) {
    const Vec3 a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Vec3 n = ff::triangleNormal(a, b, c);
    for (int k = 0; k < 3; ++k) g.N.row(F(f, k)) += n;
  }
  for (int i = 0; i < nv; ++i) {
    const double l = g.N.row(i).norm();
    g.N.row(i) = l > 0 ? Vec3(g.N.row(i) / l) : Vec3(0, 0, 1);
  }
  return g;
}

// The rows of edges.csv by vertex pair, and which of them the shell needs: edges between two
// supports carry nothing the shell needs (the supports take it), so they are left out of the
// colour range and the members, as the report leaves them out of its figures.
struct EdgeTable {
  bool present = false;  // the result has edges.csv rows
  std::vector<char> active;
  std::unordered_map<long long, int> index;
  long long nv = 0;
  // The edges.csv row of the edge ij, or -1.
  int edgeOf(int i, int j) const {
    const long long a = std::min(i, j), b = std::max(i, j);
    auto it = index.find(a * nv + b);
    return it == index.end() ? -1 : it->second;
  }
};

EdgeTable edgeTable(const ff::ResultFolder& r) {
  EdgeTable t;
  const int nv = r.numVertices();
  t.nv = nv;
  t.present = r.has_solve_data && r.edges.rows() > 0;
  if (!t.present) return t;
  t.index.reserve(r.edges.rows() * 2);
  for (Eigen::Index e = 0; e < r.edges.rows(); ++e) {
    const long long a = std::min(r.edges(e, 0), r.edges(e, 1));
    const long long b = std::max(r.edges(e, 0), r.edges(e, 1));
    t.index[a * nv + b] = static_cast<int>(e);
  }
  t.active.assign(r.edges.rows(), 1);
  if (r.support.size() == static_cast<size_t>(nv))
    for (Eigen::Index e = 0; e < r.edges.rows(); ++e)
      t.active[e] = !(r.support[r.edges(e, 0)] && r.support[r.edges(e, 1)]);
  return t;
}

// Corner colours (3 per face) by height.
std::vector<Vec3> heightColours(const ff::ResultFolder& r, const QString& unit, ColourScale& scale) {
  const Eigen::MatrixX3d& V = r.positions;
  const Eigen::MatrixX3i& F = r.faces;
  scale = ColourScale::fromRange(Ramp::Sequential, V.col(2).minCoeff(), V.col(2).maxCoeff(),
                                 tr("height z [%1]").arg(unit));
  std::vector<Vec3> colours(static_cast<size_t>(F.rows()) * 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) colours[3 * f + k] = rgb(scale.colour(V(F(f, k), 2)));
  return colours;
}

// Corner colours by a fit's deviation z - target, diverging about 0.
std::vector<Vec3> deviationColours(const ff::ResultFolder& r, const Eigen::VectorXd& deviation, const QString& unit,
                                   ColourScale& scale) {
  const Eigen::MatrixX3i& F = r.faces;
  scale = ColourScale::fromRange(Ramp::Diverging, deviation.minCoeff(), deviation.maxCoeff(),
                                 tr("deviation z − target [%1]").arg(unit));
  std::vector<Vec3> colours(static_cast<size_t>(F.rows()) * 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) colours[3 * f + k] = rgb(scale.colour(deviation[F(f, k)]));
  return colours;
}

// The target surface: the result's faces at the target heights, one light colour, vertex normals.
void addGhost(ShellScene& scene, const ff::ResultFolder& r, const Eigen::VectorXd& target) {
  Eigen::MatrixX3d V = r.positions;
  V.col(2) = target;
  const ShellGeometry g = shellGeometry(V, r.faces);
  const Vec3 colour(0.35, 0.72, 0.42);  // green: apart from the diverging blue-white-red
  scene.ghost.reserve(static_cast<size_t>(r.faces.rows()) * 3);
  for (Eigen::Index f = 0; f < r.faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      SceneVertex v;
      put(v.p, V.row(r.faces(f, k)));
      put(v.n, g.N.row(r.faces(f, k)));
      put(v.c, colour);
      scene.ghost.push_back(v);
    }
}

// Corner colours by an edge quantity (force density or dual length): each face the mean over its
// active edges (grey without one), over a robust range (1st to 99th percentile) so that a few
// outliers do not flatten the colours.
std::vector<Vec3> edgeColours(const ff::ResultFolder& r, const EdgeTable& edges, ColourBy mode, const QString& unit,
                              ColourScale& scale) {
  const Eigen::VectorXd& q = mode == ColourBy::ForceDensity ? r.force_densities : r.dual_lengths;
  std::vector<double> values;
  values.reserve(q.size());
  for (Eigen::Index e = 0; e < q.size(); ++e)
    if (edges.active[e]) values.push_back(q[e]);
  double mn = 0, mx = 0;
  if (!values.empty()) {
    const size_t lo_k = values.size() / 100, hi_k = values.size() - 1 - values.size() / 100;
    std::nth_element(values.begin(), values.begin() + lo_k, values.end());
    mn = values[lo_k];
    std::nth_element(values.begin(), values.begin() + hi_k, values.end());
    mx = values[hi_k];
  }
  QString title = mode == ColourBy::ForceDensity ? tr("force density q [kN/%1]").arg(unit)
                                                 : tr("dual length l* [%1]").arg(unit);
  if (values.size() >= 100) title += tr(", 1-99 %");
  // Signed (tension present): diverging about 0; otherwise sequential over the actual range.
  const bool signed_values = mn < -1e-9 * std::max(std::abs(mn), std::abs(mx));
  scale = ColourScale::fromRange(signed_values ? Ramp::Diverging : Ramp::Sequential, mn, mx, title);
  const Eigen::MatrixX3i& F = r.faces;
  std::vector<Vec3> colours(static_cast<size_t>(F.rows()) * 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    double sum = 0;
    int count = 0;
    for (int k = 0; k < 3; ++k) {
      const int e = edges.edgeOf(F(f, k), F(f, (k + 1) % 3));
      if (e >= 0 && edges.active[e]) {
        sum += q[e];
        ++count;
      }
    }
    const Vec3 c = count ? rgb(scale.colour(sum / count)) : Vec3(0.75, 0.75, 0.75);
    for (int k = 0; k < 3; ++k) colours[3 * f + k] = c;
  }
  return colours;
}

void addShell(SceneWriter& out, const ff::ResultFolder& r, const ShellGeometry& g, const std::vector<Vec3>& colour,
              const EdgeTable& edges) {
  const Eigen::MatrixX3d& V = r.positions;
  const Eigen::MatrixX3i& F = r.faces;
  const Eigen::MatrixX3d& N = g.N;
  out.reserveTriangles(static_cast<size_t>(F.rows()) * 3 + (edges.present ? r.edges.rows() * 6 : 0));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    out.triangle(V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2)), N.row(F(f, 0)), N.row(F(f, 1)), N.row(F(f, 2)),
                 colour[3 * f], colour[3 * f + 1], colour[3 * f + 2]);
}

// Members: ribbons along the active edges, width proportional to |axial force|.
void addMembers(SceneWriter& out, const ff::ResultFolder& r, const ShellGeometry& g, const EdgeTable& edges) {
  double amax = 0;
  for (Eigen::Index e = 0; e < r.axial_forces.size(); ++e)
    if (edges.active[e]) amax = std::max(amax, std::abs(r.axial_forces[e]));
  const double wmax = 0.3 * g.mean_edge, lift = 0.004 * g.diag;
  for (Eigen::Index e = 0; e < r.edges.rows(); ++e) {
    if (!edges.active[e]) continue;
    const int i = r.edges(e, 0), j = r.edges(e, 1);
    const double t = amax > 0 ? std::abs(r.axial_forces[e]) / amax : 0.0;
    if (t < 1e-3) continue;
    const Vec3 xi = r.positions.row(i), xj = r.positions.row(j);
    const Vec3 n = (Vec3(g.N.row(i)) + Vec3(g.N.row(j))).normalized();
    const Vec3 d = (xj - xi).normalized();
    const Vec3 side = d.cross(n).normalized() * (0.5 * wmax * t);
    const Vec3 up = n * lift;
    const bool tension = r.axial_forces[e] < 0;
    const Vec3 col = tension ? Vec3(0.85, 0.1, 0.1) : Vec3(0.2, 0.22, 0.3);
    const Vec3 a = xi - side + up, b = xi + side + up, c = xj + side + up, dd = xj - side + up;
    out.triangle(a, b, c, n, n, n, col, col, col);
    out.triangle(a, c, dd, n, n, n, col, col, col);
  }
}

// The edges.csv rows of the free chains' edges (consecutive chain vertices; closed chains wrap).
std::vector<int> chainEdges(const EdgeTable& edges, const std::vector<ff::FreeEdgeFigures>& free_edges) {
  std::vector<int> out;
  for (const ff::FreeEdgeFigures& f : free_edges) {
    const size_t n = f.vertices.size(), sides = f.closed ? n : (n > 0 ? n - 1 : 0);
    for (size_t k = 0; k < sides; ++k) {
      const int e = edges.edgeOf(f.vertices[k], f.vertices[(k + 1) % n]);
      if (e >= 0) out.push_back(e);
    }
  }
  return out;
}

// A beam of square section (side `side`) from a to b, its faces turned by n.
void addBeam(SceneWriter& out, const Vec3& a, const Vec3& b, const Vec3& n, double side, const Vec3& col) {
  const Vec3 d = (b - a).normalized();
  const Vec3 u = (n - n.dot(d) * d).norm() > 1e-12 ? Vec3((n - n.dot(d) * d).normalized()) : perpendicular(d);
  const Vec3 v = d.cross(u);
  const Vec3 corner[4] = {0.5 * side * (u + v), 0.5 * side * (-u + v), 0.5 * side * (-u - v), 0.5 * side * (u - v)};
  for (int k = 0; k < 4; ++k) {
    const Vec3 c0 = corner[k], c1 = corner[(k + 1) % 4];
    const Vec3 fn = (c0 + c1).normalized();
    out.triangle(a + c0, a + c1, b + c1, fn, fn, fn, col, col, col);
    out.triangle(a + c0, b + c1, b + c0, fn, fn, fn, col, col, col);
  }
}

// Arches: the free chains' edges as beams coloured by axial force on their own scale.
void addArches(SceneWriter& out, const ff::ResultFolder& r, const ShellGeometry& g, const std::vector<int>& chain,
               ShellScene& scene) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, amax = 0;
  for (int e : chain) {
    lo = std::min(lo, r.axial_forces[e]);
    hi = std::max(hi, r.axial_forces[e]);
    amax = std::max(amax, std::abs(r.axial_forces[e]));
  }
  scene.arch_scale = ColourScale::fromRange(lo < 0 ? Ramp::Diverging : Ramp::Warm, lo, hi,
                                            tr("free edges: axial force [kN]"));
  scene.has_arch_scale = true;
  const double lift = 0.006 * g.diag;
  for (int e : chain) {
    const int i = r.edges(e, 0), j = r.edges(e, 1);
    const double t = amax > 0 ? std::abs(r.axial_forces[e]) / amax : 0.0;
    const Vec3 n = (Vec3(g.N.row(i)) + Vec3(g.N.row(j))).normalized();
    addBeam(out, Vec3(r.positions.row(i)) + lift * n, Vec3(r.positions.row(j)) + lift * n, n,
            (0.25 + 0.35 * t) * g.mean_edge, rgb(scene.arch_scale.colour(r.axial_forces[e])));
  }
}

// Supports: a pyramid below each support point.
void addSupports(SceneWriter& out, const ff::ResultFolder& r, const ShellGeometry& g) {
  const double s = 0.45 * g.mean_edge;
  const Vec3 red(0.65, 0.08, 0.08);
  for (int i = 0; i < r.numVertices(); ++i) {
    if (!r.support[i]) continue;
    const Vec3 x = r.positions.row(i);
    const Vec3 b0 = x + Vec3(-s, -s, -1.4 * s), b1 = x + Vec3(s, -s, -1.4 * s), b2 = x + Vec3(s, s, -1.4 * s),
               b3 = x + Vec3(-s, s, -1.4 * s);
    out.flat(x, b0, b1, red);
    out.flat(x, b1, b2, red);
    out.flat(x, b2, b3, red);
    out.flat(x, b3, b0, red);
    out.flat(b0, b2, b1, red);
    out.flat(b0, b3, b2, red);
  }
}

// An arrow (8-sided shaft and cone) of length len and shaft radius rad ending at tip.
void addArrow(SceneWriter& out, const Vec3& tip, const Vec3& dir, double len, double rad, const Vec3& colour) {
  const int sides = 8;
  const double head = std::min(0.3 * len, 9 * rad);
  const Vec3 tail = tip - dir * len, neck = tip - dir * head;
  const Vec3 u = perpendicular(dir), w = dir.cross(u);
  for (int k = 0; k < sides; ++k) {
    const double a0 = 2 * M_PI * k / sides, a1 = 2 * M_PI * (k + 1) / sides;
    const Vec3 r0 = u * std::cos(a0) + w * std::sin(a0), r1 = u * std::cos(a1) + w * std::sin(a1);
    // shaft
    out.triangle(tail + rad * r0, neck + rad * r0, neck + rad * r1, r0, r0, r1, colour, colour, colour);
    out.triangle(tail + rad * r0, neck + rad * r1, tail + rad * r1, r0, r1, r1, colour, colour, colour);
    // head cone
    const Vec3 h0 = neck + 2.4 * rad * r0, h1 = neck + 2.4 * rad * r1;
    out.triangle(h0, tip, h1, r0, dir, r1, colour, colour, colour);
    out.flat(neck, h1, h0, colour);
  }
}

// Reactions: arrows ending at the supports (the force each exerts on the shell). With many
// supports every k-th one gets its arrow (about 60 arrows stay legible), pillars always. Returns k.
int addReactions(SceneWriter& out, const ff::ResultFolder& r, const ShellGeometry& g) {
  const int nv = r.numVertices();
  double rmax = 0;
  for (int i = 0; i < nv; ++i)
    if (r.support[i]) rmax = std::max(rmax, r.reactions.row(i).norm());
  const Vec3 orange(0.95, 0.55, 0.05);
  int count = 0;
  for (int i = 0; i < nv; ++i) count += r.support[i] ? 1 : 0;
  const int stride = std::max(1, count / 60);
  int seen = 0;
  for (int i = 0; rmax > 0 && i < nv; ++i) {
    if (!r.support[i]) continue;
    const bool pillar = !r.shell.is_boundary(r.shell.vertex_handle(i));
    if (seen++ % stride != 0 && !pillar) continue;
    const Vec3 R = r.reactions.row(i);
    const double m = R.norm() / rmax;
    if (m < 1e-3) continue;
    addArrow(out, r.positions.row(i), R.normalized(), 0.07 * g.diag * m, 0.0035 * g.diag * std::sqrt(m), orange);
  }
  return stride;
}

// A sphere per packed vertex (a UV sphere, coarser on large packings).
void addSpheres(SceneWriter& out, const PackingDisplay& pk) {
  const int rings = pk.V.rows() > 20000 ? 5 : 8, segs = 2 * rings;
  const Vec3 blue(0.25, 0.45, 0.85);
  auto point = [&](int ring, int seg) {
    const double th = M_PI * ring / rings, ph = 2 * M_PI * seg / segs;
    return Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  };
  for (Eigen::Index i = 0; i < pk.V.rows(); ++i) {
    const Vec3 c = pk.V.row(i);
    const double rad = 0.999 * pk.radii[i];
    if (!(rad > 0)) continue;
    for (int a = 0; a < rings; ++a)
      for (int b = 0; b < segs; ++b) {
        const Vec3 p00 = point(a, b), p01 = point(a, b + 1), p10 = point(a + 1, b), p11 = point(a + 1, b + 1);
        out.triangle(c + rad * p00, c + rad * p10, c + rad * p11, p00, p10, p11, blue, blue, blue);
        out.triangle(c + rad * p00, c + rad * p11, c + rad * p01, p00, p11, p01, blue, blue, blue);
      }
  }
}

// Each packed face's incircle as a line loop, lifted 0.002 diag off the face on its normal side.
void addIncircles(SceneWriter& out, const PackingDisplay& pk, double diag) {
  const Vec3 ink(0.05, 0.05, 0.05);
  const int segs = 24;
  const ff::Incircles circles = ff::faceIncircles(pk.V, pk.F);
  for (Eigen::Index f = 0; f < pk.F.rows(); ++f) {
    const double rad = circles.radius[f];
    if (!(rad > 0)) continue;  // degenerate face
    const Vec3 A = pk.V.row(pk.F(f, 0)), B = pk.V.row(pk.F(f, 1));
    const Vec3 centre = circles.centre.row(f), n = circles.normal.row(f);
    const Vec3 u = (B - A).normalized(), w = n.cross(u);
    const Vec3 off = n * (0.002 * diag);
    for (int k = 0; k < segs; ++k) {
      const double t0 = 2 * M_PI * k / segs, t1 = 2 * M_PI * (k + 1) / segs;
      out.line(centre + off + rad * (std::cos(t0) * u + std::sin(t0) * w),
               centre + off + rad * (std::cos(t1) * u + std::sin(t1) * w), ink);
    }
  }
}

void addPacking(SceneWriter& out, const PackingDisplay& pk, const ShellSceneSettings& settings, double diag) {
  const Vec3 grey(0.78, 0.78, 0.80);
  for (Eigen::Index f = 0; f < pk.F.rows(); ++f) {
    const Vec3 a = pk.V.row(pk.F(f, 0)), b = pk.V.row(pk.F(f, 1)), c = pk.V.row(pk.F(f, 2));
    out.flat(a, b, c, grey);
  }
  if (settings.spheres && pk.radii.size() == pk.V.rows()) addSpheres(out, pk);
  if (settings.incircles) addIncircles(out, pk, diag);
}

}  // namespace

ShellScene buildShellScene(const ff::ResultFolder& r, const PackingDisplay* packing,
                           const ShellSceneSettings& settings, const std::vector<ff::FreeEdgeFigures>& free_edges,
                           const FitDisplay* fit) {
  ShellScene scene;
  if (r.numFaces() == 0) return scene;
  const ShellGeometry geometry = shellGeometry(r.positions, r.faces);
  const EdgeTable edges = edgeTable(r);
  const bool fitted = fit && fit->present() && fit->target.size() == r.numVertices() &&
                      fit->deviation.size() == r.numVertices();
  ColourBy mode = edges.present ? settings.colour_by : ColourBy::Height;
  if (mode == ColourBy::Deviation && !fitted) mode = ColourBy::Height;
  const std::vector<Vec3> colour =
      mode == ColourBy::Height      ? heightColours(r, settings.length_unit, scene.scale)
      : mode == ColourBy::Deviation ? deviationColours(r, fit->deviation, settings.length_unit, scene.scale)
                                    : edgeColours(r, edges, mode, settings.length_unit, scene.scale);
  scene.has_scale = true;

  SceneWriter out(scene);
  const bool packed = packing && packing->V.rows() > 0;
  if (!packed) addShell(out, r, geometry, colour, edges);
  if (settings.members && edges.present && !packed) addMembers(out, r, geometry, edges);
  if (settings.arches && edges.present && !packed) {
    const std::vector<int> chain = chainEdges(edges, free_edges);
    if (!chain.empty()) addArches(out, r, geometry, chain, scene);
  }
  if (r.support.size() == static_cast<size_t>(r.numVertices())) {
    if (settings.supports) addSupports(out, r, geometry);
    if (settings.reactions && r.has_solve_data) scene.reaction_stride = addReactions(out, r, geometry);
  }
  if (packed) addPacking(out, *packing, settings, geometry.diag);
  if (fitted && settings.ghost && !packed) addGhost(scene, r, fit->target);
  return scene;
}

}  // namespace ffgui
