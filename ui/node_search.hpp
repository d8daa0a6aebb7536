// The Tab menu: a searchable list of the registry's node types that pops up at the cursor;
// typing filters by name or category, Enter (or a click) picks the highlighted type.
#pragma once

#include <QFrame>
#include <QStringList>

class QLineEdit;
class QListWidget;

namespace fg::graph {
class Registry;
}

namespace fg::ui {

class NodeSearch : public QFrame {
  Q_OBJECT
 public:
  NodeSearch(const graph::Registry& registry, QWidget* parent = nullptr);
  // Shows the popup with its top-left at `global_pos`, filter cleared and focused.
  void popup(QPoint global_pos);
  QLineEdit* filter() const { return filter_; }
  QListWidget* list() const { return list_; }
  QStringList visible_types() const;

 signals:
  void type_chosen(QString type);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void refilter(const QString& text);
  void choose();
  QLineEdit* filter_;
  QListWidget* list_;
};

}  // namespace fg::ui
