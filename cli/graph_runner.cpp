#include "cli/graph_runner.hpp"

#include <unistd.h>

#include <tbb/global_control.h>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>

#include "core/error.hpp"
#include "core/retarget_report.hpp"
#include "graph/error.hpp"
#include "graph/evaluator.hpp"
#include "graph/plugin.hpp"
#include "graph/preset.hpp"
#include "nodes/face_nodes.hpp"
#include "nodes/face_values.hpp"

namespace fg::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<graph::NodeId> nodes_of_type(const graph::Graph& g, const char* type) {
  std::vector<graph::NodeId> out;
  for (graph::NodeId id : g.nodes())
    if (g.type(id) == type) out.push_back(id);
  return out;
}

void apply_set(graph::Graph& g, const std::string& assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set " + assignment + ": expected NAME=VALUE");
  const std::string name = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  bool known = false;
  for (const graph::ExposedParam& e : g.exposed()) known = known || e.name == name;
  if (!known)
    throw InputError("--set " + name + ": the graph exposes no parameter '" + name +
                     "' (it exposes: " + exposed_names(g) + ")");
  // A path typed on the command line is relative to the current folder, as in any program (paths
  // inside a preset stay relative to the preset's folder).
  const graph::ParamSpec spec = g.exposed_spec(name);
  const bool relative_path =
      spec.kind == graph::ParamKind::Path && !text.empty() && fs::path(text).is_relative();
  try {
    g.set_exposed(name,
                  graph::parse_param(
                      spec, relative_path ? fs::absolute(text).lexically_normal().string() : text,
                      "--set " + name));
  } catch (const graph::EditError& e) {
    throw InputError(e.what());
  }
}

// The sample presets read the case `facegraph sample --out DIR` writes; say so when it is absent.
std::string missing_input_hint(const fs::path& resolved) {
  fs::path dir;
  for (fs::path p = resolved; !p.empty() && p != p.parent_path(); p = p.parent_path())
    if (p.filename() == "sample" && p.parent_path().filename() == "out") dir = p;
  if (dir.empty()) return "";
  return "; generate the procedural sample case with: facegraph sample --out " +
         fs::path(dir).lexically_normal().string();
}

// Every exposed Path parameter must name an existing file (unless its node is optional).
void check_exposed_inputs(const graph::Graph& g) {
  for (const graph::ExposedParam& e : g.exposed()) {
    const graph::ParamSpec spec = g.exposed_spec(e.name);
    if (spec.kind != graph::ParamKind::Path) continue;
    const std::string value = std::get<std::string>(g.exposed_value(e.name));
    const graph::NodeId node = e.node;
    const bool optional =
        g.type(node) == nodes::kLoadAnimation && std::get<bool>(g.param(node, "optional"));
    if (optional) continue;
    if (value.empty() && e.param == "regions") continue;  // regions.json is optional
    const fs::path resolved =
        fs::path(value).is_absolute() ? fs::path(value) : fs::path(g.base_dir()) / value;
    if (value.empty() || !fs::exists(resolved))
      throw InputError("parameter '" + e.name + "' (" + g.name(node) + "." + e.param + "): " +
                       (value.empty()
                            ? std::string("no file given")
                            : "'" + resolved.lexically_normal().string() + "' does not exist") +
                       missing_input_hint(resolved));
  }
}

// Progress lines: a bar on a terminal, one line per finished node otherwise, or JSON lines.
class ProgressPrinter final : public graph::GraphObserver {
 public:
  ProgressPrinter(const graph::Graph& g, std::string log, bool quiet, std::string command)
      : graph_(g),
        command_(std::move(command)),
        json_(log == "json"),
        quiet_(quiet),
        tty_(isatty(fileno(stderr)) != 0) {
    total_ = g.nodes().size();
  }
  void evaluation_state_changed(graph::NodeId id, graph::NodeState state) override {
    if (quiet_ || (state != graph::NodeState::Clean && state != graph::NodeState::Failed)) return;
    std::lock_guard lock(mutex_);
    ++done_;
    const std::string name = graph_.name(id);
    if (json_) {
      std::cerr << json{{"event", "node"},
                        {"node", name},
                        {"type", graph_.type(id)},
                        {"state", graph::to_string(state)},
                        {"done", done_}}
                       .dump()
                << "\n";
    } else if (tty_) {
      const size_t width = 30,
                   filled = std::min(width, width * done_ / std::max<size_t>(total_, 1));
      std::cerr << "\r[" << std::string(filled, '#') << std::string(width - filled, ' ') << "] "
                << done_ << " " << name << "\033[K" << std::flush;
    } else {
      std::cerr << command_ << ": [" << done_ << "] " << name
                << (state == graph::NodeState::Clean ? " done" : " failed") << "\n";
    }
  }
  void finish() {
    if (!quiet_ && !json_ && tty_ && done_ > 0) std::cerr << "\n";
  }

 private:
  const graph::Graph& graph_;
  std::string command_;
  bool json_, quiet_, tty_;
  std::mutex mutex_;
  size_t done_ = 0, total_ = 0;
};

std::string kind_name(graph::ParamKind kind) {
  return graph::to_string(kind);
}

json param_json(const graph::ParamSpec& p) {
  json j = {{"name", p.name},
            {"kind", kind_name(p.kind)},
            {"default", graph::format_param(p.default_value)},
            {"doc", p.doc}};
  if (p.min) j["min"] = *p.min;
  if (p.max) j["max"] = *p.max;
  if (!p.choices.empty()) j["choices"] = p.choices;
  return j;
}

json ports_json(const std::vector<graph::PortSpec>& ports) {
  json a = json::array();
  for (const graph::PortSpec& p : ports)
    a.push_back({{"name", p.name}, {"type", p.type}, {"doc", p.doc}, {"optional", p.optional}});
  return a;
}

std::string range_text(const graph::ParamSpec& p) {
  std::string out;
  if (!p.choices.empty()) {
    for (const std::string& c : p.choices) {
      if (!out.empty()) out += " / ";
      out += c;
    }
  } else if (p.min || p.max) {
    out += '[';
    if (p.min) out += graph::format_param(*p.min);
    out += ", ";
    if (p.max) out += graph::format_param(*p.max);
    out += ']';
  }
  return out;
}

// A fresh node of the type, or null for types that cannot be made empty (a Reference needs a file).
std::unique_ptr<graph::Node> make_node(const graph::Registry& registry,
                                       const graph::NodeTypeEntry& entry) {
  try {
    return registry.create(entry.info->name);
  } catch (const std::exception&) {
    return nullptr;
  }
}

}  // namespace

std::string exposed_names(const graph::Graph& g) {
  std::string names;
  for (const graph::ExposedParam& e : g.exposed()) names += (names.empty() ? "" : ", ") + e.name;
  return names.empty() ? "(none)" : names;
}

const graph::Registry& face_registry() {
  static const graph::Registry* registry = [] {
    auto* r = new graph::Registry();
    nodes::register_face_nodes(*r);
    for (const graph::PluginReport& report : graph::load_plugins_from_environment(*r))
      if (!report.ok) std::cerr << "facegraph: warning: " << report.error << "\n";
    return r;
  }();
  return *registry;
}

std::unique_ptr<graph::Graph> prepare_graph(const RunOptions& o) {
  if (o.log != "text" && o.log != "json")
    throw InputError("--log " + o.log + ": expected text or json");
  if (o.threads < 0) throw InputError("--threads must be ≥ 0");
  std::unique_ptr<graph::Graph> g;
  try {
    g = graph::load_preset_file(face_registry(), o.graph_file);
  } catch (const graph::PresetError& e) {
    throw InputError(e.what());
  }
  apply_run_options(*g, o);
  return g;
}

void apply_run_options(graph::Graph& g, const RunOptions& o) {
  for (const std::string& s : o.sets) apply_set(g, s);
  if (!o.frames.empty()) {
    nodes::parse_frame_range(o.frames, "--frames");
    for (graph::NodeId id : nodes_of_type(g, nodes::kLoadAnimation))
      g.set_param(id, "frames", o.frames);
  }
  for (graph::NodeId id : nodes_of_type(g, nodes::kExport)) {
    const fs::path path = std::get<std::string>(g.param(id, "path"));
    if (path.is_relative()) g.set_param(id, "path", (fs::path(o.out) / path).string());
  }
  check_exposed_inputs(g);
}

int run_graph(const RunOptions& o) {
  std::unique_ptr<graph::Graph> g;
  try {
    g = prepare_graph(o);
  } catch (const std::exception& e) {
    std::cerr << "facegraph run: error: " << e.what() << "\n";
    return 2;
  }
  return run_prepared_graph(*g, o);
}

int run_prepared_graph(graph::Graph& graph, const RunOptions& o, const std::string& command) {
  graph::Graph* g = &graph;
  // Core's parallel loops (TBB) and the graph's executor share the thread limit; chunking is
  // fixed by frame counts, so results do not depend on it.
  std::optional<tbb::global_control> limit;
  if (o.threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, o.threads);
  const std::unique_ptr<graph::Executor> executor = graph::make_tbb_executor(o.threads);
  graph::Cache cache;
  graph::Evaluator evaluator(*g, cache, *executor);

  std::vector<graph::Plug> targets;
  const std::vector<graph::NodeId> exports = nodes_of_type(*g, nodes::kExport);
  const std::vector<graph::NodeId> reports = nodes_of_type(*g, nodes::kErrorReport);
  for (graph::NodeId id : exports) targets.push_back({id, "path"});
  for (graph::NodeId id : reports) targets.push_back({id, "report"});
  if (targets.empty()) {
    std::cerr << command << ": error: " << o.graph_file
              << ": the graph has no Export or Error Report node, nothing to run\n";
    return 2;
  }

  ProgressPrinter progress(*g, o.log, o.quiet, command);
  g->add_observer(&progress);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<graph::EvalResult> results = evaluator.evaluate(targets);
  g->remove_observer(&progress);
  progress.finish();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::set<std::string> errors;
  for (const graph::EvalResult& r : results)
    // The root cause (the failing node's own message), not every downstream "upstream failed".
    if (!r.ok())
      errors.insert(r.cancelled ? "evaluation cancelled" : r.cause.empty() ? r.error : r.cause);
  if (!errors.empty()) {
    for (const std::string& e : errors) {
      if (o.log == "json")
        std::cerr << json{{"event", "error"}, {"message", e}}.dump() << "\n";
      else
        std::cerr << command << ": error: " << e << "\n";
    }
    return 1;
  }
  if (o.quiet) return 0;
  for (size_t i = exports.size(); i < results.size(); ++i) {
    const auto* report = graph::value_if<nodes::RetargetReport>(*results[i].value);
    if (!report) continue;
    if (o.log == "json") {
      std::cout
          << json::parse(retarget_report_json(report->result, report->options))["summary"].dump()
          << "\n";
    } else {
      std::cout << g->name(targets[i].node) << ":\n" << retarget_summary_table(report->result);
    }
  }
  for (size_t i = 0; i < exports.size(); ++i) {
    const std::string& path = *graph::value_if<std::string>(*results[i].value);
    if (o.log == "json")
      std::cout << json{{"event", "wrote"}, {"node", g->name(exports[i])}, {"path", path}}.dump()
                << "\n";
    else
      std::cout << "wrote " << path << "\n";
  }
  if (o.log == "text") {
    char buf[64];
    std::snprintf(buf, sizeof buf, "done in %.2f s\n", seconds);
    std::cout << buf;
  }
  return 0;
}

int validate_graph(const std::string& graph_file) {
  try {
    const std::unique_ptr<graph::Graph> g = graph::load_preset_file(face_registry(), graph_file);
    std::cout << graph_file << ": valid (" << g->nodes().size() << " nodes, " << g->wires().size()
              << " wires; exposed: " << exposed_names(*g) << ")\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "facegraph validate: error: " << e.what() << "\n";
    return 2;
  }
}

std::string nodes_text(const graph::Registry& registry) {
  std::string out;
  for (const graph::NodeTypeEntry* e : registry.node_types()) {
    const std::unique_ptr<graph::Node> node = make_node(registry, *e);
    if (!node) continue;
    out += e->info->name + "  (" + e->info->category + ", v" + std::to_string(e->info->version) +
           ")\n  " + e->info->doc + "\n";
    for (const graph::PortSpec& p : node->inputs())
      out += "  in  " + p.name + ": " + p.type + (p.optional ? " (optional)" : "") + "  " + p.doc +
             "\n";
    for (const graph::PortSpec& p : node->outputs())
      out += "  out " + p.name + ": " + p.type + "  " + p.doc + "\n";
    for (const graph::ParamSpec& p : node->params()) {
      const std::string range = range_text(p);
      out += "  param " + p.name + " = " + graph::format_param(p.default_value) +
             (range.empty() ? "" : " " + range) + "  " + p.doc + "\n";
    }
    out += "\n";
  }
  return out;
}

std::string nodes_json(const graph::Registry& registry) {
  json types = json::array();
  for (const graph::NodeTypeEntry* e : registry.node_types()) {
    const std::unique_ptr<graph::Node> node = make_node(registry, *e);
    if (!node) continue;
    json params = json::array();
    for (const graph::ParamSpec& p : node->params()) params.push_back(param_json(p));
    types.push_back({{"name", e->info->name},
                     {"category", e->info->category},
                     {"version", e->info->version},
                     {"doc", e->info->doc},
                     {"origin", e->origin},
                     {"inputs", ports_json(node->inputs())},
                     {"outputs", ports_json(node->outputs())},
                     {"params", params}});
  }
  json ports = json::array();
  for (const graph::PortTypeInfo* p : registry.port_types())
    ports.push_back({{"name", p->name}, {"doc", p->doc}});
  return json{{"port_types", ports}, {"node_types", types}}.dump(2) + "\n";
}

std::string nodes_markdown(const graph::Registry& registry) {
  std::string out =
      "# Node types\n\n"
      "Generated by `facegraph nodes --markdown > docs/nodes.md`; do not edit by hand.\n\n"
      "## Port types\n\n| type | content |\n|---|---|\n";
  for (const graph::PortTypeInfo* p : registry.port_types())
    out += "| " + p->name + " | " + p->doc + " |\n";
  for (const graph::NodeTypeEntry* e : registry.node_types()) {
    const std::unique_ptr<graph::Node> node = make_node(registry, *e);
    if (!node) continue;
    out += "\n## " + e->info->name + "\n\n*" + e->info->category + ", version " +
           std::to_string(e->info->version) + "*. " + e->info->doc + "\n";
    if (!node->inputs().empty() || !node->outputs().empty()) {
      out += "\n| port | type | |\n|---|---|---|\n";
      for (const graph::PortSpec& p : node->inputs())
        out += "| in `" + p.name + "` | " + p.type + (p.optional ? " (optional)" : "") + " | " +
               p.doc + " |\n";
      for (const graph::PortSpec& p : node->outputs())
        out += "| out `" + p.name + "` | " + p.type + " | " + p.doc + " |\n";
    }
    if (!node->params().empty()) {
      out += "\n| parameter | kind | default | range | |\n|---|---|---|---|---|\n";
      for (const graph::ParamSpec& p : node->params())
        out += "| `" + p.name + "` | " + kind_name(p.kind) + " | " +
               graph::format_param(p.default_value) + " | " + range_text(p) + " | " + p.doc +
               " |\n";
    }
  }
  return out;
}

}  // namespace fg::cli
