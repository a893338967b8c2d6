#pragma once
// Plan edits that rebuild the plan (issue 14: the free edges' sag, "corners only", a support
// clicked on an arched mesh plan) run off the GUI thread, as the solve does: the document's
// PlanEdit is taken on the GUI thread, ProjectDocument::buildPlan runs on a BackgroundJob, and the
// new plan is committed (ProjectDocument::restore) and pushed as one PlanEditCommand when it is
// ready. Until then the document, and every view, keeps the last plan.
//
// Order: edits run one at a time in the order they were requested; a sag edit that waits replaces
// the waiting sag edit before it (a spin box being stepped is one rebuild). An edit's PlanEdit is
// taken when its turn comes, from the document as it is then. When the document changed while an
// edit was being built (undo, painting), its result is dropped and the edit is built again on top
// of the change; a new project (ProjectDocument::reset) drops the running and waiting edits.
// Failure behaviour: a refused edit (the document's or the library's ff::Error line) emits
// refused(title, message) and leaves the document and the undo stack as they were.
#include <QObject>
#include <QString>

#include <deque>
#include <functional>
#include <optional>

#include "gui/project_document.h"

class QUndoStack;

namespace ffgui {

class BackgroundJob;

class PlanEditor : public QObject {
  Q_OBJECT
 public:
  PlanEditor(ProjectDocument* doc, QUndoStack* undo, QObject* parent = nullptr);

  // The edits (one undo step each once committed). toggleSupport on a plan whose supports do not
  // shape it is applied at once (ToggleSupportCommand), unless an edit is running or waiting: then
  // it is refused, since the clicked vertex belongs to a plan about to be replaced.
  void setSag(std::optional<double> sag);
  void cornersOnly();
  void toggleSupport(int vertex);

  // An edit is being built or waits.
  bool isBusy() const;

 signals:
  void busyChanged(bool busy);
  void refused(const QString& title, const QString& message);
  // The last waiting edit was committed or refused (emitted after committed/refused).
  void idle();
  void committed(const QString& text);

 private:
  struct Request {
    QString text, refusal_title;
    std::function<ProjectDocument::PlanEdit()> prepare;  // throws ff::Error when refused at once
    bool is_sag = false;
  };
  void enqueue(Request request);
  void startNext();
  void jobSucceeded();
  void jobFailed(const QString& message);
  void finish();  // after a commit or a refusal: the next edit, or idle
  void dropAll();

  ProjectDocument* doc_;
  QUndoStack* undo_;
  BackgroundJob* job_;
  std::deque<Request> waiting_;
  std::optional<Request> running_;
  int running_revision_ = 0;
  bool discard_running_ = false;
};

}  // namespace ffgui
