// A node box: name and type in a header coloured by category, typed ports with labels, a
// state badge (cached, dirty, running with progress, error with the message as tooltip) and the
// last cook's time and memory (graph::CookStats) beside the type.
// Bypassed nodes are drawn faded with a "bypassed" strip.
#pragma once

#include <QGraphicsItem>
#include <QString>
#include <vector>

#include "graph/graph.hpp"

namespace fg::ui {

class PortItem;
class WireItem;

class NodeItem : public QGraphicsItem {
 public:
  enum { Type = UserType + 1 };
  static constexpr double kWidth = 180.0;

  // Reads the node's ports and current state from `graph`.
  NodeItem(const graph::Graph& graph, graph::NodeId id);
  int type() const override { return Type; }
  QRectF boundingRect() const override;
  void paint(QPainter* painter, const QStyleOptionGraphicsItem* option, QWidget*) override;

  graph::NodeId id() const { return id_; }
  QString name() const { return name_; }
  const std::vector<PortItem*>& inputs() const { return inputs_; }
  const std::vector<PortItem*>& outputs() const { return outputs_; }
  PortItem* port(const std::string& name, bool is_input) const;

  void set_name(const QString& name);
  void set_enabled(bool enabled);
  bool enabled() const { return enabled_; }
  // `error` is the last evaluation error (Failed), shown as the badge's tooltip.
  void set_state(graph::NodeState state, const QString& error = {});
  graph::NodeState state() const { return state_; }
  void set_progress(double fraction);
  void set_cook(const graph::CookStats& stats);
  const graph::CookStats& cook() const { return cook_; }
  QString cook_label() const;  // what the box shows: "12.3 ms · 4.1 MB", "" before a cook
  double progress() const { return progress_; }
  QString badge_tooltip() const;

  void attach(WireItem* wire) { wires_.push_back(wire); }
  void detach(WireItem* wire);

 protected:
  QVariant itemChange(GraphicsItemChange change, const QVariant& value) override;

 private:
  double height() const;
  QRectF badge_rect() const;

  graph::NodeId id_;
  QString name_, type_name_, category_;
  bool enabled_ = true;
  graph::NodeState state_ = graph::NodeState::Dirty;
  QString error_;
  double progress_ = 0;
  graph::CookStats cook_;
  std::vector<PortItem*> inputs_, outputs_;
  std::vector<WireItem*> wires_;
};

}  // namespace fg::ui
