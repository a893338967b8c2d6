#pragma once
// The window's masonry blocks (issue 17): View > Blocks cuts the current result into blocks
// (ff::cutIntoBlocks, formfinding/export/block_cut.h) and shows them in the 3D view coloured by
// joint angle (blocks_scene.h); File > Export > Blocks writes the block folder (ff::writeBlockFolder:
// STEP, DXF, OBJ, PLY, CSV, report.json) on a worker thread. A thin layer: the cut and the files
// are the library's, the same as `formfind blocks`.
#include <QObject>
#include <QString>

#include <functional>
#include <memory>

#include "formfinding/export/block_cut.h"
#include "gui/blocks_scene.h"

class QWidget;

namespace ffgui {

class BackgroundJob;
class ShellView;

class BlocksController : public QObject {
  Q_OBJECT
 public:
  using Notify = std::function<void(const QString& title, const QString& message)>;
  using Status = std::function<void(const QString& text)>;
  BlocksController(QWidget* window, ShellView* view, Notify error, Status status);

  // The result to cut (its folder, read again for each cut so that a packing made since counts),
  // or none (empty). Hides the blocks of an earlier result.
  void setResult(const QString& result_dir, const QString& length_unit, const QString& export_folder);
  bool hasResult() const { return !result_dir_.isEmpty(); }

  // Cuts the current result and shows the blocks; false (after `error`) when the cut is refused.
  bool show(const ff::BlockOptions& options);
  void hide();
  // The blocks shown, or null.
  std::shared_ptr<const BlocksDisplay> shown() const { return shown_; }

  // Starts writing the block folder in the background (false, after `error`, when no result or an
  // export is running); exported(ok, message) follows on the GUI thread.
  bool exportTo(const ff::BlockOptions& options, const QString& folder);
  bool exporting() const;

  // The dialogs of the View and Export menu entries.
  void showDialog();
  void exportDialog();

 signals:
  void exported(bool ok, const QString& message);

 private:
  QWidget* window_;
  ShellView* view_;
  Notify error_;
  Status status_;
  BackgroundJob* job_;
  QString result_dir_, unit_ = "m", export_folder_;
  ff::BlockOptions options_;
  std::shared_ptr<const BlocksDisplay> shown_;
};

}  // namespace ffgui
