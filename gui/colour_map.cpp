#include "gui/colour_map.h"

#include <QLinearGradient>

#include <algorithm>
#include <cmath>

namespace ffgui {

namespace {

// viridis at t = 0, 1/8, ..., 1
const double kViridis[9][3] = {{68, 1, 84},    {71, 44, 122},  {59, 81, 139},   {44, 113, 142}, {33, 144, 141},
                               {39, 173, 129}, {92, 200, 99},  {170, 220, 50},  {253, 231, 37}};
// blue - white - red
const double kDiverging[5][3] = {{33, 102, 172}, {146, 197, 222}, {247, 247, 247}, {244, 165, 130}, {178, 24, 43}};
// white - light orange - orange - dark red
const double kLight[5][3] = {{255, 255, 255}, {254, 242, 225}, {252, 224, 190}, {248, 200, 150}, {242, 172, 112}};
// purple - red - orange (inferno's middle part: distinct from viridis surfaces)
const double kWarm[5][3] = {{74, 12, 107}, {147, 38, 103}, {210, 70, 66}, {243, 120, 25}, {250, 180, 30}};

template <int N>
QColor interpolate(const double (&stops)[N][3], double t) {
  if (!std::isfinite(t)) return QColor(128, 128, 128);
  t = std::clamp(t, 0.0, 1.0) * (N - 1);
  const int k = std::min(static_cast<int>(t), N - 2);
  const double f = t - k;
  auto c = [&](int channel) {
    return static_cast<int>(std::lround(stops[k][channel] * (1 - f) + stops[k + 1][channel] * f));
  };
  return QColor(c(0), c(1), c(2));
}

}  // namespace

QColor rampColour(Ramp ramp, double t) {
  switch (ramp) {
    case Ramp::Sequential: return interpolate(kViridis, t);
    case Ramp::Diverging: return interpolate(kDiverging, t);
    case Ramp::Warm: return interpolate(kWarm, t);
    case Ramp::Light: break;
  }
  return interpolate(kLight, t);
}

ColourScale ColourScale::fromRange(Ramp ramp, double min, double max, const QString& title) {
  ColourScale s;
  s.ramp = ramp;
  s.title = title;
  if (!std::isfinite(min) || !std::isfinite(max)) min = max = 0;
  if (ramp == Ramp::Diverging) {
    const double m = std::max(std::abs(min), std::abs(max));
    min = -m;
    max = m;
  }
  if (max - min <= 1e-300 * std::max(1.0, std::abs(max))) {
    // A constant field: a small symmetric range so it gets the middle colour.
    const double pad = std::max(std::abs(max) * 1e-6, 1e-12);
    min -= pad;
    max += pad;
  }
  s.min = min;
  s.max = max;
  return s;
}

QColor ColourScale::colour(double value) const { return rampColour(ramp, (value - min) / (max - min)); }

QString formatNumber(double value, int digits) {
  if (!std::isfinite(value)) return QString::number(value);
  const double a = std::abs(value);
  if (a == 0) return "0";
  if (a >= 1e-3 && a < 1e5) return QString::number(value, 'g', digits);
  return QString::number(value, 'e', digits - 1);
}

void drawLegend(QPainter& painter, const QRect& area, const ColourScale& scale) {
  painter.save();
  painter.setRenderHint(QPainter::Antialiasing, true);
  QFont font = painter.font();
  font.setPointSizeF(9);
  painter.setFont(font);
  const QFontMetrics fm(font);
  const int bar_w = 16, bar_h = std::max(60, area.height() - 2 * fm.height() - 16);
  const QString labels[3] = {formatNumber(scale.max), formatNumber(0.5 * (scale.min + scale.max)),
                             formatNumber(scale.min)};
  int label_w = 0;
  for (const QString& l : labels) label_w = std::max(label_w, fm.horizontalAdvance(l));
  const int width = std::max(fm.horizontalAdvance(scale.title) + 12, bar_w + label_w + 24);
  const QRect box(area.left(), area.top(), width, bar_h + fm.height() + 18);
  painter.setPen(QColor(0, 0, 0, 60));
  painter.setBrush(QColor(255, 255, 255, 215));
  painter.drawRoundedRect(box, 4, 4);
  painter.setPen(Qt::black);
  painter.drawText(QPoint(box.left() + 6, box.top() + fm.ascent() + 4), scale.title);
  const QRect bar(box.left() + 8, box.top() + fm.height() + 10, bar_w, bar_h);
  QLinearGradient g(bar.bottomLeft(), bar.topLeft());
  for (int k = 0; k <= 8; ++k) g.setColorAt(k / 8.0, rampColour(scale.ramp, k / 8.0));
  painter.setBrush(g);
  painter.setPen(QColor(60, 60, 60));
  painter.drawRect(bar);
  for (int k = 0; k < 3; ++k) {
    const int y = bar.top() + k * bar.height() / 2;
    painter.drawLine(bar.right(), y, bar.right() + 4, y);
    painter.drawText(QPoint(bar.right() + 7, y + fm.ascent() / 2 - 1), labels[k]);
  }
  painter.restore();
}

}  // namespace ffgui
