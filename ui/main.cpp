// facegraph-editor: the Qt6 node editor.
//   facegraph-editor [PRESET.json] [--evaluate] [--select NODE] [--screenshot FILE.png]
// --screenshot grabs the window (after the evaluation and the inspection, if asked) and quits:
// how the documentation's pictures are made, also without a display (QT_QPA_PLATFORM=offscreen).
#include <QApplication>
#include <QCommandLineParser>
#include <QTimer>
#include <cstdio>

#include "core/blas_threads.hpp"
#include "ui/main_window.hpp"
#include "ui/theme.hpp"

int main(int argc, char** argv) {
  fg::keep_blas_on_calling_thread();
  QApplication app(argc, argv);
  QApplication::setApplicationName("facegraph-editor");
  QApplication::setOrganizationName("facegraph");
  fg::ui::apply_dark_theme(app);

  QCommandLineParser parser;
  parser.setApplicationDescription("Node editor for facegraph presets");
  parser.addHelpOption();
  parser.addPositionalArgument("preset", "a graph preset (.json) to open");
  const QCommandLineOption evaluate("evaluate", "evaluate the graph once it is open");
  const QCommandLineOption select("select", "select this node", "NODE");
  const QCommandLineOption screenshot("screenshot", "save the window as FILE and quit", "FILE");
  parser.addOptions({evaluate, select, screenshot});
  parser.process(app);

  fg::ui::MainWindow window;
  window.show();
  const QStringList files = parser.positionalArguments();
  if (!files.isEmpty()) {
    if (!window.open_preset(files.front()) && parser.isSet(screenshot)) return 2;
  } else {
    window.offer_untitled_recovery();
  }

  // Scripted steps, each after the previous finished: evaluate, select, grab.
  auto grab = [&] {
    if (!parser.isSet(screenshot)) return;
    QTimer::singleShot(300, &app, [&] {
      const bool saved = window.grab().save(parser.value(screenshot));
      if (!saved)
        std::fprintf(stderr, "facegraph-editor: cannot write %s\n",
                     qPrintable(parser.value(screenshot)));
      app.exit(saved ? 0 : 1);
    });
  };
  auto choose = [&] {
    if (!parser.isSet(select)) return grab();
    QObject::connect(&window, &fg::ui::MainWindow::inspection_shown, &app, grab,
                     Qt::SingleShotConnection);
    window.select_node(parser.value(select));
  };
  if (parser.isSet(evaluate)) {
    QObject::connect(&window, &fg::ui::MainWindow::evaluation_finished, &app, choose,
                     Qt::SingleShotConnection);
    window.evaluate();
  } else {
    choose();
  }
  return app.exec();
}
