#include "gui/export_dialog.h"

#include <QCheckBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QPushButton>

namespace ffgui {

ExportDialog::ExportDialog(const QString& format, const QString& suggested_file, const QString& unit,
                           bool has_spheres, QWidget* parent)
    : QDialog(parent), format_(format) {
  setWindowTitle(tr("Export %1").arg(format.toUpper()));
  setObjectName("export_dialog");
  auto* form = new QFormLayout(this);
  file_ = new QLineEdit(suggested_file, this);
  file_->setObjectName("export_file");
  file_->setMinimumWidth(380);
  auto* browse = new QPushButton(tr("Browse..."), this);
  auto* row = new QHBoxLayout;
  row->addWidget(file_, 1);
  row->addWidget(browse);
  form->addRow(tr("File"), row);
  connect(browse, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, windowTitle(), file_->text(),
                                                   tr("%1 files (*.%2)").arg(format_.toUpper(), format_));
    if (!f.isEmpty()) file_->setText(f);
  });
  const bool solid_format = format == "step" || format == "iges";
  thickness_ = new QDoubleSpinBox(this);
  thickness_->setObjectName("export_thickness");
  thickness_->setDecimals(4);
  thickness_->setRange(0, 1e6);
  thickness_->setSuffix(" " + unit);
  thickness_->setSpecialValueText(tr("none (surface)"));
  thickness_->setToolTip(tr("> 0: a closed solid of this thickness, the shell being its middle surface."));
  if (solid_format) form->addRow(tr("Thickness"), thickness_);
  else thickness_->hide();
  spheres_ = new QCheckBox(tr("include the packing's spheres"), this);
  spheres_->setEnabled(has_spheres);
  spheres_->setChecked(has_spheres);
  if (solid_format || format == "dxf") form->addRow(spheres_);
  else spheres_->hide();
  members_ = new QCheckBox(tr("members as lines (layer MEMBERS)"), this);
  members_->setChecked(true);
  if (format == "dxf") form->addRow(members_);
  else members_->hide();
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  buttons->button(QDialogButtonBox::Ok)->setText(tr("Export"));
  form->addRow(buttons);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
}

QString ExportDialog::file() const { return file_->text(); }
void ExportDialog::setFile(const QString& file) { file_->setText(file); }
double ExportDialog::thickness() const { return !thickness_->isHidden() ? thickness_->value() : 0.0; }
void ExportDialog::setThickness(double t) { thickness_->setValue(t); }
bool ExportDialog::spheres() const { return !spheres_->isHidden() && spheres_->isEnabled() && spheres_->isChecked(); }
bool ExportDialog::members() const { return !members_->isHidden() && members_->isChecked(); }

}  // namespace ffgui
