#include "ui/auto_layout.hpp"

#include <algorithm>
#include <map>

#include "ui/node_item.hpp"

namespace fg::ui {
namespace {
constexpr double kColumn = NodeItem::kWidth + 90, kGap = 40, kHeader = 34, kRow = 20;
}

std::map<graph::NodeId, std::array<double, 2>> unpositioned_layout(const graph::Graph& graph) {
  std::map<graph::NodeId, std::array<double, 2>> layout;
  const std::vector<graph::NodeId> nodes = graph.nodes();
  std::vector<graph::NodeId> unplaced;
  double below = 0;  // new nodes go under the ones already placed
  bool any_placed = false;
  for (graph::NodeId id : nodes) {
    if (auto xy = graph.position(id)) {
      below = std::max(below, (*xy)[1] + 300);
      any_placed = true;
    } else {
      unplaced.push_back(id);
    }
  }
  if (unplaced.empty()) return layout;
  if (!any_placed) below = 0;

  // Longest-path depth; the graph is acyclic, so |nodes| relaxation rounds suffice.
  std::map<graph::NodeId, int> depth;
  const std::vector<graph::Wire> wires = graph.wires();
  for (std::size_t round = 0; round < nodes.size(); ++round) {
    bool changed = false;
    for (const graph::Wire& w : wires)
      if (depth[w.to.node] < depth[w.from.node] + 1) {
        depth[w.to.node] = depth[w.from.node] + 1;
        changed = true;
      }
    if (!changed) break;
  }
  std::map<int, double> column_height;
  for (graph::NodeId id : unplaced) {
    const int column = depth[id];
    const auto node = graph.node(id);
    const double height = kHeader + kRow * static_cast<double>(std::max(node->inputs().size(),
                                                                        node->outputs().size()));
    layout[id] = {column * kColumn, below + column_height[column]};
    column_height[column] += height + kGap;
  }
  return layout;
}

int place_unpositioned_nodes(graph::Graph& graph) {
  const auto layout = unpositioned_layout(graph);
  for (const auto& [id, xy] : layout) graph.set_position(id, xy[0], xy[1]);
  return static_cast<int>(layout.size());
}

}  // namespace fg::ui
