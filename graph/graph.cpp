#include "graph/graph.hpp"

#include <algorithm>
#include <cctype>
#include <deque>

#include "graph/graph_impl.hpp"
#include "graph/registry.hpp"

namespace fg::graph {

const char* to_string(NodeState state) {
  switch (state) {
    case NodeState::Dirty:
      return "dirty";
    case NodeState::Computing:
      return "computing";
    case NodeState::Clean:
      return "clean";
    case NodeState::Failed:
      return "failed";
  }
  return "?";
}

NodeRecord& Graph::Impl::record(NodeId id) {
  auto it = records.find(id);
  if (it == records.end()) throw EditError("no node with id " + std::to_string(id));
  return it->second;
}

const NodeRecord& Graph::Impl::record(NodeId id) const {
  return const_cast<Graph::Impl*>(this)->record(id);
}

void Graph::Impl::notify(const std::function<void(GraphObserver&)>& call) {
  std::vector<GraphObserver*> targets;
  {
    std::lock_guard lock(observers_mutex);
    if (observers.empty()) return;  // the common headless case: no copy per node
    targets = observers;
  }
  for (GraphObserver* o : targets) call(*o);
}

namespace {

using Notes = std::vector<std::function<void(GraphObserver&)>>;

// Runs `apply` under the graph lock. `apply` validates before changing anything and returns true
// if it changed something values depend on: then running evaluations are cancelled and the
// generation bumped before the lock is released. Observers hear about it afterwards.
template <class Apply>
void edit(Graph::Impl& impl, Apply&& apply) {
  Notes notes;
  {
    std::lock_guard lock(impl.mutex);
    if (apply(notes)) {
      for (const CancelToken& t : impl.running) t.cancel();
      ++impl.generation;
    }
  }
  for (const auto& note : notes) impl.notify(note);
}

// Marks `start` and everything downstream dirty, stopping at nodes already dirty.
void mark_dirty(Graph::Impl& impl, NodeId start, Notes& notes) {
  std::vector<NodeId> stack{start};
  while (!stack.empty()) {
    NodeRecord& r = impl.record(stack.back());
    stack.pop_back();
    if (!r.clean) continue;
    r.clean = false;
    r.state = NodeState::Dirty;
    notes.push_back(
        [id = r.id](GraphObserver& o) { o.evaluation_state_changed(id, NodeState::Dirty); });
    for (const ConsumerRef& c : r.consumers) stack.push_back(c.node);
  }
}

void check_name(const std::string& name) {
  if (name.empty() || name.find('.') != std::string::npos ||
      std::all_of(name.begin(), name.end(), [](unsigned char c) { return std::isspace(c); }))
    throw EditError("invalid node name '" + name + "': must be non-empty and contain no '.'");
}

std::string auto_name(const Graph::Impl& impl, std::string_view type) {
  std::string stem;
  for (char c : type)
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '_') stem += c;
  if (stem.empty()) stem = "Node";
  for (int i = 1;; ++i) {
    std::string name = stem + std::to_string(i);
    if (!impl.by_name.count(name)) return name;
  }
}

std::string dotted(const NodeRecord& r, const std::string& port) {
  return r.name + "." + port;
}

bool compatible(const std::string& from_type, const std::string& to_type) {
  return from_type == to_type || from_type == kAnyType || to_type == kAnyType;
}

bool same_ports(const std::vector<PortSpec>& a, const std::vector<PortSpec>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const auto& x, const auto& y) {
    return x.name == y.name && x.type == y.type;
  });
}

// Whether replacing `a` by `b` (with parameters `b_params`) can change no value.
bool evaluates_alike(const NodeRecord& a, const Node& b, const std::vector<ParamValue>& b_params) {
  const Node& n = *a.node;
  if (n.type_info().name != b.type_info().name || n.type_info().version != b.type_info().version)
    return false;
  if (!same_ports(n.inputs(), b.inputs()) || !same_ports(n.outputs(), b.outputs())) return false;
  if (a.params != b_params || n.params().size() != b.params().size()) return false;
  for (std::size_t p = 0; p < b.params().size(); ++p)
    if (n.params()[p].name != b.params()[p].name) return false;
  Hasher ha, hb;
  n.hash_instance(ha);
  b.hash_instance(hb);
  return ha.finish() == hb.finish();
}

// replace_node's wires into `r` for the new node `fresh`: kept on inputs of the same name and a
// compatible type (renumbered), else removed.
std::vector<std::optional<SourceRef>> rewire_inputs(Graph::Impl& impl, NodeRecord& r,
                                                    const Node& fresh, Notes& notes) {
  std::vector<std::optional<SourceRef>> inputs(fresh.inputs().size());
  for (std::size_t i = 0; i < r.inputs.size(); ++i) {
    if (!r.inputs[i]) continue;
    NodeRecord& src = impl.record(r.inputs[i]->node);
    const std::string& port = r.node->inputs()[i].name;
    const int j = fresh.input_index(port);
    const std::string& from_type = src.node->outputs()[r.inputs[i]->output].type;
    for (auto c = src.consumers.begin(); c != src.consumers.end(); ++c) {
      if (c->node != r.id || c->input != static_cast<int>(i)) continue;
      if (j >= 0 && compatible(from_type, fresh.inputs()[j].type)) {
        c->input = j;
        inputs[j] = r.inputs[i];
      } else {
        Wire w{{src.id, src.node->outputs()[c->output].name}, {r.id, port}};
        notes.push_back([w](GraphObserver& o) { o.wire_changed(w, false); });
        src.consumers.erase(c);
      }
      break;
    }
  }
  return inputs;
}

// replace_node's wires out of `r`: kept from outputs of the same name and a compatible type.
void rewire_outputs(Graph::Impl& impl, NodeRecord& r, const Node& fresh, Notes& notes) {
  std::vector<ConsumerRef> kept;
  for (const ConsumerRef& c : r.consumers) {
    NodeRecord& dst = impl.record(c.node);
    const std::string& port = r.node->outputs()[c.output].name;
    const int o = fresh.output_index(port);
    if (o >= 0 && compatible(fresh.outputs()[o].type, dst.node->inputs()[c.input].type)) {
      kept.push_back(ConsumerRef{c.node, c.input, o});
      dst.inputs[c.input]->output = o;
      continue;
    }
    dst.inputs[c.input].reset();
    mark_dirty(impl, dst.id, notes);
    Wire w{{r.id, port}, {dst.id, dst.node->inputs()[c.input].name}};
    notes.push_back([w](GraphObserver& o) { o.wire_changed(w, false); });
  }
  r.consumers = std::move(kept);
}

}  // namespace

Graph::Graph(const Registry& registry) : registry_(registry), impl_(std::make_unique<Impl>()) {}
Graph::~Graph() {
  cancel_evaluations();
}

NodeId Graph::add_node(std::string_view type, std::string name) {
  return add_node(registry_.create(type), std::move(name));
}

NodeId Graph::add_node(std::unique_ptr<Node> node, std::string name) {
  if (!node) throw EditError("add_node: null node");
  if (!node->has_type())
    throw EditError(
        "add_node: the node has no registered type (make it with Registry::create "
        "or stamp it with Registry::adopt)");
  NodeId id = kNoNode;
  edit(*impl_, [&](Notes& notes) {
    if (name.empty()) name = auto_name(*impl_, node->type_info().name);
    check_name(name);
    if (impl_->by_name.count(name)) throw EditError("a node named '" + name + "' already exists");
    id = impl_->next_id++;
    NodeRecord r;
    r.id = id;
    r.name = name;
    for (const auto& p : node->params()) r.params.push_back(p.default_value);
    r.inputs.resize(node->inputs().size());
    r.node = std::move(node);
    impl_->records.emplace(id, std::move(r));
    impl_->order.push_back(id);
    impl_->by_name.emplace(name, id);
    notes.push_back([id](GraphObserver& o) { o.node_added(id); });
    return false;  // a new node changes no existing value
  });
  return id;
}

void Graph::remove_node(NodeId id) {
  edit(*impl_, [&](Notes& notes) {
    NodeRecord& r = impl_->record(id);
    for (std::size_t i = 0; i < r.inputs.size(); ++i) {
      if (!r.inputs[i]) continue;
      NodeRecord& src = impl_->record(r.inputs[i]->node);
      std::erase_if(src.consumers, [&](const ConsumerRef& c) { return c.node == id; });
      Wire w{{src.id, src.node->outputs()[r.inputs[i]->output].name},
             {id, r.node->inputs()[i].name}};
      notes.push_back([w](GraphObserver& o) { o.wire_changed(w, false); });
    }
    for (const ConsumerRef& c : r.consumers) {
      NodeRecord& dst = impl_->record(c.node);
      dst.inputs[c.input].reset();
      mark_dirty(*impl_, dst.id, notes);
      Wire w{{id, r.node->outputs()[c.output].name}, {dst.id, dst.node->inputs()[c.input].name}};
      notes.push_back([w](GraphObserver& o) { o.wire_changed(w, false); });
    }
    std::erase_if(impl_->exposed, [&](const ExposedParam& e) { return e.node == id; });
    std::erase(impl_->order, id);
    impl_->by_name.erase(r.name);
    notes.push_back([id, name = r.name](GraphObserver& o) { o.node_removed(id, name); });
    impl_->records.erase(id);
    return true;
  });
}

void Graph::replace_node(NodeId id, std::unique_ptr<Node> node) {
  if (!node || !node->has_type()) throw EditError("replace_node: a node of a registered type");
  const std::shared_ptr<const Node> fresh = std::move(node);
  edit(*impl_, [&](Notes& notes) {
    NodeRecord& r = impl_->record(id);
    std::vector<ParamValue> params;
    for (const ParamSpec& p : fresh->params()) params.push_back(p.default_value);
    const bool alike = evaluates_alike(r, *fresh, params) && (r.enabled || fresh->pass_through());
    r.inputs = rewire_inputs(*impl_, r, *fresh, notes);
    rewire_outputs(*impl_, r, *fresh, notes);
    std::erase_if(impl_->exposed, [&](const ExposedParam& e) {
      return e.node == id && fresh->param_index(e.param) < 0;
    });
    r.node = fresh;
    r.params = std::move(params);
    if (!fresh->pass_through()) r.enabled = true;
    if (!alike) mark_dirty(*impl_, id, notes);
    notes.push_back([id](GraphObserver& o) { o.node_replaced(id); });
    return !alike;
  });
}

std::unique_ptr<Graph> Graph::clone() const {
  auto copy = std::make_unique<Graph>(registry_);
  Impl& c = *copy->impl_;
  std::lock_guard lock(impl_->mutex);
  c.records = impl_->records;
  for (auto& [id, r] : c.records)
    if (r.state == NodeState::Computing) r.state = NodeState::Dirty;  // not computing in the copy
  c.order = impl_->order;
  c.by_name = impl_->by_name;
  c.exposed = impl_->exposed;
  c.base_dir = impl_->base_dir;
  c.output_dir = impl_->output_dir;
  c.ui_settings = impl_->ui_settings;
  c.next_id = impl_->next_id;
  return copy;
}

void Graph::rename_node(NodeId id, std::string name) {
  edit(*impl_, [&](Notes& notes) {
    NodeRecord& r = impl_->record(id);
    if (r.name == name) return false;
    check_name(name);
    if (impl_->by_name.count(name)) throw EditError("a node named '" + name + "' already exists");
    impl_->by_name.erase(r.name);
    impl_->by_name.emplace(name, id);
    notes.push_back([id, old = r.name](GraphObserver& o) { o.node_renamed(id, old); });
    r.name = std::move(name);
    return false;
  });
}

void Graph::connect(const Plug& from, const Plug& to) {
  edit(*impl_, [&](Notes& notes) {
    NodeRecord& src = impl_->record(from.node);
    NodeRecord& dst = impl_->record(to.node);
    const int out = src.node->output_index(from.port);
    if (out < 0) throw EditError("'" + dotted(src, from.port) + "' is not an output");
    const int in = dst.node->input_index(to.port);
    if (in < 0) throw EditError("'" + dotted(dst, to.port) + "' is not an input");
    if (const auto& existing = dst.inputs[in]) {
      const NodeRecord& old = impl_->record(existing->node);
      throw EditError("input '" + dotted(dst, to.port) + "' is already connected to '" +
                      dotted(old, old.node->outputs()[existing->output].name) + "'");
    }
    const std::string& from_type = src.node->outputs()[out].type;
    const std::string& to_type = dst.node->inputs()[in].type;
    if (!compatible(from_type, to_type))
      throw EditError("cannot connect '" + dotted(src, from.port) + "' (" + from_type + ") to '" +
                      dotted(dst, to.port) + "' (" + to_type + ")");
    // A cycle exists if src is reachable downstream of dst: find that path to name it.
    std::unordered_map<NodeId, NodeId> parent{{dst.id, kNoNode}};
    std::deque<NodeId> queue{dst.id};
    bool cycle = dst.id == src.id;
    while (!queue.empty() && !cycle) {
      const NodeRecord& r = impl_->record(queue.front());
      queue.pop_front();
      for (const ConsumerRef& c : r.consumers) {
        if (!parent.emplace(c.node, r.id).second) continue;
        if (c.node == src.id) {
          cycle = true;
          break;
        }
        queue.push_back(c.node);
      }
    }
    if (cycle) {
      std::vector<std::string> path;
      for (NodeId n = src.id; n != kNoNode; n = parent.count(n) ? parent[n] : kNoNode) {
        path.push_back(impl_->record(n).name);
        if (n == dst.id) break;
      }
      std::string text = src.name;
      for (auto it = path.rbegin(); it != path.rend(); ++it) text += " -> " + *it;
      throw EditError("connecting '" + dotted(src, from.port) + "' to '" + dotted(dst, to.port) +
                      "' would make a cycle: " + text);
    }
    dst.inputs[in] = SourceRef{src.id, out};
    src.consumers.push_back(ConsumerRef{dst.id, in, out});
    mark_dirty(*impl_, dst.id, notes);
    Wire w{{src.id, from.port}, {dst.id, to.port}};
    notes.push_back([w](GraphObserver& o) { o.wire_changed(w, true); });
    return true;
  });
}

void Graph::disconnect(const Plug& to) {
  edit(*impl_, [&](Notes& notes) {
    NodeRecord& dst = impl_->record(to.node);
    const int in = dst.node->input_index(to.port);
    if (in < 0) throw EditError("'" + dotted(dst, to.port) + "' is not an input");
    if (!dst.inputs[in]) return false;
    NodeRecord& src = impl_->record(dst.inputs[in]->node);
    const int out = dst.inputs[in]->output;
    std::erase_if(src.consumers,
                  [&](const ConsumerRef& c) { return c.node == dst.id && c.input == in; });
    dst.inputs[in].reset();
    mark_dirty(*impl_, dst.id, notes);
    Wire w{{src.id, src.node->outputs()[out].name}, {dst.id, to.port}};
    notes.push_back([w](GraphObserver& o) { o.wire_changed(w, false); });
    return true;
  });
}

void Graph::set_param(NodeId id, std::string_view param, const ParamValue& value) {
  edit(*impl_, [&](Notes& notes) {
    NodeRecord& r = impl_->record(id);
    const int p = r.node->param_index(param);
    if (p < 0)
      throw EditError("node '" + r.name + "' has no parameter '" + std::string(param) + "'");
    const ParamSpec& spec = r.node->params()[p];
    ParamValue coerced = spec.coerce(value, "node '" + r.name + "' parameter '" + spec.name + "'");
    if (coerced == r.params[p]) return false;
    r.params[p] = std::move(coerced);
    mark_dirty(*impl_, id, notes);
    notes.push_back([id, name = spec.name](GraphObserver& o) { o.param_changed(id, name); });
    return true;
  });
}

void Graph::set_enabled(NodeId id, bool enabled) {
  edit(*impl_, [&](Notes& notes) {
    NodeRecord& r = impl_->record(id);
    if (r.enabled == enabled) return false;
    if (!enabled && !r.node->pass_through())
      throw EditError("node '" + r.name + "' (" + r.node->type_info().name +
                      ") has no pass-through and cannot be disabled");
    r.enabled = enabled;
    mark_dirty(*impl_, id, notes);
    notes.push_back([id](GraphObserver& o) { o.param_changed(id, "enabled"); });
    return true;
  });
}

void Graph::set_external_value(NodeId id, ValuePtr value) {
  edit(*impl_, [&](Notes& notes) {
    NodeRecord& r = impl_->record(id);
    const bool same =
        r.external == value || (r.external && value && r.external->hash() == value->hash());
    if (same) return false;
    r.external = std::move(value);
    mark_dirty(*impl_, id, notes);
    notes.push_back([id](GraphObserver& o) { o.param_changed(id, "value"); });
    return true;
  });
}

void Graph::expose(std::string public_name, NodeId id, std::string param) {
  edit(*impl_, [&](Notes&) {
    const NodeRecord& r = impl_->record(id);
    if (public_name.empty()) throw EditError("exposed parameter with an empty name");
    if (r.node->param_index(param) < 0)
      throw EditError("cannot expose '" + r.name + "." + param + "': no such parameter");
    for (const auto& e : impl_->exposed)
      if (e.name == public_name)
        throw EditError("exposed parameter '" + public_name + "' already exists");
    impl_->exposed.push_back(ExposedParam{std::move(public_name), id, std::move(param)});
    return false;
  });
}

void Graph::unexpose(std::string_view public_name) {
  edit(*impl_, [&](Notes&) {
    std::erase_if(impl_->exposed, [&](const ExposedParam& e) { return e.name == public_name; });
    return false;
  });
}

namespace {
const ExposedParam& find_exposed(const Graph::Impl& impl, std::string_view public_name) {
  for (const auto& e : impl.exposed)
    if (e.name == public_name) return e;
  throw EditError("no exposed parameter named '" + std::string(public_name) + "'");
}
}  // namespace

void Graph::set_exposed(std::string_view public_name, const ParamValue& value) {
  ExposedParam e;
  {
    std::lock_guard lock(impl_->mutex);
    e = find_exposed(*impl_, public_name);
  }
  set_param(e.node, e.param, value);
}

ParamValue Graph::exposed_value(std::string_view public_name) const {
  std::lock_guard lock(impl_->mutex);
  const ExposedParam& e = find_exposed(*impl_, public_name);
  const NodeRecord& r = impl_->record(e.node);
  return r.params[r.node->param_index(e.param)];
}

ParamSpec Graph::exposed_spec(std::string_view public_name) const {
  std::lock_guard lock(impl_->mutex);
  const ExposedParam& e = find_exposed(*impl_, public_name);
  const NodeRecord& r = impl_->record(e.node);
  return r.node->params()[r.node->param_index(e.param)];
}

void Graph::touch(NodeId id) {
  edit(*impl_, [&](Notes& notes) {
    mark_dirty(*impl_, id, notes);
    return true;
  });
}

void Graph::refresh_files() {
  edit(*impl_, [&](Notes& notes) {
    for (NodeId id : impl_->order) {
      const NodeRecord& r = impl_->record(id);
      for (const ParamSpec& p : r.node->params())
        if (p.kind == ParamKind::Path && p.stamp_file) {
          mark_dirty(*impl_, id, notes);
          break;
        }
    }
    return true;
  });
}

void Graph::set_position(NodeId id, double x, double y) {
  std::lock_guard lock(impl_->mutex);
  impl_->record(id).position = std::array{x, y};
}

void Graph::set_base_dir(std::string dir) {
  edit(*impl_, [&](Notes&) {
    if (impl_->base_dir == dir) return false;
    impl_->base_dir = std::move(dir);
    for (NodeId id : impl_->order) impl_->record(id).clean = false;  // paths resolve anew
    return true;
  });
}

void Graph::set_output_dir(std::string dir) {
  edit(*impl_, [&](Notes& notes) {
    if (impl_->output_dir == dir) return false;
    impl_->output_dir = std::move(dir);
    for (NodeId id : impl_->order)
      if (impl_->record(id).node->writes_files()) mark_dirty(*impl_, id, notes);
    return true;
  });
}

void Graph::set_ui_setting(const std::string& key, std::string value) {
  std::lock_guard lock(impl_->mutex);
  if (value.empty())
    impl_->ui_settings.erase(key);
  else
    impl_->ui_settings[key] = std::move(value);
}

std::string Graph::output_dir() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->output_dir;
}

std::string Graph::ui_setting(std::string_view key) const {
  std::lock_guard lock(impl_->mutex);
  auto it = impl_->ui_settings.find(std::string(key));
  return it == impl_->ui_settings.end() ? std::string() : it->second;
}

std::map<std::string, std::string> Graph::ui_settings() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->ui_settings;
}

std::vector<NodeId> Graph::nodes() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->order;
}

NodeId Graph::find(std::string_view name) const {
  std::lock_guard lock(impl_->mutex);
  auto it = impl_->by_name.find(std::string(name));
  return it == impl_->by_name.end() ? kNoNode : it->second;
}

NodeId Graph::id(std::string_view name) const {
  const NodeId id = find(name);
  if (id == kNoNode) throw EditError("no node named '" + std::string(name) + "'");
  return id;
}

std::string Graph::name(NodeId id) const {
  std::lock_guard lock(impl_->mutex);
  return impl_->record(id).name;
}

std::string Graph::type(NodeId id) const {
  std::lock_guard lock(impl_->mutex);
  return impl_->record(id).node->type_info().name;
}

std::shared_ptr<const Node> Graph::node(NodeId id) const {
  std::lock_guard lock(impl_->mutex);
  return impl_->record(id).node;
}

ParamValue Graph::param(NodeId id, std::string_view param) const {
  std::lock_guard lock(impl_->mutex);
  const NodeRecord& r = impl_->record(id);
  const int p = r.node->param_index(param);
  if (p < 0) throw EditError("node '" + r.name + "' has no parameter '" + std::string(param) + "'");
  return r.params[p];
}

bool Graph::enabled(NodeId id) const {
  std::lock_guard lock(impl_->mutex);
  return impl_->record(id).enabled;
}

ValuePtr Graph::external_value(NodeId id) const {
  std::lock_guard lock(impl_->mutex);
  return impl_->record(id).external;
}

std::optional<std::array<double, 2>> Graph::position(NodeId id) const {
  std::lock_guard lock(impl_->mutex);
  return impl_->record(id).position;
}

std::string Graph::base_dir() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->base_dir;
}

std::vector<Wire> Graph::wires() const {
  std::lock_guard lock(impl_->mutex);
  std::vector<Wire> out;
  for (NodeId id : impl_->order) {
    const NodeRecord& dst = impl_->record(id);
    for (std::size_t i = 0; i < dst.inputs.size(); ++i) {
      if (!dst.inputs[i]) continue;
      const NodeRecord& src = impl_->record(dst.inputs[i]->node);
      out.push_back(Wire{{src.id, src.node->outputs()[dst.inputs[i]->output].name},
                         {id, dst.node->inputs()[i].name}});
    }
  }
  return out;
}

std::optional<Plug> Graph::source(const Plug& input) const {
  std::lock_guard lock(impl_->mutex);
  const NodeRecord& dst = impl_->record(input.node);
  const int in = dst.node->input_index(input.port);
  if (in < 0) throw EditError("'" + dotted(dst, input.port) + "' is not an input");
  if (!dst.inputs[in]) return std::nullopt;
  const NodeRecord& src = impl_->record(dst.inputs[in]->node);
  return Plug{src.id, src.node->outputs()[dst.inputs[in]->output].name};
}

std::vector<ExposedParam> Graph::exposed() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->exposed;
}

NodeState Graph::state(NodeId id) const {
  std::lock_guard lock(impl_->mutex);
  return impl_->record(id).state;
}

std::string Graph::error(NodeId id) const {
  std::lock_guard lock(impl_->mutex);
  return impl_->record(id).error;
}

CookStats Graph::cook_stats(NodeId id) const {
  std::lock_guard lock(impl_->mutex);
  return impl_->record(id).cook;
}

Hash128 Graph::structure_hash() const {
  std::lock_guard lock(impl_->mutex);
  Hasher h;
  for (NodeId id : impl_->order) {
    const NodeRecord& r = impl_->record(id);
    h.string(r.name).string(r.node->type_info().name).i64(r.node->type_info().version);
    h.boolean(r.enabled);
    for (const auto& p : r.params) hash_param(h, p);
    r.node->hash_instance(h);
    for (const auto& in : r.inputs) {
      if (!in) {
        h.u64(0);
        continue;
      }
      h.string(impl_->record(in->node).name).i64(in->output);
    }
  }
  for (const auto& e : impl_->exposed)
    h.string(e.name).string(impl_->record(e.node).name).string(e.param);
  return h.finish();
}

Plug Graph::plug(std::string_view text) const {
  const auto dot = text.find('.');
  if (dot == std::string_view::npos)
    throw EditError("'" + std::string(text) + "' is not of the form Node.port");
  return Plug{id(text.substr(0, dot)), std::string(text.substr(dot + 1))};
}

void Graph::add_observer(GraphObserver* observer) const {
  std::lock_guard lock(impl_->observers_mutex);
  impl_->observers.push_back(observer);
}

void Graph::remove_observer(GraphObserver* observer) const {
  std::lock_guard lock(impl_->observers_mutex);
  std::erase(impl_->observers, observer);
}

void Graph::cancel_evaluations() {
  std::lock_guard lock(impl_->mutex);
  for (const CancelToken& t : impl_->running) t.cancel();
}

}  // namespace fg::graph
