#include "gui/live_solver.h"

#include <QMetaObject>

#include <exception>
#include <utility>

#include "formfinding/shell/shell_session.h"
#include "gui/solve_runner.h"

namespace ffgui {

namespace {

// The solve thread's state: the session, made on the thread by its first solve.
class SessionHolder : public QObject {
 public:
  std::unique_ptr<ff::ShellSession> session;
};

}  // namespace

struct LiveSolver::Reply {
  SolveOutcomePtr outcome;
  QString error;
  bool final = false, warm = false, cancelled = false;
  int factorizations = 0;
  double ms = 0;
};

LiveSolver::LiveSolver(QObject* parent)
    : QObject(parent), context_(new SessionHolder), cancel_(std::make_shared<std::atomic<bool>>(false)) {
  thread_.setObjectName("live_solver");
  context_->moveToThread(&thread_);
  connect(&thread_, &QThread::finished, context_, &QObject::deleteLater);  // the session dies on its thread
  thread_.start();
  clock_.start();
}

LiveSolver::~LiveSolver() {
  cancel_->store(true);
  thread_.quit();
  thread_.wait();
}

void LiveSolver::request(std::shared_ptr<const ff::ShellProblem> problem, int revision, const QString& result_dir) {
  ++requests_;
  Request r{std::move(problem), revision, result_dir};
  if (running_) pending_ = std::move(r);  // replaces an older waiting request
  else start(std::move(r));
}

void LiveSolver::dropPending() { pending_.reset(); }

void LiveSolver::resetSession() {
  pending_.reset();
  reset_next_ = true;
  cancel_->store(true);  // the running solve's outcome is dropped
  cancel_ = std::make_shared<std::atomic<bool>>(false);
}

void LiveSolver::start(Request request) {
  ++started_;
  running_ = request;
  const bool reset = std::exchange(reset_next_, false);
  auto* holder = static_cast<SessionHolder*>(context_);
  QMetaObject::invokeMethod(
      context_,
      [this, holder, request, reset, cancel = cancel_] {
        auto reply = std::make_shared<Reply>();
        reply->final = !request.result_dir.isEmpty();
        QElapsedTimer timer;
        timer.start();
        try {
          if (!holder->session) holder->session = std::make_unique<ff::ShellSession>();
          if (reset) holder->session->reset();
          ff::ShellSession& session = *holder->session;
          ff::SelfSupportingResult result =
              session.solve(*request.problem, [cancel](const ff::SolveProgress&) { return !cancel->load(); });
          reply->warm = session.lastWasWarm();
          reply->factorizations = session.lastFactorizations();
          reply->outcome = reply->final ? writeSolveOutcome(std::move(result), request.revision, request.result_dir)
                                        : unwrittenSolveOutcome(std::move(result), request.revision);
        } catch (const std::exception& e) {
          reply->error = QString::fromUtf8(e.what());
        } catch (...) {
          reply->error = "unknown error";
        }
        reply->ms = timer.nsecsElapsed() / 1e6;
        reply->cancelled = cancel->load();
        // The destructor waits for this thread, so `this` outlives the call; a reply still queued
        // when it is destroyed is dropped with it.
        QMetaObject::invokeMethod(this, [this, reply] { done(reply); }, Qt::QueuedConnection);
      },
      Qt::QueuedConnection);
}

void LiveSolver::done(const std::shared_ptr<Reply>& reply) {
  running_.reset();
  if (pending_) {
    Request next = std::move(*pending_);
    pending_.reset();
    start(std::move(next));  // the thread works on while the views take this outcome
  }
  if (reply->cancelled) return;
  ++reported_;
  last_final_ = reply->final;
  last_warm_ = reply->warm;
  last_factorizations_ = reply->factorizations;
  last_ms_ = reply->ms;
  last_error_ = reply->error;
  if (reply->outcome) last_outcome_ = reply->outcome;
  report_times_.push_back(clock_.elapsed());
  if (report_times_.size() > 10) report_times_.pop_front();
  emit finished(reply->final, reply->error.isEmpty());
}

double LiveSolver::rate(double window_ms) const {
  if (report_times_.size() < 2) return 0;
  const qint64 newest = report_times_.back();
  qint64 oldest = newest;
  int n = 0;
  for (qint64 t : report_times_)
    if (newest - t <= window_ms) {
      oldest = std::min(oldest, t);
      ++n;
    }
  return n >= 2 && newest > oldest ? (n - 1) * 1000.0 / static_cast<double>(newest - oldest) : 0;
}

}  // namespace ffgui
