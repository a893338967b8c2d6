#pragma once
// The 2D plan view: the plan mesh, supports, the load map (colour map with legend), point loads,
// and after a solve the force diagram (the orthogonal dual of the weighted triangulation) and
// the weights as circles of radius sqrt|w| coloured by sign (de Goes et al. 2014, Fig. 1).
//
// Navigation in every tool: wheel zooms at the cursor, right or middle drag pans, double click
// or F fits. Tools (left button):
//   Navigate   drag pans
//   Supports   click toggles the nearest vertex between support and free (a boundary vertex
//              that is not a support is free: it belongs to a free edge, drawn as a ring)
//   Brush      drag paints load intensity: + strength (force/area) at the centre with a smooth
//              fall-off to 0 at the radius; Shift removes. One stroke = one undo step.
//   PointLoad  click adds the point load to the nearest vertex (adds up); Shift+click removes the
//              vertex's point loads.
// Every edit is pushed on the QUndoStack given to setUndoStack(); support clicks go through the
// PlanEditor given to setPlanEditor() (a support can re-arch the plan: plan_editor.h).
// Live update (live_update.h): each brush dab emits liveEdit(true) (held: the stroke's end
// follows), the end of a stroke, a support click and a point-load click emit liveRelease().
#include <QImage>
#include <QWidget>

#include <vector>

#include "gui/colour_map.h"
#include "gui/solve_outcome.h"

class QPainter;
class QUndoStack;

namespace ffgui {

class PlanEditor;
class ProjectDocument;

class PlanView : public QWidget {
  Q_OBJECT
 public:
  enum class Tool { Navigate, Supports, Brush, PointLoad };
  enum Layer { Mesh = 1, Loads = 2, Supports = 4, ForceDiagram = 8, Weights = 16, Legend = 32 };

  explicit PlanView(QWidget* parent = nullptr);
  void setDocument(ProjectDocument* doc);
  void setUndoStack(QUndoStack* stack) { undo_ = stack; }
  void setPlanEditor(PlanEditor* editor) { editor_ = editor; }
  void setResult(SolveOutcomePtr outcome);

  Tool tool() const { return tool_; }
  void setTool(Tool tool);
  void setLayer(Layer layer, bool on);
  bool layer(Layer layer) const { return (layers_ & layer) != 0; }
  void setBrushRadius(double r) { brush_radius_ = r; update(); }
  void setBrushStrength(double s) { brush_strength_ = s; }
  void setPointLoadValue(double p) { point_load_ = p; }
  double brushRadius() const { return brush_radius_; }

  // Plan <-> widget pixel coordinates (y up in the plan).
  QPointF toScreen(double x, double y) const;
  QPointF toPlan(const QPointF& screen) const;
  // Nearest plan vertex to a widget position, or -1 when none is within max_pixels.
  int vertexAt(const QPointF& screen, double max_pixels = 12) const;

 public slots:
  void fit();
  // Zooms by `factor` about the plan point `centre` (plan coordinates).
  void zoomAt(const QPointF& centre, double factor);

 signals:
  void statusMessage(const QString& text);
  void liveEdit(bool held);
  void liveRelease();

 protected:
  void paintEvent(QPaintEvent*) override;
  void resizeEvent(QResizeEvent*) override;
  void mousePressEvent(QMouseEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;
  void mouseReleaseEvent(QMouseEvent*) override;
  void mouseDoubleClickEvent(QMouseEvent*) override;
  void wheelEvent(QWheelEvent*) override;
  void keyPressEvent(QKeyEvent*) override;
  void leaveEvent(QEvent*) override;

 private:
  void documentReset();
  void planChanged();  // same document, new geometry (sag, re-meshed outline, undo)
  void invalidate();
  // The cached picture: faces (load map), edges, weights, force diagram, supports, point loads,
  // legends, the out-of-date note and the scale bar, in this order (later ones on top).
  void render(QImage& image) const;
  ColourScale drawFaces(QPainter& p, const std::vector<QPointF>& screen) const;  // returns the load scale
  void drawEdges(QPainter& p, const std::vector<QPointF>& screen, double edge_px) const;
  void drawWeights(QPainter& p, const std::vector<QPointF>& screen) const;
  void drawForceDiagram(QPainter& p, double edge_px) const;
  void drawSupports(QPainter& p, const std::vector<QPointF>& screen, double edge_px) const;
  void drawPointLoads(QPainter& p, const std::vector<QPointF>& screen) const;
  void drawLegends(QPainter& p, int width, const ColourScale& load_scale, bool have_result) const;
  void drawScaleBar(QPainter& p, double y) const;
  void paintDab(const QPointF& screen, bool subtract);
  void finishStroke();
  void clickPointLoad(int v, bool remove);

  ProjectDocument* doc_ = nullptr;
  QUndoStack* undo_ = nullptr;
  PlanEditor* editor_ = nullptr;
  SolveOutcomePtr outcome_;
  std::vector<std::pair<int, int>> edges_;         // unique plan edges
  std::vector<std::pair<int, int>> result_edges_;  // the solved triangulation's (after flips)
  Tool tool_ = Tool::Navigate;
  int layers_ = Mesh | Loads | Supports | ForceDiagram | Weights | Legend;
  double scale_ = 1;        // pixels per plan unit
  QPointF centre_;          // plan point at the widget centre
  QImage cache_;
  bool cache_valid_ = false;
  // interaction
  bool panning_ = false;
  bool user_moved_ = false;  // zoomed or panned since the last fit
  QPointF last_mouse_;
  QPointF hover_;
  bool hovering_ = false;
  double brush_radius_ = 1, brush_strength_ = 0.2, point_load_ = 10;
  bool stroking_ = false;
  bool stroke_was_painted_ = false;
  std::vector<int> stroke_vertices_;
  std::vector<double> stroke_before_;
  std::vector<char> stroke_touched_;
};

}  // namespace ffgui
