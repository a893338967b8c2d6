#pragma once
// Live update while a control moves (issue 16, item 1): when the main window asks its solve thread
// (live_solver.h) for a live or a final solve of the document.
//   edit(held): a moving control (the H slider or spin box, the rise, a brush dab) has just changed
//     the document's solve input: a live solve of the document as it is now is requested (the solver
//     keeps at most one waiting). held: a release() follows (a slider held down, a brush stroke);
//     otherwise (a spin box stepped or typed) the control counts as released kSettleMs after its
//     last change.
//   release(): the control was let go (slider released, stroke ended, editing finished, a support
//     clicked): one final solve of the document, written into result_dir() as Solve writes it,
//     unless the shown result (current()) is already a written one of this revision or this
//     revision's final was already requested. While the plan editor rebuilds the plan, the final
//     waits for its idle().
// Nothing is requested while allowed() is false (the caller's rule: live update switched on, a
// result shown, no Solve or fit running). A new document or a changed plan resets the session.
// Failure behaviour: a document that cannot give its solve input (ProjectDocument::problem throws)
// requests nothing and emits message() with the reason.
#include <QObject>
#include <QString>
#include <QTimer>

#include <functional>

#include "gui/solve_outcome.h"

namespace ffgui {

class LiveSolver;
class PlanEditor;
class ProjectDocument;

class LiveUpdate : public QObject {
  Q_OBJECT
 public:
  static constexpr int kSettleMs = 400;

  struct Hooks {
    std::function<bool()> allowed;
    std::function<SolveOutcomePtr()> current;   // the outcome the views show (may be null)
    std::function<QString()> result_dir;         // a new folder for a final solve's files
  };
  LiveUpdate(ProjectDocument* doc, PlanEditor* editor, Hooks hooks, QObject* parent = nullptr);

  LiveSolver* solver() const { return solver_; }
  // The status bar's line while live solves run: the rate (updates/s over the last 2 s), the last
  // update's time on the solve thread (the solve and its outcome), the solve's own, whether it was
  // warm and its factorisations.
  QString rateText() const;

 public slots:
  void edit(bool held);
  void release();
  void stop();  // a Solve or fit takes over: the waiting request and the pending release are dropped

 signals:
  void message(const QString& text);

 private:
  void request(bool final);

  ProjectDocument* doc_;
  PlanEditor* editor_;
  Hooks hooks_;
  LiveSolver* solver_;
  QTimer settle_;
  int final_revision_ = -1;
  bool final_after_plan_ = false;
};

}  // namespace ffgui
