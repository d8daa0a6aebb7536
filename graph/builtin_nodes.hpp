// Node types every registry has: Input (a value fed from code), Output (a named result), Group
// (a graph inside a node) and Reference (a preset file used as one node, see preset.hpp).
#pragma once

#include <functional>
#include <memory>
#include <mutex>

#include "graph/graph.hpp"
#include "graph/node.hpp"

namespace fg::graph {

class Registry;

inline constexpr const char* kInputType = "Input";
inline constexpr const char* kOutputType = "Output";
inline constexpr const char* kGroupType = "Group";
inline constexpr const char* kReferenceType = "Reference";

void register_builtin_nodes(Registry& registry);

// Outputs the value set with Graph::set_external_value, hashed by content like any value. Its
// "type" parameter names the expected port type ("Any" accepts all); inside a group each Input
// node becomes one input of the group.
class InputNode final : public Node {
 public:
  InputNode();
  void compute(ComputeContext& ctx) const override;
};

// Forwards its input; inside a group each Output node becomes one output of the group.
class OutputNode final : public Node {
 public:
  OutputNode();
  void compute(ComputeContext& ctx) const override;
};

// A node holding a graph: the inner Input nodes are its inputs, the inner Output nodes its
// outputs, the inner exposed parameters its parameters. The inner graph is fixed once the group
// is made (its structure is part of every output key); compute() evaluates it with the outer
// cache, executor, cancellation and output folder. Editing a group makes a new one
// (edit_group).
class GroupNode : public Node {
 public:
  explicit GroupNode(std::unique_ptr<Graph> inner);
  const Graph& inner() const { return *inner_; }
  void compute(ComputeContext& ctx) const override;
  void hash_instance(Hasher& h) const override { h.hash(structure_); }
  bool writes_files() const override { return writes_files_; }

 private:
  std::unique_ptr<Graph> inner_;
  std::vector<NodeId> input_nodes_;
  std::vector<Plug> output_plugs_;
  Hash128 structure_;
  bool writes_files_ = false;
  mutable std::mutex mutex_;  // one compute at a time drives the inner graph
};

// A Group loaded from a preset file; presets store only the path (plus parameter values).
class ReferenceNode final : public GroupNode {
 public:
  ReferenceNode(std::unique_ptr<Graph> inner, std::string path)
      : GroupNode(std::move(inner)), path_(std::move(path)) {}
  const std::string& path() const { return path_; }  // as written in the preset

 private:
  std::string path_;
};

// Edits the graph inside Group `id` of `outer`. A group's graph is never changed in place (an
// evaluation may be using it): `change` edits a copy (Graph::clone, with the group's current
// parameter values set on the exposed parameters they drive), and a new group made from the copy
// replaces the node (Graph::replace_node: same name and place, the wires on the ports that are
// still there, the parameters as the copy exposes them; the node and its downstream are dirtied
// unless nothing that affects values changed). `change` throwing leaves `outer` unchanged. A
// Reference's graph is its preset file's: EditError "'R' is a Reference to 'sub.json'...".
void edit_group(Graph& outer, NodeId id, const std::function<void(Graph& inner)>& change);

}  // namespace fg::graph
