// The catalogue of port types and node types (like Maya's registerNode), plus the per-type
// preset upgraders. Register at start-up (built-ins, then plugins); afterwards it is read-only
// and may be shared by any number of graphs and threads.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "graph/node.hpp"

namespace fg::graph {

using NodeFactory = std::function<std::unique_ptr<Node>()>;

struct PortTypeInfo {
  std::string name;
  std::string doc;
  std::string origin;  // "builtin" or the plugin file that registered it
};

struct NodeTypeEntry {
  std::shared_ptr<const NodeTypeInfo> info;
  NodeFactory factory;
  std::string origin;
};

// What an upgrader may change when a preset holds an older type version: parameter values
// (keyed by name, as read from the file) and port names used by wires (old → new).
struct NodeUpgrade {
  std::map<std::string, ParamValue> params;
  std::map<std::string, std::string> renamed_ports;
};
// Turns a node saved at `from_version` into one of from_version + 1.
using Upgrader = std::function<void(NodeUpgrade&)>;

class Registry {
 public:
  // Holds the built-in port types (Bool, Int, Double, String, Doubles) and node types (Input,
  // Output, Group).
  Registry();
  // Not copyable: the built-in Group factory and every node's type entry point into it.
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;

  void register_port_type(std::string name, std::string doc = "");
  template <class T>
  void register_type(std::string doc = "") {
    register_port_type(std::string(ValueTraits<T>::name), std::move(doc));
  }

  // Validates the declaration (built once from the factory): unique non-empty names, known port
  // types, defaults within range; throws RegistryError naming the type.
  void register_node(NodeTypeInfo info, NodeFactory factory);
  template <class T>
  void register_node(NodeTypeInfo info) {
    register_node(std::move(info), [] { return std::make_unique<T>(); });
  }
  void register_upgrader(std::string type, int from_version, Upgrader upgrader);

  bool has_port_type(std::string_view name) const;
  const NodeTypeEntry* find(std::string_view type) const;
  const Upgrader* upgrader(std::string_view type, int from_version) const;
  std::vector<const PortTypeInfo*> port_types() const;
  std::vector<const NodeTypeEntry*> node_types() const;  // by category, then name

  // A new node of `type`; throws EditError if the type is unknown.
  std::unique_ptr<Node> create(std::string_view type) const;
  // Stamps a node built outside the factory (e.g. a Group from a preset) with its type entry.
  void adopt(Node& node, std::string_view type) const;

  // All-or-nothing registration for plugin loading: everything registered between begin and
  // rollback is removed again. `origin` is recorded on each entry for messages.
  void begin_batch(std::string origin);
  void commit_batch();
  void rollback_batch();

 private:
  std::map<std::string, PortTypeInfo, std::less<>> port_types_;
  std::map<std::string, NodeTypeEntry, std::less<>> node_types_;
  std::map<std::pair<std::string, int>, Upgrader> upgraders_;
  std::string origin_ = "builtin";
  std::vector<std::string> batch_ports_, batch_nodes_;
  std::vector<std::pair<std::string, int>> batch_upgraders_;
};

}  // namespace fg::graph
