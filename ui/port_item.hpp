// One port of a node box: a dot coloured by its wire type, inputs on the left, outputs on the
// right. While a wire is dragged, ports it cannot connect to are dimmed.
#pragma once

#include <QGraphicsItem>
#include <string>

namespace fg::ui {

class NodeItem;

class PortItem : public QGraphicsItem {
 public:
  enum { Type = UserType + 2 };
  static constexpr double kRadius = 6.0;

  PortItem(NodeItem* node, std::string name, std::string type, bool is_input,
           const std::string& doc);
  int type() const override { return Type; }
  QRectF boundingRect() const override;
  void paint(QPainter* painter, const QStyleOptionGraphicsItem*, QWidget*) override;

  NodeItem* node() const { return node_; }
  const std::string& name() const { return name_; }
  const std::string& port_type() const { return type_; }
  bool is_input() const { return is_input_; }
  QPointF centre() const { return scenePos(); }  // wires attach here
  // Could a wire dragged from `other` end here? Opposite directions, other nodes, equal types
  // (or Any). Cycles are left to the engine, which refuses them with a message.
  bool accepts(const PortItem& other) const;
  void set_dimmed(bool dimmed);
  bool dimmed() const { return dimmed_; }

 private:
  NodeItem* node_;
  std::string name_, type_;
  bool is_input_;
  bool dimmed_ = false;
};

}  // namespace fg::ui
