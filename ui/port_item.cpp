#include "ui/port_item.hpp"

#include <QCursor>
#include <QPainter>

#include "graph/value.hpp"
#include "ui/node_item.hpp"
#include "ui/theme.hpp"

namespace fg::ui {

PortItem::PortItem(NodeItem* node, std::string name, std::string type, bool is_input,
                   const std::string& doc)
    : QGraphicsItem(node),
      node_(node),
      name_(std::move(name)),
      type_(std::move(type)),
      is_input_(is_input) {
  setAcceptHoverEvents(true);
  setCursor(Qt::CrossCursor);
  QString tip = QString::fromStdString(name_ + " (" + type_ + ")");
  if (!doc.empty()) tip += "\n" + QString::fromStdString(doc);
  setToolTip(tip);
}

QRectF PortItem::boundingRect() const {
  const double r = kRadius + 2;
  return QRectF(-r, -r, 2 * r, 2 * r);
}

void PortItem::paint(QPainter* painter, const QStyleOptionGraphicsItem*, QWidget*) {
  QColor colour = port_type_colour(type_);
  if (dimmed_) colour = QColor(85, 85, 85);
  painter->setRenderHint(QPainter::Antialiasing);
  painter->setPen(QPen(QColor(30, 30, 30), 1.5));
  painter->setBrush(colour);
  painter->drawEllipse(QPointF(0, 0), kRadius, kRadius);
}

bool PortItem::accepts(const PortItem& other) const {
  if (other.is_input_ == is_input_ || other.node_ == node_) return false;
  return type_ == other.type_ || type_ == graph::kAnyType || other.type_ == graph::kAnyType;
}

void PortItem::set_dimmed(bool dimmed) {
  if (dimmed_ == dimmed) return;
  dimmed_ = dimmed;
  update();
}

}  // namespace fg::ui
