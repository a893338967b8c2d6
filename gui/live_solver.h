#pragma once
// The GUI's solve thread for live re-solves (issue 16, item 1): one QThread that keeps one
// ff::ShellSession (shell_session.h) per open document, created, used and destroyed on that thread,
// so a solve of the same plan and supports starts warm from the last solve's weights and CHOLMOD
// factors, and any other solve is cold.
//
// Requests are coalesced: at most one solve runs; a request made meanwhile waits, and a newer
// request replaces the waiting one (nothing queues up). A live request (empty result_dir) writes
// nothing: its outcome is unwrittenSolveOutcome (solve_runner.h). A final request writes the
// result folder into result_dir as Solve does (writeSolveOutcome): the same four files, read back.
// resetSession(): a new document or a changed plan. The waiting request is dropped, the running
// solve is cancelled and its outcome never reported, and the next solve is cold (the session also
// tells a changed plan or supports itself).
// Failure behaviour: a solve that throws (bad input, a failed write) reports ok = false with the
// library's line (lastError()); the session keeps its last result. A live solve that does not
// converge is reported ok with its outcome's result.converged false; the caller decides what to show.
// Destruction cancels the running solve (through the progress callback) and waits for the thread.
#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QThread>

#include <atomic>
#include <deque>
#include <memory>
#include <optional>

#include "formfinding/shell/shell_problem.h"
#include "gui/solve_outcome.h"

namespace ffgui {

class LiveSolver : public QObject {
  Q_OBJECT
 public:
  explicit LiveSolver(QObject* parent = nullptr);
  ~LiveSolver() override;

  // A solve of `problem` (document revision `revision`); result_dir empty: live, else final.
  void request(std::shared_ptr<const ff::ShellProblem> problem, int revision, const QString& result_dir = {});
  void dropPending();  // forget the waiting request (the running one still reports)
  void resetSession();
  bool isRunning() const { return running_.has_value(); }
  bool isBusy() const { return running_ || pending_; }

  // About the last reported solve.
  SolveOutcomePtr lastOutcome() const { return last_outcome_; }
  bool lastWasFinal() const { return last_final_; }
  bool lastWasWarm() const { return last_warm_; }       // the session's lastWasWarm()
  int lastFactorizations() const { return last_factorizations_; }
  double lastMilliseconds() const { return last_ms_; }  // on the solve thread: solve and outcome
  QString lastError() const { return last_error_; }
  // Counts since construction: requests made, solves started, solves reported.
  int requests() const { return requests_; }
  int started() const { return started_; }
  int reported() const { return reported_; }
  // Reported solves per second over the last (up to 10) reports within `window_ms` of the newest;
  // 0 with fewer than two.
  double rate(double window_ms = 2000) const;

 signals:
  // A solve ended (ok: lastOutcome() holds it; else lastError()). Emitted on the GUI thread.
  void finished(bool final, bool ok);

 private:
  struct Request {
    std::shared_ptr<const ff::ShellProblem> problem;
    int revision = 0;
    QString result_dir;
  };
  struct Reply;
  void start(Request request);
  void done(const std::shared_ptr<Reply>& reply);

  QThread thread_;
  QObject* context_;  // lives on thread_: owns the session
  std::optional<Request> running_;
  std::optional<Request> pending_;
  bool reset_next_ = false;
  std::shared_ptr<std::atomic<bool>> cancel_;
  SolveOutcomePtr last_outcome_;
  bool last_final_ = false;
  bool last_warm_ = false;
  int last_factorizations_ = 0;
  double last_ms_ = 0;
  QString last_error_;
  int requests_ = 0, started_ = 0, reported_ = 0;
  QElapsedTimer clock_;
  std::deque<qint64> report_times_;  // clock_ ms of the last reports
};

}  // namespace ffgui
