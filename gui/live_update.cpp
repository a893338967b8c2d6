#include "gui/live_update.h"

#include <exception>
#include <memory>
#include <utility>

#include "gui/live_solver.h"
#include "gui/plan_editor.h"
#include "gui/project_document.h"

namespace ffgui {

LiveUpdate::LiveUpdate(ProjectDocument* doc, PlanEditor* editor, Hooks hooks, QObject* parent)
    : QObject(parent), doc_(doc), editor_(editor), hooks_(std::move(hooks)), solver_(new LiveSolver(this)) {
  settle_.setSingleShot(true);
  settle_.setInterval(kSettleMs);
  connect(&settle_, &QTimer::timeout, this, &LiveUpdate::release);
  auto reset = [this] {
    final_after_plan_ = false;
    final_revision_ = -1;
    settle_.stop();
    solver_->resetSession();
  };
  connect(doc_, &ProjectDocument::reset, this, reset);
  connect(doc_, &ProjectDocument::planChanged, this, [this] { solver_->resetSession(); });
  connect(editor_, &PlanEditor::idle, this, [this] {
    if (std::exchange(final_after_plan_, false)) release();
  });
}

void LiveUpdate::edit(bool held) {
  if (!hooks_.allowed()) return;
  if (held) settle_.stop();
  else settle_.start();
  if (!editor_->isBusy()) request(false);  // else the plan is about to change: the release solves it
}

void LiveUpdate::release() {
  settle_.stop();
  if (!hooks_.allowed()) return;
  const SolveOutcomePtr shown = hooks_.current();
  if (shown && shown->written() && shown->document_revision == doc_->revision()) return;
  if (final_revision_ == doc_->revision()) return;
  if (editor_->isBusy()) {
    final_after_plan_ = true;
    return;
  }
  request(true);
}

void LiveUpdate::stop() {
  settle_.stop();
  final_after_plan_ = false;
  solver_->dropPending();
}

void LiveUpdate::request(bool final) {
  std::shared_ptr<const ff::ShellProblem> problem;
  try {
    problem = std::make_shared<const ff::ShellProblem>(doc_->problem());
  } catch (const std::exception& e) {
    emit message(tr("Live update: %1").arg(QString::fromUtf8(e.what())));
    return;
  }
  solver_->request(std::move(problem), doc_->revision(), final ? hooks_.result_dir() : QString());
  if (final) final_revision_ = doc_->revision();
}

QString LiveUpdate::rateText() const {
  const double rate = solver_->rate();
  const SolveOutcomePtr last = solver_->lastOutcome();
  const QString ms = tr("%1 ms per update (solve %2 ms, %3, %4 factorisations)")
                         .arg(solver_->lastMilliseconds(), 0, 'f', 1)
                         .arg(last ? 1000 * last->solved.seconds_total : 0.0, 0, 'f', 1)
                         .arg(solver_->lastWasWarm() ? tr("warm") : tr("cold"))
                         .arg(solver_->lastFactorizations());
  return rate > 0 ? tr("Live: %1 updates/s, %2").arg(rate, 0, 'f', 1).arg(ms) : tr("Live: %1").arg(ms);
}

}  // namespace ffgui
