// The node editor's scene: a view of the GraphDocument. Items follow the document's signals
// (nodes, wires, names, bypass, positions, evaluation state and progress) and every user
// gesture — wiring by dragging between ports, moving, deleting, pasting — becomes a document
// edit, hence an undo command. The scene never changes the graph itself.
#pragma once

#include <QGraphicsScene>
#include <QStringList>
#include <array>
#include <map>
#include <utility>
#include <vector>

#include "graph/graph.hpp"

namespace fg::ui {

class GraphDocument;
class NodeItem;
class PortItem;
class WireItem;

class GraphScene : public QGraphicsScene {
  Q_OBJECT
 public:
  explicit GraphScene(GraphDocument& document, QObject* parent = nullptr);
  ~GraphScene() override;
  GraphDocument& document() const { return document_; }

  NodeItem* node_item(graph::NodeId id) const;
  NodeItem* node_item(const QString& name) const;
  std::vector<NodeItem*> node_items() const;  // graph order
  std::vector<WireItem*> wire_items() const;
  WireItem* wire_into(const QString& node, const QString& input) const;

  QStringList selected_names() const;  // graph order
  void sync_states();                  // every badge from the graph's state
  void select_nodes(const QStringList& names);

  // Edits of the selection (each one undo step).
  void delete_selection();  // selected nodes, and selected wires are disconnected
  void toggle_bypass();
  void group_selection();
  QString copy_selection() const;  // also put on the clipboard
  // Pastes a fragment with its top-left node at `at` and selects what was pasted.
  bool paste(const QString& fragment, QPointF at);
  void duplicate_selection();

  // Starts, continues and ends a wire drag as the mouse would (public for tests and the view).
  bool begin_wire_drag(PortItem* from);
  void drag_wire_to(QPointF scene_pos);
  bool end_wire_drag(QPointF scene_pos);
  PortItem* wire_drag_source() const { return drag_from_; }

 signals:
  void selected_nodes_changed(QStringList names);

 protected:
  void mousePressEvent(QGraphicsSceneMouseEvent* event) override;
  void mouseMoveEvent(QGraphicsSceneMouseEvent* event) override;
  void mouseReleaseEvent(QGraphicsSceneMouseEvent* event) override;

 private:
  void rebuild();
  void add_node(graph::NodeId id);
  void remove_node(graph::NodeId id);
  void wire_changed(graph::NodeId from_node, const QString& from_port, graph::NodeId to_node,
                    const QString& to_port, bool connected);
  void remove_wire(WireItem* wire);
  void commit_moves();
  PortItem* port_at(QPointF scene_pos) const;

  GraphDocument& document_;
  // Where the nodes of the graph shown that have no position are drawn (a group's graph
  // written without them, which the scene cannot edit).
  QPointF model_position(graph::NodeId id) const;
  std::map<graph::NodeId, std::array<double, 2>> layout_;
  std::map<graph::NodeId, NodeItem*> nodes_;
  std::map<std::pair<graph::NodeId, std::string>, WireItem*> wires_;  // by input
  PortItem* drag_from_ = nullptr;
  QGraphicsPathItem* drag_wire_ = nullptr;
};

}  // namespace fg::ui
