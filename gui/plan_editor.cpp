#include "gui/plan_editor.h"

#include <QUndoStack>

#include <any>
#include <exception>
#include <memory>

#include "gui/background_job.h"
#include "gui/edit_commands.h"

namespace ffgui {

PlanEditor::PlanEditor(ProjectDocument* doc, QUndoStack* undo, QObject* parent)
    : QObject(parent), doc_(doc), undo_(undo), job_(new BackgroundJob(this)) {
  connect(job_, &BackgroundJob::succeeded, this, &PlanEditor::jobSucceeded);
  connect(job_, &BackgroundJob::failed, this, &PlanEditor::jobFailed);
  connect(job_, &BackgroundJob::cancelled, this, &PlanEditor::finish);
  connect(doc_, &ProjectDocument::reset, this, &PlanEditor::dropAll);
}

bool PlanEditor::isBusy() const { return running_.has_value() || !waiting_.empty(); }

void PlanEditor::setSag(std::optional<double> sag) {
  if (!isBusy() && sag == doc_->sag()) return;
  Request r;
  r.text = sag ? tr("sag %1").arg(*sag) : tr("straight free edges");
  r.refusal_title = tr("Cannot arch the free edges");
  r.prepare = [doc = doc_, sag] { return doc->sagEdit(sag); };
  r.is_sag = true;
  enqueue(std::move(r));
}

void PlanEditor::cornersOnly() {
  Request r;
  r.text = tr("supports at the corners only");
  r.refusal_title = tr("Cannot support the corners");
  r.prepare = [doc = doc_] { return doc->cornersOnlyEdit(); };
  enqueue(std::move(r));
}

void PlanEditor::toggleSupport(int vertex) {
  const QString title = tr("Cannot change the support");
  if (isBusy()) {
    emit refused(title, tr("the plan is being rebuilt: click the vertex again once the new plan is shown"));
    return;
  }
  try {
    if (!doc_->supportsShapePlan()) {
      ToggleSupportCommand::applyAndPush(doc_, undo_, vertex);  // throws when refused
      return;
    }
    const bool was = doc_->supports().at(vertex);
    Request r;
    r.text = was ? tr("free vertex %1").arg(vertex) : tr("support vertex %1").arg(vertex);
    r.refusal_title = title;
    r.prepare = [doc = doc_, vertex, was] { return doc->supportEdit(vertex, !was); };
    enqueue(std::move(r));
  } catch (const std::exception& e) {
    emit refused(title, QString::fromUtf8(e.what()));
  }
}

void PlanEditor::enqueue(Request request) {
  const bool was_busy = isBusy();
  if (request.is_sag && !waiting_.empty() && waiting_.back().is_sag) waiting_.back() = std::move(request);
  else waiting_.push_back(std::move(request));
  if (!was_busy) emit busyChanged(true);
  if (!running_) startNext();
}

void PlanEditor::startNext() {
  while (!running_ && !waiting_.empty()) {
    Request request = std::move(waiting_.front());
    waiting_.pop_front();
    std::shared_ptr<const ProjectDocument::PlanEdit> edit;
    try {
      edit = std::make_shared<const ProjectDocument::PlanEdit>(request.prepare());
    } catch (const std::exception& e) {
      emit refused(request.refusal_title, QString::fromUtf8(e.what()));
      continue;
    }
    running_ = std::move(request);
    running_revision_ = doc_->revision();
    discard_running_ = false;
    job_->start("plan", [edit](const BackgroundJob::Report&) -> std::any {
      return std::make_shared<const ProjectDocument::PlanSnapshot>(ProjectDocument::buildPlan(*edit));
    });
  }
  if (!running_) {
    emit busyChanged(false);
    emit idle();
  }
}

void PlanEditor::jobSucceeded() {
  if (discard_running_) {
    finish();
    return;
  }
  if (doc_->revision() != running_revision_) {
    // The document changed meanwhile: build the same edit again on top of the change.
    waiting_.push_front(std::move(*running_));
    running_.reset();
    startNext();
    return;
  }
  const auto after = std::any_cast<std::shared_ptr<const ProjectDocument::PlanSnapshot>>(job_->result());
  ProjectDocument::PlanSnapshot before = doc_->snapshot();
  const QString text = running_->text;
  try {
    doc_->restore(*after);
  } catch (const std::exception& e) {
    jobFailed(QString::fromUtf8(e.what()));
    return;
  }
  undo_->push(new PlanEditCommand(doc_, std::move(before), text));
  emit committed(text);
  finish();
}

void PlanEditor::jobFailed(const QString& message) {
  const bool report = running_ && !discard_running_;
  const QString title = running_ ? running_->refusal_title : QString();
  running_.reset();
  if (report) emit refused(title, message);
  startNext();
}

void PlanEditor::finish() {
  running_.reset();
  startNext();
}

void PlanEditor::dropAll() {
  waiting_.clear();
  if (running_) discard_running_ = true;  // its result is dropped when it ends
}

}  // namespace ffgui
