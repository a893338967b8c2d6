#pragma once
// The side panel: solve parameters (H as a fine adjustment around its automatic value, target
// rise, method, the free edges' sag, all with units), the edit tools (and "Corners only") of the plan view with their settings, and the
// Solve / Cancel buttons with the progress bar. Parameter edits become undoable commands; the
// panel follows the document (undo, open) through its signals.
// Live update (live_update.h): the H slider (the spin box's range in steps of 0.001), the H spin box
// and the rise emit liveEdit(held) after each edit they push (held while the slider is down) and
// liveRelease() when the slider is released or their editing is finished; the auto/custom H and
// the rise's check box, single steps, emit liveRelease() alone.
#include <QWidget>

class QButtonGroup;
class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QGroupBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QRadioButton;
class QSlider;
class QUndoStack;

namespace ffgui {

class ProjectDocument;
class PlanEditor;
class PlanView;

class ParametersPanel : public QWidget {
  Q_OBJECT
 public:
  ParametersPanel(ProjectDocument* doc, QUndoStack* undo, PlanEditor* editor, PlanView* plan, QWidget* parent = nullptr);

  QPushButton* solveButton() const { return solve_; }
  QPushButton* cancelButton() const { return cancel_; }
  QProgressBar* progressBar() const { return progress_; }
  QDoubleSpinBox* hFactorBox() const { return h_factor_; }
  QSlider* hSlider() const { return h_slider_; }
  QDoubleSpinBox* riseBox() const { return rise_; }

 public slots:
  void refresh();  // reads every value from the document
  void setSolving(bool solving);
  void setProgress(const QString& stage, int iteration, double error);
  void setStatusText(const QString& text);

 signals:
  void solveRequested();
  void cancelRequested();
  void cornersOnlyRequested();
  void liveEdit(bool held);
  void liveRelease();

 private:
  // The three groups of the panel (they set the member widgets below).
  QGroupBox* buildShellGroup();
  void connectShellGroup();  // H, rise and method edits become undo commands
  QGroupBox* buildToolsGroup();
  QGroupBox* buildSolveGroup();
  void pushH();
  void pushRise();
  void pushSag();  // a plan edit (plan_editor.h); a refusal sets the controls back (refresh)

  ProjectDocument* doc_;
  QUndoStack* undo_;
  PlanEditor* editor_;
  PlanView* plan_;
  bool updating_ = false;
  QRadioButton* h_auto_;
  QRadioButton* h_custom_;
  QDoubleSpinBox* h_factor_;
  QSlider* h_slider_;
  QLabel* h_auto_label_;
  QLabel* h_value_label_;
  QCheckBox* rise_on_;
  QDoubleSpinBox* rise_;
  QComboBox* method_;
  QCheckBox* sag_on_;
  QDoubleSpinBox* sag_;
  QPushButton* corners_only_;
  QLabel* method_help_;
  QButtonGroup* tools_;
  QDoubleSpinBox* brush_radius_;
  QDoubleSpinBox* brush_strength_;
  QDoubleSpinBox* point_load_;
  QLabel* summary_;
  QPushButton* solve_;
  QPushButton* cancel_;
  QProgressBar* progress_;
  QLabel* progress_label_;
};

}  // namespace ffgui
