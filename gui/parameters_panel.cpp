#include "gui/parameters_panel.h"

#include <QButtonGroup>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QRadioButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QUndoStack>
#include <QVBoxLayout>

#include <cmath>

#include "gui/colour_map.h"
#include "gui/edit_commands.h"
#include "gui/plan_editor.h"
#include "gui/plan_view.h"
#include "gui/project_document.h"

namespace ffgui {

ParametersPanel::ParametersPanel(ProjectDocument* doc, QUndoStack* undo, PlanEditor* editor, PlanView* plan,
                                 QWidget* parent)
    : QWidget(parent), doc_(doc), undo_(undo), editor_(editor), plan_(plan) {
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(buildShellGroup());
  connectShellGroup();
  layout->addWidget(buildToolsGroup());
  summary_ = new QLabel(this);
  summary_->setObjectName("plan_summary");
  summary_->setWordWrap(true);
  layout->addWidget(summary_);
  layout->addWidget(buildSolveGroup());
  layout->addStretch(1);
  connect(solve_, &QPushButton::clicked, this, &ParametersPanel::solveRequested);
  connect(cancel_, &QPushButton::clicked, this, &ParametersPanel::cancelRequested);
  connect(doc_, &ProjectDocument::reset, this, &ParametersPanel::refresh);
  connect(doc_, &ProjectDocument::parametersChanged, this, &ParametersPanel::refresh);
  connect(doc_, &ProjectDocument::supportsChanged, this, &ParametersPanel::refresh);
  connect(doc_, &ProjectDocument::loadsChanged, this, &ParametersPanel::refresh);
  connect(editor_, &PlanEditor::refused, this, &ParametersPanel::refresh);  // back to the document's values
  refresh();
}

QGroupBox* ParametersPanel::buildShellGroup() {
  auto* shell = new QGroupBox(tr("Shell"), this);
  auto* form = new QFormLayout(shell);
  h_auto_ = new QRadioButton(tr("auto"), shell);
  h_custom_ = new QRadioButton(tr("× auto"), shell);
  h_factor_ = new QDoubleSpinBox(shell);
  h_factor_->setObjectName("h_factor");
  h_factor_->setDecimals(4);
  h_factor_->setRange(0.5, 3.0);
  h_factor_->setSingleStep(0.001);
  h_factor_->setValue(1.0);
  h_factor_->setToolTip(tr("H relative to its automatic value. H is a fine adjustment: slightly above 1 shrinks the "
                           "free vertices' dual cells and gives the supports the rest; far from 1 the weights grow "
                           "and the solve may be refused."));
  auto* hrow = new QHBoxLayout;
  hrow->addWidget(h_auto_);
  hrow->addWidget(h_custom_);
  hrow->addWidget(h_factor_, 1);
  form->addRow(tr("H"), hrow);
  h_slider_ = new QSlider(Qt::Horizontal, shell);
  h_slider_->setObjectName("h_slider");
  h_slider_->setRange(qRound(h_factor_->minimum() * 1000), qRound(h_factor_->maximum() * 1000));
  h_slider_->setPageStep(10);
  h_slider_->setValue(1000);
  h_slider_->setToolTip(tr("Drag to change H × auto in steps of 0.001: the shell follows while you drag."));
  form->addRow(QString(), h_slider_);
  h_auto_label_ = new QLabel(shell);
  h_value_label_ = new QLabel(shell);
  h_value_label_->setObjectName("h_value");
  form->addRow(tr("auto H"), h_auto_label_);
  form->addRow(tr("H used"), h_value_label_);
  rise_on_ = new QCheckBox(tr("target"), shell);
  rise_ = new QDoubleSpinBox(shell);
  rise_->setDecimals(4);
  rise_->setRange(1e-4, 1e6);
  rise_->setValue(1.0);
  auto* rrow = new QHBoxLayout;
  rrow->addWidget(rise_on_);
  rrow->addWidget(rise_, 1);
  form->addRow(tr("Rise"), rrow);
  method_ = new QComboBox(shell);
  method_->setObjectName("method");
  method_->addItem("newton", static_cast<int>(ff::CompressionMethod::Newton));
  method_->addItem("ipopt", static_cast<int>(ff::CompressionMethod::Ipopt));
  method_->addItem("flips", static_cast<int>(ff::CompressionMethod::Flips));
  form->addRow(tr("Method"), method_);
  sag_on_ = new QCheckBox(tr("arch"), shell);
  sag_on_->setObjectName("sag_on");
  sag_ = new QDoubleSpinBox(shell);
  sag_->setObjectName("sag");
  sag_->setDecimals(3);
  sag_->setRange(0.001, 0.499);
  sag_->setSingleStep(0.01);
  sag_->setValue(0.1);
  sag_->setSuffix(tr(" × chord"));
  sag_->setKeyboardTracking(false);
  sag_->setToolTip(tr("Each free edge between two supports arches inward by this fraction of its chord "
                      "(\"free_edges\": {\"sag\": s}, 0 < s < 0.5); a straight free edge cannot carry itself."));
  auto* srow = new QHBoxLayout;
  srow->addWidget(sag_on_);
  srow->addWidget(sag_, 1);
  form->addRow(tr("Free edges"), srow);
  method_help_ = new QLabel(shell);
  method_help_->setWordWrap(true);
  method_help_->setStyleSheet("color: #555;");
  form->addRow(method_help_);
  return shell;

}

void ParametersPanel::connectShellGroup() {
  connect(h_auto_, &QRadioButton::toggled, this, [this](bool on) {
    if (updating_ || !on) return;
    undo_->push(SetParameterCommand::setH(doc_, std::nullopt));
    emit liveRelease();
  });
  connect(h_custom_, &QRadioButton::toggled, this, [this](bool on) {
    if (updating_ || !on) return;
    pushH();
    emit liveRelease();
  });
  connect(h_factor_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] {
    if (updating_) return;
    if (!h_custom_->isChecked()) {
      updating_ = true;
      h_custom_->setChecked(true);
      updating_ = false;
    }
    pushH();
    const QSignalBlocker block(h_slider_);
    h_slider_->setValue(qRound(h_factor_->value() * 1000));
    emit liveEdit(h_slider_->isSliderDown());
  });
  connect(h_factor_, &QDoubleSpinBox::editingFinished, this, &ParametersPanel::liveRelease);
  connect(h_slider_, &QSlider::valueChanged, this, [this](int value) {
    if (!updating_) h_factor_->setValue(value / 1000.0);  // pushes H, as typing it does
  });
  connect(h_slider_, &QSlider::sliderReleased, this, &ParametersPanel::liveRelease);
  connect(rise_on_, &QCheckBox::toggled, this, [this] {
    if (updating_) return;
    pushRise();
    emit liveRelease();
  });
  connect(rise_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] {
    if (updating_) return;
    if (!rise_on_->isChecked()) {
      updating_ = true;
      rise_on_->setChecked(true);
      updating_ = false;
    }
    pushRise();
    emit liveEdit(false);
  });
  connect(rise_, &QDoubleSpinBox::editingFinished, this, &ParametersPanel::liveRelease);
  connect(sag_on_, &QCheckBox::toggled, this, [this] {
    if (!updating_) pushSag();
  });
  connect(sag_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] {
    if (updating_) return;
    if (!sag_on_->isChecked()) {
      updating_ = true;
      sag_on_->setChecked(true);
      updating_ = false;
    }
    pushSag();
  });
  connect(method_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
    if (updating_) return;
    undo_->push(SetParameterCommand::setMethod(doc_, static_cast<ff::CompressionMethod>(method_->currentData().toInt())));
  });
}

QGroupBox* ParametersPanel::buildToolsGroup() {
  auto* tools = new QGroupBox(tr("Edit the plan"), this);
  auto* tform = new QFormLayout(tools);
  tools_ = new QButtonGroup(this);
  const char* names[4] = {QT_TR_NOOP("Navigate"), QT_TR_NOOP("Supports"), QT_TR_NOOP("Load brush"),
                          QT_TR_NOOP("Point load")};
  auto* tgrid = new QHBoxLayout;
  for (int k = 0; k < 4; ++k) {
    auto* b = new QPushButton(tr(names[k]), tools);
    b->setCheckable(true);
    b->setObjectName(QString("tool_%1").arg(k));
    tools_->addButton(b, k);
    tgrid->addWidget(b);
  }
  tools_->button(0)->setChecked(true);
  tform->addRow(tgrid);
  corners_only_ = new QPushButton(tr("Corners only"), tools);
  corners_only_->setObjectName("corners_only");
  corners_only_->setToolTip(tr("Support the plan at its corners only (where the boundary turns by more than 30°): "
                               "every other boundary vertex becomes free."));
  tform->addRow(tr("Supports"), corners_only_);
  connect(corners_only_, &QPushButton::clicked, this, &ParametersPanel::cornersOnlyRequested);
  connect(tools_, &QButtonGroup::idClicked, this, [this](int id) { plan_->setTool(static_cast<PlanView::Tool>(id)); });
  brush_radius_ = new QDoubleSpinBox(tools);
  brush_radius_->setDecimals(3);
  brush_radius_->setRange(1e-6, 1e6);
  brush_strength_ = new QDoubleSpinBox(tools);
  brush_strength_->setDecimals(3);
  brush_strength_->setRange(0.001, 1e6);
  brush_strength_->setValue(0.2);
  brush_strength_->setToolTip(tr("Load intensity added at the brush centre per dab (Shift+drag removes)."));
  point_load_ = new QDoubleSpinBox(tools);
  point_load_->setDecimals(3);
  point_load_->setRange(0.001, 1e9);
  point_load_->setValue(10);
  point_load_->setSuffix(" kN");
  point_load_->setToolTip(tr("Added to the clicked vertex (Shift+click removes its point loads)."));
  tform->addRow(tr("Brush radius"), brush_radius_);
  tform->addRow(tr("Brush strength"), brush_strength_);
  tform->addRow(tr("Point load"), point_load_);
  connect(brush_radius_, qOverload<double>(&QDoubleSpinBox::valueChanged), plan_, &PlanView::setBrushRadius);
  connect(brush_strength_, qOverload<double>(&QDoubleSpinBox::valueChanged), plan_, &PlanView::setBrushStrength);
  connect(point_load_, qOverload<double>(&QDoubleSpinBox::valueChanged), plan_, &PlanView::setPointLoadValue);
  auto* hint = new QLabel(tr("Wheel: zoom · right drag: pan · F or double click: fit"), tools);
  hint->setStyleSheet("color: #555;");
  tform->addRow(hint);
  return tools;

}

QGroupBox* ParametersPanel::buildSolveGroup() {
  auto* solve = new QGroupBox(tr("Solve"), this);
  auto* sl = new QVBoxLayout(solve);
  auto* brow = new QHBoxLayout;
  solve_ = new QPushButton(tr("Solve"), solve);
  solve_->setObjectName("solve");
  solve_->setDefault(true);
  cancel_ = new QPushButton(tr("Cancel"), solve);
  cancel_->setObjectName("cancel");
  cancel_->setEnabled(false);
  brow->addWidget(solve_, 1);
  brow->addWidget(cancel_);
  sl->addLayout(brow);
  progress_ = new QProgressBar(solve);
  progress_->setRange(0, 1);
  progress_->setValue(0);
  progress_->setTextVisible(false);
  sl->addWidget(progress_);
  progress_label_ = new QLabel(tr("Ready."), solve);
  progress_label_->setWordWrap(true);
  sl->addWidget(progress_label_);
  return solve;
}

void ParametersPanel::pushH() {
  const double a = doc_->autoH();
  if (!(a > 0)) return;
  undo_->push(SetParameterCommand::setH(doc_, h_factor_->value() * a));
}

void ParametersPanel::pushRise() {
  undo_->push(SetParameterCommand::setRise(doc_, rise_on_->isChecked() ? std::optional<double>(rise_->value())
                                                                        : std::nullopt));
}

void ParametersPanel::pushSag() {
  const std::optional<double> sag = sag_on_->isChecked() ? std::optional<double>(sag_->value()) : std::nullopt;
  editor_->setSag(sag);
}

void ParametersPanel::refresh() {
  updating_ = true;
  const bool have = doc_->hasPlan();
  setEnabled(true);
  const QString unit = doc_->lengthUnit();
  const double a = have ? doc_->autoH() : 0.0;
  h_auto_label_->setText(have ? tr("%1 1/%2").arg(formatNumber(a, 5), unit) : "-");
  const std::optional<double> H = doc_->H();
  h_auto_->setChecked(!H);
  h_custom_->setChecked(H.has_value());
  if (H && a > 0) h_factor_->setValue(*H / a);
  else if (!H) h_factor_->setValue(1.0);
  h_slider_->setValue(qRound(h_factor_->value() * 1000));
  const double used = H ? *H : a;
  h_value_label_->setText(have ? tr("%1 1/%2%3").arg(formatNumber(used, 5), unit,
                                                     H && a > 0 ? tr("  (%1 × auto)").arg(*H / a, 0, 'f', 4) : tr("  (auto)"))
                               : "-");
  rise_->setSuffix(" " + unit);
  rise_on_->setChecked(doc_->rise().has_value());
  if (doc_->rise()) rise_->setValue(*doc_->rise());
  method_->setCurrentIndex(method_->findData(static_cast<int>(doc_->method())));
  sag_on_->setChecked(doc_->sag().has_value());
  if (doc_->sag()) sag_->setValue(*doc_->sag());
  switch (doc_->method()) {
    case ff::CompressionMethod::Newton:
      method_help_->setText(tr("Newton on the capacity energy; negative dual lengths become tension members."));
      break;
    case ff::CompressionMethod::Ipopt:
      method_help_->setText(tr("Ipopt with l* ≥ 0 on every edge: compression only."));
      break;
    case ff::CompressionMethod::Flips:
      method_help_->setText(tr("Newton alternating with flips of negative dual edges: compression only."));
      break;
  }
  brush_radius_->setSuffix(" " + unit);
  brush_strength_->setSuffix(" kN/" + unit + QStringLiteral("²"));
  if (have && std::abs(brush_radius_->value() - plan_->brushRadius()) > 1e-12) brush_radius_->setValue(plan_->brushRadius());
  if (have) {
    const Eigen::VectorXd loads = doc_->totalLoads();
    summary_->setText(tr("%1 vertices, %2 faces, %3 supports, total load %4 kN, %5 point loads")
                          .arg(doc_->numVertices())
                          .arg(doc_->planFaces().rows())
                          .arg(doc_->supportCount())
                          .arg(formatNumber(loads.sum(), 4))
                          .arg(doc_->pointLoads().size()));
  } else {
    summary_->setText(tr("No project open."));
  }
  solve_->setEnabled(have && !cancel_->isEnabled());
  updating_ = false;
}

void ParametersPanel::setSolving(bool solving) {
  solve_->setEnabled(!solving && doc_->hasPlan());
  cancel_->setEnabled(solving);
  if (solving) {
    progress_->setRange(0, 0);  // busy indicator: the number of Newton steps is not known ahead
    progress_label_->setText(tr("Solving..."));
  } else {
    progress_->setRange(0, 1);
    progress_->setValue(1);
  }
}

void ParametersPanel::setStatusText(const QString& text) { progress_label_->setText(text); }

void ParametersPanel::setProgress(const QString& stage, int iteration, double error) {
  progress_label_->setText(tr("%1: iteration %2, error %3").arg(stage).arg(iteration).arg(formatNumber(error)));
}

}  // namespace ffgui
