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
  form_ = new QFormLayout;
  form_->setLabelAlignment(Qt::AlignRight);
  layout->addLayout(form_);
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
    if (shown.count(it.key())) continue;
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

void ResultsPanel::setReport(const nlohmann::json& report, const QString& length_unit, bool out_of_date) {
  const bool converged = report.value("converged", true);
  QString text = converged ? tr("<b>Shell in equilibrium.</b>") : tr("<b style='color:#b00'>Not converged.</b>");
  if (out_of_date) text += tr("<br><span style='color:#a50'>The project changed since this solve.</span>");
  header_->setText(text);
  fill(form_, report, "result_", length_unit);
}

void ResultsPanel::setPackingReport(const nlohmann::json& report, const QString& length_unit) {
  packing_header_->setText(tr("<b>Sphere packing</b>"));
  packing_header_->setVisible(true);
  fill(packing_form_, report, "packing_", length_unit);
}

}  // namespace ffgui
