#include "formfinding/study/summary_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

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

std::string num(double v, const char* fmt = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string valueLabel(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number()) return num(v.get<double>(), "%.6g");
  return v.dump();
}

// Nice linear ticks covering [lo, hi].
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

}  // namespace

std::string summaryPlotSvg(const std::vector<std::string>& keys, const std::vector<json>& rows_in,
                           const std::string& title) {
  const bool swept = !keys.empty();
  std::vector<const json*> rows, explicit_rows;
  for (const json& r : rows_in) {
    if (swept && !r.value("from_sweep", false)) explicit_rows.push_back(&r);
    else rows.push_back(&r);
  }
  // The x axis.
  bool numeric_x = swept;
  std::vector<std::string> categories;
  auto xValue = [&](const json& r) -> json {
    if (!swept) return r.value("case", std::string());
    const json p = r.value("parameters", json::object());
    return p.contains(keys[0]) ? p[keys[0]] : json(nullptr);
  };
  for (const json* r : rows) {
    const json x = xValue(*r);
    if (!x.is_number()) numeric_x = false;
    const std::string label = valueLabel(x);
    if (std::find(categories.begin(), categories.end(), label) == categories.end()) categories.push_back(label);
  }
  auto xPosition = [&](const json& r) -> double {
    const json x = xValue(r);
    if (numeric_x) return x.get<double>();
    return static_cast<double>(std::find(categories.begin(), categories.end(), valueLabel(x)) - categories.begin());
  };
  // Series: one per combination of the other keys.
  std::vector<Series> series;
  std::map<std::string, size_t> series_at;
  for (const json* r : rows) {
    std::string label;
    if (keys.size() > 1) {
      const json p = r->value("parameters", json::object());
      for (size_t k = 1; k < keys.size(); ++k) {
        if (!label.empty()) label += ", ";
        label += keys[k] + " = " + (p.contains(keys[k]) ? valueLabel(p[keys[k]]) : "?");
      }
    } else {
      label = swept ? "cases" : "cases (by index)";
    }
    auto it = series_at.find(label);
    if (it == series_at.end()) {
      it = series_at.emplace(label, series.size()).first;
      series.push_back({label, {}});
    }
    series[it->second].points.push_back({xPosition(*r), r});
  }
  for (auto& s : series)
    std::stable_sort(s.points.begin(), s.points.end(), [](const auto& a, const auto& b) { return a.first < b.first; });

  struct Panel {
    const char* column;
    const char* label;
    bool log;
  };
  const Panel panels[] = {{"max_height", "max height", false},
                          {"min_dual_length", "min dual length", false},
                          {"max_axial_force", "max axial force", false},
                          {"equilibrium_residual", "equilibrium residual (log10)", true}};
  const double pw = 430, ph = 300;  // panel size
  const double ml = 78, mr = 20, mt = 34, mb = 58;  // plot margins inside a panel
  const double top = title.empty() ? 20 : 46;
  const int cols = 2;
  std::vector<const json*> failed;
  for (const json& rr : rows_in)
    if (const json* r = &rr; r->contains("error") && (*r)["error"].is_string() && !r->value("max_height", json()).is_number()) failed.push_back(r);
  const double legend_h = 24 + 18.0 * series.size() + 16.0 * std::min<size_t>(failed.size(), 12) +
                          (explicit_rows.empty() ? 0 : 18);
  const double width = cols * pw + 20, height = top + 2 * ph + legend_h + 10;

  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << num(width) << "\" height=\""
    << num(height) << "\" viewBox=\"0 0 " << num(width) << " " << num(height)
    << "\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"12\">\n"
    << "<rect x=\"0\" y=\"0\" width=\"" << num(width) << "\" height=\"" << num(height) << "\" fill=\"white\"/>\n";
  if (!title.empty())
    o << "<text x=\"" << num(width / 2) << "\" y=\"28\" text-anchor=\"middle\" font-size=\"17\" font-weight=\"bold\">"
      << esc("study " + title) << "</text>\n";
  const std::string xlabel = swept ? keys[0] : "case";

  for (int pi = 0; pi < 4; ++pi) {
    const Panel& P = panels[pi];
    const double ox = 10 + (pi % cols) * pw, oy = top + (pi / cols) * ph;
    const double x0 = ox + ml, x1 = ox + pw - mr, y0 = oy + ph - mb, y1 = oy + mt;
    // Value ranges.
    double vlo = INFINITY, vhi = -INFINITY, xlo = INFINITY, xhi = -INFINITY;
    auto valueOf = [&](const json& r, double& v) {
      if (!r.contains(P.column) || !r[P.column].is_number()) return false;
      v = r[P.column].get<double>();
      if (!std::isfinite(v)) return false;
      if (P.log) {
        if (v <= 0) return false;
        v = std::log10(v);
      }
      return true;
    };
    for (const auto& s : series)
      for (const auto& [x, r] : s.points) {
        double v;
        xlo = std::min(xlo, x);
        xhi = std::max(xhi, x);
        if (!valueOf(*r, v)) continue;
        vlo = std::min(vlo, v);
        vhi = std::max(vhi, v);
      }
    o << "<g class=\"panel\" id=\"" << P.column << "\">\n";
    o << "<rect x=\"" << num(x0) << "\" y=\"" << num(y1) << "\" width=\"" << num(x1 - x0) << "\" height=\""
      << num(y0 - y1) << "\" fill=\"#fafafa\" stroke=\"#333\" stroke-width=\"1\"/>\n";
    o << "<text x=\"" << num((x0 + x1) / 2) << "\" y=\"" << num(oy + 20) << "\" text-anchor=\"middle\" font-size=\"14\">"
      << esc(P.label) << "</text>\n";
    o << "<text x=\"" << num((x0 + x1) / 2) << "\" y=\"" << num(y0 + 40) << "\" text-anchor=\"middle\">" << esc(xlabel)
      << "</text>\n";
    if (!std::isfinite(vlo)) {
      o << "<text x=\"" << num((x0 + x1) / 2) << "\" y=\"" << num((y0 + y1) / 2)
        << "\" text-anchor=\"middle\" fill=\"#888\">no values</text>\n</g>\n";
      continue;
    }
    // y ticks
    std::vector<double> yt;
    if (P.log) {
      vlo = std::floor(vlo);
      vhi = std::ceil(vhi);
      if (vhi <= vlo) vhi = vlo + 1;
      const int decades = static_cast<int>(vhi - vlo);
      const int every = std::max(1, (decades + 5) / 6);
      for (int d = static_cast<int>(vlo); d <= static_cast<int>(vhi); d += every) yt.push_back(d);
    } else {
      yt = linearTicks(vlo, vhi);
    }
    // x ticks
    std::vector<double> xt;
    std::vector<std::string> xtl;
    if (numeric_x) {
      xt = linearTicks(xlo, xhi);
      for (double t : xt) xtl.push_back(num(t, "%g"));
    } else {
      xlo = -0.5;
      xhi = std::max<double>(0.5, categories.size() - 0.5);
      const size_t every = std::max<size_t>(1, (categories.size() + 7) / 8);
      for (size_t k = 0; k < categories.size(); k += every) {
        xt.push_back(static_cast<double>(k));
        std::string l = categories[k];
        if (l.size() > 14) l = l.substr(0, 13) + "~";
        xtl.push_back(l);
      }
    }
    // 4% padding so that markers at the extreme ticks do not sit on the frame.
    if (numeric_x) {
      const double pad = 0.04 * (xhi - xlo);
      xlo -= pad;
      xhi += pad;
    }
    {
      const double pad = 0.04 * (vhi - vlo);
      vlo -= pad;
      vhi += pad;
    }
    auto X = [&](double x) { return x0 + (x - xlo) / (xhi - xlo) * (x1 - x0); };
    auto Y = [&](double v) { return y0 - (v - vlo) / (vhi - vlo) * (y0 - y1); };
    for (double t : yt) {
      const double y = Y(t);
      o << "<line x1=\"" << num(x0) << "\" y1=\"" << num(y) << "\" x2=\"" << num(x1) << "\" y2=\"" << num(y)
        << "\" stroke=\"#ddd\"/>";
      o << "<line x1=\"" << num(x0 - 5) << "\" y1=\"" << num(y) << "\" x2=\"" << num(x0) << "\" y2=\"" << num(y)
        << "\" stroke=\"#333\"/>";
      const std::string label = P.log ? "1e" + num(t, "%.0f") : num(t, "%g");
      o << "<text x=\"" << num(x0 - 8) << "\" y=\"" << num(y + 4) << "\" text-anchor=\"end\">" << esc(label)
        << "</text>\n";
    }
    for (size_t k = 0; k < xt.size(); ++k) {
      const double x = X(xt[k]);
      o << "<line x1=\"" << num(x) << "\" y1=\"" << num(y0) << "\" x2=\"" << num(x) << "\" y2=\"" << num(y0 + 5)
        << "\" stroke=\"#333\"/>";
      o << "<text x=\"" << num(x) << "\" y=\"" << num(y0 + 19) << "\" text-anchor=\"middle\">" << esc(xtl[k])
        << "</text>\n";
    }
    for (size_t si = 0; si < series.size(); ++si) {
      const char* colour = kColours[si % (sizeof kColours / sizeof kColours[0])];
      std::string path;
      bool pen_down = false;
      for (const auto& [x, r] : series[si].points) {
        double v;
        if (!valueOf(*r, v)) {
          pen_down = false;
          continue;
        }
        path += (pen_down ? " L " : " M ") + num(X(x)) + " " + num(Y(v));
        pen_down = true;
      }
      if (!path.empty())
        o << "<path d=\"" << path.substr(1) << "\" fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"1.8\"/>\n";
      for (const auto& [x, r] : series[si].points) {
        double v;
        if (!valueOf(*r, v)) continue;
        const bool conv = r->value("converged", false);
        o << "<circle cx=\"" << num(X(x)) << "\" cy=\"" << num(Y(v)) << "\" r=\"3.5\" fill=\""
          << (conv ? colour : "white") << "\" stroke=\"" << colour << "\" stroke-width=\"1.5\"><title>"
          << esc(r->value("case", std::string()) + ": " + num(r->at(P.column).get<double>(), "%.6g")) << "</title></circle>\n";
      }
    }
    o << "</g>\n";
  }
  // Legend and notes.
  double ly = top + 2 * ph + 14;
  o << "<g class=\"legend\">\n<text x=\"20\" y=\"" << num(ly) << "\" font-weight=\"bold\">"
    << esc(keys.size() > 1 ? "lines:" : "line:") << "</text>\n";
  ly += 18;
  for (size_t si = 0; si < series.size(); ++si) {
    const char* colour = kColours[si % (sizeof kColours / sizeof kColours[0])];
    o << "<line x1=\"20\" y1=\"" << num(ly - 4) << "\" x2=\"48\" y2=\"" << num(ly - 4) << "\" stroke=\"" << colour
      << "\" stroke-width=\"2\"/><circle cx=\"34\" cy=\"" << num(ly - 4) << "\" r=\"3.5\" fill=\"" << colour
      << "\"/><text x=\"56\" y=\"" << num(ly) << "\">" << esc(series[si].label) << "</text>\n";
    ly += 18;
  }
  o << "<text x=\"" << num(width - 20) << "\" y=\"" << num(top + 2 * ph + 14)
    << "\" text-anchor=\"end\" fill=\"#555\">filled: converged; hollow: shell not converged</text>\n";
  if (!explicit_rows.empty()) {
    std::string names;
    for (const json* r : explicit_rows) names += (names.empty() ? "" : ", ") + r->value("case", std::string());
    if (names.size() > 140) names = names.substr(0, 137) + "...";
    o << "<text x=\"20\" y=\"" << num(ly) << "\" fill=\"#555\">" << esc("explicit cases (see summary.csv): " + names)
      << "</text>\n";
    ly += 18;
  }
  for (size_t k = 0; k < failed.size() && k < 12; ++k) {
    std::string msg = (*failed[k])["case"].get<std::string>() + " failed: " + (*failed[k])["error"].get<std::string>();
    if (msg.size() > 150) msg = msg.substr(0, 147) + "...";
    o << "<text x=\"20\" y=\"" << num(ly) << "\" fill=\"#b00\">" << esc(msg) << "</text>\n";
    ly += 16;
  }
  o << "</g>\n</svg>\n";
  return o.str();
}

}  // namespace ff
