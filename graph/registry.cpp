#include "graph/registry.hpp"

#include <algorithm>
#include <set>

#include "graph/builtin_nodes.hpp"

namespace fg::graph {

Registry::Registry() {
  register_type<bool>("true or false");
  register_type<std::int64_t>("64-bit integer");
  register_type<double>("double-precision number");
  register_type<std::string>("text");
  register_type<std::vector<double>>("list of numbers");
  register_builtin_nodes(*this);
}

void Registry::register_port_type(std::string name, std::string doc) {
  if (name.empty() || name == kAnyType)
    throw RegistryError("port type '" + name + "': reserved or empty name");
  if (auto it = port_types_.find(name); it != port_types_.end())
    throw RegistryError("port type '" + name + "' is already registered (by " + it->second.origin +
                        ")");
  port_types_.emplace(name, PortTypeInfo{name, std::move(doc), origin_});
  batch_ports_.push_back(std::move(name));
}

bool Registry::has_port_type(std::string_view name) const {
  return name == kAnyType || port_types_.find(name) != port_types_.end();
}

void Registry::register_node(NodeTypeInfo info, NodeFactory factory) {
  const std::string what = "node type '" + info.name + "'";
  if (info.name.empty()) throw RegistryError("node type with an empty name");
  if (info.version < 1) throw RegistryError(what + ": type version must be >= 1");
  if (!factory) throw RegistryError(what + ": no factory");
  if (auto it = node_types_.find(info.name); it != node_types_.end())
    throw RegistryError(what + " is already registered (by " + it->second.origin + ")");
  std::unique_ptr<Node> prototype = factory();
  if (!prototype) throw RegistryError(what + ": factory returned null");
  auto check_ports = [&](const std::vector<PortSpec>& ports, const char* kind) {
    std::set<std::string> seen;
    for (const auto& p : ports) {
      if (p.name.empty() || p.name.find('.') != std::string::npos)
        throw RegistryError(what + ": " + kind + " '" + p.name + "': empty or dotted name");
      if (!seen.insert(p.name).second)
        throw RegistryError(what + ": duplicate " + kind + " '" + p.name + "'");
      if (!has_port_type(p.type))
        throw RegistryError(what + ": " + kind + " '" + p.name + "' has unregistered type '" +
                            p.type + "'");
    }
  };
  check_ports(prototype->inputs(), "input");
  check_ports(prototype->outputs(), "output");
  std::set<std::string> params;
  for (const auto& p : prototype->params()) {
    if (p.name.empty() || !params.insert(p.name).second)
      throw RegistryError(what + ": empty or duplicate parameter '" + p.name + "'");
    try {
      p.coerce(p.default_value, "default");
    } catch (const EditError& e) {
      throw RegistryError(what + ": parameter '" + p.name + "': " + e.what());
    }
  }
  if (const auto& pt = prototype->pass_through()) {
    const auto& in = prototype->inputs()[pt->first];
    const auto& out = prototype->outputs()[pt->second];
    if (in.type != out.type && in.type != kAnyType && out.type != kAnyType)
      throw RegistryError(what + ": pass-through " + in.name + " -> " + out.name +
                          " joins different types");
  }
  std::string name = info.name;
  node_types_.emplace(name, NodeTypeEntry{std::make_shared<const NodeTypeInfo>(std::move(info)),
                                          std::move(factory), origin_});
  batch_nodes_.push_back(std::move(name));
}

void Registry::register_upgrader(std::string type, int from_version, Upgrader upgrader) {
  auto key = std::pair{std::move(type), from_version};
  if (upgraders_.count(key))
    throw RegistryError("upgrader for '" + key.first + "' from version " +
                        std::to_string(from_version) + " is already registered");
  upgraders_.emplace(key, std::move(upgrader));
  batch_upgraders_.push_back(std::move(key));
}

const NodeTypeEntry* Registry::find(std::string_view type) const {
  auto it = node_types_.find(type);
  return it == node_types_.end() ? nullptr : &it->second;
}

const Upgrader* Registry::upgrader(std::string_view type, int from_version) const {
  auto it = upgraders_.find(std::pair{std::string(type), from_version});
  return it == upgraders_.end() ? nullptr : &it->second;
}

std::vector<const PortTypeInfo*> Registry::port_types() const {
  std::vector<const PortTypeInfo*> out;
  for (const auto& [name, info] : port_types_) out.push_back(&info);
  return out;
}

std::vector<const NodeTypeEntry*> Registry::node_types() const {
  std::vector<const NodeTypeEntry*> out;
  for (const auto& [name, entry] : node_types_) out.push_back(&entry);
  std::stable_sort(out.begin(), out.end(),
                   [](auto* a, auto* b) { return a->info->category < b->info->category; });
  return out;
}

std::unique_ptr<Node> Registry::create(std::string_view type) const {
  const NodeTypeEntry* entry = find(type);
  if (!entry) throw EditError("unknown node type '" + std::string(type) + "'");
  std::unique_ptr<Node> node = entry->factory();
  node->type_ = entry->info;
  return node;
}

void Registry::adopt(Node& node, std::string_view type) const {
  const NodeTypeEntry* entry = find(type);
  if (!entry) throw EditError("unknown node type '" + std::string(type) + "'");
  node.type_ = entry->info;
}

void Registry::begin_batch(std::string origin) {
  origin_ = std::move(origin);
  batch_ports_.clear();
  batch_nodes_.clear();
  batch_upgraders_.clear();
}

void Registry::commit_batch() {
  begin_batch("builtin");
}

void Registry::rollback_batch() {
  for (const auto& n : batch_ports_) port_types_.erase(n);
  for (const auto& n : batch_nodes_) node_types_.erase(n);
  for (const auto& k : batch_upgraders_) upgraders_.erase(k);
  begin_batch("builtin");
}

}  // namespace fg::graph
