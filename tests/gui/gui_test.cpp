// QtTest tests of formfind-gui's main window under a virtual X display (see CMakeLists.txt).
// They drive the window as a designer would (menu actions, clicks in the plan view, the undo
// action) and check the outcome against the domain library and the `formfind` CLI.
#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QSettings>
#include <QDoubleSpinBox>
#include <QFile>
#include <QLabel>
#include <QMessageBox>
#include <QProcess>
#include <QPushButton>
#include <QSet>
#include <QSignalSpy>
#include <QSlider>
#include <QStandardPaths>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QTimer>
#include <QUndoStack>
#include <QtTest/QtTest>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "formfinding/shell/load_map.h"
#include "formfinding/io/project.h"
#include "formfinding/mesh/mesh.h"
#include "formfinding/shell/supports.h"
#include "gui/blocks_controller.h"
#include "gui/export_dialog.h"
#include "gui/live_solver.h"
#include "gui/live_update.h"
#include "gui/main_window.h"
#include "gui/parameters_panel.h"
#include "gui/plan_editor.h"
#include "gui/plan_view.h"
#include "gui/project_document.h"
#include "gui/results_panel.h"
#include "gui/shell_view.h"

using namespace ffgui;

namespace {

const QString kDome = QStringLiteral(FF_SOURCE_DIR "/projects/dome/project.json");

// Shows w in script mode (errors are returned, not shown in dialogs), waits until it is on the
// screen and opens `project` (none when empty).
bool showAndOpen(MainWindow& w, const QString& project = kDome) {
  w.setScriptMode(true);
  w.show();
  if (!QTest::qWaitForWindowExposed(&w)) return false;
  return project.isEmpty() || w.openProject(project);
}

// The distinct colours of every step-th pixel in both directions.
QSet<QRgb> sampledColours(const QImage& image, int step) {
  QSet<QRgb> colours;
  for (int y = 0; y < image.height(); y += step)
    for (int x = 0; x < image.width(); x += step) colours.insert(image.pixel(x, y));
  return colours;
}

// Solves through the Solve action and waits for the result (or failure).
bool solveAndWait(MainWindow& w, QString* message = nullptr, int timeout_ms = 300000) {
  QSignalSpy spy(&w, &MainWindow::solveFinished);
  w.solveAction()->trigger();
  if (!spy.wait(timeout_ms)) return false;
  if (message) *message = spy.at(0).at(1).toString();
  return spy.at(0).at(0).toBool();
}

// showAndOpen, then solveAndWait; *message says which step failed or the solve's message.
bool showOpenAndSolve(MainWindow& w, const QString& project, QString* message) {
  if (!showAndOpen(w, project)) {
    *message = "could not open " + project;
    return false;
  }
  return solveAndWait(w, message);
}

QString labelText(MainWindow& w, const QString& key) {
  auto* label = w.resultsPanel()->findChild<QLabel*>("result_" + key);
  return label ? label->text() : QString("<no label result_%1>").arg(key);
}

// The free vertex nearest to the plan's centre (an interior vertex of the dome).
int centralFreeVertex(const ProjectDocument& doc) {
  const Eigen::MatrixX3d& V = doc.planVertices();
  const Eigen::RowVector3d c = V.colwise().mean();
  int best = -1;
  double best_d = 1e300;
  for (int i = 0; i < doc.numVertices(); ++i) {
    const double d = (V.row(i) - c).squaredNorm();
    if (!doc.supports()[i] && d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

QPoint screenOf(const PlanView& view, const ProjectDocument& doc, int v) {
  return view.toScreen(doc.planVertices()(v, 0), doc.planVertices()(v, 1)).toPoint();
}

// Accepts the next modal dialog (ExportDialog or QMessageBox) with `fill` applied first.
void onNextModal(std::function<void(QWidget*)> fill) {
  auto attempt = std::make_shared<std::function<void()>>();
  *attempt = [fill, attempt] {
    QWidget* modal = QApplication::activeModalWidget();
    if (!modal) {
      QTimer::singleShot(50, *attempt);
      return;
    }
    fill(modal);
  };
  QTimer::singleShot(50, *attempt);
}

// A 24-gon of radius 3, counter-clockwise: a plan small enough for quick packings and cuts.
std::vector<std::array<double, 2>> smallDisk() {
  std::vector<std::array<double, 2>> disk;
  for (int k = 0; k < 24; ++k) disk.push_back({3 * std::cos(2 * M_PI * k / 24), 3 * std::sin(2 * M_PI * k / 24)});
  return disk;
}

// Writes DIR/outline.json (a polygon of the given corners, counter-clockwise) and DIR/project.json
// meshing it at load time with max_edge 0.6 (small, so that packings are quick); returns the project.
QString writeOutlineProject(const QTemporaryDir& dir, const std::vector<std::array<double, 2>>& corners) {
  nlohmann::json outline = {{"outer", nlohmann::json::array()}};
  for (const auto& c : corners) outline["outer"].push_back({c[0], c[1]});
  std::ofstream(dir.filePath("outline.json").toStdString()) << outline.dump();
  const nlohmann::json project = {{"plan", {{"outline", "outline.json"}, {"max_edge", 0.6}}},
                                  {"loads", {{"uniform", 1.0}}}};
  std::ofstream(dir.filePath("project.json").toStdString()) << project.dump();
  return dir.filePath("project.json");
}

// Runs Solve > Sphere packing and waits for it; false when it failed.
bool packAndWait(MainWindow& w, QString* message) {
  QSignalSpy spy(&w, &MainWindow::packingFinished);
  w.packAction()->trigger();
  if (!spy.wait(600000)) return false;
  *message = spy.at(0).at(1).toString();
  return spy.at(0).at(0).toBool();
}

QByteArray fileBytes(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray("<cannot read " + path.toUtf8() + ">");
}

// `formfind solve PROJECT`'s report.json without its timings (null when the solve failed).
nlohmann::json cliReport(const QString& project) {
  QTemporaryDir out;
  QProcess cli;
  cli.start(FF_FORMFIND, {"solve", project, "-q", "-o", out.path()});
  if (!cli.waitForFinished(300000) || cli.exitCode() != 0) return nullptr;
  std::ifstream in(out.filePath("report.json").toStdString());
  nlohmann::json report = nlohmann::json::parse(in);
  report.erase("seconds");
  return report;
}

// A 10 x 10 square outline (max edge 0.5) on its boundary, rise 3: projects/cross_vault before
// the corners and the sag are set.
QString writeSquareProject(const QTemporaryDir& dir) {
  std::ofstream(dir.filePath("outline.json").toStdString()) << R"({"outer": [[0, 0], [10, 0], [10, 10], [0, 10]]})";
  const nlohmann::json project = {{"plan", {{"outline", "outline.json"}, {"max_edge", 0.5}}},
                                  {"loads", {{"uniform", 1.0}}}, {"rise", 3.0}};
  std::ofstream(dir.filePath("project.json").toStdString()) << project.dump();
  return dir.filePath("project.json");
}

// Waits until the plan editor has committed (or refused) every plan edit it was given.
bool waitForPlan(MainWindow& w) {
  if (!w.planEditor()->isBusy()) return true;
  QSignalSpy idle(w.planEditor(), &PlanEditor::idle);
  return idle.wait(120000);
}

// Sets the panel's sag control as a designer does (check box, then value) and waits for the plan.
void setSagControl(MainWindow& w, std::optional<double> sag) {
  auto* on = w.parametersPanel()->findChild<QCheckBox*>("sag_on");
  auto* value = w.parametersPanel()->findChild<QDoubleSpinBox*>("sag");
  QVERIFY(on && value);
  if (!sag) on->setChecked(false);
  else if (value->value() == *sag) on->setChecked(true);
  else value->setValue(*sag);  // checks the box too
  QVERIFY(waitForPlan(w));
}

// Pixels of the image within `tolerance` of colour c (per channel).
long pixelsNear(const QImage& image, const QColor& c, int tolerance) {
  long n = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const QColor p = image.pixelColor(x, y);
      n += std::abs(p.red() - c.red()) <= tolerance && std::abs(p.green() - c.green()) <= tolerance &&
           std::abs(p.blue() - c.blue()) <= tolerance;
    }
  return n;
}

// Where the tests leave screenshots to look at: $FF_GUI_SCREENSHOTS, or nowhere.
void keepScreenshot(const QImage& image, const QString& name) {
  const QString dir = qEnvironmentVariable("FF_GUI_SCREENSHOTS");
  if (!dir.isEmpty()) image.save(QDir(dir).filePath(name));
}

// The z column of DIR/vertices.csv, in row (id) order.
std::vector<double> csvHeights(const QString& dir) {
  std::ifstream in(QDir(dir).filePath("vertices.csv").toStdString());
  std::string line;
  std::getline(in, line);
  std::vector<double> z;
  double x = 0, y = 0, h = 0;
  while (std::getline(in, line))
    if (std::sscanf(line.c_str(), "%*d,%lf,%lf,%lf", &x, &y, &h) == 3) z.push_back(h);
  return z;
}

nlohmann::json reportOf(const QString& dir) {
  std::ifstream in(QDir(dir).filePath("report.json").toStdString());
  return in.good() ? nlohmann::json::parse(in) : nlohmann::json();
}

// The window's written result against a cold `formfind solve` of the document as it is: the
// document saved beside copies of the files of project_dir, solved by the CLI; heights to 1e-10,
// both converged.
void expectResultMatchesColdCli(MainWindow& w, const QString& project_dir) {
  QVERIFY(w.outcome() && w.outcome()->written());
  QTemporaryDir dir;
  const QDir source(project_dir);
  for (const QString& name : source.entryList(QDir::Files)) QFile::copy(source.filePath(name), dir.filePath(name));
  const QString project = dir.filePath("live.json");
  QVERIFY(w.saveProjectAs(project));
  const QString out = dir.filePath("cold");
  QProcess cli;
  cli.start(FF_FORMFIND, {"solve", project, "-q", "-o", out});
  QVERIFY(cli.waitForFinished(300000));
  QVERIFY2(cli.exitCode() == 0, cli.readAllStandardError().constData());
  const std::vector<double> gui = csvHeights(w.resultFolder()), cold = csvHeights(out);
  QVERIFY(!cold.empty());
  QCOMPARE(gui.size(), cold.size());
  double worst = 0;
  for (size_t i = 0; i < gui.size(); ++i) worst = std::max(worst, std::abs(gui[i] - cold[i]));
  qInfo("written heights vs a cold formfind solve: max |dz| = %.3g", worst);
  QVERIFY2(worst <= 1e-10, qPrintable(QString("max |dz| = %1").arg(worst)));
  QCOMPARE(reportOf(w.resultFolder()).value("converged", false), true);
  QCOMPARE(reportOf(out).value("converged", false), true);
}

// Drags the H slider as a hand does, without letting go: `bursts` bursts of `per_burst` one-step
// changes, no events processed within a burst, pause_ms of event loop after each. Returns the
// number of value changes.
int dragH(MainWindow& w, int bursts, int per_burst, int pause_ms) {
  QSlider* slider = w.parametersPanel()->hSlider();
  slider->setSliderDown(true);
  int changes = 0;
  for (int b = 0; b < bursts; ++b) {
    for (int k = 0; k < per_burst; ++k, ++changes) slider->setValue(slider->value() + 1);
    QTest::qWait(pause_ms);
  }
  return changes;
}

// Lets go of the H slider and waits for the final solve; false when it failed or did not come.
bool releaseH(MainWindow& w, QString* message) {
  QSignalSpy spy(&w, &MainWindow::liveSolveFinished);
  w.parametersPanel()->hSlider()->setSliderDown(false);
  if (!spy.wait(300000)) return false;
  *message = spy.at(0).at(1).toString();
  return spy.at(0).at(0).toBool();
}

}  // namespace

class GuiTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

  // Open the bundled dome, solve in the window, compare the results panel with `formfind solve`.
  void openRunMatchesCli() {
    MainWindow w;
    QVERIFY(showAndOpen(w));
    QString message;
    QVERIFY2(solveAndWait(w, &message), qPrintable(message));
    QVERIFY(w.outcome() != nullptr);

    QTemporaryDir out;
    QProcess cli;
    cli.start(FF_FORMFIND, {"solve", kDome, "-o", out.path()});
    QVERIFY(cli.waitForFinished(300000));
    QVERIFY2(cli.exitCode() == 0, cli.readAllStandardError().constData());
    std::ifstream in((out.path() + "/report.json").toStdString());
    QVERIFY(in.good());
    const nlohmann::json report = nlohmann::json::parse(in);
    for (const char* key : {"equilibrium_residual", "capacity_residual", "min_dual_length", "tension_edges",
                            "total_load", "max_height", "H"}) {
      QVERIFY2(report.contains(key), key);
      const QString shown = labelText(w, key).section(' ', 0, 0);  // value without its unit
      QVERIFY2(shown == ResultsPanel::formatReportValue(report[key]),
               qPrintable(QString("%1: window %2, formfind solve %3")
                              .arg(key, shown, ResultsPanel::formatReportValue(report[key]))));
    }
    // The residuals themselves: the same solve of the same problem.
    const nlohmann::json& gui = w.outcome()->result.report;
    QVERIFY(gui["equilibrium_residual"].get<double>() < 1e-10);
    QCOMPARE(gui["equilibrium_residual"].get<double>(), report["equilibrium_residual"].get<double>());
    QCOMPARE(gui["capacity_residual"].get<double>(), report["capacity_residual"].get<double>());
  }

  // Click a vertex with the Supports tool: the project gains a support; Undo removes it.
  void toggleSupportAndUndo() {
    MainWindow w;
    QVERIFY(showAndOpen(w));
    ProjectDocument* doc = w.document();
    const int before = doc->supportCount();
    QVERIFY(doc->project().supports.boundary == ff::BoundarySupports::All);
    QVERIFY(doc->project().supports.vertices.empty());
    const int v = centralFreeVertex(*doc);
    QVERIFY(v >= 0);
    w.planView()->setTool(PlanView::Tool::Supports);
    QTest::mouseClick(w.planView(), Qt::LeftButton, {}, screenOf(*w.planView(), *doc, v));
    QVERIFY(doc->supports()[v]);
    QCOMPARE(doc->supportCount(), before + 1);
    QCOMPARE(doc->project().supports.vertices, std::vector<int>{v});
    QVERIFY(doc->project().supports.boundary == ff::BoundarySupports::All);
    QVERIFY(doc->isModified());
    // The solve's input follows the project.
    QVERIFY(doc->problem().support[v]);

    QAction* undo = w.findChild<QAction*>("undo");
    QVERIFY(undo && undo->isEnabled());
    undo->trigger();
    QVERIFY(!doc->supports()[v]);
    QCOMPARE(doc->supportCount(), before);
    QVERIFY(doc->project().supports.vertices.empty());
    QVERIFY(!doc->problem().support[v]);
    QVERIFY(!doc->isModified());
    w.findChild<QAction*>("redo")->trigger();
    QVERIFY(doc->supports()[v]);

    // Freeing a boundary vertex turns "boundary" into an explicit list without it.
    w.undoStack()->clear();
    int b = -1;
    for (int i = 0; i < doc->numVertices() && b < 0; ++i)
      if (doc->boundary()[i]) b = i;
    QTest::mouseClick(w.planView(), Qt::LeftButton, {}, screenOf(*w.planView(), *doc, b));
    QVERIFY(!doc->supports()[b]);
    QVERIFY(doc->project().supports.boundary == ff::BoundarySupports::None);
    QCOMPARE(static_cast<int>(doc->project().supports.vertices.size()), before);  // before - b + v
    undo->trigger();
    QVERIFY(doc->supports()[b]);
    QVERIFY(doc->project().supports.boundary == ff::BoundarySupports::All);
  }

  // A brush stroke adds load where it passes; Undo restores every vertex load exactly.
  void paintLoadsAndUndo() {
    MainWindow w;
    QVERIFY(showAndOpen(w));
    ProjectDocument* doc = w.document();
    const Eigen::VectorXd original = doc->distributedLoads();
    const int v = centralFreeVertex(*doc);
    PlanView* plan = w.planView();
    plan->setTool(PlanView::Tool::Brush);
    plan->setBrushRadius(1.0);
    plan->setBrushStrength(0.5);
    const QPoint p = screenOf(*plan, *doc, v);
    QTest::mousePress(plan, Qt::LeftButton, {}, p);
    QTest::mouseMove(plan, p + QPoint(20, 0));
    QTest::mouseRelease(plan, Qt::LeftButton, {}, p + QPoint(20, 0));
    const Eigen::VectorXd painted = doc->distributedLoads();
    QVERIFY(painted[v] > original[v]);
    QVERIFY(doc->loadsPainted());
    // Only vertices within the brush changed, and none decreased.
    const Eigen::VectorXd diff = painted - original;
    QVERIFY(diff.minCoeff() >= 0);
    int changed = 0;
    for (int i = 0; i < diff.size(); ++i) changed += diff[i] > 0;
    QVERIFY(changed > 1 && changed < doc->numVertices() / 2);
    // Intensity at the centre went up by at most 2 dabs of 0.5 (the fall-off is <= 1).
    QVERIFY(doc->loadIntensity()[v] - original[v] / doc->areaShares()[v] <= 1.0 + 1e-12);
    QCOMPARE(w.undoStack()->count(), 1);  // one stroke = one undo step
    w.findChild<QAction*>("undo")->trigger();
    QVERIFY((doc->distributedLoads() - original).cwiseAbs().maxCoeff() == 0.0);
    QVERIFY(!doc->loadsPainted());
    w.findChild<QAction*>("redo")->trigger();
    QVERIFY((doc->distributedLoads() - painted).cwiseAbs().maxCoeff() == 0.0);
  }

  void pointLoadAndUndo() {
    MainWindow w;
    QVERIFY(showAndOpen(w));
    ProjectDocument* doc = w.document();
    const int v = centralFreeVertex(*doc);
    const double total = doc->totalLoads().sum();
    w.planView()->setTool(PlanView::Tool::PointLoad);
    w.planView()->setPointLoadValue(7.5);
    QTest::mouseClick(w.planView(), Qt::LeftButton, {}, screenOf(*w.planView(), *doc, v));
    QCOMPARE(static_cast<int>(doc->pointLoads().size()), 1);
    QCOMPARE(doc->pointLoads()[0].vertex, v);
    QCOMPARE(doc->pointLoads()[0].load, 7.5);
    QVERIFY(std::abs(doc->totalLoads().sum() - (total + 7.5)) < 1e-9 * total);
    // The solve's loads equal the domain library's for the edited spec.
    ff::LoadSpec spec = doc->project().loads;
    const Eigen::VectorXd expected = ff::computeVertexLoads(doc->plan(), spec);
    QCOMPARE((doc->problem().loads - expected).cwiseAbs().maxCoeff(), 0.0);
    w.findChild<QAction*>("undo")->trigger();
    QVERIFY(doc->pointLoads().empty());
    QCOMPARE(doc->totalLoads().sum(), total);
  }

  // H, rise and method through the side panel are undoable.
  void parametersUndo() {
    MainWindow w;
    QVERIFY(showAndOpen(w));
    ProjectDocument* doc = w.document();
    QVERIFY(!doc->H().has_value());
    const double a = doc->autoH();
    QVERIFY(a > 0);
    QDoubleSpinBox* factor = w.findChild<QDoubleSpinBox*>("h_factor");
    QVERIFY(factor);
    factor->setValue(1.004);
    QVERIFY(doc->H().has_value());
    QVERIFY(std::abs(*doc->H() - 1.004 * a) < 1e-12 * a);
    factor->setValue(1.005);  // merges with the previous step
    QVERIFY(std::abs(*doc->H() - 1.005 * a) < 1e-12 * a);
    w.findChild<QAction*>("undo")->trigger();
    QVERIFY(!doc->H().has_value());
    auto* method = w.findChild<QComboBox*>("method");
    const ff::CompressionMethod original = doc->method();
    const ff::CompressionMethod other =
        original == ff::CompressionMethod::Ipopt ? ff::CompressionMethod::Flips : ff::CompressionMethod::Ipopt;
    method->setCurrentIndex(method->findText(ff::toString(other)));
    QCOMPARE(doc->method(), other);
    w.findChild<QAction*>("undo")->trigger();
    QCOMPARE(doc->method(), original);
    QCOMPARE(method->currentText(), QString(ff::toString(original)));
  }

  // File > Export > STEP: the dialog appears, the file is written and is a STEP file.
  void exportStepThroughMenu() {
    MainWindow w;
    QVERIFY(showAndOpen(w));
    QString message;
    QVERIFY2(solveAndWait(w, &message), qPrintable(message));
    QTemporaryDir dir;
    const QString file = dir.filePath("dome.step");
    bool seen = false;
    onNextModal([&](QWidget* modal) {
      auto* dialog = qobject_cast<ExportDialog*>(modal);
      if (!dialog) {
        modal->close();
        return;
      }
      seen = true;
      dialog->setFile(file);
      dialog->accept();
    });
    QAction* step = w.exportAction("step");
    QVERIFY(step);
    step->trigger();
    QVERIFY(seen);
    QVERIFY(QFile::exists(file));
    QFile f(file);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QByteArray head = f.read(64);
    QVERIFY2(head.startsWith("ISO-10303-21"), head.constData());
    QVERIFY(f.size() > 10000);
  }

  // The 3D view renders the shell: many distinct colours, not just the background.
  void shellViewNotBlank() {
    MainWindow w;
    QVERIFY(showAndOpen(w));
    const QImage empty = w.shellView()->grabFramebuffer();
    QString message;
    QVERIFY2(solveAndWait(w, &message), qPrintable(message));
    QTest::qWait(100);
    for (auto mode : {ShellView::ColourBy::Height, ShellView::ColourBy::ForceDensity, ShellView::ColourBy::DualLength}) {
      w.shellView()->setColourBy(mode);
      const QImage image = w.shellView()->grabFramebuffer();
      QVERIFY(!image.isNull());
      QVERIFY(image.width() > 100 && image.height() > 100);
      QSet<QRgb> colours;
      const QRgb background = image.pixel(2, 2);
      long covered = 0;
      for (int y = 0; y < image.height(); y += 2)
        for (int x = 0; x < image.width(); x += 2) {
          const QRgb c = image.pixel(x, y);
          colours.insert(c);
          covered += c != background;
        }
      const double fraction = double(covered) / ((image.width() / 2) * (image.height() / 2));
      QVERIFY2(colours.size() > 100, qPrintable(QString("%1 colours").arg(colours.size())));
      QVERIFY2(fraction > 0.05, qPrintable(QString("covered %1").arg(fraction)));
    }
    // Before the solve the view was empty: (nearly) one colour.
    QVERIFY(sampledColours(empty, 4).size() < 10);
  }

  // An infeasible H: the solver's message in a dialog, no result, the window still usable.
  void failureShowsMessage() {
    MainWindow w;  // not in script mode: errors go to a message box
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.openProject(kDome));
    w.document()->setH(0.01 * w.document()->autoH());
    QString dialog_text;
    onNextModal([&](QWidget* modal) {
      if (auto* box = qobject_cast<QMessageBox*>(modal)) dialog_text = box->text();
      modal->close();
    });
    QString message;
    QVERIFY(!solveAndWait(w, &message));
    QVERIFY(w.outcome() == nullptr);
    QVERIFY2(!dialog_text.isEmpty(), "no message box");
    QCOMPARE(dialog_text, message);
    QVERIFY2(dialog_text.contains("H"), qPrintable(dialog_text));
    // Back to auto: the solve works.
    w.document()->setH(std::nullopt);
    w.setScriptMode(true);
    QVERIFY2(solveAndWait(w, &message), qPrintable(message));
  }

  // Save As writes the project and the painted loads; loading it back gives the same problem.
  void saveAndReopen() {
    MainWindow w;
    QVERIFY(showAndOpen(w));
    ProjectDocument* doc = w.document();
    const int v = centralFreeVertex(*doc);
    PlanView* plan = w.planView();
    plan->setTool(PlanView::Tool::Supports);
    QTest::mouseClick(plan, Qt::LeftButton, {}, screenOf(*plan, *doc, v));
    plan->setTool(PlanView::Tool::Brush);
    plan->setBrushRadius(1.5);
    const QPoint p = screenOf(*plan, *doc, v) + QPoint(30, 30);
    QTest::mousePress(plan, Qt::LeftButton, {}, p);
    QTest::mouseRelease(plan, Qt::LeftButton, {}, p);
    const ff::ShellProblem edited = doc->problem();

    QTemporaryDir dir;
    QFile::copy(FF_SOURCE_DIR "/projects/dome/plan.obj", dir.filePath("plan.obj"));
    const QString path = dir.filePath("edited.json");
    QVERIFY(w.saveProjectAs(path));
    QVERIFY(!doc->isModified());
    QVERIFY(QFile::exists(dir.filePath("edited-loads.csv")));
    const ff::Project reloaded = ff::loadProject(path.toStdString());
    const ff::ShellProblem again = ff::buildShellProblem(reloaded);
    QCOMPARE(again.support, edited.support);
    QCOMPARE((again.loads - edited.loads).cwiseAbs().maxCoeff(), 0.0);  // %.17g round trip
    // And the window opens it.
    QVERIFY(w.openProject(path));
    QCOMPARE(w.document()->supports(), edited.support);
  }

  // Cancel during a solve: no result, no dialog, and the next solve works. The window's event
  // loop keeps running while the solver works on its thread.
  void cancelAndResponsiveness() {
    MainWindow w;
    QVERIFY(showAndOpen(w, FF_SOURCE_DIR "/projects/loadmap/project.json"));
    {
      QSignalSpy spy(&w, &MainWindow::solveFinished);
      w.solveAction()->trigger();
      QVERIFY(w.job()->isRunning());
      w.cancelJob();
      QVERIFY(spy.wait(300000));
      QVERIFY(!spy.at(0).at(0).toBool());
      QCOMPARE(spy.at(0).at(1).toString(), QString("cancelled"));
      QVERIFY(w.outcome() == nullptr);
    }
    // A full solve while a 10 ms timer ticks on the GUI thread: the longest gap stays short.
    QElapsedTimer clock;
    qint64 last = 0, longest = 0;
    int ticks = 0;
    QTimer ticker;
    ticker.setInterval(10);
    connect(&ticker, &QTimer::timeout, this, [&] {
      const qint64 now = clock.elapsed();
      if (w.job()->isRunning()) {
        longest = std::max(longest, now - last);
        ++ticks;
      }
      last = now;
    });
    clock.start();
    ticker.start();
    QString message;
    QVERIFY2(solveAndWait(w, &message), qPrintable(message));
    ticker.stop();
    qInfo("solve took %.2f s; %d GUI timer ticks meanwhile, longest gap %lld ms", w.job()->seconds(), ticks, longest);
    QVERIFY(w.outcome() != nullptr);
    if (w.job()->seconds() > 0.5) {
      QVERIFY(ticks > 0);
      QVERIFY2(longest < 1000, qPrintable(QString("GUI blocked for %1 ms").arg(longest)));
    }
  }

  // Live drag of H (issue 16): quick value changes give coalesced solves on the solve thread, the
  // last for the final value, which the view shows with nothing written; the event loop runs
  // throughout; on release one final solve writes the folder, equal to a cold `formfind solve`.
  // $FF_LIVE_PROJECT drags another project (to measure the rate on a larger plan).
  void liveDragH() {
    const QString project = qEnvironmentVariable("FF_LIVE_PROJECT", kDome);
    MainWindow w;
    QString message;
    QVERIFY2(showOpenAndSolve(w, project, &message), qPrintable(message));
    const QDir results = QFileInfo(w.resultFolder()).dir();
    const int folders = static_cast<int>(results.entryList(QDir::Dirs | QDir::NoDotAndDotDot).size());
    LiveSolver* live = w.liveUpdate()->solver();
    const int requests = live->requests(), started = live->started();
    QElapsedTimer clock;
    qint64 last = 0, longest = 0;
    int ticks = 0;  // while a solve runs
    QTimer ticker;
    ticker.setInterval(2);
    connect(&ticker, &QTimer::timeout, this, [&] {
      longest = std::max(longest, clock.elapsed() - last);
      last = clock.elapsed();
      ticks += live->isRunning();
    });
    double busy_ms = 0;  // the solve thread's time on the drag's solves
    connect(live, &LiveSolver::finished, this, [&] { busy_ms += live->lastMilliseconds(); });
    clock.start();
    ticker.start();
    const int changes = dragH(w, 8, 5, 15);
    QTRY_VERIFY_WITH_TIMEOUT(!live->isBusy(), 120000);
    ticker.stop();
    const int solves = live->started() - started;
    qInfo("%d changes, %d solves; %s; GUI timer: %d ticks while solving, longest gap %lld ms", changes, solves,
          qPrintable(w.liveUpdate()->rateText()), ticks, longest);
    QCOMPARE(live->requests() - requests, changes);
    QVERIFY2(solves < changes, qPrintable(QString("%1 solves for %2 changes").arg(solves).arg(changes)));
    // The event loop ran while solves ran, and was never held for the solves: its longest gap stays
    // under 1 s, or under half the solve thread's busy time where load makes the solves take seconds.
    QVERIFY(ticks > 0);
    QVERIFY2(longest < std::max(1000.0, busy_ms / 2),
             qPrintable(QString("GUI blocked for %1 ms (solves %2 ms)").arg(longest).arg(busy_ms)));
    // The last solve is for the final value, shown by both views and the results panel.
    ProjectDocument* doc = w.document();
    const SolveOutcomePtr shown = live->lastOutcome();
    QVERIFY(shown && !live->lastWasFinal() && live->lastWasWarm());
    QCOMPARE(shown->document_revision, doc->revision());
    QVERIFY(doc->H().has_value());
    QCOMPARE(shown->result.report["H"].get<double>(), *doc->H());
    QVERIFY(!shown->written());
    QVERIFY(w.outcome() == shown);
    QVERIFY(w.shellView()->outcome() == shown);
    QCOMPARE(labelText(w, "H").section(' ', 0, 0), ResultsPanel::formatReportValue(shown->result.report["H"]));
    QCOMPARE(static_cast<int>(results.entryList(QDir::Dirs | QDir::NoDotAndDotDot).size()), folders);  // nothing written
    QVERIFY(!w.packAction()->isEnabled());
    const QString status = w.findChild<QLabel*>("status_label")->text();
    QVERIFY2(status.contains("updates/s"), qPrintable(status));
    QTest::qWait(100);  // the panels laid out and painted
    keepScreenshot(w.grab().toImage(), "live16-drag.png");
    // Release: one final solve, written as Solve writes it.
    QVERIFY2(releaseH(w, &message), qPrintable(message));
    QCOMPARE(live->started() - started, solves + 1);
    QVERIFY(live->lastWasFinal());
    QVERIFY(w.outcome()->written());
    QCOMPARE(w.outcome()->document_revision, doc->revision());
    QCOMPARE(static_cast<int>(results.entryList(QDir::Dirs | QDir::NoDotAndDotDot).size()), folders + 1);
    QVERIFY(w.packAction()->isEnabled());
    expectResultMatchesColdCli(w, QFileInfo(project).absolutePath());
  }

  // A brush stroke moves the shell live (the dabs' solves coalesced, nothing written); its end is
  // one undo step and one final solve, equal to a cold `formfind solve` of the painted project.
  void liveBrushStroke() {
    MainWindow w;
    QVERIFY(showAndOpen(w));
    QString message;
    QVERIFY2(solveAndWait(w, &message), qPrintable(message));
    LiveSolver* live = w.liveUpdate()->solver();
    const int started = live->started(), requests = live->requests();
    ProjectDocument* doc = w.document();
    PlanView* plan = w.planView();
    plan->setTool(PlanView::Tool::Brush);
    plan->setBrushRadius(1.0);
    plan->setBrushStrength(0.5);
    const QPoint p = screenOf(*plan, *doc, centralFreeVertex(*doc));
    QTest::mousePress(plan, Qt::LeftButton, {}, p);
    for (int k = 1; k <= 10; ++k) QTest::mouseMove(plan, p + QPoint(3 * k, 0));
    QTRY_VERIFY_WITH_TIMEOUT(!live->isBusy(), 120000);
    const int dabs = live->requests() - requests;
    QCOMPARE(dabs, 11);
    QVERIFY(live->started() - started >= 1 && live->started() - started <= dabs);
    QVERIFY(w.outcome() == live->lastOutcome());
    QVERIFY(!w.outcome()->written());
    QCOMPARE(w.outcome()->document_revision, doc->revision());
    QVERIFY((w.outcome()->result.loads - doc->problem().loads).cwiseAbs().maxCoeff() == 0.0);
    QSignalSpy final(&w, &MainWindow::liveSolveFinished);
    QTest::mouseRelease(plan, Qt::LeftButton, {}, p + QPoint(30, 0));
    QVERIFY(final.wait(300000));
    QVERIFY2(final.at(0).at(0).toBool(), qPrintable(final.at(0).at(1).toString()));
    QCOMPARE(w.undoStack()->count(), 1);
    QVERIFY(w.outcome()->written());
    expectResultMatchesColdCli(w, FF_SOURCE_DIR "/projects/dome");
  }

  // Stepping the rise (a spin box: no release signal) re-solves live and, kSettleMs after the last
  // step, once written: warm (a rise-only change keeps the weights), the shell at the new rise.
  void liveRiseSettles() {
    const QString project = FF_SOURCE_DIR "/projects/cross_vault/project.json";
    MainWindow w;
    QString message;
    QVERIFY2(showOpenAndSolve(w, project, &message), qPrintable(message));
    LiveSolver* live = w.liveUpdate()->solver();
    QDoubleSpinBox* rise = w.parametersPanel()->riseBox();
    QSignalSpy final(&w, &MainWindow::liveSolveFinished);
    for (double r : {3.1, 3.2, 3.3}) rise->setValue(r);
    QVERIFY(final.wait(300000));
    QVERIFY2(final.at(0).at(0).toBool(), qPrintable(final.at(0).at(1).toString()));
    QCOMPARE(final.count(), 1);
    QVERIFY(live->lastWasFinal() && live->lastWasWarm());
    QCOMPARE(*w.document()->rise(), 3.3);
    QVERIFY(w.outcome()->written());
    QVERIFY(std::abs(w.outcome()->result.report["max_height"].get<double>() - 3.3) < 1e-9);
    QTest::qWait(2 * LiveUpdate::kSettleMs);
    QCOMPARE(final.count(), 1);  // one final for the three steps
  }

  // A live solve that fails (H below its feasible bound on the dome: ff::Error) keeps the last good
  // shell and shows the library's line in the status bar; its final solve fails too, writing nothing.
  void liveFailureKeepsLastShell() {
    MainWindow w;
    QVERIFY(showAndOpen(w));
    QString message;
    QVERIFY2(solveAndWait(w, &message), qPrintable(message));
    const SolveOutcomePtr good = w.outcome();
    const QDir results = QFileInfo(w.resultFolder()).dir();
    const int folders = static_cast<int>(results.entryList(QDir::Dirs | QDir::NoDotAndDotDot).size());
    LiveSolver* live = w.liveUpdate()->solver();
    QSignalSpy solved(live, &LiveSolver::finished);
    QSlider* slider = w.parametersPanel()->hSlider();
    slider->setSliderDown(true);
    slider->setValue(950);  // H = 0.95 auto: the free cells would need more than the plan's area
    QVERIFY(solved.wait(120000));
    QVERIFY(!solved.at(0).at(1).toBool());
    QVERIFY2(live->lastError().contains("infeasible"), qPrintable(live->lastError()));
    QVERIFY(w.outcome() == good);
    QVERIFY(w.shellView()->outcome() == good);
    const QString status = w.findChild<QLabel*>("status_label")->text();
    QVERIFY2(status.contains(live->lastError()), qPrintable(status));
    QSignalSpy final(&w, &MainWindow::liveSolveFinished);
    slider->setSliderDown(false);
    QVERIFY(final.wait(120000));
    QVERIFY(!final.at(0).at(0).toBool());
    QVERIFY(w.outcome() == good);
    QCOMPARE(static_cast<int>(results.entryList(QDir::Dirs | QDir::NoDotAndDotDot).size()), folders);
  }

  // A connectivity change (the sag of projects/cross_vault re-meshes the outline) resets the live
  // session: the first solve of the drag after it is cold with its own factors, the next warm, and
  // the final result equals a cold `formfind solve` of the new plan.
  void liveAfterPlanChangeStartsCold() {
    const QString project = FF_SOURCE_DIR "/projects/cross_vault/project.json";
    MainWindow w;
    QString message;
    QVERIFY2(showOpenAndSolve(w, project, &message), qPrintable(message));
    LiveSolver* live = w.liveUpdate()->solver();
    dragH(w, 3, 3, 30);
    QTRY_VERIFY_WITH_TIMEOUT(!live->isBusy(), 120000);
    QVERIFY(live->lastWasWarm());  // the session's plan
    qInfo("cross_vault: %s", qPrintable(w.liveUpdate()->rateText()));
    QVERIFY2(releaseH(w, &message), qPrintable(message));
    ProjectDocument* doc = w.document();
    const Eigen::MatrixX3i faces_before = doc->planFaces();
    QSignalSpy replanned(doc, &ProjectDocument::planChanged);
    setSagControl(w, 0.15);
    QVERIFY(replanned.count() >= 1);
    QVERIFY(doc->planFaces().rows() != faces_before.rows() || doc->planFaces() != faces_before);
    QSignalSpy solved(live, &LiveSolver::finished);
    QSlider* slider = w.parametersPanel()->hSlider();
    slider->setSliderDown(true);
    slider->setValue(slider->value() + 1);
    QVERIFY(solved.wait(120000));
    QVERIFY(!live->lastWasWarm());
    QVERIFY(live->lastFactorizations() > 0);  // its own, none kept from the old plan
    QCOMPARE(live->lastOutcome()->result.numVertices(), doc->numVertices());
    QCOMPARE(live->lastOutcome()->result.faces.rows(), live->lastOutcome()->solved.faces.rows());
    slider->setValue(slider->value() + 1);
    QVERIFY(solved.wait(120000));
    QVERIFY(live->lastWasWarm());
    QVERIFY2(releaseH(w, &message), qPrintable(message));
    QCOMPARE(w.outcome()->document_revision, doc->revision());
    expectResultMatchesColdCli(w, QFileInfo(project).absolutePath());
  }

  // New projects from a plan mesh and from an outline solve; the recent-files list remembers opens.
  void newProjectsAndRecent() {
    MainWindow w;
    QVERIFY(showAndOpen(w, QString()));
    ProjectDocument* doc = w.document();
    doc->newFromPlanMesh(FF_SOURCE_DIR "/projects/dome/plan.obj");
    QVERIFY(doc->hasPlan());
    QVERIFY(doc->isModified());
    QVERIFY(doc->filePath().isEmpty());
    QCOMPARE(doc->supportCount(), static_cast<int>(std::count(doc->boundary().begin(), doc->boundary().end(), true)));
    QString message;
    QVERIFY2(solveAndWait(w, &message), qPrintable(message));
    doc->newFromOutline(FF_SOURCE_DIR "/projects/outline/outline.json", 0.8);
    QVERIFY(doc->hasPlan());
    QVERIFY(w.outcome() == nullptr);  // a new plan drops the old result
    QVERIFY2(solveAndWait(w, &message), qPrintable(message));
    QVERIFY(w.outcome()->result.numVertices() == doc->numVertices());
    QVERIFY(w.openProject(kDome));
    const QStringList recent = QSettings().value("recentFiles").toStringList();
    QVERIFY(!recent.isEmpty());
    QCOMPARE(recent.first(), QFileInfo(kDome).absoluteFilePath());
  }

  // Every export format through the window's export path (the same call the menu makes).
  void exportEveryFormat() {
    MainWindow w;
    QVERIFY(showAndOpen(w));
    QString message;
    QVERIFY2(solveAndWait(w, &message), qPrintable(message));
    QTemporaryDir dir;
    for (const char* format : {"step", "iges", "dxf", "obj", "ply", "stl", "csv"}) {
      QVERIFY2(w.exportAction(format) != nullptr, format);
      const QString file = dir.filePath(QString("shell.%1").arg(format));
      QVERIFY2(w.exportTo(format, file, 0.0, false, false), format);
      if (QString(format) == "csv") {
        QVERIFY(!QDir(dir.path()).entryList({"shell*.csv"}).isEmpty());
      } else {
        QVERIFY2(QFileInfo(file).size() > 1000, format);
      }
    }
    // A solid STEP with thickness.
    QVERIFY(w.exportTo("step", dir.filePath("solid.step"), 0.1, false, false));
    QVERIFY(QFileInfo(dir.filePath("solid.step")).size() > QFileInfo(dir.filePath("shell.step")).size());
  }

  // View > Blocks shows the shell cut into blocks coloured by joint angle; Export > Blocks writes the
  // block folder `formfind blocks` writes; a refused cut is one message and leaves the shell shown.
  void blocksViewAndExport() {
    MainWindow w;
    QVERIFY(showAndOpen(w, QString()));
    QTemporaryDir dir;
    QVERIFY(w.openProject(writeOutlineProject(dir, smallDisk())));
    QVERIFY(w.findChild<QAction*>("view_blocks") != nullptr);
    QVERIFY(w.findChild<QAction*>("export_blocks") != nullptr);
    QString message;
    QVERIFY2(solveAndWait(w, &message), qPrintable(message));
    ff::BlockOptions options;
    options.thickness = 50;  // folds the lower surface: refused, the shell stays
    QVERIFY(!w.blocks()->show(options));
    QVERIFY(!w.shellView()->showsBlocks());
    options.thickness = 0.1;
    QVERIFY(w.blocks()->show(options));
    QVERIFY(w.shellView()->showsBlocks());
    QCOMPARE(static_cast<int>(w.blocks()->shown()->blocks.blocks.size()), w.document()->numVertices());
    QTest::qWait(100);
    QVERIFY(sampledColours(w.shellView()->grabFramebuffer(), 2).size() > 50);

    QSignalSpy exported(w.blocks(), &BlocksController::exported);
    const QString out = dir.filePath("blocks");
    QVERIFY(w.blocks()->exportTo(options, out));
    QVERIFY(exported.wait(600000));
    QVERIFY2(exported.at(0).at(0).toBool(), qPrintable(exported.at(0).at(1).toString()));
    for (const char* name : {"blocks.step", "blocks.dxf", "blocks.obj", "blocks.ply", "blocks.csv", "report.json"})
      QVERIFY2(QFileInfo(QDir(out).filePath(name)).size() > 0, name);
    // The same cut as the command line's.
    QProcess cli;
    cli.start(FF_FORMFIND, {"blocks", w.resultFolder(), "--thickness", "0.1", "-o", dir.filePath("cli")});
    QVERIFY(cli.waitForFinished(600000));
    QCOMPARE(cli.exitCode(), 0);
    QCOMPARE(fileBytes(QDir(out).filePath("blocks.csv")), fileBytes(dir.filePath("cli/blocks.csv")));
    QCOMPARE(fileBytes(QDir(out).filePath("blocks.obj")), fileBytes(dir.filePath("cli/blocks.obj")));
    w.findChild<QAction*>("view_shell")->trigger();
    QVERIFY(!w.shellView()->showsBlocks());
  }

  // Free edges (issue 14): Corners only and a sag on a square outline, solved in the window, give
  // the report `formfind solve` gives for the saved project; undo takes both back.
  void cornersOnlyAndSagMatchCli() {
    MainWindow w;
    QVERIFY(showAndOpen(w, QString()));
    QTemporaryDir dir;
    QVERIFY(w.openProject(writeSquareProject(dir)));
    ProjectDocument* doc = w.document();
    const int boundary_supports = doc->supportCount();
    const int straight_vertices = doc->numVertices();
    QAction* corners = w.findChild<QAction*>("corners_only_action");
    QVERIFY(corners);
    corners->trigger();
    QVERIFY(waitForPlan(w));
    QCOMPARE(doc->supportCount(), 4);
    QVERIFY(doc->project().supports.corners);
    QVERIFY(doc->project().supports.boundary == ff::BoundarySupports::None);
    setSagControl(w, 0.1);
    QCOMPARE(doc->sag(), std::optional<double>(0.1));
    QCOMPARE(doc->supportCount(), 4);
    QVERIFY(doc->planVertices().col(1).maxCoeff() <= 10 + 1e-12);
    const int mid = ff::nearestVertex(doc->plan(), 5, 0);
    QVERIFY(std::abs(doc->planVertices()(mid, 1) - 1.0) < 1e-2);  // the side arched in by 0.1 x 10
    QString message;
    QVERIFY2(solveAndWait(w, &message), qPrintable(message));
    QCOMPARE(w.outcome()->solved.free_edges.size(), size_t(4));
    const QString saved = dir.filePath("vault.json");
    QVERIFY(w.saveProjectAs(saved));
    const nlohmann::json cli = cliReport(saved);
    QVERIFY2(!cli.is_null(), "formfind solve of the saved project failed");
    nlohmann::json gui = w.outcome()->result.report;
    gui.erase("seconds");
    QVERIFY2(gui == cli, qPrintable(QString::fromStdString(gui.dump() + "\n" + cli.dump())));
    const nlohmann::json written = nlohmann::json::parse(fileBytes(saved).toStdString());
    QCOMPARE(written["free_edges"]["sag"].get<double>(), 0.1);
    QCOMPARE(written["supports"]["corners"].get<bool>(), true);
    // An outline-level support of an arched outline cannot be freed by a click: refused, no step.
    const int steps = w.undoStack()->count();
    const int corner = ff::nearestVertex(doc->plan(), 0, 0);
    w.planView()->setTool(PlanView::Tool::Supports);
    QTest::mouseClick(w.planView(), Qt::LeftButton, {}, screenOf(*w.planView(), *doc, corner));
    QVERIFY(doc->supports()[corner]);
    QCOMPARE(w.undoStack()->count(), steps);
    // Undo: straight edges again, then every boundary vertex a support.
    w.undoStack()->undo();
    QVERIFY(!doc->sag());
    QCOMPARE(doc->numVertices(), straight_vertices);
    w.undoStack()->undo();
    QCOMPARE(doc->supportCount(), boundary_supports);
    QVERIFY(!doc->project().supports.corners);
  }

  // On a mesh plan a support clicked on a free edge splits it, and the arches follow (the plan
  // is re-arched from the loaded one); the sag round-trips through the project file; a sag the
  // library refuses is one message and changes nothing.
  void toggleFreeEdgeSupportAndSag() {
    QTemporaryDir dir;
    QProcess mesher;
    mesher.start(FF_FORMFIND, {"mesh-plan", FF_SOURCE_DIR "/projects/cross_vault/outline.json", "-o",
                               dir.filePath("square.obj"), "--max-edge", "0.6"});
    QVERIFY(mesher.waitForFinished(60000) && mesher.exitCode() == 0);
    std::ofstream(dir.filePath("project.json").toStdString())
        << R"({"plan": "square.obj", "supports": {"corners": true}, "free_edges": {"sag": 0.1}})";
    MainWindow w;
    QVERIFY(showAndOpen(w, dir.filePath("project.json")));
    ProjectDocument* doc = w.document();
    QCOMPARE(doc->sag(), std::optional<double>(0.1));
    QCOMPARE(w.parametersPanel()->findChild<QDoubleSpinBox*>("sag")->value(), 0.1);
    QVERIFY(w.parametersPanel()->findChild<QCheckBox*>("sag_on")->isChecked());
    // The side's midpoint (on the arch, 1 m in) becomes a support: two arches of half the chord.
    const int mid = ff::nearestVertex(doc->basePlan(), 5, 0);
    QVERIFY(!doc->supports()[mid]);
    QVERIFY(std::abs(doc->planVertices()(mid, 1) - 1.0) < 1e-2);  // near the arch's middle
    w.planView()->setTool(PlanView::Tool::Supports);
    QTest::mouseClick(w.planView(), Qt::LeftButton, {}, screenOf(*w.planView(), *doc, mid));
    QVERIFY(waitForPlan(w));
    QVERIFY(doc->supports()[mid]);
    QCOMPARE(doc->supportCount(), 5);
    QVERIFY(std::abs(doc->planVertices()(mid, 1)) < 1e-12);  // a support stays where it was loaded
    const int quarter = ff::nearestVertex(doc->basePlan(), 2.5, 0);
    QVERIFY(std::abs(doc->planVertices()(quarter, 1) - 0.5) < 0.05);  // 0.1 x 5 m at the middle of a half
    const QString saved = dir.filePath("saved.json");
    QVERIFY(w.saveProjectAs(saved));
    const ff::ShellProblem again = ff::buildShellProblem(ff::loadProject(saved.toStdString()));
    const ff::ShellProblem shown = doc->problem();
    QCOMPARE(again.support, shown.support);
    QCOMPARE((ff::vertexMatrix(again.plan) - ff::vertexMatrix(shown.plan)).cwiseAbs().maxCoeff(), 0.0);
    QCOMPARE((again.loads - shown.loads).cwiseAbs().maxCoeff(), 0.0);
    // Sag round trip: 0.2 written and read back; off removes the key.
    setSagControl(w, 0.2);
    QVERIFY(w.saveProjectAs(saved));
    QCOMPARE(nlohmann::json::parse(fileBytes(saved).toStdString())["free_edges"]["sag"].get<double>(), 0.2);
    QVERIFY(w.openProject(saved));
    QCOMPARE(w.document()->sag(), std::optional<double>(0.2));
    setSagControl(w, std::nullopt);
    QVERIFY(!doc->sag());
    QCOMPARE((doc->planVertices() - ff::vertexMatrix(doc->basePlan())).cwiseAbs().maxCoeff(), 0.0);
    QVERIFY(w.saveProjectAs(saved));
    QVERIFY(!nlohmann::json::parse(fileBytes(saved).toStdString()).contains("free_edges"));
    // Refusals: out of range (the library's words), and nothing to arch on the boundary-supported dome.
    {
      QSignalSpy refused(w.planEditor(), &PlanEditor::refused);
      w.planEditor()->setSag(0.6);
      QVERIFY(waitForPlan(w));
      QCOMPARE(refused.count(), 1);
      QVERIFY2(refused.at(0).at(1).toString().contains("must be in (0, 0.5)"), qPrintable(refused.at(0).at(1).toString()));
    }
    QVERIFY(!doc->sag());
    QVERIFY(w.openProject(kDome));
    const int steps = w.undoStack()->count();
    setSagControl(w, 0.1);
    QVERIFY(!w.document()->sag());
    QVERIFY(!w.parametersPanel()->findChild<QCheckBox*>("sag_on")->isChecked());
    QCOMPARE(w.undoStack()->count(), steps);
  }

  // The force diagram of a vault on its corners closes the free chains' cells at their dual
  // points p_c, and the 3D view shows the arches by axial force with their own legend.
  void forceDiagramClosesFreeEdges() {
    MainWindow w;
    QVERIFY(showAndOpen(w, FF_SOURCE_DIR "/projects/cross_vault/project.json"));
    QString message;
    QVERIFY2(solveAndWait(w, &message), qPrintable(message));
    const ForceDiagram& fd = w.outcome()->force_diagram;
    QCOMPARE(fd.dual_points.size(), size_t(4));
    const auto& chains = w.outcome()->solved.free_edges;
    for (size_t c = 0; c < chains.size(); ++c)
      QCOMPARE(fd.dual_points[c], QPointF(chains[c].dual_point.x(), chains[c].dual_point.y()));
    size_t closing = 0;
    for (size_t k = 0; k < fd.segments.size(); ++k) {
      if (fd.chain[k] < 0) continue;
      ++closing;
      QCOMPARE(fd.segments[k].p2(), fd.dual_points[fd.chain[k]]);
    }
    size_t chain_edges = 0;
    for (const auto& c : chains) chain_edges += c.vertices.size() - 1;
    QCOMPARE(closing, chain_edges);
    // The picture: the closed cells' colour and the dual point markers are drawn.
    w.planView()->fit();
    QTest::qWait(100);
    const QImage plan = w.planView()->grab().toImage();
    keepScreenshot(plan, "free_edges_plan.png");
    QVERIFY2(pixelsNear(plan, QColor(130, 40, 170), 30) > 2000, "no closed cells drawn");
    const QImage window = w.grab().toImage();
    keepScreenshot(window, "free_edges_window.png");
    const QImage shell = w.shellView()->grabFramebuffer();
    keepScreenshot(shell, "free_edges_shell.png");
    QVERIFY(sampledColours(shell, 2).size() > 100);
  }

  // Issue 14: a sag change on the cross vault re-meshes its arched outline off the GUI thread. The
  // window keeps the last plan until the new one is ready and its event loop runs meanwhile; Solve
  // pressed meanwhile solves the new plan; the results panel lists each chain's figures as
  // report.json has them; a sag the library refuses leaves the previous plan.
  void sagRebuildOffGuiThread() {
    MainWindow w;
    QVERIFY(showAndOpen(w, FF_SOURCE_DIR "/projects/cross_vault/project.json"));
    ProjectDocument* doc = w.document();
    PlanEditor* editor = w.planEditor();
    QCOMPARE(doc->sag(), std::optional<double>(0.1));
    auto middleOfSide = [doc] { return doc->planVertices()(ff::nearestVertex(doc->plan(), 5, 0), 1); };
    QVERIFY(std::abs(middleOfSide() - 1.0) < 1e-2);  // the side arched in by 0.1 x its 10 m chord
    const Eigen::MatrixX3d before = doc->planVertices();
    const int steps = w.undoStack()->count();
    // A 10 ms timer on the GUI thread while the plan is rebuilt: its longest gap stays short.
    QElapsedTimer clock;
    qint64 last = 0, longest = 0;
    int ticks = 0;
    QTimer ticker;
    ticker.setInterval(10);
    connect(&ticker, &QTimer::timeout, this, [&] {
      const qint64 now = clock.elapsed();
      if (editor->isBusy()) {
        longest = std::max(longest, now - last);
        ++ticks;
      }
      last = now;
    });
    clock.start();
    ticker.start();
    QSignalSpy idle(editor, &PlanEditor::idle);
    QSignalSpy solved(&w, &MainWindow::solveFinished);
    // An event posted before the edit is handled before the rebuild's end can be (posted events
    // are handled in order): it sees the editor busy, i.e. the event loop runs while it works.
    bool handled_while_busy = false;
    QTimer::singleShot(0, this, [&] { handled_while_busy = editor->isBusy(); });
    w.parametersPanel()->findChild<QDoubleSpinBox*>("sag")->setValue(0.2);
    // Back on the GUI thread at once: the rebuild runs, the last plan is still the document's.
    QVERIFY(editor->isBusy());
    QCOMPARE(doc->sag(), std::optional<double>(0.1));
    QVERIFY(doc->planVertices() == before);
    w.solveAction()->trigger();  // waits for the new plan
    QVERIFY(!w.job()->isRunning());
    const qint64 started = clock.elapsed();
    QVERIFY(idle.wait(120000));
    const qint64 rebuild_ms = clock.elapsed() - started;
    ticker.stop();
    qInfo("plan rebuilt in %lld ms; %d GUI timer ticks meanwhile, longest gap %lld ms", rebuild_ms, ticks, longest);
    QVERIFY(handled_while_busy);
    if (rebuild_ms > 500) {
      QVERIFY(ticks > 0);
      QVERIFY2(longest < 1000, qPrintable(QString("GUI blocked for %1 ms").arg(longest)));
    }
    QCOMPARE(doc->sag(), std::optional<double>(0.2));
    QVERIFY(std::abs(middleOfSide() - 2.0) < 2e-2);  // re-arched: 0.2 x 10 m
    QCOMPARE(w.undoStack()->count(), steps + 1);
    QVERIFY(solved.wait(300000));
    QVERIFY2(solved.at(0).at(0).toBool(), qPrintable(solved.at(0).at(1).toString()));
    QCOMPARE(w.outcome()->result.numVertices(), doc->numVertices());
    // The results panel's chains: report.json's "free_edges", and the force diagram's tension count.
    const nlohmann::json chains = w.outcome()->result.report["free_edges"];
    QCOMPARE(chains.size(), size_t(4));
    const std::vector<int>& tension = w.outcome()->force_diagram.chain_tension;
    QCOMPARE(tension.size(), chains.size());
    auto chainLabel = [&](size_t c, const char* key) {
      auto* label = w.resultsPanel()->findChild<QLabel*>(QString("free_edge_%1_%2").arg(c).arg(key));
      return label ? label->text() : QString("<no label %1 of chain %2>").arg(key).arg(c);
    };
    for (size_t c = 0; c < chains.size(); ++c) {
      const nlohmann::json& chain = chains[c];
      QCOMPARE(chainLabel(c, "supports"),
               QString("%1 – %2").arg(chain["supports"][0].get<int>()).arg(chain["supports"][1].get<int>()));
      QCOMPARE(chainLabel(c, "vertices"), QString::number(chain["vertices"].get<int>()));
      QCOMPARE(chainLabel(c, "sag"), ResultsPanel::formatReportValue(chain["sag"]) + " × chord");
      QVERIFY(std::abs(chain["sag"].get<double>() - 0.2) < 1e-3);
      QCOMPARE(chainLabel(c, "max_axial_force"), ResultsPanel::formatReportValue(chain["max_axial_force"]) + " kN");
      QCOMPARE(chainLabel(c, "min_axial_force"), ResultsPanel::formatReportValue(chain["min_axial_force"]) + " kN");
      const bool shown = w.resultsPanel()->findChild<QLabel*>(QString("free_edge_%1_tension_edges").arg(c)) != nullptr;
      QCOMPARE(shown, tension[c] > 0);
      if (shown) QCOMPARE(chainLabel(c, "tension_edges"), QString::number(tension[c]));
    }
    QTest::qWait(1000);
    keepScreenshot(w.grab().toImage(), "cross_vault_window.png");
    keepScreenshot(w.resultsPanel()->grab().toImage(), "cross_vault_results_panel.png");
    // A refused sag: one message, the previous plan and no undo step.
    const Eigen::MatrixX3d arched = doc->planVertices();
    QSignalSpy refused(editor, &PlanEditor::refused);
    editor->setSag(0.6);
    QVERIFY(waitForPlan(w));
    QCOMPARE(refused.count(), 1);
    QVERIFY2(refused.at(0).at(1).toString().contains("must be in (0, 0.5)"), qPrintable(refused.at(0).at(1).toString()));
    QCOMPARE(doc->sag(), std::optional<double>(0.2));
    QVERIFY(doc->planVertices() == arched);
    QCOMPARE(w.undoStack()->count(), steps + 1);
    QCOMPARE(w.parametersPanel()->findChild<QDoubleSpinBox*>("sag")->value(), 0.2);
  }

  // File > Load target sets the project's "target" (one undo step) and Save writes it relative to
  // the project file; undo takes it back.
  void loadTargetAndUndo() {
    MainWindow w;
    QVERIFY(showAndOpen(w));
    ProjectDocument* doc = w.document();
    QVERIFY(w.findChild<QAction*>("load_target") != nullptr);
    QVERIFY(doc->target().kind == ff::TargetSpec::Kind::None);
    QTemporaryDir dir;
    const QString obj = dir.filePath("shape.obj");
    QVERIFY(QFile::copy(FF_SOURCE_DIR "/projects/fit_dome/target.obj", obj));
    QVERIFY(!w.loadTarget(dir.filePath("missing.obj")));
    QVERIFY(w.loadTarget(obj));
    QVERIFY(doc->target().kind == ff::TargetSpec::Kind::Mesh);
    QCOMPARE(QString::fromStdString(doc->target().path), QFileInfo(obj).absoluteFilePath());
    const QString saved = dir.filePath("project.json");
    QVERIFY(w.saveProjectAs(saved));
    const nlohmann::json written = nlohmann::json::parse(fileBytes(saved).toStdString());
    QCOMPARE(QString::fromStdString(written["target"]["mesh"].get<std::string>()), QString("shape.obj"));
    QCOMPARE(QString::fromStdString(doc->target().path), QFileInfo(obj).absoluteFilePath());  // after the move
    QVERIFY(w.loadTarget(dir.filePath("h.png"), 0, 2) == false);  // no such image
    std::ofstream(dir.filePath("h.csv").toStdString()) << "id,z\n0,0\n";
    QVERIFY(w.loadTarget(dir.filePath("h.csv")));
    QVERIFY(doc->target().kind == ff::TargetSpec::Kind::Csv);
    w.undoStack()->undo();
    QVERIFY(doc->target().kind == ff::TargetSpec::Kind::Mesh);
    w.undoStack()->undo();
    QVERIFY(doc->target().kind == ff::TargetSpec::Kind::None);
  }

  // Solve > Fit the support heights too sets the project's "fit": {"supports": "free_heights"} (one
  // undo step, saved with the project) and follows the document: a project opened with it checks it.
  void fitSupportHeightsToggle() {
    MainWindow w;
    QVERIFY(showAndOpen(w));
    ProjectDocument* doc = w.document();
    QAction* a = w.fitSupportHeightsAction();
    QVERIFY(a && a->isCheckable() && !a->isChecked());
    a->trigger();
    QVERIFY(a->isChecked());
    QVERIFY(doc->fitSettings().supports == ff::FitSupports::FreeHeights);
    QTemporaryDir dir;
    const QString saved = dir.filePath("project.json");
    QVERIFY(w.saveProjectAs(saved));
    const nlohmann::json written = nlohmann::json::parse(fileBytes(saved).toStdString());
    QCOMPARE(QString::fromStdString(written["fit"]["supports"].get<std::string>()), QString("free_heights"));
    w.undoStack()->undo();
    QVERIFY(!a->isChecked());
    QVERIFY(doc->fitSettings().supports == ff::FitSupports::Fixed);
    MainWindow reopened;
    QVERIFY(reopened.openProject(saved));
    QVERIFY(reopened.fitSupportHeightsAction()->isChecked());
  }

  // Issue 15 on free edges: Solve > Fit on projects/fit_vault (four corners, arched free edges) gives
  // the CLI's shell, coloured by deviation, with the free edges' figures in the results panel.
  void fitVaultWithFreeEdges() {
    const QString project = FF_SOURCE_DIR "/projects/fit_vault/project.json";
    QTemporaryDir out;
    QProcess cli;
    cli.start(FF_FORMFIND, {"fit", project, "-o", out.path()});
    MainWindow w;
    QVERIFY(showAndOpen(w, project));
    QSignalSpy fitted(&w, &MainWindow::fitFinished);
    w.fitAction()->trigger();
    QVERIFY(fitted.wait(600000));
    QVERIFY2(fitted.at(0).at(0).toBool(), qPrintable(fitted.at(0).at(1).toString()));
    if (cli.state() != QProcess::NotRunning) QVERIFY(cli.waitForFinished(600000));
    QCOMPARE(cli.exitCode(), 0);
    const std::vector<double> gui = csvHeights(w.resultFolder()), ref = csvHeights(out.path());
    QCOMPARE(gui.size(), ref.size());
    for (size_t i = 0; i < gui.size(); ++i) QVERIFY2(std::abs(gui[i] - ref[i]) <= 1e-12, qPrintable(QString("vertex %1").arg(i)));
    const nlohmann::json& report = w.outcome()->result.report;
    QVERIFY(report["converged"].get<bool>());
    QCOMPARE(report["free_edges"].size(), size_t(4));
    QCOMPARE(report["tension_edges"].get<int>(), 0);
    QVERIFY(w.shellView()->colourBy() == ShellView::ColourBy::Deviation);
    QLabel* header = w.resultsPanel()->findChild<QLabel*>("free_edges_header");
    QVERIFY(header && header->isVisible());
    QTest::qWait(100);
    keepScreenshot(w.grab().toImage(), "fit_vault_window.png");
  }

  // Issue 15: Solve > Fit on projects/fit_dome runs off the GUI thread, colours the shell by its
  // deviation from the target (with a legend) and shows the target as a ghost layer that the
  // View menu toggles; the result files are `formfind fit`'s for the same project.
  void fitDomeMatchesCli() {
    const QString project = FF_SOURCE_DIR "/projects/fit_dome/project.json";
    QTemporaryDir out;
    QProcess cli;
    cli.start(FF_FORMFIND, {"fit", project, "-o", out.path()});
    MainWindow w;
    QVERIFY(showAndOpen(w, project));
    QAction* deviation = w.findChild<QAction*>("colour_deviation");
    QAction* ghost = w.findChild<QAction*>("view_ghost");
    QVERIFY(deviation && ghost);
    QVERIFY(!deviation->isEnabled());
    QSignalSpy fitted(&w, &MainWindow::fitFinished);
    w.fitAction()->trigger();
    QVERIFY(w.job()->isRunning());
    QVERIFY(!w.solveAction()->isEnabled());
    QVERIFY(fitted.wait(600000));
    QVERIFY2(fitted.at(0).at(0).toBool(), qPrintable(fitted.at(0).at(1).toString()));
    if (cli.state() != QProcess::NotRunning) QVERIFY(cli.waitForFinished(600000));  // may have ended meanwhile
    QCOMPARE(cli.exitStatus(), QProcess::NormalExit);
    QVERIFY2(cli.exitCode() == 0 || cli.exitCode() == 2, cli.readAllStandardError().constData());
    // The files: the CLI's heights, targets and deviations to 1e-12, the same edges and report figures.
    auto columns = [](const QString& file) {
      std::ifstream in(file.toStdString());
      std::string line;
      std::getline(in, line);
      std::vector<std::array<double, 3>> rows;  // z, target_z, deviation
      while (std::getline(in, line)) {
        std::vector<double> v;
        std::stringstream cells(line);
        for (std::string cell; std::getline(cells, cell, ',');) v.push_back(std::stod(cell));
        if (v.size() == 14) rows.push_back({v[3], v[12], v[13]});
      }
      return rows;
    };
    const auto gui = columns(w.resultFolder() + "/vertices.csv"), ref = columns(out.filePath("vertices.csv"));
    QCOMPARE(gui.size(), size_t(w.document()->numVertices()));
    QCOMPARE(gui.size(), ref.size());
    for (size_t i = 0; i < gui.size(); ++i)
      for (int k = 0; k < 3; ++k) QVERIFY2(std::abs(gui[i][k] - ref[i][k]) <= 1e-12, qPrintable(QString("vertex %1").arg(i)));
    const nlohmann::json cli_report = nlohmann::json::parse(fileBytes(out.filePath("report.json")).toStdString());
    const nlohmann::json& gui_report = w.outcome()->result.report;
    QCOMPARE(gui_report["converged"], cli_report["converged"]);
    QVERIFY(std::abs(gui_report["fit"]["deviation"]["max"].get<double>() - cli_report["fit"]["deviation"]["max"].get<double>()) <= 1e-12);
    QCOMPARE(w.resultsPanel()->findChild<QLabel*>("fit_deviation_max")->text(),
             ResultsPanel::formatReportValue(gui_report["fit"]["deviation"]["max"]) + " m");
    // Deviation colours with their legend, and the ghost layer.
    QVERIFY(w.outcome()->fit.present());
    QVERIFY(deviation->isEnabled() && deviation->isChecked());
    QVERIFY(w.shellView()->colourBy() == ShellView::ColourBy::Deviation);
    QTest::qWait(100);
    const QImage with_ghost = w.shellView()->grabFramebuffer();
    QVERIFY(w.shellView()->scene().scale.title.startsWith("deviation"));
    QVERIFY(w.shellView()->scene().scale.ramp == Ramp::Diverging);
    QCOMPARE(w.shellView()->scene().ghost.size(), size_t(3 * w.outcome()->result.numFaces()));
    QVERIFY(sampledColours(with_ghost, 2).size() > 100);
    keepScreenshot(with_ghost, "fit_dome_shell.png");
    keepScreenshot(w.grab().toImage(), "fit_dome_window.png");
    ghost->trigger();  // off
    QTest::qWait(100);
    const QImage without = w.shellView()->grabFramebuffer();
    QVERIFY(w.shellView()->scene().ghost.empty());
    QVERIFY(without != with_ghost);
    ghost->trigger();
    QTest::qWait(100);
    QVERIFY(!w.shellView()->grabFramebuffer().isNull());
    QVERIFY(!w.shellView()->scene().ghost.empty());
    // A solve afterwards has no deviation: the colours go back to height.
    QString message;
    QVERIFY2(solveAndWait(w, &message), qPrintable(message));
    QVERIFY(!deviation->isEnabled());
    QVERIFY(w.shellView()->colourBy() == ShellView::ColourBy::Height);
  }

  // Solve > Sphere packing: spheres are shown, spheres.csv lands in the result folder.
  void packingShowsSpheres() {
    MainWindow w;
    QVERIFY(showAndOpen(w, QString()));
    // A small disk (outline meshed at load time) keeps the packing quick.
    QTemporaryDir dir;
    QVERIFY(w.openProject(writeOutlineProject(dir, smallDisk())));
    QVERIFY(w.document()->numVertices() < 400);
    QString message;
    QVERIFY2(solveAndWait(w, &message), qPrintable(message));
    QVERIFY(w.packAction()->isEnabled());
    QVERIFY2(packAndWait(w, &message), qPrintable(message));
    QVERIFY(QFile::exists(w.resultFolder() + "/spheres.csv"));
    QVERIFY(QFile::exists(w.resultFolder() + "/packed.obj"));
    auto* tangency = w.resultsPanel()->findChild<QLabel*>("packing_tangency_max");
    QVERIFY(tangency);
    QTest::qWait(100);
    QVERIFY(sampledColours(w.shellView()->grabFramebuffer(), 2).size() > 50);
  }

  // The window's packing of a solved shell is `formfind pack --project`'s on the same project:
  // the same packed.obj and spheres.csv, the same report figures in the results panel. A square
  // plan has boundary corners, which both pin (they would slide round the corner otherwise).
  void packingMatchesCli() {
    MainWindow w;
    QVERIFY(showAndOpen(w, QString()));
    QTemporaryDir dir;
    const QString project = writeOutlineProject(dir, {{-3, -3}, {3, -3}, {3, 3}, {-3, 3}});
    QVERIFY(w.openProject(project));
    QVERIFY(w.document()->numVertices() < 400);
    QString message;
    QVERIFY2(solveAndWait(w, &message), qPrintable(message));
    QVERIFY2(packAndWait(w, &message), qPrintable(message));

    QTemporaryDir out;
    QProcess cli;
    cli.start(FF_FORMFIND, {"pack", "--project", project, "-q", "-o", out.path()});
    QVERIFY(cli.waitForFinished(600000));
    QVERIFY2(cli.exitCode() == 0 || cli.exitCode() == 2, cli.readAllStandardError().constData());  // 2: not packed
    for (const char* name : {"packed.obj", "spheres.csv"}) {
      const QByteArray gui = fileBytes(w.resultFolder() + "/" + name), pack = fileBytes(out.filePath(name));
      QVERIFY2(!gui.isEmpty() && gui == pack, name);
    }
    std::ifstream in(out.filePath("report.json").toStdString());
    const nlohmann::json report = nlohmann::json::parse(in);
    QCOMPARE(report.value("converged", false), cli.exitCode() == 0);
    const std::pair<const char*, const char*> shown[] = {
        {"converged", ""},     {"message", ""},         {"tangency_max", ""}, {"tangency_rms", ""},
        {"hausdorff", " m"},   {"min_angle_deg", " deg"}, {"folded_faces", ""}, {"iterations", ""},
        {"evaluations", ""},   {"pinned", ""},          {"method", ""},       {"solver", ""}};
    for (const auto& [key, unit] : shown) {
      auto* label = w.resultsPanel()->findChild<QLabel*>(QString("packing_") + key);
      QVERIFY2(label, key);
      QCOMPARE(label->text(), ResultsPanel::formatReportValue(report[key]) + unit);
    }
    // The square's corners stayed where the solve put them.
    const Eigen::MatrixX3d& solved = w.outcome()->result.positions;
    std::ifstream spheres(out.filePath("spheres.csv").toStdString());
    std::string line;
    std::getline(spheres, line);  // header
    int corners = 0;
    for (int i = 0; std::getline(spheres, line); ++i) {
      if (std::abs(std::abs(solved(i, 0)) - 3) > 1e-12 || std::abs(std::abs(solved(i, 1)) - 3) > 1e-12) continue;
      double x = 0, y = 0, z = 0;
      QVERIFY(std::sscanf(line.c_str(), "%*d,%lf,%lf,%lf", &x, &y, &z) == 3);
      QCOMPARE(Eigen::Vector3d(x, y, z), Eigen::Vector3d(solved.row(i).transpose()));
      ++corners;
    }
    QCOMPARE(corners, 4);
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat format;
  format.setVersion(3, 3);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  QSurfaceFormat::setDefaultFormat(format);
  QApplication app(argc, argv);
  QApplication::setOrganizationName("formfinding-tests");
  QApplication::setApplicationName("formfind-gui-tests");
  GuiTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "gui_test.moc"
