#include "ui/breadcrumb_bar.hpp"

#include <QHBoxLayout>
#include <QLabel>
#include <QToolButton>

#include "ui/graph_document.hpp"

namespace fg::ui {
namespace {
const QString kSeparator = QString::fromUtf8(" \u203a ");  // ›
}

BreadcrumbBar::BreadcrumbBar(GraphDocument& document, QWidget* parent)
    : QWidget(parent),
      document_(document),
      layout_(new QHBoxLayout(this)),
      badge_(new QLabel(this)) {
  layout_->setContentsMargins(6, 2, 6, 2);
  layout_->setSpacing(0);
  badge_->setStyleSheet(
      "QLabel { background: #7a5a1e; color: #f4e4c4; border-radius: 3px; padding: 1px 6px; }");
  layout_->addStretch(1);
  layout_->addWidget(badge_);
  connect(&document_, &GraphDocument::view_changed, this, &BreadcrumbBar::rebuild);
  rebuild();
}

QString BreadcrumbBar::text() const {
  QStringList names;
  for (const QToolButton* b : segments_) names.push_back(b->text());
  return names.join(kSeparator);
}

void BreadcrumbBar::rebuild() {
  for (QWidget* w : parts_) {  // later: a segment's click may be what brought us here
    layout_->removeWidget(w);
    w->hide();
    w->deleteLater();
  }
  parts_.clear();
  segments_.clear();
  const QStringList path = document_.view_path();
  for (int level = 0; level <= path.size(); ++level) {
    if (level > 0) {
      auto* separator = new QLabel(kSeparator, this);
      layout_->insertWidget(static_cast<int>(parts_.size()), separator);
      separator->show();  // now, not when the layout next gets to it
      parts_.push_back(separator);
    }
    auto* segment = new QToolButton(this);
    segment->setAutoRaise(true);
    segment->setText(level == 0 ? QString("Root") : path[level - 1]);
    const bool shown = level == path.size();
    if (shown) segment->setStyleSheet("QToolButton { font-weight: bold; }");
    segment->setToolTip(shown ? QString("the level shown") : "Go up to " + segment->text());
    connect(segment, &QToolButton::clicked, this, [this, level] { document_.go_to_level(level); });
    layout_->insertWidget(static_cast<int>(parts_.size()), segment);
    segment->show();
    parts_.push_back(segment);
    segments_.push_back(segment);
  }
  const QString read_only = document_.view_read_only();
  badge_->setText("read-only");
  badge_->setToolTip(read_only);
  badge_->setVisible(!read_only.isEmpty());
}

}  // namespace fg::ui
