#include "gui/shell_view.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace ffgui {

namespace {

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 colour;
uniform mat4 mvp;
uniform mat4 modelview;
out vec3 v_normal;
out vec3 v_colour;
out vec3 v_eye;
void main() {
  gl_Position = mvp * vec4(position, 1.0);
  v_normal = mat3(modelview) * normal;
  v_eye = (modelview * vec4(position, 1.0)).xyz;
  v_colour = colour;
}
)";

const char* kFragmentShader = R"(#version 330 core
in vec3 v_normal;
in vec3 v_colour;
in vec3 v_eye;
uniform int lit;
out vec4 frag;
void main() {
  if (lit == 0) { frag = vec4(v_colour, 1.0); return; }
  vec3 n = normalize(v_normal);
  vec3 v = normalize(-v_eye);
  if (dot(n, v) < 0.0) n = -n;                  // two-sided
  vec3 key = normalize(vec3(-0.4, 0.6, 0.7));   // a key light above-left of the viewer
  float diffuse = 0.55 * max(dot(n, v), 0.0) + 0.35 * max(dot(n, key), 0.0);
  vec3 h = normalize(key + v);
  float spec = 0.12 * pow(max(dot(n, h), 0.0), 40.0);
  frag = vec4(v_colour * (0.28 + diffuse) + vec3(spec), 1.0);
}
)";

using Vec3 = Eigen::Vector3d;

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

}  // namespace

// The legend and key, drawn by a transparent child widget over the GL frame (composited by Qt,
// so it shows in window grabs as well).
class ShellView::Overlay : public QWidget {
 public:
  explicit Overlay(ShellView* view) : QWidget(view), view_(view) {
    setAttribute(Qt::WA_TransparentForMouseEvents);
    setAttribute(Qt::WA_NoSystemBackground);
  }
 protected:
  void paintEvent(QPaintEvent*) override {
    QPainter p(this);
    view_->paintOverlay(p);
  }
 private:
  ShellView* view_;
};

ShellView::ShellView(QWidget* parent) : QOpenGLWidget(parent) {
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(320, 240);
  overlay_ = new Overlay(this);
}

ShellView::~ShellView() {
  if (!gl_ready_) return;
  makeCurrent();
  tri_vbo_.destroy();
  line_vbo_.destroy();
  tri_vao_.destroy();
  line_vao_.destroy();
  program_.reset();
  doneCurrent();
}

void ShellView::setResult(SolveOutcomePtr outcome, const QString& length_unit) {
  const bool first = !outcome_;
  outcome_ = std::move(outcome);
  unit_ = length_unit;
  packing_.reset();
  dirty_ = true;
  if (first) fit();
  update();
}

void ShellView::setPacking(std::shared_ptr<const PackingDisplay> packing) {
  packing_ = std::move(packing);
  dirty_ = true;
  update();
}

void ShellView::clear() {
  outcome_.reset();
  packing_.reset();
  dirty_ = true;
  update();
}

void ShellView::setColourBy(ColourBy c) {
  colour_by_ = c;
  dirty_ = true;
  update();
}
void ShellView::setShowMembers(bool on) { show_members_ = on; dirty_ = true; update(); }
void ShellView::setShowReactions(bool on) { show_reactions_ = on; dirty_ = true; update(); }
void ShellView::setShowSupports(bool on) { show_supports_ = on; dirty_ = true; update(); }
void ShellView::setShowSpheres(bool on) { show_spheres_ = on; dirty_ = true; update(); }
void ShellView::setShowIncircles(bool on) { show_incircles_ = on; dirty_ = true; update(); }

void ShellView::rebuild() {
  triangles_.clear();
  lines_.clear();
  have_scale_ = false;
  if (!outcome_ || outcome_->result.numFaces() == 0) return;
  const ff::ResultFolder& r = outcome_->result;
  const Eigen::MatrixX3d& V = r.V;
  const Eigen::MatrixX3i& F = r.F;
  const int nv = r.numVertices(), nf = r.numFaces();

  // Scene size and mean edge length.
  const Vec3 lo = V.colwise().minCoeff(), hi = V.colwise().maxCoeff();
  const double diag = std::max((hi - lo).norm(), 1e-12);
  double mean_edge = 0;
  for (int f = 0; f < nf; ++f) mean_edge += (V.row(F(f, 0)) - V.row(F(f, 1))).norm();
  mean_edge /= std::max(nf, 1);

  // Vertex normals (area weighted).
  Eigen::MatrixX3d N = Eigen::MatrixX3d::Zero(nv, 3);
  Eigen::MatrixX3d FN(nf, 3);
  for (int f = 0; f < nf; ++f) {
    const Vec3 a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Vec3 n = (b - a).cross(c - a);
    FN.row(f) = n.normalized();
    for (int k = 0; k < 3; ++k) N.row(F(f, k)) += n;
  }
  for (int i = 0; i < nv; ++i) {
    const double l = N.row(i).norm();
    N.row(i) = l > 0 ? Vec3(N.row(i) / l) : Vec3(0, 0, 1);
  }

  // Edge lookup (vertex pair -> edges.csv row).
  std::unordered_map<long long, int> edge_index;
  const bool edges = r.has_solve_data && r.edge_vertices.rows() > 0;
  if (edges) {
    edge_index.reserve(r.edge_vertices.rows() * 2);
    for (Eigen::Index e = 0; e < r.edge_vertices.rows(); ++e) {
      const long long a = std::min(r.edge_vertices(e, 0), r.edge_vertices(e, 1));
      const long long b = std::max(r.edge_vertices(e, 0), r.edge_vertices(e, 1));
      edge_index[a * nv + b] = static_cast<int>(e);
    }
  }
  // Edges between two supports carry nothing the shell needs (the supports take it): they are
  // left out of the colour range and the members, as the report leaves them out of its figures.
  std::vector<char> active(edges ? r.edge_vertices.rows() : 0, 1);
  if (edges && r.support.size() == nv)
    for (Eigen::Index e = 0; e < r.edge_vertices.rows(); ++e)
      active[e] = !(r.support[r.edge_vertices(e, 0)] && r.support[r.edge_vertices(e, 1)]);
  auto edgeOf = [&](int i, int j) {
    const long long a = std::min(i, j), b = std::max(i, j);
    auto it = edge_index.find(a * nv + b);
    return it == edge_index.end() ? -1 : it->second;
  };

  // Surface colours.
  ColourBy mode = colour_by_;
  if (!edges && mode != ColourBy::Height) mode = ColourBy::Height;
  std::vector<Vec3> corner_colour(static_cast<size_t>(nf) * 3);
  if (mode == ColourBy::Height) {
    scale_ = ColourScale::fromRange(Ramp::Sequential, V.col(2).minCoeff(), V.col(2).maxCoeff(),
                                    tr("height z [%1]").arg(unit_));
    for (int f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) corner_colour[3 * f + k] = rgb(scale_.colour(V(F(f, k), 2)));
  } else {
    const Eigen::VectorXd& q = mode == ColourBy::ForceDensity ? r.force_density : r.dual_length;
    // A robust range (1st to 99th percentile) so a few outliers do not flatten the colours.
    std::vector<double> values;
    values.reserve(q.size());
    for (Eigen::Index e = 0; e < q.size(); ++e)
      if (active[e]) values.push_back(q[e]);
    double mn = 0, mx = 0;
    if (!values.empty()) {
      const size_t lo_k = values.size() / 100, hi_k = values.size() - 1 - values.size() / 100;
      std::nth_element(values.begin(), values.begin() + lo_k, values.end());
      mn = values[lo_k];
      std::nth_element(values.begin(), values.begin() + hi_k, values.end());
      mx = values[hi_k];
    }
    QString title = mode == ColourBy::ForceDensity ? tr("force density q [kN/%1]").arg(unit_)
                                                   : tr("dual length l* [%1]").arg(unit_);
    if (values.size() >= 100) title += tr(", 1-99 %");
    // Signed (tension present): diverging about 0; otherwise sequential over the actual range.
    const bool signed_values = mn < -1e-9 * std::max(std::abs(mn), std::abs(mx));
    scale_ = ColourScale::fromRange(signed_values ? Ramp::Diverging : Ramp::Sequential, mn, mx, title);
    for (int f = 0; f < nf; ++f) {
      double sum = 0;
      int count = 0;
      for (int k = 0; k < 3; ++k) {
        const int e = edgeOf(F(f, k), F(f, (k + 1) % 3));
        if (e >= 0 && active[e]) {
          sum += q[e];
          ++count;
        }
      }
      const Vec3 c = count ? rgb(scale_.colour(sum / count)) : Vec3(0.75, 0.75, 0.75);
      for (int k = 0; k < 3; ++k) corner_colour[3 * f + k] = c;
    }
  }
  have_scale_ = true;

  auto tri = [&](const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& na, const Vec3& nb, const Vec3& nc,
                 const Vec3& ca, const Vec3& cb, const Vec3& cc) {
    Vertex v[3];
    put(v[0].p, a); put(v[0].n, na); put(v[0].c, ca);
    put(v[1].p, b); put(v[1].n, nb); put(v[1].c, cb);
    put(v[2].p, c); put(v[2].n, nc); put(v[2].c, cc);
    triangles_.insert(triangles_.end(), v, v + 3);
  };
  auto flat = [&](const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& col) {
    Vec3 n = (b - a).cross(c - a);
    n = n.norm() > 0 ? n.normalized() : Vec3(0, 0, 1);
    tri(a, b, c, n, n, n, col, col, col);
  };
  auto line = [&](const Vec3& a, const Vec3& b, const Vec3& col) {
    Vertex v[2];
    put(v[0].p, a); put(v[0].n, Vec3(0, 0, 1)); put(v[0].c, col);
    put(v[1].p, b); put(v[1].n, Vec3(0, 0, 1)); put(v[1].c, col);
    lines_.insert(lines_.end(), v, v + 2);
  };

  // The shell (or, after a packing, the packed mesh in place of it).
  const bool packed = packing_ && packing_->V.rows() > 0;
  if (!packed) {
    triangles_.reserve(static_cast<size_t>(nf) * 3 + (edges ? r.edge_vertices.rows() * 6 : 0));
    for (int f = 0; f < nf; ++f)
      tri(V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2)), N.row(F(f, 0)), N.row(F(f, 1)), N.row(F(f, 2)),
          corner_colour[3 * f], corner_colour[3 * f + 1], corner_colour[3 * f + 2]);
  }

  // Members: ribbons along the edges, lifted slightly off the surface on its normal side.
  if (show_members_ && edges && !packed) {
    double amax = 0;
    for (Eigen::Index e = 0; e < r.axial_force.size(); ++e)
      if (active[e]) amax = std::max(amax, std::abs(r.axial_force[e]));
    const double wmax = 0.3 * mean_edge, lift = 0.004 * diag;
    for (Eigen::Index e = 0; e < r.edge_vertices.rows(); ++e) {
      if (!active[e]) continue;
      const int i = r.edge_vertices(e, 0), j = r.edge_vertices(e, 1);
      const double t = amax > 0 ? std::abs(r.axial_force[e]) / amax : 0.0;
      if (t < 1e-3) continue;
      const Vec3 xi = V.row(i), xj = V.row(j);
      const Vec3 n = (Vec3(N.row(i)) + Vec3(N.row(j))).normalized();
      const Vec3 d = (xj - xi).normalized();
      const Vec3 side = d.cross(n).normalized() * (0.5 * wmax * t);  // width proportional to |axial force|
      const Vec3 up = n * lift;
      const bool tension = r.axial_force[e] < 0;
      const Vec3 col = tension ? Vec3(0.85, 0.1, 0.1) : Vec3(0.2, 0.22, 0.3);
      const Vec3 a = xi - side + up, b = xi + side + up, c = xj + side + up, dd = xj - side + up;
      tri(a, b, c, n, n, n, col, col, col);
      tri(a, c, dd, n, n, n, col, col, col);
    }
  }

  // Supports: pyramids below the support points; reactions: arrows ending at the support.
  if (r.support.size() == nv) {
    const double s = 0.45 * mean_edge;
    const Vec3 red(0.65, 0.08, 0.08);
    if (show_supports_) {
      for (int i = 0; i < nv; ++i) {
        if (!r.support[i]) continue;
        const Vec3 x = V.row(i);
        const Vec3 b0 = x + Vec3(-s, -s, -1.4 * s), b1 = x + Vec3(s, -s, -1.4 * s), b2 = x + Vec3(s, s, -1.4 * s),
                   b3 = x + Vec3(-s, s, -1.4 * s);
        flat(x, b0, b1, red);
        flat(x, b1, b2, red);
        flat(x, b2, b3, red);
        flat(x, b3, b0, red);
        flat(b0, b2, b1, red);
        flat(b0, b3, b2, red);
      }
    }
    if (show_reactions_ && r.has_solve_data) {
      double rmax = 0;
      for (int i = 0; i < nv; ++i)
        if (r.support[i]) rmax = std::max(rmax, r.reaction.row(i).norm());
      const Vec3 orange(0.95, 0.55, 0.05);
      const int sides = 8;
      // With many supports, every k-th one gets its arrow (about 60 arrows stay legible).
      int count = 0;
      for (int i = 0; i < nv; ++i) count += r.support[i] ? 1 : 0;
      reaction_stride_ = std::max(1, count / 60);
      int seen = 0;
      for (int i = 0; rmax > 0 && i < nv; ++i) {
        if (!r.support[i]) continue;
        const bool pillar = !r.shell.is_boundary(r.shell.vertex_handle(i));
        if (seen++ % reaction_stride_ != 0 && !pillar) continue;  // pillars always get theirs
        const Vec3 R = r.reaction.row(i);
        const double m = R.norm() / rmax;
        if (m < 1e-3) continue;
        const Vec3 dir = R.normalized();
        const double len = 0.07 * diag * m, rad = 0.0035 * diag * std::sqrt(m), head = std::min(0.3 * len, 9 * rad);
        const Vec3 tip = V.row(i);
        const Vec3 tail = tip - dir * len, neck = tip - dir * head;
        const Vec3 u = perpendicular(dir), w = dir.cross(u);
        for (int k = 0; k < sides; ++k) {
          const double a0 = 2 * M_PI * k / sides, a1 = 2 * M_PI * (k + 1) / sides;
          const Vec3 r0 = u * std::cos(a0) + w * std::sin(a0), r1 = u * std::cos(a1) + w * std::sin(a1);
          // shaft
          tri(tail + rad * r0, neck + rad * r0, neck + rad * r1, r0, r0, r1, orange, orange, orange);
          tri(tail + rad * r0, neck + rad * r1, tail + rad * r1, r0, r1, r1, orange, orange, orange);
          // head cone
          const Vec3 h0 = neck + 2.4 * rad * r0, h1 = neck + 2.4 * rad * r1;
          tri(h0, tip, h1, r0, dir, r1, orange, orange, orange);
          flat(neck, h1, h0, orange);
        }
      }
    }
  }

  // Packing: the packed mesh, its spheres and incircles.
  if (packed) {
    const PackingDisplay& pk = *packing_;
    const Vec3 grey(0.78, 0.78, 0.80);
    for (Eigen::Index f = 0; f < pk.F.rows(); ++f) {
      const Vec3 a = pk.V.row(pk.F(f, 0)), b = pk.V.row(pk.F(f, 1)), c = pk.V.row(pk.F(f, 2));
      flat(a, b, c, grey);
    }
    if (show_spheres_ && pk.radii.size() == pk.V.rows()) {
      const int rings = pk.V.rows() > 20000 ? 5 : 8, segs = 2 * rings;
      const Vec3 blue(0.25, 0.45, 0.85);
      for (Eigen::Index i = 0; i < pk.V.rows(); ++i) {
        const Vec3 c = pk.V.row(i);
        const double rad = 0.999 * pk.radii[i];
        if (!(rad > 0)) continue;
        auto point = [&](int ring, int seg) {
          const double th = M_PI * ring / rings, ph = 2 * M_PI * seg / segs;
          return Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
        };
        for (int a = 0; a < rings; ++a)
          for (int b = 0; b < segs; ++b) {
            const Vec3 p00 = point(a, b), p01 = point(a, b + 1), p10 = point(a + 1, b), p11 = point(a + 1, b + 1);
            tri(c + rad * p00, c + rad * p10, c + rad * p11, p00, p10, p11, blue, blue, blue);
            tri(c + rad * p00, c + rad * p11, c + rad * p01, p00, p11, p01, blue, blue, blue);
          }
      }
    }
    if (show_incircles_) {
      const Vec3 ink(0.05, 0.05, 0.05);
      const int segs = 24;
      for (Eigen::Index f = 0; f < pk.F.rows(); ++f) {
        const Vec3 A = pk.V.row(pk.F(f, 0)), B = pk.V.row(pk.F(f, 1)), C = pk.V.row(pk.F(f, 2));
        const double a = (B - C).norm(), b = (C - A).norm(), c = (A - B).norm(), s = a + b + c;
        const Vec3 n = (B - A).cross(C - A);
        if (!(s > 0) || n.norm() == 0) continue;
        const Vec3 centre = (a * A + b * B + c * C) / s;
        const double rad = n.norm() / s;  // 2 area / perimeter
        const Vec3 u = (B - A).normalized(), w = n.normalized().cross(u);
        const Vec3 off = n.normalized() * (0.002 * diag);
        for (int k = 0; k < segs; ++k) {
          const double t0 = 2 * M_PI * k / segs, t1 = 2 * M_PI * (k + 1) / segs;
          line(centre + off + rad * (std::cos(t0) * u + std::sin(t0) * w),
               centre + off + rad * (std::cos(t1) * u + std::sin(t1) * w), ink);
        }
      }
    }
  }
}

void ShellView::initializeGL() {
  initializeOpenGLFunctions();
  program_ = std::make_unique<QOpenGLShaderProgram>();
  program_->addShaderFromSourceCode(QOpenGLShader::Vertex, kVertexShader);
  program_->addShaderFromSourceCode(QOpenGLShader::Fragment, kFragmentShader);
  if (!program_->link()) qWarning("shell view shader: %s", qPrintable(program_->log()));
  auto setup = [this](QOpenGLVertexArrayObject& vao, QOpenGLBuffer& vbo) {
    vao.create();
    vao.bind();
    vbo.create();
    vbo.bind();
    vbo.setUsagePattern(QOpenGLBuffer::StaticDraw);
    glEnableVertexAttribArray(0);
    glEnableVertexAttribArray(1);
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, p)));
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, n)));
    glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, c)));
    vao.release();
    vbo.release();
  };
  setup(tri_vao_, tri_vbo_);
  setup(line_vao_, line_vbo_);
  gl_ready_ = true;
  dirty_ = true;
}

void ShellView::upload() {
  tri_vbo_.bind();
  tri_vbo_.allocate(triangles_.data(), static_cast<int>(triangles_.size() * sizeof(Vertex)));
  tri_vbo_.release();
  line_vbo_.bind();
  line_vbo_.allocate(lines_.data(), static_cast<int>(lines_.size() * sizeof(Vertex)));
  line_vbo_.release();
  tri_count_ = static_cast<int>(triangles_.size());
  line_count_ = static_cast<int>(lines_.size());
}

void ShellView::resizeGL(int, int) { overlay_->setGeometry(rect()); }

QMatrix4x4 ShellView::viewMatrix() const {
  const float yaw = qDegreesToRadians(yaw_), pitch = qDegreesToRadians(pitch_);
  const QVector3D dir(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
  QMatrix4x4 m;
  m.lookAt(target_ + distance_ * dir, target_, QVector3D(0, 0, 1));
  return m;
}

QMatrix4x4 ShellView::projectionMatrix() const {
  QMatrix4x4 m;
  const float aspect = height() > 0 ? float(width()) / float(height()) : 1.0f;
  const float near_plane = std::max(0.02f * distance_, distance_ - 3 * radius_);
  m.perspective(35.0f, aspect, near_plane, distance_ + 3 * radius_);
  return m;
}

void ShellView::fit() {
  if (outcome_ && outcome_->result.numVertices() > 0) {
    const Eigen::MatrixX3d& V = outcome_->result.V;
    const Vec3 lo = V.colwise().minCoeff(), hi = V.colwise().maxCoeff();
    const Vec3 c = 0.5 * (lo + hi);
    target_ = QVector3D(c[0], c[1], c[2]);
    radius_ = static_cast<float>(std::max(0.5 * (hi - lo).norm(), 1e-9));
  } else {
    target_ = QVector3D(0, 0, 0);
    radius_ = 1;
  }
  const float aspect = height() > 0 ? std::min(1.0f, float(width()) / float(height())) : 1.0f;
  distance_ = 1.08f * radius_ / std::sin(qDegreesToRadians(17.5f) * aspect);
  yaw_ = -60;
  pitch_ = 28;
  update();
}

void ShellView::paintGL() {
  if (dirty_) {
    rebuild();
    upload();
    dirty_ = false;
  }
  glClearColor(0.97f, 0.97f, 0.98f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (tri_count_ > 0 || line_count_ > 0) {
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    const QMatrix4x4 view = viewMatrix();
    const QMatrix4x4 mvp = projectionMatrix() * view;
    program_->bind();
    program_->setUniformValue("mvp", mvp);
    program_->setUniformValue("modelview", view);
    program_->setUniformValue("lit", 1);
    tri_vao_.bind();
    glDrawArrays(GL_TRIANGLES, 0, tri_count_);
    tri_vao_.release();
    if (line_count_ > 0) {
      program_->setUniformValue("lit", 0);
      line_vao_.bind();
      glDrawArrays(GL_LINES, 0, line_count_);
      line_vao_.release();
    }
    program_->release();
    glDisable(GL_DEPTH_TEST);
  }
  overlay_->update();
}

void ShellView::paintOverlay(QPainter& p) {
  p.setRenderHint(QPainter::Antialiasing, true);
  if (!outcome_) {
    p.setPen(QColor(120, 120, 120));
    p.drawText(rect(), Qt::AlignCenter, tr("The 3D shell appears here after a solve."));
    return;
  }
  if (have_scale_ && !(packing_ && packing_->V.rows() > 0)) drawLegend(p, QRect(10, 10, 120, 170), scale_);
  QFont font = p.font();
  font.setPointSizeF(9);
  p.setFont(font);
  QStringList key;
  if (packing_ && packing_->V.rows() > 0) key << tr("packed mesh: spheres (blue) and incircles");
  else {
    if (show_members_) key << tr("members: width ∝ |axial force|, dark = compression, red = tension");
    if (show_reactions_)
      key << (reaction_stride_ > 1 ? tr("orange arrows: support reactions (force on the shell), one arrow per %1 supports")
                                         .arg(reaction_stride_)
                                   : tr("orange arrows: support reactions (force on the shell)"));
  }
  key << tr("drag: orbit · right drag: pan · wheel: zoom · F: fit");
  p.setPen(QColor(60, 60, 60));
  int y = height() - 8 - 16 * (key.size() - 1);
  for (const QString& k : key) {
    p.drawText(QPoint(10, y), k);
    y += 16;
  }
}

void ShellView::mousePressEvent(QMouseEvent* e) {
  setFocus();
  last_mouse_ = e->pos();
  drag_button_ = e->button();
  drag_pan_ = e->button() != Qt::LeftButton || (e->modifiers() & Qt::ShiftModifier);
}

void ShellView::mouseMoveEvent(QMouseEvent* e) {
  if (drag_button_ == Qt::NoButton) return;
  const QPoint d = e->pos() - last_mouse_;
  last_mouse_ = e->pos();
  if (drag_pan_) {
    const QMatrix4x4 view = viewMatrix();
    const QVector3D right(view(0, 0), view(0, 1), view(0, 2)), up(view(1, 0), view(1, 1), view(1, 2));
    const float k = 2 * distance_ * std::tan(qDegreesToRadians(17.5f)) / std::max(1, height());
    target_ -= right * (d.x() * k) - up * (d.y() * k);
  } else {
    yaw_ -= 0.4f * d.x();
    pitch_ = std::clamp(pitch_ + 0.4f * d.y(), -89.0f, 89.0f);
  }
  update();
}

void ShellView::mouseReleaseEvent(QMouseEvent*) { drag_button_ = Qt::NoButton; }

void ShellView::mouseDoubleClickEvent(QMouseEvent*) { fit(); }

void ShellView::wheelEvent(QWheelEvent* e) {
  distance_ *= std::pow(0.9985f, static_cast<float>(e->angleDelta().y()));
  distance_ = std::clamp(distance_, 1e-3f * radius_, 100.0f * radius_);
  update();
}

void ShellView::keyPressEvent(QKeyEvent* e) {
  if (e->key() == Qt::Key_F) fit();
  else QOpenGLWidget::keyPressEvent(e);
}

}  // namespace ffgui
