#include "ui/graph_scene.hpp"

#include <QApplication>
#include <QClipboard>
#include <QGraphicsSceneMouseEvent>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QUndoStack>
#include <limits>

#include "ui/auto_layout.hpp"
#include "ui/evaluation_worker.hpp"
#include "ui/graph_document.hpp"
#include "ui/node_item.hpp"
#include "ui/port_item.hpp"
#include "ui/wire_item.hpp"

namespace fg::ui {

GraphScene::GraphScene(GraphDocument& document, QObject* parent)
    : QGraphicsScene(parent), document_(document) {
  setBackgroundBrush(QColor(42, 42, 42));
  setItemIndexMethod(QGraphicsScene::NoIndex);  // items move a lot; scenes stay small
  connect(&document_, &GraphDocument::graph_reset, this, &GraphScene::rebuild);
  connect(&document_, &GraphDocument::node_added, this, [this](quint64 id) { add_node(id); });
  connect(&document_, &GraphDocument::node_removed, this, [this](quint64 id) { remove_node(id); });
  // A replaced node (an edited group) may have other ports: its box and wires are made anew.
  connect(&document_, &GraphDocument::node_replaced, this, [this](quint64 id) {
    const bool selected = node_item(id) && node_item(id)->isSelected();
    remove_node(id);
    add_node(id);
    for (const graph::Wire& w : document_.view().wires())
      if (w.from.node == id || w.to.node == id)
        wire_changed(w.from.node, QString::fromStdString(w.from.port), w.to.node,
                     QString::fromStdString(w.to.port), true);
    if (selected) node_item(id)->setSelected(true);
  });
  connect(&document_, &GraphDocument::node_renamed, this, [this](quint64 id) {
    if (NodeItem* item = node_item(id))
      item->set_name(QString::fromStdString(document_.view().name(id)));
  });
  connect(&document_, &GraphDocument::node_moved, this, [this](quint64 id) {
    if (NodeItem* item = node_item(id))
      if (auto xy = document_.view().position(id)) item->setPos((*xy)[0], (*xy)[1]);
  });
  connect(&document_, &GraphDocument::wire_changed, this, &GraphScene::wire_changed);
  connect(&document_, &GraphDocument::param_changed, this, [this](quint64 id, const QString& p) {
    if (NodeItem* item = node_item(id); item && p == "enabled")
      item->set_enabled(document_.view().enabled(id));
  });
  connect(&document_, &GraphDocument::state_changed, this, [this](quint64 id, int state) {
    // Only the notification says Computing (Graph::state() never does); the other states are
    // read back from the graph, as notifications from several threads can arrive out of order.
    if (NodeItem* item = node_item(id)) {
      item->set_state(state == static_cast<int>(graph::NodeState::Computing)
                          ? graph::NodeState::Computing
                          : document_.view().state(id),
                      QString::fromStdString(document_.view().error(id)));
      item->set_cook(document_.view().cook_stats(id));
    }
  });
  // A cancelled node is not always notified back to Dirty: once the worker is idle, nothing
  // computes, so the graph's states are the whole truth.
  connect(&document_.worker(), &EvaluationWorker::busy_changed, this, [this](bool busy) {
    if (!busy) sync_states();
  });
  connect(&document_, &GraphDocument::progress_changed, this, [this](quint64 id, double f) {
    if (NodeItem* item = node_item(id)) item->set_progress(f);
  });
  connect(this, &QGraphicsScene::selectionChanged, this,
          [this] { emit selected_nodes_changed(selected_names()); });
  rebuild();
}

GraphScene::~GraphScene() {
  // The base class deletes the items and may report selection changes on the way.
  blockSignals(true);
  nodes_.clear();
  wires_.clear();
}

void GraphScene::rebuild() {
  const QStringList selected = selected_names();
  drag_from_ = nullptr;
  drag_wire_ = nullptr;
  wires_.clear();
  nodes_.clear();
  {
    const QSignalBlocker block(this);
    clear();
  }
  const graph::Graph& g = document_.view();
  layout_ = unpositioned_layout(g);
  for (graph::NodeId id : g.nodes()) add_node(id);
  for (const graph::Wire& w : g.wires())
    wire_changed(w.from.node, QString::fromStdString(w.from.port), w.to.node,
                 QString::fromStdString(w.to.port), true);
  select_nodes(selected);
}

void GraphScene::add_node(graph::NodeId id) {
  if (nodes_.count(id)) return;
  auto* item = new NodeItem(document_.view(), id);
  item->setPos(model_position(id));
  addItem(item);
  nodes_[id] = item;
}

QPointF GraphScene::model_position(graph::NodeId id) const {
  if (const auto xy = document_.view().position(id)) return {(*xy)[0], (*xy)[1]};
  const auto it = layout_.find(id);
  return it == layout_.end() ? QPointF() : QPointF(it->second[0], it->second[1]);
}

void GraphScene::remove_node(graph::NodeId id) {
  auto it = nodes_.find(id);
  if (it == nodes_.end()) return;
  for (auto w = wires_.begin(); w != wires_.end();) {
    WireItem* wire = w->second;
    if (wire->from()->node() == it->second || wire->to()->node() == it->second) {
      w = wires_.erase(w);
      remove_wire(wire);
    } else {
      ++w;
    }
  }
  if (drag_from_ && drag_from_->node() == it->second) end_wire_drag({});
  NodeItem* item = it->second;
  nodes_.erase(it);  // first: deleting a selected item emits selectionChanged
  delete item;
}

void GraphScene::wire_changed(graph::NodeId from_node, const QString& from_port,
                              graph::NodeId to_node, const QString& to_port, bool connected) {
  const auto key = std::make_pair(to_node, to_port.toStdString());
  if (auto it = wires_.find(key); it != wires_.end()) {
    WireItem* wire = it->second;
    wires_.erase(it);
    remove_wire(wire);
  }
  if (!connected) return;
  NodeItem* from = node_item(from_node);
  NodeItem* to = node_item(to_node);
  if (!from || !to) return;
  PortItem* out = from->port(from_port.toStdString(), false);
  PortItem* in = to->port(to_port.toStdString(), true);
  if (!out || !in) return;
  auto* wire = new WireItem(out, in);
  addItem(wire);
  from->attach(wire);
  to->attach(wire);
  wires_[key] = wire;
}

void GraphScene::remove_wire(WireItem* wire) {
  wire->from()->node()->detach(wire);
  wire->to()->node()->detach(wire);
  delete wire;
}

void GraphScene::sync_states() {
  const graph::Graph& g = document_.view();
  for (const auto& [id, item] : nodes_) {
    item->set_state(g.state(id), QString::fromStdString(g.error(id)));
    item->set_cook(g.cook_stats(id));
  }
}

NodeItem* GraphScene::node_item(graph::NodeId id) const {
  auto it = nodes_.find(id);
  return it == nodes_.end() ? nullptr : it->second;
}

NodeItem* GraphScene::node_item(const QString& name) const {
  return node_item(document_.view().find(name.toStdString()));
}

std::vector<NodeItem*> GraphScene::node_items() const {
  std::vector<NodeItem*> items;
  for (graph::NodeId id : document_.view().nodes())
    if (NodeItem* item = node_item(id)) items.push_back(item);
  return items;
}

std::vector<WireItem*> GraphScene::wire_items() const {
  std::vector<WireItem*> items;
  for (const auto& [key, wire] : wires_) items.push_back(wire);
  return items;
}

WireItem* GraphScene::wire_into(const QString& node, const QString& input) const {
  auto it = wires_.find({document_.view().find(node.toStdString()), input.toStdString()});
  return it == wires_.end() ? nullptr : it->second;
}

QStringList GraphScene::selected_names() const {
  QStringList names;
  for (NodeItem* item : node_items())
    if (item->isSelected()) names.push_back(item->name());
  return names;
}

void GraphScene::select_nodes(const QStringList& names) {
  {
    const QSignalBlocker block(this);  // one notification, not one per item
    clearSelection();
    for (const QString& name : names)
      if (NodeItem* item = node_item(name)) item->setSelected(true);
  }
  emit selected_nodes_changed(selected_names());
}

void GraphScene::delete_selection() {
  const QStringList nodes = selected_names();
  std::vector<std::pair<QString, QString>> inputs;
  for (const auto& [key, wire] : wires_)
    if (wire->isSelected() && !nodes.contains(wire->to()->node()->name()))
      inputs.emplace_back(wire->to()->node()->name(), QString::fromStdString(key.second));
  if (nodes.isEmpty() && inputs.empty()) return;
  document_.undo_stack()->beginMacro("Delete");
  for (const auto& [node, input] : inputs) document_.disconnect_port(node, input);
  if (!nodes.isEmpty()) document_.remove_nodes(nodes);
  document_.undo_stack()->endMacro();
}

void GraphScene::toggle_bypass() {
  const QStringList names = selected_names();
  if (names.isEmpty()) return;
  document_.undo_stack()->beginMacro("Toggle bypass");
  for (const QString& name : names)
    if (NodeItem* item = node_item(name)) document_.set_enabled(name, !item->enabled());
  document_.undo_stack()->endMacro();
}

void GraphScene::group_selection() {
  QString group;
  if (document_.group(selected_names(), &group)) select_nodes({group});
}

QString GraphScene::copy_selection() const {
  const QStringList names = selected_names();
  if (names.isEmpty()) return {};
  const QString fragment = document_.copy(names);
  QApplication::clipboard()->setText(fragment);
  return fragment;
}

bool GraphScene::paste(const QString& fragment, QPointF at) {
  // The fragment's positions are those of the copied nodes: shift their top-left corner to `at`.
  QPointF top_left(std::numeric_limits<double>::max(), std::numeric_limits<double>::max());
  const QJsonObject positions = QJsonDocument::fromJson(fragment.toUtf8())
                                    .object()
                                    .value("ui")
                                    .toObject()
                                    .value("positions")
                                    .toObject();
  for (const QJsonValue& xy : positions) {
    top_left.setX(std::min(top_left.x(), xy.toArray().at(0).toDouble()));
    top_left.setY(std::min(top_left.y(), xy.toArray().at(1).toDouble()));
  }
  const QPointF offset = positions.isEmpty() ? QPointF() : at - top_left;
  QStringList pasted;
  if (!document_.paste(fragment, offset, &pasted)) return false;
  select_nodes(pasted);
  return true;
}

void GraphScene::duplicate_selection() {
  const QStringList names = selected_names();
  if (names.isEmpty()) return;
  QStringList pasted;
  if (document_.paste(document_.copy(names), QPointF(40, 40), &pasted)) select_nodes(pasted);
}

PortItem* GraphScene::port_at(QPointF scene_pos) const {
  // A little slack around the dot: ports are small targets.
  const double r = PortItem::kRadius + 4;
  for (QGraphicsItem* item : items(QRectF(scene_pos - QPointF(r, r), QSizeF(2 * r, 2 * r))))
    if (item->type() == PortItem::Type) return static_cast<PortItem*>(item);
  return nullptr;
}

bool GraphScene::begin_wire_drag(PortItem* from) {
  if (!from || drag_from_) return false;
  drag_from_ = from;
  drag_wire_ = addPath(WireItem::curve(from->centre(), from->centre()),
                       QPen(QColor(230, 230, 230), 2.0, Qt::DashLine));
  drag_wire_->setZValue(10);
  for (NodeItem* node : node_items()) {
    for (PortItem* p : node->inputs()) p->set_dimmed(p != from && !p->accepts(*from));
    for (PortItem* p : node->outputs()) p->set_dimmed(p != from && !p->accepts(*from));
  }
  return true;
}

void GraphScene::drag_wire_to(QPointF scene_pos) {
  if (!drag_from_) return;
  const QPointF port = drag_from_->centre();
  drag_wire_->setPath(drag_from_->is_input() ? WireItem::curve(scene_pos, port)
                                             : WireItem::curve(port, scene_pos));
}

bool GraphScene::end_wire_drag(QPointF scene_pos) {
  if (!drag_from_) return false;
  PortItem* from = drag_from_;
  drag_from_ = nullptr;
  delete drag_wire_;
  drag_wire_ = nullptr;
  for (NodeItem* node : node_items()) {
    for (PortItem* p : node->inputs()) p->set_dimmed(false);
    for (PortItem* p : node->outputs()) p->set_dimmed(false);
  }
  PortItem* to = port_at(scene_pos);
  if (!to || !to->accepts(*from)) return false;
  PortItem* out = from->is_input() ? to : from;
  PortItem* in = from->is_input() ? from : to;
  return document_.connect_ports(out->node()->name(), QString::fromStdString(out->name()),
                                 in->node()->name(), QString::fromStdString(in->name()));
}

void GraphScene::mousePressEvent(QGraphicsSceneMouseEvent* event) {
  if (event->button() == Qt::LeftButton)
    if (PortItem* port = port_at(event->scenePos())) {
      begin_wire_drag(port);
      event->accept();
      return;
    }
  QGraphicsScene::mousePressEvent(event);
}

void GraphScene::mouseMoveEvent(QGraphicsSceneMouseEvent* event) {
  if (drag_from_) {
    drag_wire_to(event->scenePos());
    event->accept();
    return;
  }
  QGraphicsScene::mouseMoveEvent(event);
}

void GraphScene::mouseReleaseEvent(QGraphicsSceneMouseEvent* event) {
  if (drag_from_ && event->button() == Qt::LeftButton) {
    end_wire_drag(event->scenePos());
    event->accept();
    return;
  }
  QGraphicsScene::mouseReleaseEvent(event);
  if (event->button() == Qt::LeftButton) commit_moves();
}

void GraphScene::commit_moves() {
  // Dragging moved the items; the document learns the new positions as one undoable move.
  std::map<QString, QPointF> moved;
  for (NodeItem* item : node_items()) {
    if (!item->isSelected()) continue;  // only selected items move
    if (model_position(item->id()) != item->pos()) moved[item->name()] = item->pos();
  }
  if (!moved.empty()) document_.move_nodes(moved);
}

}  // namespace fg::ui
