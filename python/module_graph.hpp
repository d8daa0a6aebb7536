// A loaded preset as the Python module sees it: exposed parameters, values fed from numpy in
// place of the preset's Load nodes, and evaluation that releases the GIL, reports progress on
// the calling thread and can be cancelled.
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <string>
#include <vector>

#include "graph/cache.hpp"
#include "graph/cancel.hpp"
#include "graph/evaluator.hpp"
#include "graph/executor.hpp"
#include "graph/graph.hpp"

namespace fg::python {

namespace py = pybind11;

class ModuleGraph {
 public:
  // Loads a preset with the face registry (built-in nodes plus FACEGRAPH_PLUGIN_PATH plugins).
  // threads: evaluation threads, 0 for all cores.
  ModuleGraph(const std::string& preset_path, int threads);

  // [{name, node, param, kind, value, default, doc, min, max, choices}] in preset order.
  py::list exposed() const;
  py::object get(const std::string& name) const;
  // A Python bool / int / float / str / sequence of floats, or text parsed as `--set` does.
  void set(const std::string& name, const py::object& value);

  // [(name, type)] in creation order.
  py::list nodes() const;
  // The "Node.port" output wired into the input `input` ("Node.port"), or None.
  py::object source(const std::string& input) const;
  // A node parameter, e.g. to read a Load node's path.
  py::object param(const std::string& node, const std::string& param) const;
  void set_param(const std::string& node, const std::string& param, const py::object& value);

  // Feeds `value` where node `node` (a Load node of the preset, or an Input node) produced its
  // output: the first call replaces the node by an Input node of the same name and wires; later
  // calls only set the value (equal content dirties nothing).
  void set_value(const std::string& node, graph::ValuePtr value);

  // Evaluates "Node.port" outputs; returns one dict {value, error, failed_node, cause,
  // cancelled} per output. progress(fraction, node_name) is called on this thread every
  // `interval` seconds with the GIL held; returning False cancels, as does `cancel`.
  py::list evaluate(const std::vector<std::string>& outputs, const py::object& progress,
                    const graph::CancelToken& cancel, double interval);

  // Cancels every evaluation of this graph (from any thread).
  void cancel() { graph_->cancel_evaluations(); }

 private:
  std::unique_ptr<graph::Graph> graph_;
  std::unique_ptr<graph::Executor> executor_;
  graph::Cache cache_;  // kept across evaluate() calls: only what changed recomputes
  std::unique_ptr<graph::Evaluator> evaluator_;
};

void bind_graph(py::module_& m);
void bind_values(py::module_& m);

}  // namespace fg::python
