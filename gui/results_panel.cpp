#include "gui/results_panel.h"

#include <QFormLayout>
#include <QLabel>
#include <QVBoxLayout>

#include <cmath>
#include <map>
#include <vector>

namespace ffgui {

namespace {

struct KeyInfo {
  const char* key;
  const char* label;
  const char* unit;  // "L" = length unit, "1/L", "F" = force; empty = none
};

const std::vector<KeyInfo> kSolveKeys = {
    {"method", "method", ""},
    {"converged", "converged", ""},
    {"message", "message", ""},
    {"H", "H", "1/L"},
    {"stress_scale", "stress scale", ""},
    {"iterations", "iterations", ""},
    {"flips", "flips", ""},
    {"ipopt_status", "Ipopt status", ""},
    {"tension_edges", "tension edges", ""},
    {"equilibrium_residual", "equilibrium residual", ""},
    {"capacity_residual", "capacity residual", ""},
    {"min_dual_length", "min dual length", "L"},
    {"total_load", "total load", "F"},
    {"total_reaction", "total reaction", "F"},
    {"max_height", "max height", "L"},
};

// The packing report's figures first (ff::packingReport), then its settings.
const std::vector<KeyInfo> kPackingKeys = {
    {"converged", "converged", ""},
    {"message", "message", ""},
    {"tangency_max", "tangency max", ""},
    {"tangency_rms", "tangency rms", ""},
    {"tolerance", "tolerance", ""},
    {"hausdorff", "hausdorff", "L"},
    {"min_angle_deg", "min angle", "deg"},
    {"folded_faces", "folded faces", ""},
    {"iterations", "iterations", ""},
    {"evaluations", "evaluations", ""},
    {"seconds", "seconds", "s"},
};

QString unitText(const char* unit, const QString& L) {
  const QString u(unit);
  if (u == "L") return L;
  if (u == "1/L") return "1/" + L;
  if (u == "F") return "kN";
  if (u == "s" || u == "deg") return u;
  return {};
}

QString labelFor(const std::string& key) {
  QString s = QString::fromStdString(key);
  s.replace('_', ' ');
  return s;
}

}  // namespace

ResultsPanel::ResultsPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  header_ = new QLabel(tr("No result yet: press Solve."), this);
  header_->setObjectName("result_header");
  header_->setWordWrap(true);
  layout->addWidget(header_);
  fit_header_ = new QLabel(this);
  fit_header_->setObjectName("fit_header");
  fit_header_->setVisible(false);
  layout->addWidget(fit_header_);
  fit_form_ = new QFormLayout;
  fit_form_->setLabelAlignment(Qt::AlignRight);
  layout->addLayout(fit_form_);
  form_ = new QFormLayout;
  form_->setLabelAlignment(Qt::AlignRight);
  layout->addLayout(form_);
  free_edges_header_ = new QLabel(this);
  free_edges_header_->setObjectName("free_edges_header");
  free_edges_header_->setVisible(false);
  layout->addWidget(free_edges_header_);
  free_edges_form_ = new QFormLayout;
  free_edges_form_->setLabelAlignment(Qt::AlignRight);
  layout->addLayout(free_edges_form_);
  packing_header_ = new QLabel(this);
  packing_header_->setVisible(false);
  layout->addWidget(packing_header_);
  packing_form_ = new QFormLayout;
  packing_form_->setLabelAlignment(Qt::AlignRight);
  layout->addLayout(packing_form_);
  layout->addStretch(1);
}

QString ResultsPanel::formatReportValue(const nlohmann::json& v) {
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number_integer() || v.is_number_unsigned()) return QString::number(v.get<long long>());
  if (v.is_number_float()) {
    const double x = v.get<double>();
    const double a = std::abs(x);
    if (a != 0 && (a < 1e-3 || a >= 1e6)) return QString::number(x, 'e', 3);
    return QString::number(x, 'g', 4);
  }
  if (v.is_string()) return QString::fromStdString(v.get<std::string>());
  if (v.is_null()) return "-";
  return QString::fromStdString(v.dump());
}

void ResultsPanel::clear() {
  while (form_->rowCount() > 0) form_->removeRow(0);
  while (fit_form_->rowCount() > 0) fit_form_->removeRow(0);
  fit_header_->setVisible(false);
  while (free_edges_form_->rowCount() > 0) free_edges_form_->removeRow(0);
  free_edges_header_->setVisible(false);
  while (packing_form_->rowCount() > 0) packing_form_->removeRow(0);
  packing_header_->setVisible(false);
  header_->setText(tr("No result yet: press Solve."));
}

void ResultsPanel::fill(QFormLayout* form, const nlohmann::json& report, const QString& prefix, const QString& L) {
  while (form->rowCount() > 0) form->removeRow(0);
  std::map<std::string, bool> shown;
  auto add = [&](const std::string& key, const QString& label, const QString& unit, const nlohmann::json& value) {
    auto* l = new QLabel(formatReportValue(value) + (unit.isEmpty() ? QString() : " " + unit), this);
    l->setObjectName(prefix + QString::fromStdString(key));
    l->setTextInteractionFlags(Qt::TextSelectableByMouse);
    l->setWordWrap(true);
    form->addRow(label, l);
    shown[key] = true;
  };
  const bool solve = prefix == "result_";
  for (const KeyInfo& k : solve ? kSolveKeys : kPackingKeys)
    if (report.contains(k.key)) add(k.key, tr(k.label), unitText(k.unit, L), report[k.key]);
  for (auto it = report.begin(); it != report.end(); ++it) {
    if (shown.count(it.key()) || (solve && it.key() == "fit")) continue;  // "fit": its own block
    if (it.value().is_object()) {
      for (auto jt = it.value().begin(); jt != it.value().end(); ++jt)
        if (!jt.value().is_structured())
          add(it.key() + "_" + jt.key(), labelFor(it.key() + " " + jt.key()),
              it.key() == "seconds" ? "s" : QString(), jt.value());
    } else if (!it.value().is_array()) {
      add(it.key(), labelFor(it.key()), QString(), it.value());
    }
  }
}

void ResultsPanel::fillFit(const nlohmann::json& fit, const QString& L) {
  while (fit_form_->rowCount() > 0) fit_form_->removeRow(0);
  fit_header_->setVisible(fit.is_object());
  if (!fit.is_object()) return;
  fit_header_->setText(tr("<b>Fit to the target</b> (%1)").arg(QString::fromStdString(fit.value("target", std::string()))));
  const nlohmann::json deviation = fit.value("deviation", nlohmann::json::object());
  auto add = [&](const QString& key, const QString& label, const nlohmann::json& value, const QString& unit) {
    auto* l = new QLabel(formatReportValue(value) + (unit.isEmpty() ? QString() : " " + unit), this);
    l->setObjectName("fit_" + key);
    l->setTextInteractionFlags(Qt::TextSelectableByMouse);
    l->setWordWrap(true);
    fit_form_->addRow(label, l);
  };
  const nlohmann::json none;
  add("deviation_max", tr("deviation max"), deviation.value("max", none), L);
  add("deviation_rms", tr("deviation RMS"), deviation.value("rms", none), L);
  add("deviation_max_relative", tr("max / diameter"), deviation.value("max_relative", none), {});
  add("deviation_rms_relative", tr("RMS / diameter"), deviation.value("rms_relative", none), {});
  add("diameter", tr("plan diameter"), fit.value("diameter", none), L);
  add("target_self_supporting", tr("target self-supporting"), fit.value("target_self_supporting", none), {});
  add("target_residual", tr("target residual"), fit.value("target_residual", none), {});
  add("refined_kept", tr("refined step kept"), fit.value("refined_kept", none), {});
  add("refine_method", tr("refinement"), fit.value("refine_method", none), {});
  add("refine_converged", tr("refinement converged"), fit.value("refine_converged", none), {});
  add("refine_status", tr("Ipopt status"), fit.value("refine_status", none), {});
  add("iterations", tr("iterations"), fit.value("iterations", none), {});
  add("seconds", tr("fit time"), fit.value("seconds", none), "s");
}

void ResultsPanel::fillFreeEdges(const nlohmann::json& free_edges, const std::vector<int>& chain_tension) {
  while (free_edges_form_->rowCount() > 0) free_edges_form_->removeRow(0);
  const bool any = free_edges.is_array() && !free_edges.empty();
  free_edges_header_->setVisible(any);
  if (!any) return;
  free_edges_header_->setText(tr("<b>Free edges</b> (%1 chains)").arg(free_edges.size()));
  auto add = [&](int c, const char* key, const QString& label, const QString& text) {
    auto* l = new QLabel(text, this);
    l->setObjectName(QString("free_edge_%1_%2").arg(c).arg(key));
    l->setTextInteractionFlags(Qt::TextSelectableByMouse);
    l->setWordWrap(true);  // as the other values: the scroll area then scrolls instead of squeezing rows
    free_edges_form_->addRow(label, l);
  };
  for (int c = 0; c < static_cast<int>(free_edges.size()); ++c) {
    const nlohmann::json& chain = free_edges[c];
    const nlohmann::json supports = chain.value("supports", nlohmann::json());
    const QString ends = supports.is_array() && supports.size() == 2
                             ? tr("%1 – %2").arg(supports[0].get<int>()).arg(supports[1].get<int>())
                             : tr("closed opening");
    add(c, "supports", tr("<b>chain %1</b> supports").arg(c + 1), ends);
    add(c, "vertices", tr("vertices"), formatReportValue(chain.value("vertices", nlohmann::json())));
    add(c, "sag", tr("sag"), chain.contains("sag") ? formatReportValue(chain["sag"]) + tr(" × chord") : "-");
    add(c, "max_axial_force", tr("largest force"), formatReportValue(chain.value("max_axial_force", nlohmann::json())) + " kN");
    add(c, "min_axial_force", tr("smallest force"), formatReportValue(chain.value("min_axial_force", nlohmann::json())) + " kN");
    const int tension = c < static_cast<int>(chain_tension.size()) ? chain_tension[c] : 0;
    if (tension > 0) add(c, "tension_edges", tr("tension edges"), QString::number(tension));
  }
}

void ResultsPanel::setReport(const nlohmann::json& report, const QString& length_unit, bool out_of_date,
                             const std::vector<int>& chain_tension) {
  const bool converged = report.value("converged", true);
  QString text = converged ? tr("<b>Shell in equilibrium.</b>") : tr("<b style='color:#b00'>Not converged.</b>");
  if (out_of_date) text += tr("<br><span style='color:#a50'>The project changed since this solve.</span>");
  header_->setText(text);
  fillFit(report.value("fit", nlohmann::json()), length_unit);
  fill(form_, report, "result_", length_unit);
  fillFreeEdges(report.value("free_edges", nlohmann::json::array()), chain_tension);
}

void ResultsPanel::setPackingReport(const nlohmann::json& report, const QString& length_unit) {
  packing_header_->setText(tr("<b>Sphere packing</b>"));
  packing_header_->setVisible(true);
  fill(packing_form_, report, "packing_", length_unit);
}

}  // namespace ffgui
