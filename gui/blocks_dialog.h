#pragma once
// The dialog of a block cut (ff::BlockOptions, formfinding/export/block_cut.h): thickness, cells
// (dual, or packing when the result has a packing), friction angle, density, and for an export
// the output folder (with a Browse button).
#include <QDialog>

#include "formfinding/export/block_cut.h"

class QComboBox;
class QDoubleSpinBox;
class QLineEdit;

namespace ffgui {

class BlocksDialog : public QDialog {
  Q_OBJECT
 public:
  // An empty suggested_folder makes the dialog one that shows the blocks (no folder field).
  BlocksDialog(const ff::BlockOptions& options, bool has_packing, const QString& length_unit,
               const QString& suggested_folder, QWidget* parent = nullptr);
  ff::BlockOptions options() const;
  QString folder() const;

 private:
  QDoubleSpinBox* thickness_;
  QComboBox* cells_;
  QDoubleSpinBox* friction_;
  QDoubleSpinBox* density_;
  QLineEdit* folder_ = nullptr;
};

}  // namespace ffgui
