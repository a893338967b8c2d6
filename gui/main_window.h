#pragma once
// The main window of formfind-gui: menus (File with recent files and the fit target, Edit with
// undo/redo, View, Solve with Fit and whether it fits the support heights too, Export), the plan view and the 3D shell view side by side, the
// parameters panel on the left and the results panel on the right, the status bar.
// Solve and Fit pressed while a plan edit is being rebuilt (plan_editor.h) run once the new plan
// is committed, and not at all when the edit is refused (solveFinished / fitFinished false).
// Live update (Solve > Live update, on by default; live_update.h): once a result is shown, moving
// H, the rise, the load brush or clicking a support re-solves on the solve thread (live_solver.h)
// and the views and the results panel follow each finished solve, nothing written; the last good
// shell stays until the next is ready, and a live solve that fails or does not converge leaves it
// with the reason in the status bar, which otherwise shows the rate. On release one final solve
// writes the result folder as Solve does (liveSolveFinished). Export, packing and blocks need a
// written result: during a drag they wait for the final solve. A Solve or fit drops the waiting
// live request, and live results older than the shown result are not shown.
//
// Script mode (command line --run/--screenshot/--quit): errors go to stderr and the exit code
// instead of message boxes, and nothing asks a question.
#include <QMainWindow>
#include <QTemporaryDir>

#include <memory>

#include "gui/solve_outcome.h"
#include "gui/solve_runner.h"

class QAction;
class QActionGroup;
class QLabel;
class QMenu;
class QSplitter;
class QUndoStack;

namespace ffgui {

class BackgroundJob;
class BlocksController;
class LiveUpdate;
class ParametersPanel;
class PlanEditor;
class PlanView;
class ProjectDocument;
class ResultsPanel;
class ShellView;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  ProjectDocument* document() const { return doc_; }
  QUndoStack* undoStack() const { return undo_; }
  PlanView* planView() const { return plan_; }
  ShellView* shellView() const { return shell_; }
  ResultsPanel* resultsPanel() const { return results_; }
  ParametersPanel* parametersPanel() const { return params_; }
  BackgroundJob* job() const { return job_; }
  BlocksController* blocks() const { return blocks_; }
  PlanEditor* planEditor() const { return editor_; }
  LiveUpdate* liveUpdate() const { return live_; }
  SolveOutcomePtr outcome() const { return outcome_; }
  // The export action of a format name ("step", "iges", "dxf", "obj", "ply", "stl", "csv").
  QAction* exportAction(const QString& format) const;
  QAction* solveAction() const { return solve_action_; }
  QAction* packAction() const { return pack_action_; }
  QAction* fitAction() const { return fit_action_; }
  QAction* fitSupportHeightsAction() const { return fit_supports_action_; }
  QAction* liveAction() const { return live_action_; }

  void setScriptMode(bool on) { script_mode_ = on; }
  // "both" (default), "plan" or "shell": which views the central area shows.
  void setViewLayout(const QString& layout);

  // Returns false (after showing/printing the message) on failure.
  bool openProject(const QString& path);
  bool saveProjectAs(const QString& path);
  // Export the current result to `file` in the format its extension implies.
  bool exportTo(const QString& format, const QString& file, double thickness, bool spheres, bool members);
  // Folder of the latest result (empty before the first solve).
  QString resultFolder() const;
  // Sets the fit target (one undo step) to a mesh (OBJ/OFF/PLY/STL), a height-field PNG (heights
  // min + (max - min) * grey) or a CSV of heights per vertex ("id,z"), chosen by the extension.
  bool loadTarget(const QString& file, double min = 0, double max = 1);

 public slots:
  void solve();
  // The self-supporting shell nearest to the project's target (fit_runner.h), off the GUI thread.
  void fit();
  void cancelJob();
  void runPacking();
  // Edit > Supports at the corners only (also the panel's button): one undo step.
  void cornersOnly();

 signals:
  void solveFinished(bool ok, const QString& message);
  void fitFinished(bool ok, const QString& message);
  void packingFinished(bool ok, const QString& message);
  // The final (written) solve of a live update ended (ok false when it threw: the message); not
  // emitted for a final dropped by a new document or plan (LiveSolver::resetSession).
  void liveSolveFinished(bool ok, const QString& message);

 protected:
  void closeEvent(QCloseEvent*) override;

 private:
  void buildMenus();  // the menus below and the tool bar
  void buildFileMenu();
  void buildEditMenu();
  void buildViewMenu();
  void buildSolveMenu();
  void buildHelpMenu();
  // While a job runs: Solve and Sphere packing disabled, Cancel enabled (and the panel's buttons);
  // afterwards the reverse, Sphere packing only with a result to pack.
  void setBusy(bool busy);
  void showError(const QString& title, const QString& message);
  bool maybeSave();
  void updateTitle();
  void updateRecentMenu();
  void addRecent(const QString& path);
  void newFromPlan();
  void newFromOutline();
  void openDialog();
  bool save();
  bool saveAsDialog();
  void saveResultFolderDialog();
  void exportDialog(const QString& format);
  void loadTargetDialog();
  // True (and `what`, "solve" or "fit", noted to run later) while the plan editor is busy.
  bool deferWhilePlanRebuilds(const QString& what);
  void finishedSignal(const QString& job, bool ok, const QString& message);
  void jobSucceeded();
  void resultSucceeded(bool fitted);
  // Shows a written solve's or fit's outcome with its status lines; returns the report's message.
  QString showResult(SolveOutcomePtr outcome, bool fitted, double seconds);
  void liveFinished(bool final, bool ok);
  bool liveAllowed() const;
  bool newerThanShown(const SolveOutcome& outcome) const;
  // True with a written result; else shows "Solve first" under `title` and returns false.
  bool requireWrittenResult(const QString& title, const QString& what);
  QString newResultDir(const QString& kind);
  void jobFailed(const QString& message);
  void jobCancelled();
  void jobProgress(const QString& stage, int iteration, double error);
  void setOutcome(SolveOutcomePtr outcome);
  void refreshResultsPanel();

  ProjectDocument* doc_;
  QUndoStack* undo_;
  PlanView* plan_;
  ShellView* shell_;
  QSplitter* splitter_;
  ParametersPanel* params_;
  ResultsPanel* results_;
  BackgroundJob* job_;
  BlocksController* blocks_;
  PlanEditor* editor_;
  LiveUpdate* live_;
  QLabel* status_label_;
  QMenu* recent_menu_ = nullptr;
  QMenu* export_menu_ = nullptr;
  QAction* undo_action_ = nullptr;
  QAction* redo_action_ = nullptr;
  QAction* solve_action_ = nullptr;
  QAction* fit_supports_action_ = nullptr;  // checked: "fit": {"supports": "free_heights"}
  QAction* cancel_action_ = nullptr;
  QAction* corners_action_ = nullptr;
  QAction* pack_action_ = nullptr;
  QAction* fit_action_ = nullptr;
  QAction* live_action_ = nullptr;
  QAction* height_colour_action_ = nullptr;
  QAction* deviation_colour_action_ = nullptr;
  QString after_plan_;  // "solve" or "fit" waiting for the plan editor, or empty
  std::vector<std::pair<QString, QAction*>> export_actions_;
  SolveOutcomePtr outcome_;
  std::unique_ptr<QTemporaryDir> temp_dir_;
  int solve_count_ = 0;
  bool script_mode_ = false;
  nlohmann::json packing_report_;
};

}  // namespace ffgui
