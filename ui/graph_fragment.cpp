#include "ui/graph_fragment.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <unordered_map>

#include "graph/builtin_nodes.hpp"
#include "graph/error.hpp"
#include "graph/preset.hpp"
#include "graph/registry.hpp"

namespace fg::ui {
namespace {

using Json = nlohmann::ordered_json;

std::string node_of(const std::string& dotted) {
  return dotted.substr(0, dotted.find('.'));
}

const graph::PortSpec& output_spec(const graph::Graph& graph, const graph::Plug& plug) {
  const auto node = graph.node(plug.node);
  return node->outputs()[node->output_index(plug.port)];
}

const graph::PortSpec& input_spec(const graph::Graph& graph, const graph::Plug& plug) {
  const auto node = graph.node(plug.node);
  return node->inputs()[node->input_index(plug.port)];
}

}  // namespace

std::string unique_node_name(const graph::Graph& graph, const std::string& wanted) {
  if (graph.find(wanted) == graph::kNoNode) return wanted;
  std::string stem = wanted;
  while (!stem.empty() && std::isdigit(static_cast<unsigned char>(stem.back()))) stem.pop_back();
  for (int i = 1;; ++i) {
    std::string name = stem + std::to_string(i);
    if (graph.find(name) == graph::kNoNode) return name;
  }
}

std::string copy_fragment(const graph::Graph& graph, const std::vector<std::string>& names,
                          bool keep_exposed) {
  const std::set<std::string> chosen(names.begin(), names.end());
  Json all = Json::parse(graph::save_preset(graph));
  Json nodes = Json::array(), wires = Json::array(), exposed = Json::object(),
       positions = Json::object();
  for (const Json& n : all["nodes"])
    if (chosen.count(n["name"].get<std::string>())) nodes.push_back(n);
  for (const Json& w : all["wires"])
    if (chosen.count(node_of(w["from"])) && chosen.count(node_of(w["to"]))) wires.push_back(w);
  if (keep_exposed)
    for (const auto& [public_name, target] : all["exposed"].items())
      if (chosen.count(node_of(target))) exposed[public_name] = target;
  for (const auto& [name, xy] : all["ui"]["positions"].items())
    if (chosen.count(name)) positions[name] = xy;
  Json fragment;
  fragment["format_version"] = all["format_version"];
  fragment["nodes"] = std::move(nodes);
  fragment["wires"] = std::move(wires);
  fragment["exposed"] = std::move(exposed);
  fragment["ui"] = Json{{"positions", std::move(positions)}};
  return fragment.dump(2) + "\n";
}

std::unique_ptr<graph::Node> clone_node(const graph::Graph& source, graph::NodeId id) {
  const graph::Registry& registry = source.registry();
  const auto node = source.node(id);
  if (const auto* ref = dynamic_cast<const graph::ReferenceNode*>(node.get()))
    return graph::make_reference_node(registry, ref->path(), source.base_dir());
  if (const auto* group = dynamic_cast<const graph::GroupNode*>(node.get())) {
    // The inner graph is fixed once grouped, so a copy is its preset loaded again.
    auto inner = graph::load_preset(registry, graph::save_preset(group->inner()),
                                    "group '" + source.name(id) + "'", group->inner().base_dir());
    auto copy = std::make_unique<graph::GroupNode>(std::move(inner));
    registry.adopt(*copy, graph::kGroupType);
    return copy;
  }
  return registry.create(source.type(id));
}

std::vector<std::string> paste_fragment(graph::Graph& graph, std::string_view fragment, double dx,
                                        double dy, const std::string& source) {
  const auto pasted = graph::load_preset(graph.registry(), fragment, source, graph.base_dir());
  std::vector<std::string> added;
  try {
    std::unordered_map<graph::NodeId, graph::NodeId> to_new;
    for (graph::NodeId id : pasted->nodes()) {
      const std::string name = unique_node_name(graph, pasted->name(id));
      const graph::NodeId created = graph.add_node(clone_node(*pasted, id), name);
      added.push_back(name);
      to_new[id] = created;
      for (const graph::ParamSpec& spec : pasted->node(id)->params())
        graph.set_param(created, spec.name, pasted->param(id, spec.name));
      if (!pasted->enabled(id)) graph.set_enabled(created, false);
      if (auto xy = pasted->position(id)) graph.set_position(created, (*xy)[0] + dx, (*xy)[1] + dy);
    }
    for (const graph::Wire& w : pasted->wires())
      graph.connect({to_new.at(w.from.node), w.from.port}, {to_new.at(w.to.node), w.to.port});
  } catch (...) {
    for (auto it = added.rbegin(); it != added.rend(); ++it) graph.remove_node(graph.id(*it));
    throw;
  }
  return added;
}

std::string group_nodes(graph::Graph& graph, const std::vector<std::string>& names,
                        std::string group_name) {
  if (names.empty()) throw graph::EditError("group: no nodes selected");
  std::set<graph::NodeId> chosen;
  for (const std::string& name : names) chosen.insert(graph.id(name));
  const graph::Registry& registry = graph.registry();
  auto inner =
      graph::load_preset(registry, copy_fragment(graph, names, true), "group", graph.base_dir());

  // The selection's bounding box places the group and its inner Input / Output nodes.
  double min_x = 0, max_x = 0, sum_x = 0, sum_y = 0;
  int placed = 0;
  for (graph::NodeId id : chosen)
    if (auto xy = graph.position(id)) {
      min_x = placed ? std::min(min_x, (*xy)[0]) : (*xy)[0];
      max_x = placed ? std::max(max_x, (*xy)[0]) : (*xy)[0];
      sum_x += (*xy)[0];
      sum_y += (*xy)[1];
      ++placed;
    }

  using PlugKey = std::pair<graph::NodeId, std::string>;
  std::map<PlugKey, std::string> group_input, group_output;  // outer plug -> group port
  std::vector<graph::Wire> outgoing;
  for (const graph::Wire& w : graph.wires()) {
    const bool from_inside = chosen.count(w.from.node) > 0, to_inside = chosen.count(w.to.node) > 0;
    if (to_inside && !from_inside) {
      PlugKey key{w.from.node, w.from.port};
      if (!group_input.count(key)) {
        const std::string name =
            unique_node_name(*inner, graph.name(w.from.node) + "_" + w.from.port);
        std::string type = output_spec(graph, w.from).type;
        if (type == graph::kAnyType) type = input_spec(graph, w.to).type;
        const graph::NodeId input = inner->add_node(graph::kInputType, name);
        inner->set_param(input, "type", type);
        inner->set_position(input, min_x - 250, 80.0 * static_cast<double>(group_input.size()));
        group_input[key] = name;
      }
      inner->connect({inner->id(group_input[key]), "value"},
                     {inner->id(graph.name(w.to.node)), w.to.port});
    } else if (from_inside && !to_inside) {
      outgoing.push_back(w);
      PlugKey key{w.from.node, w.from.port};
      if (!group_output.count(key)) {
        const std::string name =
            unique_node_name(*inner, graph.name(w.from.node) + "_" + w.from.port);
        const graph::NodeId output = inner->add_node(graph::kOutputType, name);
        inner->set_param(output, "type", output_spec(graph, w.from).type);
        inner->set_position(output, max_x + 250, 80.0 * static_cast<double>(group_output.size()));
        inner->connect({inner->id(graph.name(w.from.node)), w.from.port}, {output, "value"});
        group_output[key] = name;
      }
    }
  }
  std::vector<std::string> exposed;
  for (const graph::ExposedParam& e : graph.exposed())
    if (chosen.count(e.node)) exposed.push_back(e.name);

  auto group = std::make_unique<graph::GroupNode>(std::move(inner));
  registry.adopt(*group, graph::kGroupType);

  // Everything that can fail has been checked; now the outer graph changes.
  for (graph::NodeId id : chosen) graph.remove_node(id);
  const graph::NodeId group_id = graph.add_node(std::move(group), std::move(group_name));
  if (placed) graph.set_position(group_id, sum_x / placed, sum_y / placed);
  for (const auto& [source, port] : group_input)
    graph.connect({source.first, source.second}, {group_id, port});
  for (const graph::Wire& w : outgoing)
    graph.connect({group_id, group_output.at({w.from.node, w.from.port})}, w.to);
  for (const std::string& public_name : exposed) graph.expose(public_name, group_id, public_name);
  return graph.name(group_id);
}

}  // namespace fg::ui
