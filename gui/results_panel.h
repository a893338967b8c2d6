#pragma once
// The results panel: the figures of the solve's report.json (method, H, stress scale,
// convergence, iterations, flips, Ipopt status, tension edges, equilibrium and capacity
// residuals, minimum dual length, total load and reaction, maximum height, timings), with units,
// and the packing report's (ff::packingReport: convergence, tangency, Hausdorff distance, minimum
// angle, folded faces, iterations, timing, then the settings) when a packing ran; the known keys
// first, then the report's other keys as they are. Each value label is named "result_<key>"
// ("packing_<key>") so tests and scripts can read it; formatReportValue() is the one formatting
// both use.
// Free edges (issue 14): after the figures, one block per free chain of report.json's
// "free_edges" list, in its order: the end supports (or "closed opening"), the vertex count, the
// sag, the largest and smallest member (axial) force along it, and its tension edges when there
// are any; labels "free_edge_<c>_<key>" (c from 0; keys supports, vertices, sag, max_axial_force,
// min_axial_force, tension_edges).
// Fit (issue 15): a report with "fit" (fit_project.h) gets a "Fit to the target" block first: the
// deviation (max, RMS, both relative to the plan's diameter), the diameter, whether the target is
// itself self-supporting and its residual, the refinement's status and iterations; labels
// "fit_<key>" (deviation_max, deviation_rms, deviation_max_relative, deviation_rms_relative,
// diameter, target_self_supporting, target_residual, refined_kept, refine_status, iterations,
// seconds). The "fit" object is not repeated among the other keys.
#include <QWidget>

#include <nlohmann/json.hpp>
#include <vector>

class QFormLayout;
class QLabel;

namespace ffgui {

class ResultsPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ResultsPanel(QWidget* parent = nullptr);
  // chain_tension: per entry of report["free_edges"], its edges in tension (ForceDiagram::chain_tension);
  // missing entries count as none.
  void setReport(const nlohmann::json& report, const QString& length_unit, bool out_of_date,
                 const std::vector<int>& chain_tension = {});
  void setPackingReport(const nlohmann::json& report, const QString& length_unit);
  void clear();
  // The text shown for a report value: numbers with 4 significant digits (exponent form for
  // small/large magnitudes), booleans yes/no, strings as they are.
  static QString formatReportValue(const nlohmann::json& value);

 private:
  void fill(QFormLayout* form, const nlohmann::json& report, const QString& prefix, const QString& unit);
  void fillFit(const nlohmann::json& fit, const QString& length_unit);
  void fillFreeEdges(const nlohmann::json& free_edges, const std::vector<int>& chain_tension);
  QLabel* header_;
  QLabel* fit_header_;
  QFormLayout* fit_form_;
  QFormLayout* form_;
  QFormLayout* packing_form_;
  QLabel* packing_header_;
  QLabel* free_edges_header_;
  QFormLayout* free_edges_form_;
};

}  // namespace ffgui
