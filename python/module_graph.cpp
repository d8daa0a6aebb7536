#include "python/module_graph.hpp"

#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <future>
#include <map>
#include <mutex>
#include <set>

#include "graph/builtin_nodes.hpp"
#include "graph/error.hpp"
#include "graph/preset.hpp"
#include "nodes/face_nodes.hpp"
#include "python/convert.hpp"

namespace fg::python {
namespace {

using graph::NodeId;

py::object param_to_python(const graph::ParamValue& value) {
  return std::visit([](const auto& v) -> py::object { return py::cast(v); }, value);
}

graph::ParamValue param_from_python(const graph::ParamSpec& spec, const py::object& value,
                                    const std::string& context) {
  const bool textual = spec.kind == graph::ParamKind::String ||
                       spec.kind == graph::ParamKind::Path || spec.kind == graph::ParamKind::Enum;
  if (py::isinstance<py::str>(value)) {
    const auto text = value.cast<std::string>();
    if (textual) return text;
    return graph::parse_param(spec, text, context);  // "0.5", "true", "1,2,3" as --set takes them
  }
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  if (py::isinstance<py::int_>(value)) return value.cast<std::int64_t>();
  if (py::isinstance<py::float_>(value)) return value.cast<double>();
  if (py::isinstance<py::sequence>(value)) return value.cast<std::vector<double>>();
  // numpy scalars and other number-likes
  if (py::hasattr(value, "__float__")) return py::float_(value).cast<double>();
  throw graph::EditError(context + ": cannot use a Python " +
                         std::string(py::str(value.get_type().attr("__name__"))) + " value");
}

// The nodes `outputs` depend on (their upstream closure), for the progress fraction.
std::set<NodeId> upstream_closure(const graph::Graph& g, const std::vector<graph::Plug>& outputs) {
  std::multimap<NodeId, NodeId> inputs_of;  // node -> nodes wired into it
  for (const graph::Wire& w : g.wires()) inputs_of.emplace(w.to.node, w.from.node);
  std::set<NodeId> seen;
  std::vector<NodeId> stack;
  for (const graph::Plug& p : outputs) stack.push_back(p.node);
  while (!stack.empty()) {
    const NodeId id = stack.back();
    stack.pop_back();
    if (!seen.insert(id).second) continue;
    const auto [first, last] = inputs_of.equal_range(id);
    for (auto it = first; it != last; ++it) stack.push_back(it->second);
  }
  return seen;
}

// Collects node states and progress from worker threads; read by the evaluating thread.
class ProgressTracker final : public graph::GraphObserver {
 public:
  ProgressTracker(const graph::Graph& g, std::set<NodeId> nodes)
      : graph_(g), nodes_(std::move(nodes)) {}

  void evaluation_state_changed(NodeId id, graph::NodeState state) override {
    if (!nodes_.count(id)) return;
    std::lock_guard lock(mutex_);
    if (state == graph::NodeState::Clean || state == graph::NodeState::Failed) {
      fraction_[id] = 1.0;
    } else if (state == graph::NodeState::Computing) {
      fraction_[id] = 0.0;
      current_ = id;
    }
  }
  void node_progress(NodeId id, double fraction) override {
    if (!nodes_.count(id)) return;
    std::lock_guard lock(mutex_);
    fraction_[id] = std::clamp(fraction, 0.0, 1.0);
    current_ = id;
  }
  // (fraction of the planned work done, name of the node computing last)
  std::pair<double, std::string> snapshot() const {
    std::lock_guard lock(mutex_);
    double done = 0;
    for (const auto& [id, f] : fraction_) done += f;
    return {nodes_.empty() ? 1.0 : done / static_cast<double>(nodes_.size()),
            current_ == graph::kNoNode ? std::string() : graph_.name(current_)};
  }

 private:
  const graph::Graph& graph_;
  const std::set<NodeId> nodes_;
  mutable std::mutex mutex_;
  std::map<NodeId, double> fraction_;
  NodeId current_ = graph::kNoNode;
};

// Removes and adds the observer with the scope, also on exceptions.
class ObserverScope {
 public:
  ObserverScope(graph::Graph& g, graph::GraphObserver* o) : graph_(g), observer_(o) {
    graph_.add_observer(observer_);
  }
  ~ObserverScope() { graph_.remove_observer(observer_); }
  ObserverScope(const ObserverScope&) = delete;
  ObserverScope& operator=(const ObserverScope&) = delete;

 private:
  graph::Graph& graph_;
  graph::GraphObserver* observer_;
};

py::dict result_to_python(const graph::EvalResult& r) {
  py::dict d;
  d["value"] = r.ok() && r.value ? value_to_python(*r.value) : py::none();
  d["error"] = r.error;
  d["failed_node"] = r.failed_node;
  d["cause"] = r.cause;
  d["cancelled"] = r.cancelled;
  return d;
}

}  // namespace

ModuleGraph::ModuleGraph(const std::string& preset_path, int threads)
    : graph_(graph::load_preset_file(nodes::face_registry(), preset_path)),
      executor_(graph::make_tbb_executor(threads)),
      evaluator_(std::make_unique<graph::Evaluator>(*graph_, cache_, *executor_)) {}

py::list ModuleGraph::exposed() const {
  py::list out;
  for (const graph::ExposedParam& e : graph_->exposed()) {
    const graph::ParamSpec spec = graph_->exposed_spec(e.name);
    py::dict d;
    d["name"] = e.name;
    d["node"] = graph_->name(e.node);
    d["param"] = e.param;
    d["kind"] = graph::to_string(spec.kind);
    d["value"] = param_to_python(graph_->exposed_value(e.name));
    d["default"] = param_to_python(spec.default_value);
    d["doc"] = spec.doc;
    d["min"] = spec.min ? py::object(py::float_(*spec.min)) : py::none();
    d["max"] = spec.max ? py::object(py::float_(*spec.max)) : py::none();
    d["choices"] = spec.choices;
    out.append(d);
  }
  return out;
}

py::object ModuleGraph::get(const std::string& name) const {
  return param_to_python(graph_->exposed_value(name));
}

void ModuleGraph::set(const std::string& name, const py::object& value) {
  const graph::ParamSpec spec = graph_->exposed_spec(name);
  graph_->set_exposed(name, param_from_python(spec, value, "parameter '" + name + "'"));
}

py::list ModuleGraph::nodes() const {
  py::list out;
  for (NodeId id : graph_->nodes()) out.append(py::make_tuple(graph_->name(id), graph_->type(id)));
  return out;
}

py::object ModuleGraph::source(const std::string& input) const {
  const std::optional<graph::Plug> from = graph_->source(graph_->plug(input));
  if (!from) return py::none();
  return py::str(graph_->name(from->node) + "." + from->port);
}

py::object ModuleGraph::param(const std::string& node, const std::string& param) const {
  return param_to_python(graph_->param(graph_->id(node), param));
}

void ModuleGraph::set_param(const std::string& node, const std::string& param,
                            const py::object& value) {
  const NodeId id = graph_->id(node);
  const std::shared_ptr<const graph::Node> n = graph_->node(id);
  const int index = n->param_index(param);
  if (index < 0) throw graph::EditError("node '" + node + "' has no parameter '" + param + "'");
  graph_->set_param(id, param,
                    param_from_python(n->params()[index], value,
                                      "node '" + node + "' parameter '" + param + "'"));
}

void ModuleGraph::set_value(const std::string& node, graph::ValuePtr value) {
  NodeId id = graph_->id(node);
  const std::string type = graph_->type(id);
  if (type != graph::kInputType) {
    const std::vector<graph::PortSpec>& outputs = graph_->node(id)->outputs();
    // An OBJ sequence read frame by frame (Open Sequence, the presets' truth) given resident
    // frames: its wires go to the resident twin of each input (Error Report's truth for
    // truth_frames).
    const bool resident_frames = outputs.size() == 1 && outputs[0].type == "Frames" &&
                                 value->type() == std::string_view("Animation");
    if (!resident_frames && (outputs.size() != 1 || (outputs[0].type != value->type() &&
                                                     outputs[0].type != graph::kAnyType)))
      throw graph::EditError("node '" + node + "' (" + type + ") does not output a " +
                             std::string(value->type()) + ", so it cannot be given one");
    // Same name and wires, the value from code instead of the file.
    std::vector<graph::Plug> targets;
    for (const graph::Wire& w : graph_->wires())
      if (w.from.node == id) targets.push_back(w.to);
    constexpr std::string_view kFrames = "_frames";
    if (resident_frames)
      for (graph::Plug& to : targets)
        if (to.port.ends_with(kFrames)) to.port.resize(to.port.size() - kFrames.size());
    const auto position = graph_->position(id);
    graph_->remove_node(id);
    id = graph_->add_node(graph::kInputType, node);
    graph_->set_param(id, "type", std::string(value->type()));
    for (const graph::Plug& to : targets) graph_->connect({id, "value"}, to);
    if (position) graph_->set_position(id, (*position)[0], (*position)[1]);
  }
  graph_->set_external_value(id, std::move(value));
}

py::list ModuleGraph::evaluate(const std::vector<std::string>& outputs, const py::object& progress,
                               const graph::CancelToken& cancel, double interval) {
  std::vector<graph::Plug> plugs;
  for (const std::string& o : outputs) plugs.push_back(graph_->plug(o));
  ProgressTracker tracker(*graph_, upstream_closure(*graph_, plugs));
  ObserverScope scope(*graph_, &tracker);
  const auto period = std::chrono::duration<double>(std::max(interval, 0.001));
  // The run gets its own token so a callback can stop it without cancelling the caller's.
  const graph::CancelToken run = cancel.child();
  std::exception_ptr callback_error;
  // A callback answering False cancels the run (with the GIL held).
  const auto ask = [&] {
    const auto [fraction, node] = tracker.snapshot();
    const py::object answer = progress(fraction, node);
    if (py::isinstance<py::bool_>(answer) && !answer.cast<bool>()) run.cancel();
  };
  // One report before any work, so a callback can stop even a run too short to be polled.
  if (!progress.is_none()) ask();
  std::vector<graph::EvalResult> results;
  {
    py::gil_scoped_release release;
    auto future = std::async(std::launch::async, [&] { return evaluator_->evaluate(plugs, run); });
    while (future.wait_for(period) != std::future_status::ready) {
      py::gil_scoped_acquire acquire;
      try {
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C
        if (!progress.is_none() && !callback_error) ask();
      } catch (...) {
        callback_error = std::current_exception();
        run.cancel();
      }
    }
    results = future.get();
  }
  if (callback_error) std::rethrow_exception(callback_error);
  if (!progress.is_none()) progress(tracker.snapshot().first, py::str(""));
  py::list out;
  for (const graph::EvalResult& r : results) out.append(result_to_python(r));
  return out;
}

void bind_graph(py::module_& m) {
  py::class_<graph::CancelToken>(m, "CancelToken",
                                 "Cooperative cancellation; cancel() from any thread.")
      .def(py::init<>())
      .def("cancel", &graph::CancelToken::cancel)
      .def_property_readonly("cancelled", &graph::CancelToken::cancelled);

  py::class_<ModuleGraph>(m, "Graph", "A preset loaded for evaluation")
      .def(py::init<const std::string&, int>(), py::arg("preset_path"), py::arg("threads") = 0)
      .def("exposed", &ModuleGraph::exposed)
      .def("get", &ModuleGraph::get, py::arg("name"))
      .def("set", &ModuleGraph::set, py::arg("name"), py::arg("value"))
      .def("nodes", &ModuleGraph::nodes)
      .def("source", &ModuleGraph::source, py::arg("input"))
      .def("param", &ModuleGraph::param, py::arg("node"), py::arg("param"))
      .def("set_param", &ModuleGraph::set_param, py::arg("node"), py::arg("param"),
           py::arg("value"))
      .def("evaluate", &ModuleGraph::evaluate, py::arg("outputs"), py::arg("progress") = py::none(),
           py::arg("cancel") = graph::CancelToken(), py::arg("interval") = 0.05)
      .def("cancel", &ModuleGraph::cancel, py::call_guard<py::gil_scoped_release>());
}

}  // namespace fg::python
