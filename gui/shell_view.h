#pragma once
// The 3D shell view (QOpenGLWidget, OpenGL 3.3 core): the lifted shell shaded with a headlight,
// coloured by height, force density or dual length (legend in the corner), members as ribbons
// in the surface with width proportional to |axial force| (dark: compression, red: tension),
// free edges as beams coloured by their axial force (own legend), supports as small pyramids, reactions as arrows (the force each support exerts on the shell,
// length proportional to its magnitude), and after a packing its spheres and incircles; or the
// shell cut into masonry blocks, coloured by joint angle. After a fit it can colour the shell by
// its deviation from the target and shows the target as a translucent ghost surface (blended over
// the opaque scene, depth-tested but not written).
//
// Mouse: left drag orbits, right/middle drag (or Shift+left) pans, wheel zooms, double click or
// F fits. The scene is rebuilt on the CPU (buildShellScene, shell_scene.h) only when the data or
// the display options change, and uploaded as it is.
#include <QMatrix4x4>
#include <QOpenGLBuffer>
#include <QOpenGLExtraFunctions>
#include <QOpenGLShaderProgram>
#include <QOpenGLVertexArrayObject>
#include <QOpenGLWidget>

#include <memory>

#include "gui/blocks_scene.h"
#include "gui/shell_scene.h"
#include "gui/solve_outcome.h"

namespace ffgui {

class ShellView : public QOpenGLWidget, protected QOpenGLExtraFunctions {
  Q_OBJECT
 public:
  using ColourBy = ffgui::ColourBy;

  explicit ShellView(QWidget* parent = nullptr);
  ~ShellView() override;

  void setResult(SolveOutcomePtr outcome, const QString& length_unit);
  void setPacking(std::shared_ptr<const PackingDisplay> packing);
  // Masonry blocks to show in place of the shell (blocks_scene.h), or null for the shell again.
  void setBlocks(std::shared_ptr<const BlocksDisplay> blocks);
  bool showsBlocks() const { return blocks_ != nullptr; }
  void clear();
  bool hasResult() const { return outcome_ != nullptr; }
  SolveOutcomePtr outcome() const { return outcome_; }  // the result shown (null: none)

  ColourBy colourBy() const { return settings_.colour_by; }
  void setColourBy(ColourBy c);
  void setShowMembers(bool on);
  void setShowReactions(bool on);
  void setShowSupports(bool on);
  void setShowSpheres(bool on);
  void setShowIncircles(bool on);
  void setShowArches(bool on);
  void setShowGhost(bool on);
  // The scene as last built (for tests and scripts; rebuilt at the next paint after a change).
  const ShellScene& scene() const { return scene_; }

 public slots:
  void fit();

 protected:
  void initializeGL() override;
  void resizeGL(int w, int h) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;
  void mouseReleaseEvent(QMouseEvent*) override;
  void mouseDoubleClickEvent(QMouseEvent*) override;
  void wheelEvent(QWheelEvent*) override;
  void keyPressEvent(QKeyEvent*) override;

 private:
  class Overlay;
  void changed();  // the scene must be rebuilt
  void upload();
  void paintOverlay(QPainter& painter);
  Overlay* overlay_ = nullptr;
  QMatrix4x4 viewMatrix() const;
  QMatrix4x4 projectionMatrix() const;
  bool packed() const { return packing_ && packing_->V.rows() > 0; }

  SolveOutcomePtr outcome_;
  std::shared_ptr<const PackingDisplay> packing_;
  std::shared_ptr<const BlocksDisplay> blocks_;
  ShellSceneSettings settings_;
  ShellScene scene_;
  bool dirty_ = true;
  bool gl_ready_ = false;
  std::unique_ptr<QOpenGLShaderProgram> program_;
  QOpenGLVertexArrayObject tri_vao_, line_vao_, ghost_vao_;
  QOpenGLBuffer tri_vbo_{QOpenGLBuffer::VertexBuffer}, line_vbo_{QOpenGLBuffer::VertexBuffer},
      ghost_vbo_{QOpenGLBuffer::VertexBuffer};
  int tri_count_ = 0, line_count_ = 0, ghost_count_ = 0;

  // camera
  QVector3D target_;
  float distance_ = 10, yaw_ = -60, pitch_ = 30;  // degrees
  float radius_ = 1;                               // scene bounding radius
  QPoint last_mouse_;
  Qt::MouseButton drag_button_ = Qt::NoButton;
  bool drag_pan_ = false;
};

}  // namespace ffgui
