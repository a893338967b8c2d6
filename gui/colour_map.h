#pragma once
// Colour ramps and the legend both views draw.
//   Sequential (loads, heights, dual lengths >= 0): a perceptually ordered blue -> yellow ramp
//   (viridis-like, sampled at 9 stops).
//   Diverging (signed quantities such as force densities or weights): blue (negative) -> white
//   -> red (positive), symmetric about 0.
//   Light (load maps, drawn under the force diagram): near white -> orange.
//   Warm (free-edge arch forces, drawn over a surface coloured by the other ramps): purple -> red
//   -> orange.
#include <QColor>
#include <QPainter>
#include <QRect>
#include <QString>

namespace ffgui {

enum class Ramp { Sequential, Diverging, Light, Warm };

// t in [0, 1] (clamped).
QColor rampColour(Ramp ramp, double t);

struct ColourScale {
  Ramp ramp = Ramp::Sequential;
  double min = 0, max = 1;
  QString title;  // e.g. "load [kN/m²]"
  // Diverging scales are made symmetric about zero by fromRange.
  static ColourScale fromRange(Ramp ramp, double min, double max, const QString& title);
  QColor colour(double value) const;
};

// A vertical colour bar with the title above and min/mid/max ticks, inside `area` (top-left
// anchored, about 90 x 180 px). Draws a translucent background so it reads over any content.
void drawLegend(QPainter& painter, const QRect& area, const ColourScale& scale);

// Compact number text: 3 significant digits, exponent form outside [1e-3, 1e5).
QString formatNumber(double value, int digits = 3);

}  // namespace ffgui
