// The level the node editor shows, above the canvas: Root › Group › ..., each segment a button
// that goes back to that level (GraphDocument::go_to_level). Inside a Reference a "read-only"
// badge says whose preset file the graph is (its tooltip: why edits are refused).
#pragma once

#include <QString>
#include <QWidget>
#include <vector>

class QHBoxLayout;
class QLabel;
class QToolButton;

namespace fg::ui {

class GraphDocument;

class BreadcrumbBar : public QWidget {
  Q_OBJECT
 public:
  explicit BreadcrumbBar(GraphDocument& document, QWidget* parent = nullptr);
  // The path as shown, "Root › G › H".
  QString text() const;
  // One button per level, the root first; the last is the level shown.
  const std::vector<QToolButton*>& segments() const { return segments_; }
  QLabel* read_only_badge() const { return badge_; }

 private:
  void rebuild();

  GraphDocument& document_;
  QHBoxLayout* layout_;
  QLabel* badge_;
  std::vector<QToolButton*> segments_;
  std::vector<QWidget*> parts_;  // segments and separators, rebuilt with the path
};

}  // namespace fg::ui
