// A wire: a horizontal-tangent cubic curve from an output port to an input port, in the
// output's type colour. Selectable (Delete disconnects it).
#pragma once

#include <QGraphicsPathItem>

namespace fg::ui {

class PortItem;

class WireItem : public QGraphicsPathItem {
 public:
  enum { Type = UserType + 3 };
  WireItem(PortItem* from, PortItem* to);
  int type() const override { return Type; }
  PortItem* from() const { return from_; }
  PortItem* to() const { return to_; }
  void update_path();  // after either node moved
  void paint(QPainter* painter, const QStyleOptionGraphicsItem* option, QWidget* widget) override;

  // The curve between two scene points, also drawn for the wire being dragged.
  static QPainterPath curve(QPointF from, QPointF to);

 private:
  PortItem* from_;
  PortItem* to_;
};

}  // namespace fg::ui
