#include "ui/theme.hpp"

#include <QApplication>
#include <QFont>
#include <QPalette>
#include <QStyleFactory>
#include <functional>
#include <string>

namespace fg::ui {

void apply_dark_theme(QApplication& app) {
  app.setStyle(QStyleFactory::create("Fusion"));
  QPalette p;
  const QColor window(68, 68, 68), base(43, 43, 43), text(204, 204, 204), button(93, 93, 93),
      highlight(82, 133, 166), disabled(120, 120, 120);
  p.setColor(QPalette::Window, window);
  p.setColor(QPalette::WindowText, text);
  p.setColor(QPalette::Base, base);
  p.setColor(QPalette::AlternateBase, QColor(56, 56, 56));
  p.setColor(QPalette::ToolTipBase, QColor(255, 255, 220));
  p.setColor(QPalette::ToolTipText, Qt::black);
  p.setColor(QPalette::Text, text);
  p.setColor(QPalette::Button, button);
  p.setColor(QPalette::ButtonText, text);
  p.setColor(QPalette::BrightText, Qt::white);
  p.setColor(QPalette::Highlight, highlight);
  p.setColor(QPalette::HighlightedText, Qt::white);
  p.setColor(QPalette::Link, highlight.lighter(130));
  p.setColor(QPalette::PlaceholderText, disabled);
  for (auto role : {QPalette::WindowText, QPalette::Text, QPalette::ButtonText})
    p.setColor(QPalette::Disabled, role, disabled);
  app.setPalette(p);
  QFont font = app.font();
  font.setPointSizeF(9.5);  // Maya's dense UI, still readable at 1280x800
  app.setFont(font);
  app.setStyleSheet(
      "QDockWidget::title { background: #3a3a3a; padding: 4px; }"
      "QToolTip { border: 1px solid #222; }"
      "QGroupBox { border: 1px solid #555; margin-top: 8px; }"
      "QGroupBox::title { subcontrol-origin: margin; left: 6px; }");
}

QColor port_type_colour(std::string_view type) {
  struct Entry {
    std::string_view type;
    QColor colour;
  };
  static const Entry fixed[] = {
      {"Mesh", QColor(92, 170, 230)},
      {"Rig", QColor(224, 160, 64)},
      {"Animation", QColor(140, 200, 90)},
      {"Markers", QColor(220, 100, 180)},
      {"Weights", QColor(230, 210, 90)},
      {"Warp", QColor(90, 200, 190)},
      {"ExpressionSpace", QColor(170, 130, 230)},
      {"Supplement", QColor(230, 130, 90)},
      {"Report", QColor(150, 150, 220)},
      {"Any", QColor(180, 180, 180)},
      {"Double", QColor(120, 190, 160)},
      {"Int", QColor(110, 160, 210)},
      {"Bool", QColor(210, 120, 110)},
      {"String", QColor(200, 170, 140)},
  };
  for (const Entry& e : fixed)
    if (e.type == type) return e.colour;
  const auto hue = static_cast<int>(std::hash<std::string_view>{}(type) % 360);
  return QColor::fromHsv(hue, 120, 210);
}

QColor state_colour(graph::NodeState state) {
  switch (state) {
    case graph::NodeState::Clean:
      return QColor(96, 186, 96);
    case graph::NodeState::Dirty:
      return QColor(214, 170, 64);
    case graph::NodeState::Computing:
      return QColor(80, 150, 230);
    case graph::NodeState::Failed:
      return QColor(220, 70, 60);
  }
  return Qt::gray;
}

}  // namespace fg::ui
