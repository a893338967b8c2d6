#pragma once
// A long computation (solve, packing) on a worker thread (QtConcurrent), with progress and
// cancel, so the window stays responsive. The work function receives a `report` callback that
// it passes on to formfinding/'s progress callbacks: report returns false once cancel() was
// requested, which makes the domain code stop (it throws ff::Error or returns "cancelled").
// Exactly one of succeeded / failed / cancelled is emitted per start(), on the GUI thread.
#include <QFutureWatcher>
#include <QObject>
#include <QString>

#include <any>
#include <atomic>
#include <functional>
#include <memory>

namespace ffgui {

class BackgroundJob : public QObject {
  Q_OBJECT
 public:
  using Report = std::function<bool(const QString& stage, int iteration, double error)>;
  using Work = std::function<std::any(const Report& report)>;

  explicit BackgroundJob(QObject* parent = nullptr);
  ~BackgroundJob() override;

  bool isRunning() const { return running_; }
  // Starts `work` on the thread pool; refused (returns false) while a job is running.
  bool start(const QString& name, Work work);
  void cancel();
  // Blocks until the running job (if any) has finished; its signals are still delivered.
  void wait();
  QString name() const { return name_; }
  const std::any& result() const { return result_; }
  double seconds() const { return seconds_; }

 signals:
  void progress(const QString& stage, int iteration, double error);
  void succeeded();
  void failed(const QString& message);
  void cancelled();

 private:
  struct Outcome {
    std::any value;
    QString error;
    bool cancelled = false;
    double seconds = 0;
  };
  void finished();
  QFutureWatcher<Outcome> watcher_;
  std::shared_ptr<std::atomic<bool>> cancel_flag_;
  bool running_ = false;
  QString name_;
  std::any result_;
  double seconds_ = 0;
};

}  // namespace ffgui
