#include "formfinding/study/summary_plot.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "formfinding/base/format_number.h"

namespace ff {

using json = nlohmann::json;

namespace {

std::string esc(const std::string& s) {
  std::string o;
  for (char ch : s) {
    switch (ch) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&apos;"; break;
      default:
        if (static_cast<unsigned char>(ch) < 0x20 && ch != '\t') o += ' ';
        else o += ch;
    }
  }
  return o;
}

// Coordinates and labels: "%.6g".
std::string num(double v) { return formatNumber(v); }

std::string valueLabel(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number()) return num(v.get<double>());
  return v.dump();
}

// Nice linear ticks covering [lo, hi] (widened to tick multiples).
std::vector<double> linearTicks(double& lo, double& hi) {
  if (!(hi > lo)) {
    const double pad = lo == 0 ? 1 : std::abs(lo) * 0.1;
    lo -= pad;
    hi += pad;
  }
  const double raw = (hi - lo) / 5;
  const double mag = std::pow(10, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  lo = std::floor(lo / step + 1e-9) * step;
  hi = std::ceil(hi / step - 1e-9) * step;
  std::vector<double> t;
  for (double v = lo; v <= hi + 0.5 * step; v += step) t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return t;
}

struct Series {
  std::string label;
  std::vector<std::pair<double, const json*>> points;  // x position, row
};

const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};

const char* colour(size_t series) { return kColours[series % (sizeof kColours / sizeof kColours[0])]; }

struct Panel {
  const char* column;
  const char* label;
  bool log;
};

const Panel kPanels[] = {{"max_height", "max height", false},
                         {"min_dual_length", "min dual length", false},
                         {"max_axial_force", "max axial force", false},
                         {"equilibrium_residual", "equilibrium residual (log10)", true}};

// Layout: two columns of panels of pw x ph, each with margins around its plot area.
const double pw = 430, ph = 300;
const double ml = 78, mr = 20, mt = 34, mb = 58;
const int kColumns = 2;

// What the figure shows: the plotted rows grouped into series, the x axis, and the notes.
struct PlotData {
  std::vector<std::string> keys;
  bool swept = false;
  std::vector<const json*> rows, explicit_rows, failed;
  bool numeric_x = false;
  std::vector<std::string> categories;  // x labels in order of appearance (categorical axis)
  std::vector<Series> series;
};

json xValue(const PlotData& d, const json& r) {
  if (!d.swept) return r.value("case", std::string());
  const json p = r.value("parameters", json::object());
  return p.contains(d.keys[0]) ? p[d.keys[0]] : json(nullptr);
}

double xPosition(const PlotData& d, const json& r) {
  const json x = xValue(d, r);
  if (d.numeric_x) return x.get<double>();
  return static_cast<double>(std::find(d.categories.begin(), d.categories.end(), valueLabel(x)) -
                             d.categories.begin());
}

// The series label of a row: the values of every swept key but the first.
std::string seriesLabel(const PlotData& d, const json& r) {
  if (d.keys.size() <= 1) return d.swept ? "cases" : "cases (by index)";
  std::string label;
  const json p = r.value("parameters", json::object());
  for (size_t k = 1; k < d.keys.size(); ++k) {
    if (!label.empty()) label += ", ";
    label += d.keys[k] + " = " + (p.contains(d.keys[k]) ? valueLabel(p[d.keys[k]]) : "?");
  }
  return label;
}

PlotData collectPlotData(const std::vector<std::string>& keys, const std::vector<json>& rows_in) {
  PlotData d;
  d.keys = keys;
  d.swept = !keys.empty();
  for (const json& r : rows_in) {
    if (d.swept && !r.value("from_sweep", false)) d.explicit_rows.push_back(&r);
    else d.rows.push_back(&r);
    if (r.contains("error") && r["error"].is_string() && !r.value("max_height", json()).is_number())
      d.failed.push_back(&r);
  }
  d.numeric_x = d.swept;
  for (const json* r : d.rows) {
    const json x = xValue(d, *r);
    if (!x.is_number()) d.numeric_x = false;
    const std::string label = valueLabel(x);
    if (std::find(d.categories.begin(), d.categories.end(), label) == d.categories.end()) d.categories.push_back(label);
  }
  std::map<std::string, size_t> series_at;
  for (const json* r : d.rows) {
    const std::string label = seriesLabel(d, *r);
    auto it = series_at.find(label);
    if (it == series_at.end()) {
      it = series_at.emplace(label, d.series.size()).first;
      d.series.push_back({label, {}});
    }
    d.series[it->second].points.push_back({xPosition(d, *r), r});
  }
  for (auto& s : d.series)
    std::stable_sort(s.points.begin(), s.points.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return d;
}

// The value a panel plots for a row (log10 on a log panel); false when the row has none.
bool panelValue(const Panel& P, const json& r, double& v) {
  if (!r.contains(P.column) || !r[P.column].is_number()) return false;
  v = r[P.column].get<double>();
  if (!std::isfinite(v)) return false;
  if (P.log) {
    if (v <= 0) return false;
    v = std::log10(v);
  }
  return true;
}

// A panel's data ranges, then (after ticks) its drawing ranges.
struct PanelAxes {
  double vlo = INFINITY, vhi = -INFINITY, xlo = INFINITY, xhi = -INFINITY;
  std::vector<double> yt, xt;
  std::vector<std::string> xtl;
};

// Ticks on both axes and the padded ranges.
void panelTicks(const PlotData& d, const Panel& P, PanelAxes& a) {
  if (P.log) {
    a.vlo = std::floor(a.vlo);
    a.vhi = std::ceil(a.vhi);
    if (a.vhi <= a.vlo) a.vhi = a.vlo + 1;
    const int decades = static_cast<int>(a.vhi - a.vlo);
    const int every = std::max(1, (decades + 5) / 6);
    for (int k = static_cast<int>(a.vlo); k <= static_cast<int>(a.vhi); k += every) a.yt.push_back(k);
  } else {
    a.yt = linearTicks(a.vlo, a.vhi);
  }
  if (d.numeric_x) {
    a.xt = linearTicks(a.xlo, a.xhi);
    for (double t : a.xt) a.xtl.push_back(num(t));
  } else {
    a.xlo = -0.5;
    a.xhi = std::max<double>(0.5, d.categories.size() - 0.5);
    const size_t every = std::max<size_t>(1, (d.categories.size() + 7) / 8);
    for (size_t k = 0; k < d.categories.size(); k += every) {
      a.xt.push_back(static_cast<double>(k));
      std::string l = d.categories[k];
      if (l.size() > 14) l = l.substr(0, 13) + "~";
      a.xtl.push_back(l);
    }
  }
  // 4% padding so that markers at the extreme ticks do not sit on the frame.
  if (d.numeric_x) {
    const double pad = 0.04 * (a.xhi - a.xlo);
    a.xlo -= pad;
    a.xhi += pad;
  }
  const double pad = 0.04 * (a.vhi - a.vlo);
  a.vlo -= pad;
  a.vhi += pad;
}

// The plot area of a panel, in SVG coordinates (y grows downwards: y0 is the bottom).
struct Frame {
  double x0, x1, y0, y1;
  const PanelAxes& a;
  double X(double x) const { return x0 + (x - a.xlo) / (a.xhi - a.xlo) * (x1 - x0); }
  double Y(double v) const { return y0 - (v - a.vlo) / (a.vhi - a.vlo) * (y0 - y1); }
};

void drawTicks(std::ostream& o, const Panel& P, const Frame& f) {
  for (double t : f.a.yt) {
    const double y = f.Y(t);
    o << "<line x1=\"" << num(f.x0) << "\" y1=\"" << num(y) << "\" x2=\"" << num(f.x1) << "\" y2=\"" << num(y)
      << "\" stroke=\"#ddd\"/>";
    o << "<line x1=\"" << num(f.x0 - 5) << "\" y1=\"" << num(y) << "\" x2=\"" << num(f.x0) << "\" y2=\"" << num(y)
      << "\" stroke=\"#333\"/>";
    // Log ticks are whole decades, which "%.6g" prints as integers.
    const std::string label = P.log ? "1e" + num(t) : num(t);
    o << "<text x=\"" << num(f.x0 - 8) << "\" y=\"" << num(y + 4) << "\" text-anchor=\"end\">" << esc(label)
      << "</text>\n";
  }
  for (size_t k = 0; k < f.a.xt.size(); ++k) {
    const double x = f.X(f.a.xt[k]);
    o << "<line x1=\"" << num(x) << "\" y1=\"" << num(f.y0) << "\" x2=\"" << num(x) << "\" y2=\"" << num(f.y0 + 5)
      << "\" stroke=\"#333\"/>";
    o << "<text x=\"" << num(x) << "\" y=\"" << num(f.y0 + 19) << "\" text-anchor=\"middle\">" << esc(f.a.xtl[k])
      << "</text>\n";
  }
}

// One line per series (broken where a row has no value), one marker per value: filled for a
// converged case, hollow for a shell that did not converge.
void drawSeries(std::ostream& o, const Panel& P, const Frame& f, const Series& s, const char* col) {
  std::string path;
  bool pen_down = false;
  for (const auto& [x, r] : s.points) {
    double v;
    if (!panelValue(P, *r, v)) {
      pen_down = false;
      continue;
    }
    path += (pen_down ? " L " : " M ") + num(f.X(x)) + " " + num(f.Y(v));
    pen_down = true;
  }
  if (!path.empty())
    o << "<path d=\"" << path.substr(1) << "\" fill=\"none\" stroke=\"" << col << "\" stroke-width=\"1.8\"/>\n";
  for (const auto& [x, r] : s.points) {
    double v;
    if (!panelValue(P, *r, v)) continue;
    const bool conv = r->value("converged", false);
    o << "<circle cx=\"" << num(f.X(x)) << "\" cy=\"" << num(f.Y(v)) << "\" r=\"3.5\" fill=\"" << (conv ? col : "white")
      << "\" stroke=\"" << col << "\" stroke-width=\"1.5\"><title>"
      << esc(r->value("case", std::string()) + ": " + num(r->at(P.column).get<double>())) << "</title></circle>\n";
  }
}

void drawPanel(std::ostream& o, const PlotData& d, const Panel& P, double ox, double oy) {
  const double x0 = ox + ml, x1 = ox + pw - mr, y0 = oy + ph - mb, y1 = oy + mt;
  PanelAxes a;
  for (const auto& s : d.series)
    for (const auto& [x, r] : s.points) {
      double v;
      a.xlo = std::min(a.xlo, x);
      a.xhi = std::max(a.xhi, x);
      if (!panelValue(P, *r, v)) continue;
      a.vlo = std::min(a.vlo, v);
      a.vhi = std::max(a.vhi, v);
    }
  o << "<g class=\"panel\" id=\"" << P.column << "\">\n";
  o << "<rect x=\"" << num(x0) << "\" y=\"" << num(y1) << "\" width=\"" << num(x1 - x0) << "\" height=\""
    << num(y0 - y1) << "\" fill=\"#fafafa\" stroke=\"#333\" stroke-width=\"1\"/>\n";
  o << "<text x=\"" << num((x0 + x1) / 2) << "\" y=\"" << num(oy + 20) << "\" text-anchor=\"middle\" font-size=\"14\">"
    << esc(P.label) << "</text>\n";
  o << "<text x=\"" << num((x0 + x1) / 2) << "\" y=\"" << num(y0 + 40) << "\" text-anchor=\"middle\">"
    << esc(d.swept ? d.keys[0] : "case") << "</text>\n";
  if (!std::isfinite(a.vlo)) {
    o << "<text x=\"" << num((x0 + x1) / 2) << "\" y=\"" << num((y0 + y1) / 2)
      << "\" text-anchor=\"middle\" fill=\"#888\">no values</text>\n</g>\n";
    return;
  }
  panelTicks(d, P, a);
  const Frame f{x0, x1, y0, y1, a};
  drawTicks(o, P, f);
  for (size_t si = 0; si < d.series.size(); ++si) drawSeries(o, P, f, d.series[si], colour(si));
  o << "</g>\n";
}

// The series legend, the explicit cases and the first 12 failures, from y = top.
void drawLegend(std::ostream& o, const PlotData& d, double top, double width) {
  double ly = top;
  o << "<g class=\"legend\">\n<text x=\"20\" y=\"" << num(ly) << "\" font-weight=\"bold\">"
    << esc(d.keys.size() > 1 ? "lines:" : "line:") << "</text>\n";
  ly += 18;
  for (size_t si = 0; si < d.series.size(); ++si) {
    o << "<line x1=\"20\" y1=\"" << num(ly - 4) << "\" x2=\"48\" y2=\"" << num(ly - 4) << "\" stroke=\"" << colour(si)
      << "\" stroke-width=\"2\"/><circle cx=\"34\" cy=\"" << num(ly - 4) << "\" r=\"3.5\" fill=\"" << colour(si)
      << "\"/><text x=\"56\" y=\"" << num(ly) << "\">" << esc(d.series[si].label) << "</text>\n";
    ly += 18;
  }
  o << "<text x=\"" << num(width - 20) << "\" y=\"" << num(top)
    << "\" text-anchor=\"end\" fill=\"#555\">filled: converged; hollow: shell not converged</text>\n";
  if (!d.explicit_rows.empty()) {
    std::string names;
    for (const json* r : d.explicit_rows) names += (names.empty() ? "" : ", ") + r->value("case", std::string());
    if (names.size() > 140) names = names.substr(0, 137) + "...";
    o << "<text x=\"20\" y=\"" << num(ly) << "\" fill=\"#555\">" << esc("explicit cases (see summary.csv): " + names)
      << "</text>\n";
    ly += 18;
  }
  for (size_t k = 0; k < d.failed.size() && k < 12; ++k) {
    std::string msg = (*d.failed[k])["case"].get<std::string>() + " failed: " + (*d.failed[k])["error"].get<std::string>();
    if (msg.size() > 150) msg = msg.substr(0, 147) + "...";
    o << "<text x=\"20\" y=\"" << num(ly) << "\" fill=\"#b00\">" << esc(msg) << "</text>\n";
    ly += 16;
  }
  o << "</g>\n";
}

}  // namespace

std::string summaryPlotSvg(const std::vector<std::string>& keys, const std::vector<json>& rows,
                           const std::string& title) {
  const PlotData d = collectPlotData(keys, rows);
  const double top = title.empty() ? 20 : 46;
  const double legend_h = 24 + 18.0 * d.series.size() + 16.0 * std::min<size_t>(d.failed.size(), 12) +
                          (d.explicit_rows.empty() ? 0 : 18);
  const double width = kColumns * pw + 20, height = top + 2 * ph + legend_h + 10;

  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << num(width) << "\" height=\""
    << num(height) << "\" viewBox=\"0 0 " << num(width) << " " << num(height)
    << "\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"12\">\n"
    << "<rect x=\"0\" y=\"0\" width=\"" << num(width) << "\" height=\"" << num(height) << "\" fill=\"white\"/>\n";
  if (!title.empty())
    o << "<text x=\"" << num(width / 2) << "\" y=\"28\" text-anchor=\"middle\" font-size=\"17\" font-weight=\"bold\">"
      << esc("study " + title) << "</text>\n";
  for (int pi = 0; pi < 4; ++pi)
    drawPanel(o, d, kPanels[pi], 10 + (pi % kColumns) * pw, top + (pi / kColumns) * ph);
  drawLegend(o, d, top + 2 * ph + 14, width);
  o << "</svg>\n";
  return o.str();
}

}  // namespace ff
