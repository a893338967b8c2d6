#include "gui/plan_view.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QUndoStack>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>

#include "gui/edit_commands.h"
#include "gui/plan_editor.h"
#include "gui/project_document.h"

namespace ffgui {

namespace {
const QColor kClosingColour(130, 40, 170);  // free chains' duals and their dual points p_c

std::vector<std::pair<int, int>> uniqueEdges(const Eigen::MatrixX3i& F) {
  std::vector<std::pair<int, int>> edges;
  edges.reserve(F.rows() * 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}
}  // namespace

PlanView::PlanView(QWidget* parent) : QWidget(parent) {
  setMouseTracking(true);
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(320, 240);
  setAttribute(Qt::WA_OpaquePaintEvent);
}

void PlanView::setDocument(ProjectDocument* doc) {
  doc_ = doc;
  connect(doc_, &ProjectDocument::reset, this, &PlanView::documentReset);
  connect(doc_, &ProjectDocument::supportsChanged, this, &PlanView::invalidate);
  connect(doc_, &ProjectDocument::planChanged, this, &PlanView::planChanged);
  connect(doc_, &ProjectDocument::loadsChanged, this, &PlanView::invalidate);
  documentReset();
}

void PlanView::documentReset() {
  edges_.clear();
  outcome_.reset();
  if (doc_ && doc_->hasPlan()) {
    const Eigen::MatrixX3i& F = doc_->planFaces();
    edges_ = uniqueEdges(F);
    brush_radius_ = 4 * doc_->meanEdgeLength();
  }
  fit();
}

void PlanView::planChanged() {
  edges_ = uniqueEdges(doc_->planFaces());
  if (!user_moved_) fit();
  invalidate();
}

void PlanView::setResult(SolveOutcomePtr outcome) {
  outcome_ = std::move(outcome);
  // After flips the solved triangulation differs from the plan's: draw the solved one.
  result_edges_.clear();
  if (outcome_ && outcome_->result.numFaces() > 0) result_edges_ = uniqueEdges(outcome_->result.faces);
  if (!user_moved_) fit();
  invalidate();
}

void PlanView::setTool(Tool tool) {
  if (stroking_) finishStroke();
  tool_ = tool;
  setCursor(tool == Tool::Navigate ? Qt::OpenHandCursor : Qt::CrossCursor);
  update();
}

void PlanView::setLayer(Layer layer, bool on) {
  layers_ = on ? (layers_ | layer) : (layers_ & ~layer);
  invalidate();
}

void PlanView::invalidate() {
  cache_valid_ = false;
  update();
}

void PlanView::fit() {
  if (!doc_ || !doc_->hasPlan()) {
    invalidate();
    return;
  }
  const Eigen::MatrixX3d& V = doc_->planVertices();
  double x0 = V.col(0).minCoeff(), x1 = V.col(0).maxCoeff();
  double y0 = V.col(1).minCoeff(), y1 = V.col(1).maxCoeff();
  if (outcome_ && layer(ForceDiagram))  // the free chains' dual points lie outside the plan
    for (const QPointF& d : outcome_->force_diagram.dual_points) {
      x0 = std::min(x0, d.x()), x1 = std::max(x1, d.x());
      y0 = std::min(y0, d.y()), y1 = std::max(y1, d.y());
    }
  const double w = std::max(x1 - x0, 1e-12), h = std::max(y1 - y0, 1e-12);
  // keep the legends clear of the plan when the view is wide enough to afford it
  const double margin = 36, legend = layer(Legend) && (width() > 700 || width() > 1.15 * height()) ? 160 : 0;
  scale_ = std::min((width() - 2 * margin - legend) / w, (height() - 2 * margin) / h);
  if (!(scale_ > 0)) scale_ = 1;
  centre_ = QPointF(0.5 * (x0 + x1) + 0.5 * legend / scale_, 0.5 * (y0 + y1));
  user_moved_ = false;
  invalidate();
}

void PlanView::zoomAt(const QPointF& centre, double factor) {
  if (!(factor > 0)) return;
  scale_ *= factor;
  centre_ = centre;
  user_moved_ = true;
  invalidate();
}

QPointF PlanView::toScreen(double x, double y) const {
  return QPointF(0.5 * width() + (x - centre_.x()) * scale_, 0.5 * height() - (y - centre_.y()) * scale_);
}

QPointF PlanView::toPlan(const QPointF& s) const {
  return QPointF(centre_.x() + (s.x() - 0.5 * width()) / scale_, centre_.y() - (s.y() - 0.5 * height()) / scale_);
}

int PlanView::vertexAt(const QPointF& screen, double max_pixels) const {
  if (!doc_ || !doc_->hasPlan()) return -1;
  const QPointF p = toPlan(screen);
  const Eigen::MatrixX3d& V = doc_->planVertices();
  int best = -1;
  double best_d2 = std::pow(max_pixels / scale_, 2);
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const double dx = V(i, 0) - p.x(), dy = V(i, 1) - p.y();
    const double d2 = dx * dx + dy * dy;
    if (d2 <= best_d2) {
      best_d2 = d2;
      best = static_cast<int>(i);
    }
  }
  return best;
}

void PlanView::resizeEvent(QResizeEvent*) {
  if (!user_moved_) fit();
  invalidate();
}

void PlanView::render(QImage& image) const {
  image.fill(Qt::white);
  if (!doc_ || !doc_->hasPlan()) {
    QPainter p(&image);
    p.setPen(QColor(120, 120, 120));
    p.drawText(image.rect(), Qt::AlignCenter,
               tr("No project.\nFile > Open a project, or File > New from a plan mesh or an outline."));
    return;
  }
  // The steps share one painter: each leaves its pen, brush and font to the next.
  QPainter p(&image);
  const Eigen::MatrixX3d& V = doc_->planVertices();
  std::vector<QPointF> S(V.rows());
  for (Eigen::Index i = 0; i < V.rows(); ++i) S[i] = toScreen(V(i, 0), V(i, 1));
  const double edge_px = doc_->meanEdgeLength() * scale_;
  const ColourScale load_scale = drawFaces(p, S);
  p.setRenderHint(QPainter::Antialiasing, true);
  if (layer(Mesh) && edge_px > 3) drawEdges(p, S, edge_px);  // hidden when denser than 3 px
  const bool have_result = outcome_ && outcome_->result.has_solve_data &&
                           outcome_->result.numVertices() == doc_->numVertices();
  if (have_result && layer(Weights)) drawWeights(p, S);
  if (have_result && layer(ForceDiagram)) drawForceDiagram(p, edge_px);
  if (layer(Supports)) drawSupports(p, S, edge_px);
  drawPointLoads(p, S);
  const int width = image.width() / image.devicePixelRatio();
  if (layer(Legend)) drawLegends(p, width, load_scale, have_result);
  if (have_result && outcome_->document_revision != doc_->revision()) {
    p.setPen(QColor(160, 80, 0));
    p.drawText(QPointF(10, 20), tr("Result out of date: the project changed since the solve (Solve again)."));
  }
  drawScaleBar(p, image.height() / image.devicePixelRatio() - 16);
}

ColourScale PlanView::drawFaces(QPainter& p, const std::vector<QPointF>& S) const {
  const Eigen::MatrixX3i& F = doc_->planFaces();
  ColourScale load_scale;
  const Eigen::VectorXd q = doc_->loadIntensity();
  if (layer(Loads)) {
    // Loads are >= 0: the scale starts at 0, so a uniform load is one colour.
    load_scale = ColourScale::fromRange(Ramp::Light, 0.0, std::max(q.maxCoeff(), 1e-300),
                                        tr("load [kN/%1]").arg(doc_->lengthUnit() + QStringLiteral("²")));
    p.setRenderHint(QPainter::Antialiasing, false);
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const QColor c = load_scale.colour((q[F(f, 0)] + q[F(f, 1)] + q[F(f, 2)]) / 3.0);
      const QPointF tri[3] = {S[F(f, 0)], S[F(f, 1)], S[F(f, 2)]};
      p.setPen(QPen(c, 1.0));
      p.setBrush(c);
      p.drawPolygon(tri, 3);
    }
  } else {
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(236, 236, 236));
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const QPointF tri[3] = {S[F(f, 0)], S[F(f, 1)], S[F(f, 2)]};
      p.drawPolygon(tri, 3);
    }
  }
  return load_scale;
}

void PlanView::drawEdges(QPainter& p, const std::vector<QPointF>& S, double edge_px) const {
  // A current result's triangulation (after flips) in place of the plan's.
  const bool current_result = outcome_ && outcome_->document_revision == doc_->revision() &&
                              outcome_->result.numVertices() == doc_->numVertices() && !result_edges_.empty();
  const std::vector<std::pair<int, int>>& edges = current_result ? result_edges_ : edges_;
  std::vector<QLineF> lines;
  lines.reserve(edges.size());
  for (const auto& e : edges) lines.emplace_back(S[e.first], S[e.second]);
  p.setPen(QPen(QColor(110, 110, 110, 120), edge_px > 12 ? 0.9 : 0.6));
  p.drawLines(lines.data(), static_cast<int>(lines.size()));
}

void PlanView::drawWeights(QPainter& p, const std::vector<QPointF>& S) const {
  // Outlines only: where |w| exceeds the squared edge length the circles overlap, and fills
  // would pile up into a blot.
  const Eigen::VectorXd& w = outcome_->result.weights;
  const QPen pos_pen(QColor(20, 70, 200, 150), 0.8), neg_pen(QColor(210, 30, 30, 150), 0.8);
  p.setBrush(Qt::NoBrush);
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    if (w[i] == 0) continue;
    const double r = std::sqrt(std::abs(w[i])) * scale_;
    if (r < 0.5) continue;
    p.setPen(w[i] > 0 ? pos_pen : neg_pen);
    p.drawEllipse(S[i], r, r);
  }
}

void PlanView::drawForceDiagram(QPainter& p, double edge_px) const {
  const ffgui::ForceDiagram& fd = outcome_->force_diagram;
  std::vector<QLineF> pos, neg, closing;
  pos.reserve(fd.segments.size());
  for (size_t k = 0; k < fd.segments.size(); ++k) {
    const QLineF& l = fd.segments[k];
    const QLineF s(toScreen(l.p1().x(), l.p1().y()), toScreen(l.p2().x(), l.p2().y()));
    const bool to_dual_point = k < fd.chain.size() && fd.chain[k] >= 0;
    (fd.negative[k] ? neg : to_dual_point ? closing : pos).push_back(s);
  }
  p.setPen(QPen(QColor(10, 90, 40), edge_px > 12 ? 1.4 : 0.9));
  p.drawLines(pos.data(), static_cast<int>(pos.size()));
  // The free chains' closed cells: their edges' duals run to the chain's dual point p_c.
  p.setPen(QPen(kClosingColour, 1.2));
  p.drawLines(closing.data(), static_cast<int>(closing.size()));
  p.setPen(QPen(QColor(220, 0, 0), 1.8));
  p.drawLines(neg.data(), static_cast<int>(neg.size()));
  p.setPen(QPen(QColor(60, 0, 90), 1.2));
  p.setBrush(kClosingColour);
  for (size_t c = 0; c < fd.dual_points.size(); ++c) {
    const QPointF s = toScreen(fd.dual_points[c].x(), fd.dual_points[c].y());
    p.drawEllipse(s, 4.5, 4.5);
    p.drawText(s + QPointF(7, -6), fd.dual_points.size() > 1 ? tr("p%1").arg(c + 1) : tr("p"));
  }
}

void PlanView::drawSupports(QPainter& p, const std::vector<QPointF>& S, double edge_px) const {
  const std::vector<bool>& sup = doc_->supports();
  const std::vector<bool>& bnd = doc_->boundary();
  const double r = std::clamp(0.18 * edge_px, 2.0, 5.0);
  p.setPen(QPen(QColor(90, 0, 0), 0.8));
  p.setBrush(QColor(220, 30, 30));
  for (size_t i = 0; i < S.size(); ++i) {
    if (!sup[i]) continue;
    const double ri = bnd[i] ? r : r + 2;
    p.drawRect(QRectF(S[i].x() - ri, S[i].y() - ri, 2 * ri, 2 * ri));
  }
  // Free boundary vertices (free edges): rings, so that what the Supports tool freed shows.
  p.setPen(QPen(kClosingColour, 1.0));
  p.setBrush(Qt::white);
  for (size_t i = 0; i < S.size(); ++i)
    if (bnd[i] && !sup[i]) p.drawEllipse(S[i], 0.7 * r, 0.7 * r);
}

void PlanView::drawPointLoads(QPainter& p, const std::vector<QPointF>& S) const {
  QFont font = p.font();
  font.setPointSizeF(8);
  p.setFont(font);
  for (const ff::PointLoad& pl : doc_->pointLoads()) {
    if (pl.vertex < 0 || pl.vertex >= static_cast<int>(S.size())) continue;
    const QPointF c = S[pl.vertex];
    p.setPen(QPen(QColor(230, 120, 0), 2));
    p.setBrush(QColor(255, 200, 80));
    p.drawEllipse(c, 6, 6);
    p.drawLine(c + QPointF(-4, -4), c + QPointF(4, 4));
    p.drawLine(c + QPointF(-4, 4), c + QPointF(4, -4));
    p.setPen(QColor(120, 60, 0));
    p.drawText(c + QPointF(8, -8), formatNumber(pl.load) + " kN");
  }
}

void PlanView::drawLegends(QPainter& p, int width, const ColourScale& load_scale, bool have_result) const {
  int y = 10;
  if (layer(Loads)) {
    drawLegend(p, QRect(width - 130, y, 120, 170), load_scale);
    y += 190;
  }
  if (!have_result || !(layer(ForceDiagram) || layer(Weights))) return;
  const int x = width - 170;
  QFont font = p.font();
  font.setPointSizeF(9);
  p.setFont(font);
  const bool chains = layer(ForceDiagram) && !outcome_->force_diagram.dual_points.empty();
  const int lines = 2 + (chains ? 1 : 0) + (layer(Weights) ? 2 : 0);
  p.setPen(QColor(0, 0, 0, 60));
  p.setBrush(QColor(255, 255, 255, 215));
  p.drawRoundedRect(QRect(x, y, 160, 18 * lines + 8), 4, 4);
  int row = y + 16;
  auto key = [&](const QColor& c, bool circle, const QString& text) {
    p.setPen(QPen(c, 2));
    p.setBrush(Qt::NoBrush);
    if (circle) p.drawEllipse(QPointF(x + 16, row - 4), 5, 5);
    else p.drawLine(x + 8, row - 4, x + 24, row - 4);
    p.setPen(Qt::black);
    p.drawText(x + 32, row, text);
    row += 18;
  };
  if (layer(ForceDiagram)) {
    key(QColor(10, 90, 40), false, tr("force diagram (l* ≥ 0)"));
    key(QColor(220, 0, 0), false, tr("tension (l* < 0): %1").arg(outcome_->force_diagram.negative_count));
    if (chains) key(kClosingColour, false, tr("free edges, to p: %1").arg(outcome_->force_diagram.dual_points.size()));
  }
  if (layer(Weights)) {
    key(QColor(20, 70, 200), true, tr("weight > 0, radius √w"));
    key(QColor(210, 30, 30), true, tr("weight < 0, radius √-w"));
  }
}

void PlanView::drawScaleBar(QPainter& p, double y) const {
  const double target_px = 120;
  const double raw = target_px / scale_;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double len = mag;
  for (double m : {1.0, 2.0, 5.0})
    if (m * mag <= raw) len = m * mag;
  const double px = len * scale_;
  p.setPen(QPen(Qt::black, 2));
  p.drawLine(QPointF(14, y), QPointF(14 + px, y));
  p.drawLine(QPointF(14, y - 4), QPointF(14, y + 4));
  p.drawLine(QPointF(14 + px, y - 4), QPointF(14 + px, y + 4));
  p.drawText(QPointF(20 + px, y + 4), formatNumber(len) + " " + doc_->lengthUnit());
}

void PlanView::paintEvent(QPaintEvent*) {
  const qreal dpr = devicePixelRatioF();
  if (!cache_valid_ || cache_.size() != size() * dpr) {
    cache_ = QImage(size() * dpr, QImage::Format_ARGB32_Premultiplied);
    cache_.setDevicePixelRatio(dpr);
    render(cache_);
    cache_valid_ = true;
  }
  QPainter p(this);
  p.drawImage(0, 0, cache_);
  if (hovering_ && doc_ && doc_->hasPlan()) {
    p.setRenderHint(QPainter::Antialiasing, true);
    if (tool_ == Tool::Brush) {
      const double r = brush_radius_ * scale_;
      p.setPen(QPen(QColor(0, 0, 0, 180), 1, Qt::DashLine));
      p.setBrush(Qt::NoBrush);
      p.drawEllipse(hover_, r, r);
    } else if (tool_ == Tool::Supports || tool_ == Tool::PointLoad) {
      const int v = vertexAt(hover_);
      if (v >= 0) {
        const QPointF s = toScreen(doc_->planVertices()(v, 0), doc_->planVertices()(v, 1));
        p.setPen(QPen(QColor(0, 120, 255), 2));
        p.setBrush(Qt::NoBrush);
        p.drawEllipse(s, 8, 8);
      }
    }
  }
}

void PlanView::mousePressEvent(QMouseEvent* e) {
  setFocus();
  last_mouse_ = e->position();
  const bool pan_button = e->button() == Qt::RightButton || e->button() == Qt::MiddleButton;
  if (pan_button || (e->button() == Qt::LeftButton && tool_ == Tool::Navigate)) {
    panning_ = true;
    setCursor(Qt::ClosedHandCursor);
    return;
  }
  if (e->button() != Qt::LeftButton || !doc_ || !doc_->hasPlan()) return;
  const bool shift = e->modifiers() & Qt::ShiftModifier;
  if (tool_ == Tool::Supports) {
    const int v = vertexAt(e->position());
    if (v >= 0 && editor_) {
      editor_->toggleSupport(v);  // a refusal is the editor's signal
      emit liveRelease();
    }
  } else if (tool_ == Tool::PointLoad) {
    const int v = vertexAt(e->position());
    if (v >= 0) {
      clickPointLoad(v, shift);
      emit liveRelease();
    }
  } else if (tool_ == Tool::Brush) {
    stroking_ = true;
    stroke_was_painted_ = doc_->loadsPainted();
    stroke_vertices_.clear();
    stroke_before_.clear();
    stroke_touched_.assign(doc_->numVertices(), 0);
    paintDab(e->position(), shift);
  }
}

void PlanView::mouseMoveEvent(QMouseEvent* e) {
  hover_ = e->position();
  hovering_ = true;
  if (panning_) {
    const QPointF d = e->position() - last_mouse_;
    centre_ -= QPointF(d.x() / scale_, -d.y() / scale_);
    user_moved_ = true;
    last_mouse_ = e->position();
    invalidate();
    return;
  }
  if (stroking_) paintDab(e->position(), e->modifiers() & Qt::ShiftModifier);
  if (doc_ && doc_->hasPlan()) {
    const QPointF p = toPlan(e->position());
    QString text = tr("x = %1, y = %2 %3").arg(formatNumber(p.x(), 4), formatNumber(p.y(), 4), doc_->lengthUnit());
    const int v = vertexAt(e->position());
    if (v >= 0) {
      const Eigen::VectorXd loads = doc_->totalLoads();
      text += tr("   vertex %1: %2, load %3 kN").arg(v).arg(doc_->supports()[v] ? tr("support") : tr("free"))
                  .arg(formatNumber(loads[v]));
      if (outcome_ && outcome_->result.has_solve_data && v < outcome_->result.numVertices())
        text += tr(", z = %1, w = %2").arg(formatNumber(outcome_->result.positions(v, 2)), formatNumber(outcome_->result.weights[v]));
    }
    emit statusMessage(text);
  }
  update();
}

void PlanView::mouseReleaseEvent(QMouseEvent* e) {
  if (panning_) {
    panning_ = false;
    setCursor(tool_ == Tool::Navigate ? Qt::OpenHandCursor : Qt::CrossCursor);
    return;
  }
  if (stroking_ && e->button() == Qt::LeftButton) finishStroke();
}

void PlanView::mouseDoubleClickEvent(QMouseEvent* e) {
  if (tool_ == Tool::Navigate) fit();
  else mousePressEvent(e);
}

void PlanView::wheelEvent(QWheelEvent* e) {
  const QPointF anchor = toPlan(e->position());
  const double factor = std::pow(1.0015, e->angleDelta().y());
  scale_ *= factor;
  // keep the plan point under the cursor fixed
  const QPointF after = toPlan(e->position());
  centre_ += anchor - after;
  user_moved_ = true;
  invalidate();
}

void PlanView::keyPressEvent(QKeyEvent* e) {
  if (e->key() == Qt::Key_F) fit();
  else QWidget::keyPressEvent(e);
}

void PlanView::leaveEvent(QEvent*) {
  hovering_ = false;
  update();
}

void PlanView::paintDab(const QPointF& screen, bool subtract) {
  const QPointF c = toPlan(screen);
  const Eigen::MatrixX3d& V = doc_->planVertices();
  const Eigen::VectorXd& shares = doc_->areaShares();
  const Eigen::VectorXd& current = doc_->distributedLoads();
  const double r2 = brush_radius_ * brush_radius_;
  std::vector<int> vs;
  std::vector<double> values;
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const double dx = V(i, 0) - c.x(), dy = V(i, 1) - c.y();
    const double d2 = dx * dx + dy * dy;
    if (d2 >= r2) continue;
    const double t = 1 - d2 / r2;
    const double dq = (subtract ? -1 : 1) * brush_strength_ * t * t;  // intensity step (force/area)
    const double value = std::max(0.0, current[i] + dq * shares[i]);
    if (!stroke_touched_[i]) {
      stroke_touched_[i] = 1;
      stroke_vertices_.push_back(static_cast<int>(i));
      stroke_before_.push_back(current[i]);
    }
    vs.push_back(static_cast<int>(i));
    values.push_back(value);
  }
  if (vs.empty()) return;
  doc_->setLoadsPainted(true);
  doc_->setDistributedLoads(vs, values);
  emit liveEdit(true);
}

void PlanView::finishStroke() {
  stroking_ = false;
  if (stroke_vertices_.empty()) return;
  std::vector<double> after;
  after.reserve(stroke_vertices_.size());
  for (int v : stroke_vertices_) after.push_back(doc_->distributedLoads()[v]);
  if (undo_)
    undo_->push(new PaintLoadsCommand(doc_, std::move(stroke_vertices_), std::move(stroke_before_), std::move(after),
                                      stroke_was_painted_));
  stroke_vertices_.clear();
  stroke_before_.clear();
  emit liveRelease();  // once the stroke is an undo step
}

void PlanView::clickPointLoad(int v, bool remove) {
  std::vector<ff::PointLoad> loads = doc_->pointLoads();
  QString text;
  if (remove) {
    const auto n = loads.size();
    loads.erase(std::remove_if(loads.begin(), loads.end(), [&](const ff::PointLoad& p) { return p.vertex == v; }),
                loads.end());
    if (loads.size() == n) return;
    text = tr("remove point load at vertex %1").arg(v);
  } else {
    if (!(point_load_ > 0)) return;
    auto it = std::find_if(loads.begin(), loads.end(), [&](const ff::PointLoad& p) { return p.vertex == v; });
    if (it != loads.end()) it->load += point_load_;
    else loads.push_back({v, point_load_});
    text = tr("point load %1 kN at vertex %2").arg(point_load_).arg(v);
  }
  if (undo_) undo_->push(new SetPointLoadsCommand(doc_, std::move(loads), text));
}

}  // namespace ffgui
