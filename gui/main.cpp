// formfind-gui: the designer's window onto formfinding/ (see main_window.h).
//
//   formfind-gui [--open PROJECT] [--run] [--screenshot FILE.png] [--quit] [--view both|plan|shell]
//                [--size WxH] [--colour height|force-density|dual-length] [--pack] [--plan-zoom F,X,Y]
//                [--blocks THICKNESS]
//
// Scripted use (documentation, tests): open the project, solve, optionally run the sphere
// packing, show the shell cut into blocks (--blocks: dual cells, friction angle 30 degrees), save a
// screenshot of the whole main window once the result is shown, and exit 0; any
// failure prints "formfind-gui: <message>" on stderr and exits 1 (2 when a shell came back but is
// not converged, as `formfind solve` reports it; the screenshot is still taken).
#include <QApplication>
#include <QCommandLineParser>
#include <QSurfaceFormat>
#include <QTimer>

#include <array>
#include <cmath>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>

#include "gui/blocks_controller.h"
#include "gui/main_window.h"
#include "gui/plan_view.h"
#include "gui/shell_view.h"

namespace {

int fail(const QString& message) {
  std::cerr << "formfind-gui: " << message.toStdString() << std::endl;
  QCoreApplication::exit(1);
  return 1;
}

// The command line, as given (an option that was not given: nullopt).
struct CommandLine {
  std::optional<QString> open, size, colour, plan_zoom, blocks;
  QString screenshot, view;
  bool run = false, pack = false, quit = false;
  bool scripted() const { return run || !screenshot.isEmpty() || quit; }
};

CommandLine parseCommandLine(const QApplication& app) {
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
  QCommandLineOption blocks("blocks", "After the solve, show the shell cut into blocks this thick (needs --run).",
                            "THICKNESS");
  parser.addOptions({open, run, pack, shot, quit, view, size, colour, plan_zoom, blocks});
  parser.process(app);
  const auto given = [&parser](const QCommandLineOption& o) {
    return parser.isSet(o) ? std::optional<QString>(parser.value(o)) : std::nullopt;
  };
  return CommandLine{given(open),         given(size),        given(colour),      given(plan_zoom),
                     given(blocks),       parser.value(shot), parser.value(view), parser.isSet(run),
                     parser.isSet(pack),  parser.isSet(quit)};
}

// --size and --colour. Returns false for an unknown colouring.
bool configureWindow(ffgui::MainWindow& window, const CommandLine& c) {
  window.setScriptMode(c.scripted());
  window.setViewLayout(c.view);
  if (c.size) {
    const QStringList wh = c.size->split('x');
    if (wh.size() == 2) window.resize(wh[0].toInt(), wh[1].toInt());
  }
  if (c.colour) {
    if (*c.colour == "force-density") window.shellView()->setColourBy(ffgui::ShellView::ColourBy::ForceDensity);
    else if (*c.colour == "dual-length") window.shellView()->setColourBy(ffgui::ShellView::ColourBy::DualLength);
    else if (*c.colour != "height") return false;
  }
  return true;
}

// --plan-zoom F,X,Y: three finite numbers, F > 0 (a typo must not silently give another picture).
// Returns false for anything else.
bool parsePlanZoom(const QString& text, std::array<double, 3>& v) {
  const QStringList parts = text.split(',', Qt::SkipEmptyParts);
  bool ok = parts.size() == 3;
  for (int k = 0; ok && k < 3; ++k) {
    v[k] = parts[k].toDouble(&ok);
    ok = ok && std::isfinite(v[k]);
  }
  return ok && v[0] > 0;
}

using Zoom = std::optional<std::array<double, 3>>;

// The last scripted step: zoom the plan, let the views render the result, save the screenshot and
// quit with *exit_code.
void finish(ffgui::MainWindow& window, const QString& screenshot, bool do_quit, const Zoom& zoom,
            const std::shared_ptr<int>& exit_code) {
  if (zoom) window.planView()->zoomAt(QPointF((*zoom)[1], (*zoom)[2]), (*zoom)[0]);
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
}

// --run: solve (and with --pack, pack) once the event loop runs, then finish.
void scriptSolve(ffgui::MainWindow& window, bool do_pack, const std::function<void()>& done,
                 const std::shared_ptr<int>& exit_code) {
  QObject::connect(&window, &ffgui::MainWindow::solveFinished, &window,
                   [&window, done, do_pack, exit_code](bool ok, const QString& message) {
                     if (!ok) {
                       fail("solve failed: " + message);
                       return;
                     }
                     if (window.outcome() && !window.outcome()->result.converged) {
                       std::cerr << "formfind-gui: the shell is not converged: " << message.toStdString() << std::endl;
                       *exit_code = 2;
                     }
                     if (do_pack) window.runPacking();
                     else done();
                   });
  QObject::connect(&window, &ffgui::MainWindow::packingFinished, &window, [done](bool ok, const QString& message) {
    if (!ok) {
      fail("packing failed: " + message);
      return;
    }
    done();
  });
  QTimer::singleShot(0, &window, &ffgui::MainWindow::solve);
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
  const CommandLine c = parseCommandLine(app);

  ffgui::MainWindow window;
  if (!configureWindow(window, c)) return fail("--colour must be height, force-density or dual-length");
  window.show();
  if (c.open && !window.openProject(*c.open)) {
    if (c.scripted()) return 1;
  }
  Zoom zoom;
  if (c.plan_zoom) {
    std::array<double, 3> v{};
    if (!parsePlanZoom(*c.plan_zoom, v))
      return fail("--plan-zoom needs F,X,Y: three numbers, the factor F > 0 (e.g. 2,0.5,0)");
    zoom = v;
  }
  auto exit_code = std::make_shared<int>(0);  // 2: a shell came back, but not converged
  const QString screenshot = c.screenshot;
  const bool do_quit = c.quit;
  std::optional<double> blocks;
  if (c.blocks) {
    bool ok = false;
    blocks = c.blocks->toDouble(&ok);
    if (!ok) return fail("--blocks needs a thickness (a number)");
  }
  const auto done = [&window, screenshot, do_quit, zoom, exit_code, blocks] {
    if (blocks) {
      ff::BlockOptions options;
      options.thickness = *blocks;
      if (!window.blocks()->show(options)) {
        fail("cannot cut the shell into blocks");
        return;
      }
    }
    finish(window, screenshot, do_quit, zoom, exit_code);
  };
  if (c.run) {
    if (!c.open) return fail("--run needs --open PROJECT");
    scriptSolve(window, c.pack, done, exit_code);
  } else if (!screenshot.isEmpty() || do_quit) {
    done();
  }
  return app.exec();
}
