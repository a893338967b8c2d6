#include "gui/blocks_dialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QPushButton>

namespace ffgui {

BlocksDialog::BlocksDialog(const ff::BlockOptions& options, bool has_packing, const QString& unit,
                           const QString& suggested_folder, QWidget* parent)
    : QDialog(parent) {
  const bool exporting = !suggested_folder.isEmpty();
  setWindowTitle(exporting ? tr("Export blocks") : tr("Blocks (voussoirs)"));
  setObjectName("blocks_dialog");
  auto* form = new QFormLayout(this);
  if (exporting) {
    folder_ = new QLineEdit(suggested_folder, this);
    folder_->setObjectName("blocks_folder");
    folder_->setMinimumWidth(380);
    auto* browse = new QPushButton(tr("Browse..."), this);
    auto* row = new QHBoxLayout;
    row->addWidget(folder_, 1);
    row->addWidget(browse);
    form->addRow(tr("Folder"), row);
    connect(browse, &QPushButton::clicked, this, [this] {
      const QString d = QFileDialog::getExistingDirectory(this, windowTitle(), folder_->text());
      if (!d.isEmpty()) folder_->setText(d);
    });
  }
  thickness_ = new QDoubleSpinBox(this);
  thickness_->setObjectName("blocks_thickness");
  thickness_->setDecimals(4);
  thickness_->setRange(1e-4, 1e6);
  thickness_->setValue(options.thickness > 0 ? options.thickness : 0.1);
  thickness_->setSuffix(" " + unit);
  thickness_->setToolTip(tr("The shell is the blocks' middle surface: ± half of this along the vertex normals."));
  form->addRow(tr("Thickness"), thickness_);
  cells_ = new QComboBox(this);
  cells_->setObjectName("blocks_cells");
  cells_->addItem(tr("force diagram (dual cells)"), "dual");
  cells_->addItem(tr("packing (incircle-tangent cells)"), "packing");
  if (!has_packing) cells_->setItemData(1, 0, Qt::UserRole - 1);  // disabled without a packing
  cells_->setCurrentIndex(options.cells == ff::BlockCells::Packing && has_packing ? 1 : 0);
  form->addRow(tr("Cells"), cells_);
  friction_ = new QDoubleSpinBox(this);
  friction_->setObjectName("blocks_friction");
  friction_->setRange(0.5, 89.5);
  friction_->setValue(options.friction_deg);
  friction_->setSuffix(" °");
  friction_->setToolTip(tr("Joints whose angle to their member exceeds this can slide."));
  form->addRow(tr("Friction angle"), friction_);
  density_ = new QDoubleSpinBox(this);
  density_->setObjectName("blocks_density");
  density_->setDecimals(3);
  density_->setRange(1e-6, 1e9);
  density_->setValue(options.density);
  density_->setToolTip(tr("Mass per unit volume, for the mass column of blocks.csv."));
  if (exporting) form->addRow(tr("Density"), density_);
  else density_->hide();
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  buttons->button(QDialogButtonBox::Ok)->setText(exporting ? tr("Export") : tr("Show"));
  form->addRow(buttons);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
}

ff::BlockOptions BlocksDialog::options() const {
  ff::BlockOptions o;
  o.thickness = thickness_->value();
  o.cells = ff::parseBlockCells(cells_->currentData().toString().toStdString());
  o.friction_deg = friction_->value();
  o.density = density_->value();
  return o;
}

QString BlocksDialog::folder() const { return folder_ ? folder_->text() : QString(); }

}  // namespace ffgui
