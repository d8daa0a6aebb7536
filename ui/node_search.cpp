#include "ui/node_search.hpp"

#include <QKeyEvent>
#include <QLineEdit>
#include <QListWidget>
#include <QVBoxLayout>

#include "graph/builtin_nodes.hpp"
#include "graph/registry.hpp"

namespace fg::ui {

NodeSearch::NodeSearch(const graph::Registry& registry, QWidget* parent)
    : QFrame(parent, Qt::Popup), filter_(new QLineEdit(this)), list_(new QListWidget(this)) {
  setFrameShape(QFrame::StyledPanel);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addWidget(filter_);
  layout->addWidget(list_);
  filter_->setPlaceholderText("Search nodes...");
  for (const graph::NodeTypeEntry* entry : registry.node_types()) {
    const std::string& name = entry->info->name;
    // A Group is made from a selection and a Reference from a file, not from an empty node.
    if (name == graph::kGroupType || name == graph::kReferenceType) continue;
    auto* item = new QListWidgetItem(QString::fromStdString(name), list_);
    item->setData(Qt::UserRole, QString::fromStdString(entry->info->category));
    item->setToolTip(QString::fromStdString(entry->info->doc));
  }
  resize(240, 320);
  connect(filter_, &QLineEdit::textChanged, this, &NodeSearch::refilter);
  connect(filter_, &QLineEdit::returnPressed, this, &NodeSearch::choose);
  connect(list_, &QListWidget::itemActivated, this, &NodeSearch::choose);
  connect(list_, &QListWidget::itemClicked, this, &NodeSearch::choose);
  filter_->installEventFilter(this);
}

void NodeSearch::popup(QPoint global_pos) {
  filter_->clear();
  refilter({});
  move(global_pos);
  show();
  filter_->setFocus();
}

QStringList NodeSearch::visible_types() const {
  QStringList types;
  for (int i = 0; i < list_->count(); ++i)
    if (!list_->item(i)->isHidden()) types.push_back(list_->item(i)->text());
  return types;
}

void NodeSearch::refilter(const QString& text) {
  QListWidgetItem* first = nullptr;
  for (int i = 0; i < list_->count(); ++i) {
    QListWidgetItem* item = list_->item(i);
    const bool match = item->text().contains(text, Qt::CaseInsensitive) ||
                       item->data(Qt::UserRole).toString().contains(text, Qt::CaseInsensitive);
    item->setHidden(!match);
    if (match && !first) first = item;
  }
  list_->setCurrentItem(first);
}

void NodeSearch::choose() {
  QListWidgetItem* item = list_->currentItem();
  if (!item || item->isHidden()) return;
  hide();
  emit type_chosen(item->text());
}

bool NodeSearch::eventFilter(QObject* watched, QEvent* event) {
  // Up / Down in the filter walk the visible list, so the hands stay on the keyboard.
  if (watched == filter_ && event->type() == QEvent::KeyPress) {
    const int key = static_cast<QKeyEvent*>(event)->key();
    if (key == Qt::Key_Down || key == Qt::Key_Up) {
      int row = list_->currentRow();
      const int step = key == Qt::Key_Down ? 1 : -1;
      for (int r = row + step; r >= 0 && r < list_->count(); r += step)
        if (!list_->item(r)->isHidden()) {
          list_->setCurrentRow(r);
          break;
        }
      return true;
    }
  }
  return QFrame::eventFilter(watched, event);
}

}  // namespace fg::ui
