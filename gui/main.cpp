// formfind-gui: the designer's window onto formfinding/ (see main_window.h).
//
//   formfind-gui [--open PROJECT] [--run] [--screenshot FILE.png] [--quit] [--view both|plan|shell]
//                [--size WxH] [--colour height|force-density|dual-length] [--pack] [--plan-zoom F,X,Y]
//
// Scripted use (documentation, tests): open the project, solve, optionally run the sphere
// packing, save a screenshot of the whole main window once the result is shown, and exit 0; any
// failure prints "formfind-gui: <message>" on stderr and exits 1 (2 when a shell came back but is
// not converged, as `formfind solve` reports it; the screenshot is still taken).
#include <QApplication>
#include <QCommandLineParser>
#include <QSurfaceFormat>
#include <QTimer>

#include <array>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

#include "gui/main_window.h"
#include "gui/plan_view.h"
#include "gui/shell_view.h"

namespace {

int fail(const QString& message) {
  std::cerr << "formfind-gui: " << message.toStdString() << std::endl;
  QCoreApplication::exit(1);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  QSurfaceFormat format;
  format.setVersion(3, 3);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  format.setSamples(4);
  QSurfaceFormat::setDefaultFormat(format);
  QApplication app(argc, argv);
  QApplication::setOrganizationName("formfinding");
  QApplication::setApplicationName("formfind-gui");

  QCommandLineParser parser;
  parser.setApplicationDescription("Self-supporting shells from weighted triangulations (de Goes et al. 2014).");
  parser.addHelpOption();
  QCommandLineOption open({"o", "open"}, "Open the project file PROJECT.", "PROJECT");
  QCommandLineOption run("run", "Solve the opened project.");
  QCommandLineOption pack("pack", "After the solve, run the sphere packing (needs --run).");
  QCommandLineOption shot("screenshot", "Save a PNG of the main window once the result is shown.", "FILE.png");
  QCommandLineOption quit("quit", "Exit after the other steps (exit code 0 on success).");
  QCommandLineOption view("view", "Central views: both (default), plan or shell.", "LAYOUT", "both");
  QCommandLineOption size("size", "Window size WxH (default 1560x940).", "WxH");
  QCommandLineOption colour("colour", "3D colouring: height (default), force-density or dual-length.", "MODE");
  QCommandLineOption plan_zoom("plan-zoom", "Zoom the plan view by F about the plan point X,Y (for screenshots).",
                               "F,X,Y");
  parser.addOptions({open, run, pack, shot, quit, view, size, colour, plan_zoom});
  parser.process(app);

  ffgui::MainWindow window;
  const bool scripted = parser.isSet(run) || parser.isSet(shot) || parser.isSet(quit);
  window.setScriptMode(scripted);
  window.setViewLayout(parser.value(view));
  if (parser.isSet(size)) {
    const QStringList wh = parser.value(size).split('x');
    if (wh.size() == 2) window.resize(wh[0].toInt(), wh[1].toInt());
  }
  if (parser.isSet(colour)) {
    const QString c = parser.value(colour);
    if (c == "force-density") window.shellView()->setColourBy(ffgui::ShellView::ColourBy::ForceDensity);
    else if (c == "dual-length") window.shellView()->setColourBy(ffgui::ShellView::ColourBy::DualLength);
    else if (c != "height") return fail("--colour must be height, force-density or dual-length");
  }
  window.show();

  if (parser.isSet(open) && !window.openProject(parser.value(open))) {
    if (scripted) return 1;
  }
  const QString screenshot = parser.value(shot);
  const bool do_quit = parser.isSet(quit);
  // --plan-zoom F,X,Y: three finite numbers, F > 0 (a typo must not silently give another picture).
  std::optional<std::array<double, 3>> zoom;
  if (parser.isSet(plan_zoom)) {
    const QStringList parts = parser.value(plan_zoom).split(',', Qt::SkipEmptyParts);
    std::array<double, 3> v{};
    bool ok = parts.size() == 3;
    for (int k = 0; ok && k < 3; ++k) {
      v[k] = parts[k].toDouble(&ok);
      ok = ok && std::isfinite(v[k]);
    }
    if (!ok || !(v[0] > 0)) return fail("--plan-zoom needs F,X,Y: three numbers, the factor F > 0 (e.g. 2,0.5,0)");
    zoom = v;
  }
  auto exit_code = std::make_shared<int>(0);  // 2: a shell came back, but not converged
  auto finish = [&window, screenshot, do_quit, zoom, exit_code]() {
    if (zoom) window.planView()->zoomAt(QPointF((*zoom)[1], (*zoom)[2]), (*zoom)[0]);
    // Let the views render the result before grabbing the window.
    QTimer::singleShot(300, &window, [&window, screenshot, do_quit, exit_code] {
      if (!screenshot.isEmpty()) {
        const QImage image = window.grab().toImage();
        if (image.isNull() || !image.save(screenshot)) {
          fail("cannot write the screenshot " + screenshot);
          return;
        }
        std::cout << "formfind-gui: screenshot " << screenshot.toStdString() << " (" << image.width() << "x"
                  << image.height() << ")" << std::endl;
      }
      if (do_quit) QCoreApplication::exit(*exit_code);
    });
  };
  if (parser.isSet(run)) {
    if (!parser.isSet(open)) return fail("--run needs --open PROJECT");
    const bool do_pack = parser.isSet(pack);
    QObject::connect(&window, &ffgui::MainWindow::solveFinished, &window,
                     [&window, finish, do_pack, exit_code](bool ok, const QString& message) {
                       if (!ok) {
                         fail("solve failed: " + message);
                         return;
                       }
                       if (window.outcome() && !window.outcome()->result.converged) {
                         std::cerr << "formfind-gui: the shell is not converged: " << message.toStdString() << std::endl;
                         *exit_code = 2;
                       }
                       if (do_pack) window.runPacking();
                       else finish();
                     });
    QObject::connect(&window, &ffgui::MainWindow::packingFinished, &window, [finish](bool ok, const QString& message) {
      if (!ok) {
        fail("packing failed: " + message);
        return;
      }
      finish();
    });
    QTimer::singleShot(0, &window, &ffgui::MainWindow::solve);
  } else if (!screenshot.isEmpty() || do_quit) {
    finish();
  }
  return app.exec();
}
