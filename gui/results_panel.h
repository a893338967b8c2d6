#pragma once
// The results panel: the figures of the solve's report.json (method, H, stress scale,
// convergence, iterations, flips, Ipopt status, tension edges, equilibrium and capacity
// residuals, minimum dual length, total load and reaction, maximum height, timings), with units,
// and the packing report's (ff::packingReport: convergence, tangency, Hausdorff distance, minimum
// angle, folded faces, iterations, timing, then the settings) when a packing ran; the known keys
// first, then the report's other keys as they are. Each value label is named "result_<key>"
// ("packing_<key>") so tests and scripts can read it; formatReportValue() is the one formatting
// both use.
#include <QWidget>

#include <nlohmann/json.hpp>

class QFormLayout;
class QLabel;

namespace ffgui {

class ResultsPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ResultsPanel(QWidget* parent = nullptr);
  void setReport(const nlohmann::json& report, const QString& length_unit, bool out_of_date);
  void setPackingReport(const nlohmann::json& report, const QString& length_unit);
  void clear();
  // The text shown for a report value: numbers with 4 significant digits (exponent form for
  // small/large magnitudes), booleans yes/no, strings as they are.
  static QString formatReportValue(const nlohmann::json& value);

 private:
  void fill(QFormLayout* form, const nlohmann::json& report, const QString& prefix, const QString& unit);
  QLabel* header_;
  QFormLayout* form_;
  QFormLayout* packing_form_;
  QLabel* packing_header_;
};

}  // namespace ffgui
