#pragma once
// The export dialog: output file (with a Browse button), and the options the format can carry
// (ff::ExportOptions): thickness for STEP/IGES solids, the packing's spheres for STEP/IGES/DXF,
// members as lines for DXF. Options a format cannot carry are hidden.
#include <QDialog>

class QCheckBox;
class QDoubleSpinBox;
class QLineEdit;

namespace ffgui {

class ExportDialog : public QDialog {
  Q_OBJECT
 public:
  ExportDialog(const QString& format, const QString& suggested_file, const QString& length_unit, bool has_spheres,
               QWidget* parent = nullptr);
  QString file() const;
  void setFile(const QString& file);
  double thickness() const;
  void setThickness(double t);
  bool spheres() const;
  bool members() const;

 private:
  QString format_;
  QLineEdit* file_;
  QDoubleSpinBox* thickness_;
  QCheckBox* spheres_;
  QCheckBox* members_;
};

}  // namespace ffgui
