#include "gui/shell_view.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>
#include <cstddef>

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
uniform float alpha;
out vec4 frag;
void main() {
  if (lit == 0) { frag = vec4(v_colour, alpha); return; }
  vec3 n = normalize(v_normal);
  vec3 v = normalize(-v_eye);
  if (dot(n, v) < 0.0) n = -n;                  // two-sided
  vec3 key = normalize(vec3(-0.4, 0.6, 0.7));   // a key light above-left of the viewer
  float diffuse = 0.55 * max(dot(n, v), 0.0) + 0.35 * max(dot(n, key), 0.0);
  vec3 h = normalize(key + v);
  float spec = 0.12 * pow(max(dot(n, h), 0.0), 40.0);
  frag = vec4(v_colour * (0.28 + diffuse) + vec3(spec), alpha);
}
)";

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
  ghost_vbo_.destroy();
  tri_vao_.destroy();
  line_vao_.destroy();
  ghost_vao_.destroy();
  program_.reset();
  doneCurrent();
}

void ShellView::changed() {
  dirty_ = true;
  update();
}

void ShellView::setResult(SolveOutcomePtr outcome, const QString& length_unit) {
  const bool first = !outcome_;
  outcome_ = std::move(outcome);
  settings_.length_unit = length_unit;
  packing_.reset();
  blocks_.reset();
  dirty_ = true;
  if (first) fit();
  update();
}

void ShellView::setPacking(std::shared_ptr<const PackingDisplay> packing) {
  packing_ = std::move(packing);
  changed();
}

void ShellView::setBlocks(std::shared_ptr<const BlocksDisplay> blocks) {
  blocks_ = std::move(blocks);
  changed();
}

void ShellView::clear() {
  outcome_.reset();
  packing_.reset();
  blocks_.reset();
  changed();
}

void ShellView::setColourBy(ColourBy c) {
  settings_.colour_by = c;
  changed();
}
void ShellView::setShowMembers(bool on) { settings_.members = on; changed(); }
void ShellView::setShowReactions(bool on) { settings_.reactions = on; changed(); }
void ShellView::setShowSupports(bool on) { settings_.supports = on; changed(); }
void ShellView::setShowSpheres(bool on) { settings_.spheres = on; changed(); }
void ShellView::setShowIncircles(bool on) { settings_.incircles = on; changed(); }
void ShellView::setShowArches(bool on) { settings_.arches = on; changed(); }
void ShellView::setShowGhost(bool on) { settings_.ghost = on; changed(); }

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
    const GLsizei stride = sizeof(SceneVertex);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(SceneVertex, p)));
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(SceneVertex, n)));
    glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(SceneVertex, c)));
    vao.release();
    vbo.release();
  };
  setup(tri_vao_, tri_vbo_);
  setup(line_vao_, line_vbo_);
  setup(ghost_vao_, ghost_vbo_);
  gl_ready_ = true;
  dirty_ = true;
}

void ShellView::upload() {
  const std::vector<SceneVertex>& triangles = scene_.triangles;
  const std::vector<SceneVertex>& lines = scene_.lines;
  tri_vbo_.bind();
  tri_vbo_.allocate(triangles.data(), static_cast<int>(triangles.size() * sizeof(SceneVertex)));
  tri_vbo_.release();
  line_vbo_.bind();
  line_vbo_.allocate(lines.data(), static_cast<int>(lines.size() * sizeof(SceneVertex)));
  line_vbo_.release();
  ghost_vbo_.bind();
  ghost_vbo_.allocate(scene_.ghost.data(), static_cast<int>(scene_.ghost.size() * sizeof(SceneVertex)));
  ghost_vbo_.release();
  tri_count_ = static_cast<int>(triangles.size());
  line_count_ = static_cast<int>(lines.size());
  ghost_count_ = static_cast<int>(scene_.ghost.size());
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
    const Eigen::MatrixX3d& V = outcome_->result.positions;
    const Eigen::Vector3d lo = V.colwise().minCoeff(), hi = V.colwise().maxCoeff();
    const Eigen::Vector3d c = 0.5 * (lo + hi);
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
    scene_ = blocks_    ? buildBlocksScene(*blocks_)
             : outcome_ ? buildShellScene(outcome_->result, packing_.get(), settings_, outcome_->solved.free_edges,
                                          &outcome_->fit)
                        : ShellScene{};
    upload();
    dirty_ = false;
  }
  glClearColor(0.97f, 0.97f, 0.98f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (tri_count_ > 0 || line_count_ > 0 || ghost_count_ > 0) {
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
    program_->setUniformValue("alpha", 1.0f);
    tri_vao_.bind();
    glDrawArrays(GL_TRIANGLES, 0, tri_count_);
    tri_vao_.release();
    if (line_count_ > 0) {
      program_->setUniformValue("lit", 0);
      line_vao_.bind();
      glDrawArrays(GL_LINES, 0, line_count_);
      line_vao_.release();
    }
    if (ghost_count_ > 0) {  // translucent, last: blended over what is drawn, not hiding it
      glEnable(GL_BLEND);
      // Colour blended; the frame's alpha kept at 1 (the widget composes the frame by its alpha).
      glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
      glDepthMask(GL_FALSE);
      program_->setUniformValue("lit", 1);
      program_->setUniformValue("alpha", 0.38f);
      ghost_vao_.bind();
      glDrawArrays(GL_TRIANGLES, 0, ghost_count_);
      ghost_vao_.release();
      glDepthMask(GL_TRUE);
      glDisable(GL_BLEND);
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
  if (scene_.has_scale && (blocks_ || !packed())) drawLegend(p, QRect(10, 10, 120, 170), scene_.scale);
  if (scene_.has_arch_scale && !blocks_ && !packed()) drawLegend(p, QRect(10, 190, 120, 170), scene_.arch_scale);
  QFont font = p.font();
  font.setPointSizeF(9);
  p.setFont(font);
  QStringList key;
  if (blocks_)
    key << tr("%1 blocks, each coloured by its largest joint angle (member to joint normal); %2 of %3 joints over %4°")
               .arg(blocks_->blocks.blocks.size())
               .arg(blocks_->joints.over_friction)
               .arg(blocks_->joints.count)
               .arg(formatNumber(blocks_->friction_deg));
  else if (packed()) key << tr("packed mesh: spheres (blue) and incircles");
  else {
    if (settings_.members) key << tr("members: width ∝ |axial force|, dark = compression, red = tension");
    if (scene_.has_arch_scale)
      key << tr("free edges (arches): thickness ∝ |axial force|, colour = axial force (compression > 0)");
    if (!scene_.ghost.empty()) key << tr("translucent green: the fit's target surface (hidden where the shell is above it)");
    if (settings_.reactions)
      key << (scene_.reaction_stride > 1
                  ? tr("orange arrows: support reactions (force on the shell), one arrow per %1 supports")
                        .arg(scene_.reaction_stride)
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
