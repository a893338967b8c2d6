#include "gui/background_job.h"

#include <QElapsedTimer>
#include <QMetaObject>
#include <QPointer>
#include <QtConcurrent/QtConcurrentRun>

#include <chrono>
#include <exception>

namespace ffgui {

BackgroundJob::BackgroundJob(QObject* parent) : QObject(parent) {
  connect(&watcher_, &QFutureWatcher<Outcome>::finished, this, &BackgroundJob::finished);
}

BackgroundJob::~BackgroundJob() {
  if (cancel_flag_) cancel_flag_->store(true);
  watcher_.waitForFinished();
}

bool BackgroundJob::start(const QString& name, Work work) {
  if (running_) return false;
  running_ = true;
  name_ = name;
  result_.reset();
  cancel_flag_ = std::make_shared<std::atomic<bool>>(false);
  auto flag = cancel_flag_;
  QPointer<BackgroundJob> self(this);
  auto last = std::make_shared<std::chrono::steady_clock::time_point>();
  Report report = [flag, self, last](const QString& stage, int iteration, double error) {
    const auto now = std::chrono::steady_clock::now();
    if (now - *last > std::chrono::milliseconds(50)) {  // at most ~20 updates per second
      *last = now;
      QMetaObject::invokeMethod(
          self.data(),
          [self, stage, iteration, error] {
            if (self) emit self->progress(stage, iteration, error);
          },
          Qt::QueuedConnection);
    }
    return !flag->load();
  };
  watcher_.setFuture(QtConcurrent::run([work = std::move(work), report, flag]() {
    Outcome out;
    QElapsedTimer timer;
    timer.start();
    try {
      out.value = work(report);
    } catch (const std::exception& e) {
      out.error = QString::fromUtf8(e.what());
    } catch (...) {
      out.error = "unknown error";
    }
    out.cancelled = flag->load();
    out.seconds = timer.elapsed() / 1000.0;
    return out;
  }));
  return true;
}

void BackgroundJob::cancel() {
  if (cancel_flag_) cancel_flag_->store(true);
}

void BackgroundJob::wait() { watcher_.waitForFinished(); }

void BackgroundJob::finished() {
  Outcome out = watcher_.result();
  running_ = false;
  seconds_ = out.seconds;
  if (out.cancelled) {
    emit cancelled();
  } else if (!out.error.isEmpty()) {
    emit failed(out.error);
  } else {
    result_ = std::move(out.value);
    emit succeeded();
  }
}

}  // namespace ffgui
