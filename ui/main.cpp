// facegraph-editor: the Qt6 node editor. `facegraph-editor [PRESET.json]`.
#include <QApplication>
#include <QCommandLineParser>

#include "ui/main_window.hpp"
#include "ui/theme.hpp"

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QApplication::setApplicationName("facegraph-editor");
  QApplication::setOrganizationName("facegraph");
  fg::ui::apply_dark_theme(app);

  QCommandLineParser parser;
  parser.setApplicationDescription("Node editor for facegraph presets");
  parser.addHelpOption();
  parser.addPositionalArgument("preset", "a graph preset (.json) to open");
  parser.process(app);

  fg::ui::MainWindow window;
  window.show();
  const QStringList files = parser.positionalArguments();
  if (!files.isEmpty())
    window.open_preset(files.front());
  else
    window.offer_untitled_recovery();
  return app.exec();
}
