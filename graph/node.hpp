// A node type declares typed inputs, outputs and parameters and implements compute(). Hashing,
// caching, dirtiness, bypass and error wrapping live in the framework (evaluator.cpp), never in
// a node.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "graph/cancel.hpp"
#include "graph/error.hpp"
#include "graph/param.hpp"
#include "graph/value.hpp"

namespace fg::graph {

class Cache;
class Executor;
class Registry;

struct PortSpec {
  std::string name;
  std::string type;  // a registered port type name, or "Any"
  std::string doc;
  bool optional = false;  // inputs only: compute() runs without a wire (has_input() is false)
};

struct NodeTypeInfo {
  std::string name;      // unique, e.g. "TPS Match"
  std::string category;  // for menus, e.g. "Retarget"
  int version = 1;       // bump when parameters or ports change meaning; presets upgrade
  std::string doc;
};

class ComputeContext;

// What a node's last computation cost, recorded by the evaluator around compute() (never by a
// node): Graph::cook_stats() and ComputeContext::upstream_cooks() read it.
struct CookStats {
  double cook_ms = 0;            // wall time of the last compute() (a group's: its inner graph's)
  std::size_t output_bytes = 0;  // Value::byte_size() of what that compute() produced
  std::uint64_t cooks = 0;       // compute() calls since the node was added
  // The node was last dirty and its outputs were found in the cache under the new keys (an undo,
  // a value set back): nothing computed, and cook_ms and output_bytes stay the last compute's.
  bool cached = false;
};

// One node's cook, by name, as a report lists it.
struct NodeCook {
  std::string name;
  std::string type;
  CookStats stats;
};

class Node {
 public:
  virtual ~Node() = default;

  // Reads inputs and parameters from ctx and sets every output. May throw: a PortError blames a
  // port, any other exception blames the node. Long loops call ctx.check_cancelled() and
  // ctx.report_progress(). Must not touch shared mutable state: it can run on any thread.
  virtual void compute(ComputeContext& ctx) const = 0;

  // Instance state other than parameters that changes the outputs (a group's inner graph).
  virtual void hash_instance(Hasher&) const {}

  // Files the node reads that no parameter names, found from the parameters (`params` as
  // compute() sees them, paths resolved): a rig's description beside the rig. The evaluator keys
  // the node by their content (small files), so a rewrite re-runs the node even at the same size
  // within one tick of the file clock, where a size-and-mtime stamp would not see it.
  virtual std::vector<std::string> implied_input_files(const std::vector<ParamValue>&) const {
    return {};
  }

  // Whether the node writes files under the graph's output folder: by default, whether it has an
  // output parameter (ParamSpec::writes_file); a group, whether anything inside it does. Such a
  // node is dirtied by Graph::set_output_dir and keyed by the folder.
  virtual bool writes_files() const;

  const NodeTypeInfo& type_info() const { return *type_; }
  bool has_type() const { return type_ != nullptr; }  // set by Registry::create / adopt
  const std::vector<PortSpec>& inputs() const { return inputs_; }
  const std::vector<PortSpec>& outputs() const { return outputs_; }
  const std::vector<ParamSpec>& params() const { return params_; }
  int input_index(std::string_view name) const;  // -1 if absent
  int output_index(std::string_view name) const;
  int param_index(std::string_view name) const;
  // (input index, output index) forwarded when the node is disabled, if declared.
  const std::optional<std::pair<int, int>>& pass_through() const { return pass_through_; }

 protected:
  Node() = default;
  PortSpec& add_input(std::string name, std::string type, std::string doc = "");
  PortSpec& add_output(std::string name, std::string type, std::string doc = "");
  // Typed ports: the wire type is ValueTraits<T>::name, e.g. add_input<Rig>("target", "doc").
  template <class T>
  PortSpec& add_input(std::string name, std::string doc = "") {
    return add_input(std::move(name), std::string(ValueTraits<T>::name), std::move(doc));
  }
  template <class T>
  PortSpec& add_output(std::string name, std::string doc = "") {
    return add_output(std::move(name), std::string(ValueTraits<T>::name), std::move(doc));
  }
  ParamSpec& add_param(ParamSpec spec);
  void set_pass_through(std::string_view input, std::string_view output);

 private:
  friend class Registry;
  std::shared_ptr<const NodeTypeInfo> type_;
  std::vector<PortSpec> inputs_, outputs_;
  std::vector<ParamSpec> params_;
  std::optional<std::pair<int, int>> pass_through_;
};

// What compute() sees: its inputs, parameters, outputs to fill, cancellation and progress.
class ComputeContext {
 public:
  struct Bindings {
    const Node* node = nullptr;
    const std::string* node_name = nullptr;
    const std::vector<ValuePtr>* inputs = nullptr;  // per declared input, null if unwired
    const std::vector<ParamValue>* params = nullptr;
    std::vector<ValuePtr>* outputs = nullptr;
    const ValuePtr* external = nullptr;
    CancelToken cancel;
    std::function<void(double)> progress;
    Cache* cache = nullptr;
    Executor* executor = nullptr;
    std::function<std::vector<NodeCook>()> upstream_cooks;
    const std::string* output_dir = nullptr;  // the graph's (Graph::set_output_dir)
  };
  explicit ComputeContext(Bindings b) : b_(std::move(b)) {}

  const std::string& node_name() const { return *b_.node_name; }
  const Node& node() const { return *b_.node; }

  bool has_input(std::string_view port) const;
  // The value on input `port`; PortError if unwired.
  const ValuePtr& input(std::string_view port) const;
  // The payload as T; PortError naming the port if unwired or of another type.
  template <class T>
  const T& input_as(std::string_view port) const {
    const ValuePtr& v = input(port);
    if (const T* p = value_if<T>(*v)) return *p;
    throw PortError(std::string(port), "expected " + std::string(ValueTraits<T>::name) + ", got " +
                                           std::string(v->type()));
  }

  // The payload of input `port` as an owning pointer sharing the wire's value, for a result that
  // keeps it (shared_payload: the result's hash reuses the wire value's); errors as input_as.
  template <class T>
  std::shared_ptr<const T> shared_input(std::string_view port) const {
    input_as<T>(port);
    return shared_payload<T>(input(port));
  }

  const ParamValue& param(std::string_view name) const;
  // T is bool, std::int64_t, double, std::string (String, Path, Enum) or std::vector<double>.
  // Path parameters arrive resolved against the graph's base folder.
  template <class T>
  const T& param_as(std::string_view name) const {
    return std::get<T>(param(name));
  }

  void set_output(std::string_view port, ValuePtr value);
  template <class T>
  void output(std::string_view port, T value) {
    set_output(port, make_value<T>(std::move(value)));
  }

  // The value fed from code into an Input node (Graph::set_external_value), or null.
  const ValuePtr& external_value() const { return *b_.external; }

  bool cancelled() const { return b_.cancel.cancelled(); }
  void check_cancelled() const {
    if (cancelled()) throw Cancelled();
  }
  // fraction in [0, 1]; forwarded to GraphObserver::node_progress.
  void report_progress(double fraction) const {
    if (b_.progress) b_.progress(fraction);
  }

  // For nodes that evaluate a nested graph with the same cache, executor and cancellation.
  Cache& cache() const { return *b_.cache; }
  Executor& executor() const { return *b_.executor; }
  const CancelToken& cancel_token() const { return b_.cancel; }
  // The output folder of the graph this node is evaluated in ("" if none): a nested graph
  // resolves its output parameters against it too.
  const std::string& output_dir() const;

  // The recorded cook of every node upstream of this one (its inputs' sources, theirs, ...), in
  // the graph's node order: what a report writer lists as the timings of what fed it.
  std::vector<NodeCook> upstream_cooks() const {
    return b_.upstream_cooks ? b_.upstream_cooks() : std::vector<NodeCook>{};
  }

 private:
  Bindings b_;
};

}  // namespace fg::graph
