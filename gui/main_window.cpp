#include "gui/main_window.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QDir>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QScrollArea>
#include <QSettings>
#include <QSignalBlocker>
#include <QSplitter>
#include <QStatusBar>
#include <QToolBar>
#include <QUndoStack>

#include <cmath>
#include <iostream>
#include <utility>

#include "formfinding/base/error.h"
#include "formfinding/export/export.h"
#include "formfinding/io/packing_spec.h"
#include "formfinding/plan/outline.h"
#include "gui/background_job.h"
#include "gui/blocks_controller.h"
#include "gui/colour_map.h"
#include "gui/edit_commands.h"
#include "gui/export_dialog.h"
#include "gui/fit_runner.h"
#include "gui/live_solver.h"
#include "gui/live_update.h"
#include "gui/parameters_panel.h"
#include "gui/plan_editor.h"
#include "gui/plan_view.h"
#include "gui/project_document.h"
#include "gui/results_panel.h"
#include "gui/shell_view.h"

namespace ffgui {

namespace {

const char* kFormats[] = {"step", "iges", "dxf", "obj", "ply", "stl", "csv"};
const int kMaxRecent = 8;

QString mergeWhy(const QString& message) { return message.isEmpty() ? QObject::tr("unknown error") : message; }

}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setObjectName("main_window");
  doc_ = new ProjectDocument(this);
  undo_ = new QUndoStack(this);
  job_ = new BackgroundJob(this);
  editor_ = new PlanEditor(doc_, undo_, this);

  plan_ = new PlanView(this);
  plan_->setObjectName("plan_view");
  plan_->setUndoStack(undo_);
  plan_->setPlanEditor(editor_);
  plan_->setDocument(doc_);
  shell_ = new ShellView(this);
  shell_->setObjectName("shell_view");
  splitter_ = new QSplitter(Qt::Horizontal, this);
  splitter_->addWidget(plan_);
  splitter_->addWidget(shell_);
  splitter_->setStretchFactor(0, 2);
  splitter_->setStretchFactor(1, 3);
  setCentralWidget(splitter_);

  params_ = new ParametersPanel(doc_, undo_, editor_, plan_, this);
  auto* params_scroll = new QScrollArea(this);
  params_scroll->setWidget(params_);
  params_scroll->setWidgetResizable(true);
  params_scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  auto* left = new QDockWidget(tr("Project"), this);
  left->setObjectName("project_dock");
  left->setWidget(params_scroll);
  left->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable);
  left->setMinimumWidth(330);
  addDockWidget(Qt::LeftDockWidgetArea, left);

  results_ = new ResultsPanel(this);
  results_->setObjectName("results_panel");
  auto* results_scroll = new QScrollArea(this);
  results_scroll->setWidget(results_);
  results_scroll->setWidgetResizable(true);
  auto* right = new QDockWidget(tr("Results"), this);
  right->setObjectName("results_dock");
  right->setWidget(results_scroll);
  right->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable);
  right->setMinimumWidth(300);
  results_scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  addDockWidget(Qt::RightDockWidgetArea, right);

  status_label_ = new QLabel(this);
  status_label_->setObjectName("status_label");
  statusBar()->addWidget(status_label_, 1);
  blocks_ = new BlocksController(
      this, shell_, [this](const QString& title, const QString& message) { showError(title, message); },
      [this](const QString& text) { status_label_->setText(text); });
  connect(plan_, &PlanView::statusMessage, status_label_, &QLabel::setText);
  connect(editor_, &PlanEditor::refused, this, [this](const QString& title, const QString& message) {
    showError(title, message);
    if (!after_plan_.isEmpty()) finishedSignal(std::exchange(after_plan_, QString()), false, message);
  });
  connect(editor_, &PlanEditor::busyChanged, this, [this](bool busy) {
    if (busy) status_label_->setText(tr("Rebuilding the plan..."));
  });
  connect(editor_, &PlanEditor::committed, this, [this](const QString& text) {
    status_label_->setText(tr("Plan rebuilt: %1").arg(text));
  });
  connect(editor_, &PlanEditor::idle, this, [this] {
    const QString run = std::exchange(after_plan_, QString());
    if (run == "solve") solve();
    else if (run == "fit") fit();
  });
  connect(params_, &ParametersPanel::cornersOnlyRequested, this, &MainWindow::cornersOnly);
  live_ = new LiveUpdate(doc_, editor_,
                         {[this] { return liveAllowed(); }, [this] { return outcome_; },
                          [this] { return newResultDir("solve"); }},
                         this);
  connect(params_, &ParametersPanel::liveEdit, live_, &LiveUpdate::edit);
  connect(params_, &ParametersPanel::liveRelease, live_, &LiveUpdate::release);
  connect(plan_, &PlanView::liveEdit, live_, &LiveUpdate::edit);
  connect(plan_, &PlanView::liveRelease, live_, &LiveUpdate::release);
  connect(live_, &LiveUpdate::message, status_label_, &QLabel::setText);
  connect(live_->solver(), &LiveSolver::finished, this, &MainWindow::liveFinished);

  connect(params_, &ParametersPanel::solveRequested, this, &MainWindow::solve);
  connect(params_, &ParametersPanel::cancelRequested, this, &MainWindow::cancelJob);
  connect(job_, &BackgroundJob::succeeded, this, &MainWindow::jobSucceeded);
  connect(job_, &BackgroundJob::failed, this, &MainWindow::jobFailed);
  connect(job_, &BackgroundJob::cancelled, this, &MainWindow::jobCancelled);
  connect(job_, &BackgroundJob::progress, this, &MainWindow::jobProgress);
  connect(doc_, &ProjectDocument::modifiedChanged, this, &MainWindow::updateTitle);
  connect(doc_, &ProjectDocument::reset, this, [this] {
    setOutcome(nullptr);
    undo_->clear();
    updateTitle();
  });
  auto stale = [this] {
    if (outcome_) refreshResultsPanel();
  };
  connect(doc_, &ProjectDocument::supportsChanged, this, stale);
  connect(doc_, &ProjectDocument::loadsChanged, this, stale);
  connect(doc_, &ProjectDocument::parametersChanged, this, stale);
  connect(doc_, &ProjectDocument::targetChanged, this, stale);
  connect(undo_, &QUndoStack::cleanChanged, this, [this](bool clean) {
    if (clean && !doc_->loadsPainted()) doc_->setModified(false);
  });

  buildMenus();
  updateTitle();
  resize(1560, 940);
}

MainWindow::~MainWindow() {
  job_->cancel();
  job_->wait();
  // The stack's destructor can emit cleanChanged, whose handler reads the document (a child deleted first).
  undo_->disconnect(this);
}

void MainWindow::buildMenus() {
  buildFileMenu();
  buildEditMenu();
  buildViewMenu();
  buildSolveMenu();
  buildHelpMenu();
  QToolBar* tools = addToolBar(tr("Main"));
  tools->setObjectName("main_toolbar");
  tools->addAction(undo_action_);
  tools->addAction(redo_action_);
  tools->addSeparator();
  tools->addAction(corners_action_);
  tools->addSeparator();
  tools->addAction(solve_action_);
  tools->addAction(fit_action_);
  tools->addAction(cancel_action_);
  tools->addAction(pack_action_);
}

void MainWindow::buildFileMenu() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(tr("New from &plan mesh..."), this, &MainWindow::newFromPlan);
  file->addAction(tr("New from &outline..."), this, &MainWindow::newFromOutline);
  file->addAction(tr("&Open..."), QKeySequence::Open, this, &MainWindow::openDialog);
  recent_menu_ = file->addMenu(tr("Open &recent"));
  file->addSeparator();
  file->addAction(tr("&Save"), QKeySequence::Save, this, [this] { save(); });
  file->addAction(tr("Save &as..."), QKeySequence::SaveAs, this, [this] { saveAsDialog(); });
  file->addAction(tr("Save result &folder as..."), this, &MainWindow::saveResultFolderDialog);
  file->addSeparator();
  file->addAction(tr("Load &target..."), this, &MainWindow::loadTargetDialog)->setObjectName("load_target");
  file->addSeparator();
  export_menu_ = file->addMenu(tr("&Export"));
  const char* labels[] = {"STEP (B-rep shell or solid)...", "IGES (B-rep)...", "DXF (3D faces, members, spheres)...",
                          "OBJ mesh...", "PLY mesh with vertex data...", "STL mesh...", "CSV members and supports..."};
  for (int k = 0; k < 7; ++k) {
    const QString format = kFormats[k];
    QAction* a = export_menu_->addAction(tr(labels[k]), this, [this, format] { exportDialog(format); });
    a->setObjectName("export_" + format);
    export_actions_.emplace_back(format, a);
  }
  export_menu_->addSeparator();
  export_menu_->addAction(tr("Blocks (voussoirs): STEP solids, DXF, OBJ, PLY, CSV..."), this, [this] {
    blocks_->exportDialog();
  })->setObjectName("export_blocks");
  file->addSeparator();
  file->addAction(tr("&Quit"), QKeySequence::Quit, this, &QWidget::close);
  updateRecentMenu();
}

void MainWindow::buildEditMenu() {
  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  undo_action_ = undo_->createUndoAction(this, tr("&Undo"));
  undo_action_->setShortcut(QKeySequence::Undo);
  undo_action_->setObjectName("undo");
  redo_action_ = undo_->createRedoAction(this, tr("&Redo"));
  redo_action_->setShortcut(QKeySequence::Redo);
  redo_action_->setObjectName("redo");
  edit->addAction(undo_action_);
  edit->addAction(redo_action_);
  edit->addSeparator();
  corners_action_ = edit->addAction(tr("Supports at the &corners only"), this, &MainWindow::cornersOnly);
  corners_action_->setObjectName("corners_only_action");
  corners_action_->setToolTip(tr("Support the plan at its corners only: every other boundary vertex becomes free"));
}

void MainWindow::cornersOnly() { editor_->cornersOnly(); }

void MainWindow::buildViewMenu() {
  QMenu* view = menuBar()->addMenu(tr("&View"));
  QMenu* plan_layers = view->addMenu(tr("Plan &layers"));
  const std::pair<PlanView::Layer, const char*> layers[] = {
      {PlanView::Mesh, "Mesh"},     {PlanView::Loads, "Load map"},        {PlanView::Supports, "Supports"},
      {PlanView::ForceDiagram, "Force diagram (dual)"}, {PlanView::Weights, "Weights (circles of radius √|w|)"},
      {PlanView::Legend, "Legend"}};
  for (const auto& [layer, name] : layers) {
    QAction* a = plan_layers->addAction(tr(name));
    a->setCheckable(true);
    a->setChecked(plan_->layer(layer));
    const PlanView::Layer l = layer;
    connect(a, &QAction::toggled, this, [this, l](bool on) { plan_->setLayer(l, on); });
  }
  QMenu* colour = view->addMenu(tr("3D &colour by"));
  auto* colour_group = new QActionGroup(this);
  const std::pair<ShellView::ColourBy, const char*> modes[] = {{ShellView::ColourBy::Height, "Height"},
                                                               {ShellView::ColourBy::ForceDensity, "Force density"},
                                                               {ShellView::ColourBy::DualLength, "Dual length"},
                                                               {ShellView::ColourBy::Deviation, "Deviation from the target (fit)"}};
  for (const auto& [mode, name] : modes) {
    QAction* a = colour->addAction(tr(name));
    a->setCheckable(true);
    a->setChecked(mode == shell_->colourBy());
    colour_group->addAction(a);
    const ShellView::ColourBy m = mode;
    connect(a, &QAction::triggered, this, [this, m] { shell_->setColourBy(m); });
    if (mode == ShellView::ColourBy::Height) height_colour_action_ = a;
    if (mode == ShellView::ColourBy::Deviation) deviation_colour_action_ = a;
  }
  deviation_colour_action_->setObjectName("colour_deviation");
  deviation_colour_action_->setEnabled(false);  // after a fit
  QMenu* shell_items = view->addMenu(tr("3D &items"));
  const std::pair<void (ShellView::*)(bool), const char*> items[] = {
      {&ShellView::setShowMembers, "Members (width ∝ axial force)"},
      {&ShellView::setShowArches, "Free edges (arches) by axial force"},
      {&ShellView::setShowSupports, "Supports"},
      {&ShellView::setShowReactions, "Reaction arrows"},
      {&ShellView::setShowSpheres, "Spheres (packing)"},
      {&ShellView::setShowIncircles, "Incircles (packing)"},
      {&ShellView::setShowGhost, "Target (ghost surface, fit)"}};
  for (const auto& [setter, name] : items) {
    QAction* a = shell_items->addAction(tr(name));
    a->setCheckable(true);
    a->setChecked(true);
    auto s = setter;
    connect(a, &QAction::toggled, this, [this, s](bool on) { (shell_->*s)(on); });
    if (setter == &ShellView::setShowGhost) a->setObjectName("view_ghost");
  }
  view->addSeparator();
  view->addAction(tr("&Blocks (voussoirs)..."), this, [this] { blocks_->showDialog(); })->setObjectName("view_blocks");
  view->addAction(tr("Shell (hide the blocks)"), this, [this] { blocks_->hide(); })->setObjectName("view_shell");
  view->addSeparator();
  view->addAction(tr("&Fit views"), this, [this] {
    plan_->fit();
    shell_->fit();
  });
  view->addAction(tr("Plan and shell"), this, [this] { setViewLayout("both"); });
  view->addAction(tr("Plan only"), this, [this] { setViewLayout("plan"); });
  view->addAction(tr("Shell only"), this, [this] { setViewLayout("shell"); });
}

void MainWindow::buildSolveMenu() {
  QMenu* solve = menuBar()->addMenu(tr("&Solve"));
  solve_action_ = solve->addAction(tr("&Solve"), this, &MainWindow::solve);
  solve_action_->setShortcut(Qt::Key_F5);
  solve_action_->setObjectName("solve_action");
  fit_action_ = solve->addAction(tr("&Fit to the target"), this, &MainWindow::fit);
  fit_action_->setShortcut(Qt::Key_F6);
  fit_action_->setObjectName("fit_action");
  fit_action_->setToolTip(tr("The self-supporting shell nearest to the project's target (formfind fit)"));
  fit_supports_action_ = solve->addAction(tr("Fit the support &heights too"));
  fit_supports_action_->setObjectName("fit_support_heights_action");
  fit_supports_action_->setCheckable(true);
  fit_supports_action_->setToolTip(tr("The fit moves the supports up or down too, starting from the target's heights "
                                      "(\"fit\": {\"supports\": \"free_heights\"}); off: they keep the project's"));
  connect(fit_supports_action_, &QAction::triggered, this, [this](bool on) {
    ff::FitSettings fit = doc_->fitSettings();
    if ((fit.supports == ff::FitSupports::FreeHeights) == on) return;
    fit.supports = on ? ff::FitSupports::FreeHeights : ff::FitSupports::Fixed;
    undo_->push(new SetFitSettingsCommand(doc_, fit, on ? tr("fit the support heights") : tr("fixed support heights")));
  });
  auto sync_fit_supports = [this] {
    const QSignalBlocker block(fit_supports_action_);
    try {
      fit_supports_action_->setChecked(doc_->fitSettings().supports == ff::FitSupports::FreeHeights);
    } catch (const ff::Error&) {
      fit_supports_action_->setChecked(false);  // a bad "fit" section: the fit reports it
    }
  };
  connect(doc_, &ProjectDocument::targetChanged, this, sync_fit_supports);
  connect(doc_, &ProjectDocument::reset, this, sync_fit_supports);
  live_action_ = solve->addAction(tr("&Live update while dragging"));
  live_action_->setObjectName("live_action");
  live_action_->setCheckable(true);
  live_action_->setChecked(true);
  live_action_->setToolTip(tr("Once solved, the shell follows H, the rise, the load brush and support clicks "
                              "as they change; the result files are written when the control is released"));
  connect(live_action_, &QAction::toggled, this, [this](bool on) {
    if (!on) live_->stop();
  });
  cancel_action_ = solve->addAction(tr("&Cancel"), this, &MainWindow::cancelJob);
  cancel_action_->setShortcut(Qt::Key_Escape);
  cancel_action_->setEnabled(false);
  solve->addSeparator();
  pack_action_ = solve->addAction(tr("Sphere &packing of the shell"), this, &MainWindow::runPacking);
  pack_action_->setObjectName("pack_action");
  pack_action_->setEnabled(false);
}

void MainWindow::buildHelpMenu() {
  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&About"), this, [this] {
    QMessageBox::about(this, tr("About formfind-gui"),
                       tr("<b>formfind-gui</b><br>Self-supporting shells from weighted triangulations "
                          "(de Goes, Memari, Mullen, Desbrun 2014, §6.1, §6.3).<br>"
                          "Loads are forces in kN, lengths in the project's unit."));
  });
}

QAction* MainWindow::exportAction(const QString& format) const {
  for (const auto& [f, a] : export_actions_)
    if (f == format) return a;
  return nullptr;
}

void MainWindow::setViewLayout(const QString& layout) {
  plan_->setVisible(layout != "shell");
  shell_->setVisible(layout != "plan");
}

void MainWindow::showError(const QString& title, const QString& message) {
  if (script_mode_) {
    std::cerr << "formfind-gui: " << title.toStdString() << ": " << message.toStdString() << std::endl;
    return;
  }
  QMessageBox::critical(this, title, message);
}

void MainWindow::updateTitle() {
  setWindowTitle(tr("%1[*] - formfind-gui").arg(doc_->displayName()));
  setWindowModified(doc_->isModified());
}

void MainWindow::updateRecentMenu() {
  recent_menu_->clear();
  const QStringList files = QSettings().value("recentFiles").toStringList();
  for (const QString& f : files) {
    QAction* a = recent_menu_->addAction(QFileInfo(f).fileName() + "   (" + QFileInfo(f).absolutePath() + ")");
    connect(a, &QAction::triggered, this, [this, f] {
      if (maybeSave()) openProject(f);
    });
  }
  recent_menu_->setEnabled(!files.isEmpty());
}

void MainWindow::addRecent(const QString& path) {
  QSettings settings;
  QStringList files = settings.value("recentFiles").toStringList();
  const QString abs = QFileInfo(path).absoluteFilePath();
  files.removeAll(abs);
  files.prepend(abs);
  while (files.size() > kMaxRecent) files.removeLast();
  settings.setValue("recentFiles", files);
  updateRecentMenu();
}

bool MainWindow::maybeSave() {
  if (!doc_->isModified() || script_mode_) return true;
  const auto answer = QMessageBox::question(this, tr("Unsaved changes"),
                                            tr("%1 has unsaved changes. Save them?").arg(doc_->displayName()),
                                            QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
  if (answer == QMessageBox::Save) return save();
  return answer == QMessageBox::Discard;
}

bool MainWindow::openProject(const QString& path) {
  if (job_->isRunning()) {
    job_->cancel();
    job_->wait();
  }
  try {
    doc_->open(path);
  } catch (const std::exception& e) {
    showError(tr("Cannot open %1").arg(QFileInfo(path).fileName()), QString::fromUtf8(e.what()));
    return false;
  }
  addRecent(path);
  status_label_->setText(tr("Opened %1").arg(QDir::toNativeSeparators(path)));
  return true;
}

void MainWindow::openDialog() {
  if (!maybeSave()) return;
  const QString f = QFileDialog::getOpenFileName(this, tr("Open project"), QString(), tr("Projects (*.json)"));
  if (!f.isEmpty()) openProject(f);
}

void MainWindow::newFromPlan() {
  if (!maybeSave()) return;
  const QString f = QFileDialog::getOpenFileName(this, tr("New project from a plan mesh"), QString(),
                                                 tr("Plan meshes (*.obj *.off *.ply *.stl)"));
  if (f.isEmpty()) return;
  try {
    doc_->newFromPlanMesh(f);
  } catch (const std::exception& e) {
    showError(tr("Cannot use %1").arg(QFileInfo(f).fileName()), QString::fromUtf8(e.what()));
  }
}

void MainWindow::newFromOutline() {
  if (!maybeSave()) return;
  const QString f = QFileDialog::getOpenFileName(this, tr("New project from an outline"), QString(),
                                                 tr("Outlines (*.json *.dxf)"));
  if (f.isEmpty()) return;
  try {
    const ff::Outline outline = ff::readOutline(f.toStdString());
    const double suggestion = std::sqrt(ff::outlineArea(outline) / 800.0);  // about a thousand vertices
    bool ok = false;
    const double max_edge = QInputDialog::getDouble(this, tr("Mesh the outline"),
                                                    tr("Maximum edge length (plan units):"), suggestion, 1e-9, 1e9, 4, &ok);
    if (!ok) return;
    doc_->newFromOutline(f, max_edge);
  } catch (const std::exception& e) {
    showError(tr("Cannot mesh %1").arg(QFileInfo(f).fileName()), QString::fromUtf8(e.what()));
  }
}

bool MainWindow::save() {
  if (doc_->filePath().isEmpty()) return saveAsDialog();
  return saveProjectAs(doc_->filePath());
}

bool MainWindow::saveAsDialog() {
  if (!doc_->hasPlan()) return false;
  QString suggestion = doc_->filePath();
  if (suggestion.isEmpty())
    suggestion = QDir(QString::fromStdString(doc_->project().base_dir)).filePath("project.json");
  const QString f = QFileDialog::getSaveFileName(this, tr("Save project as"), suggestion, tr("Projects (*.json)"));
  if (f.isEmpty()) return false;
  return saveProjectAs(f);
}

bool MainWindow::saveProjectAs(const QString& path) {
  try {
    doc_->saveAs(path);
  } catch (const std::exception& e) {
    showError(tr("Cannot save %1").arg(QFileInfo(path).fileName()), QString::fromUtf8(e.what()));
    return false;
  }
  undo_->setClean();
  addRecent(path);
  updateTitle();
  status_label_->setText(tr("Saved %1").arg(QDir::toNativeSeparators(path)));
  return true;
}

QString MainWindow::resultFolder() const { return outcome_ ? outcome_->result_dir : QString(); }

void MainWindow::solve() {
  if (!doc_->hasPlan()) {
    showError(tr("Nothing to solve"), tr("Open a project or start a new one first."));
    emit solveFinished(false, tr("no project"));
    return;
  }
  if (job_->isRunning() || deferWhilePlanRebuilds("solve")) return;
  ff::ShellProblem problem;
  try {
    problem = doc_->problem();
  } catch (const std::exception& e) {
    showError(tr("Cannot solve"), QString::fromUtf8(e.what()));
    emit solveFinished(false, QString::fromUtf8(e.what()));
    return;
  }
  live_->stop();
  const QString dir = newResultDir("solve");
  const int revision = doc_->revision();
  auto shared = std::make_shared<ff::ShellProblem>(std::move(problem));
  job_->start("solve", [shared, revision, dir](const BackgroundJob::Report& report) -> std::any {
    return runSolve(*shared, revision, dir, report);
  });
  setBusy(true);
  status_label_->setText(tr("Solving (%1)...").arg(ff::toString(doc_->method())));
}

QString MainWindow::newResultDir(const QString& kind) {
  if (!temp_dir_ || !temp_dir_->isValid())
    temp_dir_ = std::make_unique<QTemporaryDir>(QDir::temp().filePath("formfind-gui-XXXXXX"));
  const QString name = QString("%1-%2").arg(kind).arg(++solve_count_);
  // Without a temporary folder (the system's temp folder unwritable) the result goes to a named
  // folder there, so the write fails with the library's one line naming it, not into the working folder.
  if (!temp_dir_->isValid()) return QDir::temp().filePath("formfind-gui-" + name);
  return QDir(temp_dir_->path()).filePath(name);
}

bool MainWindow::deferWhilePlanRebuilds(const QString& what) {
  if (!editor_->isBusy()) return false;
  after_plan_ = what;
  status_label_->setText(what == "fit" ? tr("Fitting once the plan is rebuilt...") : tr("Solving once the plan is rebuilt..."));
  return true;
}

void MainWindow::finishedSignal(const QString& job, bool ok, const QString& message) {
  if (job == "solve") emit solveFinished(ok, message);
  else if (job == "fit") emit fitFinished(ok, message);
  else emit packingFinished(ok, message);
}

void MainWindow::fit() {
  if (!doc_->hasPlan()) {
    showError(tr("Nothing to fit"), tr("Open a project or start a new one first."));
    emit fitFinished(false, tr("no project"));
    return;
  }
  if (job_->isRunning() || deferWhilePlanRebuilds("fit")) return;
  ff::ShellProblem problem;
  try {
    problem = doc_->problem();
  } catch (const std::exception& e) {
    showError(tr("Cannot fit"), QString::fromUtf8(e.what()));
    emit fitFinished(false, QString::fromUtf8(e.what()));
    return;
  }
  live_->stop();
  const QString dir = newResultDir("fit");
  const int revision = doc_->revision();
  auto shared = std::make_shared<const std::pair<ff::Project, ff::ShellProblem>>(doc_->project(), std::move(problem));
  job_->start("fit", [shared, revision, dir](const BackgroundJob::Report& report) -> std::any {
    return runFit(shared->first, shared->second, revision, dir, report);
  });
  setBusy(true);
  params_->setStatusText(tr("Fitting to the target: the fit reports when it ends..."));
  status_label_->setText(tr("Fitting to the target..."));
}

bool MainWindow::loadTarget(const QString& file, double min, double max) {
  const QString ext = QFileInfo(file).suffix().toLower();
  ff::TargetSpec target;
  target.kind = ext == "png" ? ff::TargetSpec::Kind::Image : ext == "csv" ? ff::TargetSpec::Kind::Csv : ff::TargetSpec::Kind::Mesh;
  target.path = QFileInfo(file).absoluteFilePath().toStdString();
  target.min = min;
  target.max = max;
  try {
    if (!doc_->hasPlan()) throw ff::Error("no plan: open a project or start a new one first");
    if (!QFileInfo::exists(file)) throw ff::Error("no such file: " + file.toStdString());
    ff::parseTargetSection(ff::targetToJson(target, doc_->project().base_dir), doc_->project().base_dir);  // checks it
  } catch (const std::exception& e) {
    showError(tr("Cannot use %1 as the target").arg(QFileInfo(file).fileName()), QString::fromUtf8(e.what()));
    return false;
  }
  undo_->push(new SetTargetCommand(doc_, target, tr("target %1").arg(QFileInfo(file).fileName())));
  status_label_->setText(tr("Target: %1 (Solve > Fit to the target)").arg(QDir::toNativeSeparators(file)));
  return true;
}

void MainWindow::loadTargetDialog() {
  const QString f = QFileDialog::getOpenFileName(this, tr("Load the fit's target"), QString(),
                                                 tr("Targets (*.obj *.off *.ply *.stl *.png *.csv)"));
  if (f.isEmpty()) return;
  double min = 0, max = 1;
  if (QFileInfo(f).suffix().toLower() == "png") {
    bool ok = false;
    min = QInputDialog::getDouble(this, tr("Height field"), tr("Height of black (plan units):"), 0, -1e9, 1e9, 4, &ok);
    if (!ok) return;
    max = QInputDialog::getDouble(this, tr("Height field"), tr("Height of white (plan units):"), 1, -1e9, 1e9, 4, &ok);
    if (!ok) return;
  }
  loadTarget(f, min, max);
}

void MainWindow::runPacking() {
  if (!outcome_ || !outcome_->written() || job_->isRunning()) return;
  ff::PackingOptions options;
  try {
    options = ff::parsePackingSection(doc_->project().packing).options;
  } catch (const std::exception& e) {
    showError(tr("Cannot pack"), QString::fromUtf8(e.what()));
    emit packingFinished(false, QString::fromUtf8(e.what()));
    return;
  }
  auto solved = outcome_;
  job_->start("packing", [solved, options](const BackgroundJob::Report& report) -> std::any {
    return std::make_shared<PackingOutcome>(ffgui::runPacking(*solved, options, report));
  });
  setBusy(true);
  status_label_->setText(tr("Sphere packing..."));
}

void MainWindow::setBusy(bool busy) {
  params_->setSolving(busy);
  solve_action_->setEnabled(!busy);
  fit_action_->setEnabled(!busy);
  cancel_action_->setEnabled(busy);
  pack_action_->setEnabled(!busy && outcome_ && outcome_->written());
}

void MainWindow::cancelJob() {
  if (job_->isRunning()) {
    job_->cancel();
    status_label_->setText(job_->name() == "fit" ? tr("Cancelling: the fit's result is dropped when it ends...")
                                                  : tr("Cancelling..."));
  }
}

void MainWindow::jobProgress(const QString& stage, int iteration, double error) {
  params_->setProgress(stage, iteration, error);
}

void MainWindow::jobSucceeded() {
  setBusy(false);
  if (job_->name() != "packing") {
    resultSucceeded(job_->name() == "fit");
    return;
  }
  auto packing = std::any_cast<std::shared_ptr<PackingOutcome>>(job_->result());
  shell_->setPacking(packing->display);
  packing_report_ = packing->report;
  results_->setPackingReport(packing->report, doc_->lengthUnit());
  params_->setStatusText(tr("packing %1 in %2 s, tangency %3")
                             .arg(packing->converged ? tr("converged") : tr("not converged"))
                             .arg(job_->seconds(), 0, 'f', 2)
                             .arg(formatNumber(packing->report.value("tangency_max", 0.0))));
  status_label_->setText(packing->converged ? tr("Packing done: %1").arg(packing->message)
                                            : tr("Packing not converged: %1").arg(packing->message));
  emit packingFinished(true, packing->message);
}

void MainWindow::resultSucceeded(bool fitted) {
  const QString msg = showResult(std::any_cast<SolveOutcomePtr>(job_->result()), fitted, job_->seconds());
  finishedSignal(job_->name(), true, msg);
}

QString MainWindow::showResult(SolveOutcomePtr outcome, bool fitted, double seconds) {
  setOutcome(outcome);
  const nlohmann::json& report = outcome->result.report;
  const bool converged = outcome->result.converged;
  const QString msg = QString::fromStdString(report.value("message", std::string()));
  const QString residual = formatNumber(report.value("equilibrium_residual", 0.0));
  if (fitted) {
    deviation_colour_action_->trigger();
    const nlohmann::json deviation = report.contains("fit") ? report["fit"].value("deviation", nlohmann::json()) : nullptr;
    params_->setStatusText(tr("%1 in %2 s: deviation max %3, RMS %4 %5, equilibrium residual %6")
                               .arg(converged ? tr("Fitted") : tr("Fitted, not converged"))
                               .arg(seconds, 0, 'f', 2)
                               .arg(formatNumber(deviation.is_object() ? deviation.value("max", 0.0) : 0.0))
                               .arg(formatNumber(deviation.is_object() ? deviation.value("rms", 0.0) : 0.0))
                               .arg(doc_->lengthUnit())
                               .arg(residual));
  } else {
    params_->setStatusText(tr("%1 in %2 s: %3 iterations, equilibrium residual %4")
                               .arg(converged ? tr("Solved") : tr("Not converged"))
                               .arg(seconds, 0, 'f', 2)
                               .arg(report.value("iterations", 0))
                               .arg(residual));
  }
  const QString done = fitted ? tr("Fitted") : tr("Solved");
  status_label_->setText(converged ? tr("%1: %2").arg(done, msg) : tr("%1, not converged: %2").arg(done, msg));
  return msg;
}

bool MainWindow::liveAllowed() const {
  return live_action_->isChecked() && outcome_ && doc_->hasPlan() && !job_->isRunning();
}

bool MainWindow::newerThanShown(const SolveOutcome& outcome) const {
  if (!outcome_) return true;
  const int shown = outcome_->document_revision;
  return outcome.document_revision > shown || (outcome.document_revision == shown && !outcome_->written());
}

void MainWindow::liveFinished(bool final, bool ok) {
  const LiveSolver* solver = live_->solver();
  if (!ok) {
    status_label_->setText(tr("Live update failed, the last good shell is shown: %1").arg(solver->lastError()));
    if (final) emit liveSolveFinished(false, solver->lastError());
    return;
  }
  const SolveOutcomePtr outcome = solver->lastOutcome();
  const bool show = !job_->isRunning() && newerThanShown(*outcome);  // a Solve or a later edit wins
  if (final) {
    const QString msg = show ? showResult(outcome, false, solver->lastMilliseconds() / 1000)
                             : QString::fromStdString(outcome->solved.message);
    emit liveSolveFinished(true, msg);
    return;
  }
  if (!show) return;
  if (!outcome->result.converged) {
    status_label_->setText(tr("Live update not converged, the last good shell is shown: %1")
                               .arg(QString::fromStdString(outcome->solved.message)));
    return;
  }
  setOutcome(outcome);
  params_->setStatusText(tr("Live update (written on release): %1 iterations, equilibrium residual %2")
                             .arg(outcome->solved.iterations)
                             .arg(formatNumber(outcome->solved.equilibrium_residual)));
  status_label_->setText(live_->rateText());
}

void MainWindow::jobFailed(const QString& message) {
  setBusy(false);
  const QString job = job_->name();
  const QString what = job == "solve" ? tr("The solve failed") : job == "fit" ? tr("The fit failed") : tr("The packing failed");
  params_->setStatusText(tr("%1: %2").arg(what, message));
  status_label_->setText(tr("Failed: %1").arg(message));
  showError(what, mergeWhy(message));
  finishedSignal(job, false, message);
}

void MainWindow::jobCancelled() {
  setBusy(false);
  params_->setStatusText(tr("Cancelled."));
  status_label_->setText(tr("Cancelled."));
  finishedSignal(job_->name(), false, tr("cancelled"));
}

void MainWindow::setOutcome(SolveOutcomePtr outcome) {
  outcome_ = std::move(outcome);
  plan_->setResult(outcome_);
  packing_report_ = nlohmann::json();
  if (outcome_) shell_->setResult(outcome_, doc_->lengthUnit());
  else shell_->clear();
  const QString base = doc_->filePath().isEmpty() ? QString::fromStdString(doc_->project().base_dir)
                                                  : QFileInfo(doc_->filePath()).absolutePath();
  const QString stem = doc_->filePath().isEmpty() ? QString("shell") : QFileInfo(doc_->filePath()).completeBaseName();
  blocks_->setResult(outcome_ ? outcome_->result_dir : QString(), QString::fromStdString(doc_->project().units),
                     QDir(base).filePath(stem + "-blocks"));
  pack_action_->setEnabled(outcome_ && outcome_->written() && !job_->isRunning());
  const bool fitted = outcome_ && outcome_->fit.present();
  deviation_colour_action_->setEnabled(fitted);
  if (!fitted && deviation_colour_action_->isChecked()) height_colour_action_->trigger();
  refreshResultsPanel();
}

void MainWindow::refreshResultsPanel() {
  if (!outcome_) {
    results_->clear();
    return;
  }
  results_->setReport(outcome_->result.report, doc_->lengthUnit(), outcome_->document_revision != doc_->revision(),
                      outcome_->force_diagram.chain_tension);
  if (!packing_report_.is_null()) results_->setPackingReport(packing_report_, doc_->lengthUnit());
}

bool MainWindow::requireWrittenResult(const QString& title, const QString& what) {
  if (outcome_ && outcome_->written()) return true;
  showError(title, outcome_ ? tr("The shell shown is a live update: its files are written once the control is "
                                 "released (or Solve).")
                            : what);
  return false;
}

void MainWindow::saveResultFolderDialog() {
  if (!requireWrittenResult(tr("No result"), tr("Solve first: there is no result folder to save."))) return;
  const QString dir = QFileDialog::getExistingDirectory(this, tr("Copy the result folder into"));
  if (dir.isEmpty()) return;
  const QDir src(outcome_->result_dir);
  for (const QString& name : src.entryList(QDir::Files)) {
    const QString target = QDir(dir).filePath(name);
    QFile::remove(target);
    if (!QFile::copy(src.filePath(name), target)) {
      showError(tr("Cannot save the result"), tr("could not write %1").arg(target));
      return;
    }
  }
  status_label_->setText(tr("Result folder copied to %1").arg(QDir::toNativeSeparators(dir)));
}

void MainWindow::exportDialog(const QString& format) {
  if (!requireWrittenResult(tr("Nothing to export"), tr("Solve first: export writes the current result."))) return;
  QString base = doc_->filePath().isEmpty() ? QString::fromStdString(doc_->project().base_dir)
                                            : QFileInfo(doc_->filePath()).absolutePath();
  const QString stem = doc_->filePath().isEmpty() ? QString("shell") : QFileInfo(doc_->filePath()).completeBaseName();
  ExportDialog dialog(format, QDir(base).filePath(stem + "." + format), doc_->lengthUnit(),
                      outcome_->result.has_spheres || !packing_report_.is_null(), this);
  if (dialog.exec() != QDialog::Accepted) return;
  exportTo(format, dialog.file(), dialog.thickness(), dialog.spheres(), dialog.members());
}

bool MainWindow::exportTo(const QString& format, const QString& file, double thickness, bool spheres, bool members) {
  if (!requireWrittenResult(tr("Nothing to export"), tr("Solve first: export writes the current result."))) return false;
  try {
    ff::ExportOptions options;
    options.format = ff::parseExportFormat(format.toStdString());
    options.thickness = thickness;
    options.spheres = spheres;
    options.members = members;
    options.unit = doc_->project().units;
    options.validate();
    ff::exportResult(outcome_->result_dir.toStdString(), options, file.toStdString());
  } catch (const std::exception& e) {
    showError(tr("Export failed"), QString::fromUtf8(e.what()));
    return false;
  }
  status_label_->setText(tr("Exported %1").arg(QDir::toNativeSeparators(file)));
  return true;
}

void MainWindow::closeEvent(QCloseEvent* e) {
  if (!maybeSave()) {
    e->ignore();
    return;
  }
  job_->cancel();
  e->accept();
}

}  // namespace ffgui
