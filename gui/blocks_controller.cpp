#include "gui/blocks_controller.h"

#include <QApplication>
#include <QFileInfo>

#include <chrono>

#include "formfinding/export/block_files.h"
#include "formfinding/io/result_folder_reader.h"
#include "gui/background_job.h"
#include "gui/blocks_dialog.h"
#include "gui/colour_map.h"
#include "gui/shell_view.h"

namespace ffgui {

BlocksController::BlocksController(QWidget* window, ShellView* view, Notify error, Status status)
    : QObject(window), window_(window), view_(view), error_(std::move(error)), status_(std::move(status)),
      job_(new BackgroundJob(this)) {
  options_.thickness = 0.1;
  connect(job_, &BackgroundJob::succeeded, this, [this] {
    const QString message = std::any_cast<QString>(job_->result());
    status_(message);
    emit exported(true, message);
  });
  connect(job_, &BackgroundJob::failed, this, [this](const QString& message) {
    error_(tr("Block export failed"), message);
    emit exported(false, message);
  });
  connect(job_, &BackgroundJob::cancelled, this, [this] { emit exported(false, tr("cancelled")); });
}

void BlocksController::setResult(const QString& result_dir, const QString& length_unit, const QString& export_folder) {
  result_dir_ = result_dir;
  unit_ = length_unit;
  export_folder_ = export_folder;
  shown_.reset();
}

bool BlocksController::show(const ff::BlockOptions& options) {
  if (!hasResult()) {
    error_(tr("No shell to cut"), tr("Solve first: the blocks are cut from the current result."));
    return false;
  }
  options_ = options;
  try {
    QApplication::setOverrideCursor(Qt::WaitCursor);
    const ff::ResultFolder result = ff::readResultFolder(result_dir_.toStdString());
    auto display = std::make_shared<BlocksDisplay>();
    ff::BlockCut cut = ff::cutIntoBlocks(result, options);
    display->blocks = std::move(cut.blocks);
    display->joints = cut.joints;
    display->friction_deg = options.friction_deg;
    shown_ = display;
    QApplication::restoreOverrideCursor();
  } catch (const std::exception& e) {
    QApplication::restoreOverrideCursor();
    error_(tr("Cannot cut the shell into blocks"), QString::fromUtf8(e.what()));
    return false;
  }
  view_->setBlocks(shown_);
  status_(tr("%1 blocks: joint angle max %2°, p95 %3°, %4 of %5 joints over %6°")
              .arg(shown_->blocks.blocks.size())
              .arg(formatNumber(shown_->joints.max_deg))
              .arg(formatNumber(shown_->joints.p95_deg))
              .arg(shown_->joints.over_friction)
              .arg(shown_->joints.count)
              .arg(formatNumber(options.friction_deg)));
  return true;
}

void BlocksController::hide() {
  shown_.reset();
  view_->setBlocks(nullptr);
}

bool BlocksController::exporting() const { return job_->isRunning(); }

bool BlocksController::exportTo(const ff::BlockOptions& options, const QString& folder) {
  if (!hasResult()) {
    error_(tr("No shell to cut"), tr("Solve first: the blocks are cut from the current result."));
    return false;
  }
  if (job_->isRunning()) {
    error_(tr("Block export running"), tr("Wait for the running block export to finish."));
    return false;
  }
  options_ = options;
  const std::string dir = result_dir_.toStdString(), out = folder.toStdString(), unit = unit_.toStdString();
  job_->start("blocks", [dir, out, unit, options](const BackgroundJob::Report&) -> std::any {
    const auto start = std::chrono::steady_clock::now();
    const ff::ResultFolder result = ff::readResultFolder(dir);
    const ff::BlockCut cut = ff::cutIntoBlocks(result, options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ff::writeBlockFolder(out, cut, options, {dir, result.converged, unit, seconds});
    return QObject::tr("Exported %1 blocks to %2").arg(cut.blocks.blocks.size()).arg(QString::fromStdString(out));
  });
  status_(tr("Exporting blocks to %1...").arg(folder));
  return true;
}

void BlocksController::showDialog() {
  BlocksDialog dialog(options_, QFileInfo::exists(result_dir_ + "/spheres.csv"), unit_, QString(), window_);
  if (dialog.exec() == QDialog::Accepted) show(dialog.options());
}

void BlocksController::exportDialog() {
  if (!hasResult()) {
    error_(tr("No shell to cut"), tr("Solve first: the blocks are cut from the current result."));
    return;
  }
  BlocksDialog dialog(options_, QFileInfo::exists(result_dir_ + "/spheres.csv"), unit_, export_folder_, window_);
  if (dialog.exec() == QDialog::Accepted) exportTo(dialog.options(), dialog.folder());
}

}  // namespace ffgui
