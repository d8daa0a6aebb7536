// Positions for nodes that have none (presets written by hand or by tools carry no "ui"
// section): columns by depth — the longest chain of wires from a node without inputs — and
// rows in graph order within a column.
#pragma once

#include <array>
#include <map>

#include "graph/graph.hpp"

namespace fg::ui {

// Sets a position on every node of `graph` that has none; placed nodes stay where they are
// and the new ones go below them. Returns how many nodes were placed.
int place_unpositioned_nodes(graph::Graph& graph);
// Where place_unpositioned_nodes would put them, without setting anything: how the node editor
// shows a group's or Reference's graph written without positions.
std::map<graph::NodeId, std::array<double, 2>> unpositioned_layout(const graph::Graph& graph);

}  // namespace fg::ui
