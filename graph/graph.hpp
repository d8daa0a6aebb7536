// The editable graph: nodes, wires, parameter values, exposed parameters and UI positions, with
// validation on every edit and an observer interface for editors. Thread-safe: an editor thread
// may edit while a worker evaluates (an edit cancels running evaluations first).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "graph/cancel.hpp"
#include "graph/node.hpp"

namespace fg::graph {

class Registry;

using NodeId = std::uint64_t;  // stable across renames; never reused within a graph
inline constexpr NodeId kNoNode = 0;

// One port of one node: an output (wire source) or an input (wire target).
struct Plug {
  NodeId node = kNoNode;
  std::string port;
  friend bool operator==(const Plug&, const Plug&) = default;
};

struct Wire {
  Plug from;  // an output
  Plug to;    // an input
  friend bool operator==(const Wire&, const Wire&) = default;
};

enum class NodeState { Dirty, Computing, Clean, Failed };
const char* to_string(NodeState state);

struct ExposedParam {
  std::string name;  // public, stable: what presets, the CLI (--set) and groups use
  NodeId node = kNoNode;
  std::string param;
};

// Callbacks come after the edit is applied and the graph unlocked, so an observer may query the
// graph. Evaluation callbacks (state, progress) come from worker threads: a UI must hand them
// to its own thread.
class GraphObserver {
 public:
  virtual ~GraphObserver() = default;
  virtual void node_added(NodeId) {}
  virtual void node_removed(NodeId, const std::string& /*name*/) {}
  virtual void node_renamed(NodeId, const std::string& /*old_name*/) {}
  // replace_node(): the node has a new object, maybe other ports and parameters (the wires it
  // lost were reported as disconnected first).
  virtual void node_replaced(NodeId) {}
  virtual void wire_changed(const Wire&, bool /*connected*/) {}
  virtual void param_changed(NodeId, const std::string& /*param*/) {}
  virtual void evaluation_state_changed(NodeId, NodeState) {}
  virtual void node_progress(NodeId, double /*fraction*/) {}
};

class Graph {
 public:
  explicit Graph(const Registry& registry);
  ~Graph();
  Graph(const Graph&) = delete;
  Graph& operator=(const Graph&) = delete;

  const Registry& registry() const { return registry_; }
  // A copy with the same node ids, names, parameters, wires, positions, exposures, folders, ui
  // settings and evaluation memo (clean nodes stay clean); nodes are shared, being immutable.
  // Not its observers.
  std::unique_ptr<Graph> clone() const;

  // --- editing (each throws EditError naming what is wrong, and then changes nothing) ---
  // An empty name becomes the type name plus a number ("Blur1"). Names are unique.
  NodeId add_node(std::string_view type, std::string name = "");
  // A node built by the caller (e.g. a Group); it must carry a registered type.
  NodeId add_node(std::unique_ptr<Node> node, std::string name = "");
  void remove_node(NodeId id);  // and its wires and exposures
  // Puts `node` (of a registered type) in place of node `id`, which keeps its id, name, position
  // and bypass flag (where the new node can be bypassed). Wires stay on ports of the same name
  // and a compatible type, the others are removed; the parameters become the new node's
  // defaults; exposures of parameters it lacks go. The node and its downstream become dirty
  // unless the two nodes evaluate alike (same type, ports, parameters and instance hash).
  void replace_node(NodeId id, std::unique_ptr<Node> node);
  void rename_node(NodeId id, std::string name);
  // from must be an output, to an input with no wire yet, types equal (or either "Any"), and the
  // wire may not close a cycle ("cycle: A -> B -> A").
  void connect(const Plug& from, const Plug& to);
  void disconnect(const Plug& to);  // no-op if the input is unwired
  // Setting a value equal to the current one changes nothing and dirties nothing.
  void set_param(NodeId id, std::string_view param, const ParamValue& value);
  void set_enabled(NodeId id, bool enabled);  // disabling needs a declared pass-through
  // Feeds a value from code into a node (an Input node outputs it). Identical content (same
  // hash) dirties nothing.
  void set_external_value(NodeId id, ValuePtr value);

  void expose(std::string public_name, NodeId id, std::string param);
  void unexpose(std::string_view public_name);
  void set_exposed(std::string_view public_name, const ParamValue& value);

  // Marks a node and its downstream dirty without changing it (its key is recomputed on the next
  // evaluation; unchanged inputs still hit the cache).
  void touch(NodeId id);
  // touch() on every node with a tracked file parameter (ParamSpec::track_file): after files
  // changed on disk, only the nodes reading them (and what depends on them) recompute.
  void refresh_files();

  void set_position(NodeId id, double x, double y);
  // Path parameters are resolved against this folder (a preset's folder) when evaluated.
  void set_base_dir(std::string dir);
  // Relative values of output parameters (ParamSpec::writes_file) are resolved against this
  // folder when evaluated; "" leaves them as given. Nodes with one become dirty when it changes.
  void set_output_dir(std::string dir);
  // Editor settings saved in the preset's "ui" section beside the positions (e.g. the
  // document's output folder), by key; they take no part in evaluation. "" removes one.
  void set_ui_setting(const std::string& key, std::string value);

  // --- queries ---
  std::vector<NodeId> nodes() const;         // creation order
  NodeId find(std::string_view name) const;  // kNoNode if absent
  NodeId id(std::string_view name) const;    // EditError if absent
  std::string name(NodeId id) const;
  std::string type(NodeId id) const;
  std::shared_ptr<const Node> node(NodeId id) const;
  ParamValue param(NodeId id, std::string_view param) const;
  bool enabled(NodeId id) const;
  ValuePtr external_value(NodeId id) const;
  std::optional<std::array<double, 2>> position(NodeId id) const;
  std::string base_dir() const;
  std::string output_dir() const;
  std::string ui_setting(std::string_view key) const;  // "" if unset
  std::map<std::string, std::string> ui_settings() const;
  std::vector<Wire> wires() const;  // by target node creation order, then input order
  std::optional<Plug> source(const Plug& input) const;
  std::vector<ExposedParam> exposed() const;
  ParamValue exposed_value(std::string_view public_name) const;
  ParamSpec exposed_spec(std::string_view public_name) const;
  NodeState state(NodeId id) const;
  std::string error(NodeId id) const;  // last evaluation error, empty if none
  // What the node's last compute() cost (zeros before its first); recorded by the evaluator.
  CookStats cook_stats(NodeId id) const;
  // Hash of everything that affects evaluation: types, versions, names, parameters, enabled
  // flags, wires (not positions). Groups use it as their instance hash.
  Hash128 structure_hash() const;

  // Plug from "Node.port" text; EditError if the node is unknown.
  Plug plug(std::string_view dotted) const;

  // Observing changes nothing, so a const graph (a group's) can be observed too.
  void add_observer(GraphObserver* observer) const;
  void remove_observer(GraphObserver* observer) const;

  // Requests cancellation of every evaluation running on this graph (edits do this first).
  void cancel_evaluations();

  struct Impl;  // shared with the evaluator (graph_impl.hpp)
  Impl& impl() const { return *impl_; }

 private:
  const Registry& registry_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fg::graph
