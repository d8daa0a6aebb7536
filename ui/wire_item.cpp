#include "ui/wire_item.hpp"

#include <QPainter>
#include <QStyleOptionGraphicsItem>
#include <algorithm>
#include <cmath>

#include "ui/port_item.hpp"
#include "ui/theme.hpp"

namespace fg::ui {

WireItem::WireItem(PortItem* from, PortItem* to) : from_(from), to_(to) {
  setFlag(ItemIsSelectable);
  setZValue(-1);  // under the nodes
  setPen(QPen(port_type_colour(from->port_type()), 2.0));
  setToolTip(QString::fromStdString(from->port_type()));
  update_path();
}

QPainterPath WireItem::curve(QPointF from, QPointF to) {
  const double bend = std::max(40.0, std::abs(to.x() - from.x()) * 0.5);
  QPainterPath path(from);
  path.cubicTo(from + QPointF(bend, 0), to - QPointF(bend, 0), to);
  return path;
}

void WireItem::update_path() {
  setPath(curve(from_->centre(), to_->centre()));
}

void WireItem::paint(QPainter* painter, const QStyleOptionGraphicsItem* option, QWidget*) {
  painter->setRenderHint(QPainter::Antialiasing);
  QPen p = pen();
  if (option->state & QStyle::State_Selected) {
    p.setColor(QColor(255, 255, 255));
    p.setWidthF(3.0);
  }
  painter->setPen(p);
  painter->setBrush(Qt::NoBrush);
  painter->drawPath(path());
}

}  // namespace fg::ui
