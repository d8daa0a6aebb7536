#include "cli/graph_runner.hpp"

#include "cli/path_policy.hpp"

#include <unistd.h>

#include <tbb/global_control.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/output_set.hpp"
#include "core/io/retarget_report.hpp"
#include "graph/error.hpp"
#include "graph/evaluator.hpp"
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

// The reports a run prints: every Choose Retarget's, and every Error Report's that does not feed
// one (a candidate's report is part of the choice, not a result of its own).
std::vector<graph::NodeId> result_reports(const graph::Graph& g) {
  std::vector<graph::NodeId> out = nodes_of_type(g, nodes::kChooseRetarget);
  const std::vector<graph::Wire> wires = g.wires();
  for (graph::NodeId id : nodes_of_type(g, nodes::kErrorReport)) {
    const bool candidate = std::any_of(wires.begin(), wires.end(), [&](const graph::Wire& w) {
      return w.from.node == id && g.type(w.to.node) == nodes::kChooseRetarget;
    });
    if (!candidate) out.push_back(id);
  }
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
        (g.type(node) == nodes::kLoadAnimation || g.type(node) == nodes::kOpenSequence) &&
        std::get<bool>(g.param(node, "optional"));
    if (optional) continue;
    if (value.empty() && e.param == "regions") continue;  // regions.json is optional
    const fs::path resolved =
        fs::path(value).is_absolute() ? fs::path(value) : fs::path(g.base_dir()) / value;
    std::error_code ec;
    const bool dangling = fs::is_symlink(fs::symlink_status(resolved, ec)) && !fs::exists(resolved);
    if (value.empty() || !fs::exists(resolved))
      throw InputError(
          "parameter '" + e.name + "' (" + g.name(node) + "." + e.param + "): " +
          (value.empty() ? std::string("no file given")
           : dangling ? "'" + resolved.lexically_normal().string() + "' is a symbolic link to '" +
                            fs::read_symlink(resolved, ec).string() + "', which does not exist"
                      : "'" + resolved.lexically_normal().string() + "' does not exist") +
          missing_input_hint(resolved));
  }
}

// One JSON log line. Paths and names are bytes, not always UTF-8: invalid sequences become
// U+FFFD instead of nlohmann's exception ending the log.
std::string log_line(const json& j) {
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

// Threads beyond the machine's cores only cost memory and start-up (100000 abort): clamped,
// with a warning. Results do not depend on the count.
int clamped_threads(int requested, const std::string& command) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (requested <= cores) return requested;
  std::cerr << command << ": warning: --threads " << requested
            << " is more than this machine's cores; using one thread per core\n";
  return cores;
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
      // The cook the evaluator recorded (graph::CookStats): "cached" when a dirty node's outputs
      // were found in the cache and nothing computed.
      const graph::CookStats cook = graph_.cook_stats(id);
      std::cerr << log_line({{"event", "node"},
                             {"node", name},
                             {"type", graph_.type(id)},
                             {"state", graph::to_string(state)},
                             {"done", done_},
                             {"cook_ms", cook.cook_ms},
                             {"output_bytes", cook.output_bytes},
                             {"cached", cook.cached}})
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

namespace {

PathPolicy policy_for(const std::string& graph_file, const std::string& out,
                      const std::vector<std::string>& allow_paths) {
  PathPolicy policy;
  policy.preset_dir = fs::absolute(graph_file).parent_path().lexically_normal();
  policy.out = fs::absolute(out).lexically_normal();
  for (const std::string& a : allow_paths) {
    if (a.empty()) throw InputError("--allow-path: give a folder");
    policy.allowed.push_back(fs::absolute(a).lexically_normal());
  }
  return policy;
}

// References stay inside the preset's folder (or an --allow-path folder) too: refused before
// the file is opened.
graph::ReferenceGuard reference_guard(const PathPolicy& policy) {
  return [policy](const std::string& path) {
    if (path_inside(path, policy.preset_dir)) return;
    for (const fs::path& allowed : policy.allowed)
      if (path_inside(path, allowed)) return;
    throw InputError("reference '" + path + "' lies outside the preset's folder " +
                     policy.preset_dir.string() +
                     "; a preset may read only inside its folder unless --allow-path names a "
                     "folder holding the path");
  };
}

std::unique_ptr<graph::Graph> load_confined(const std::string& graph_file,
                                            const PathPolicy& policy) {
  try {
    return graph::load_preset_file(face_registry(), graph_file, reference_guard(policy));
  } catch (const graph::PresetError& e) {
    throw InputError(e.what());
  }
}

}  // namespace

std::unique_ptr<graph::Graph> load_preset_confined(const std::string& graph_file,
                                                   const std::vector<std::string>& allow_paths) {
  return load_confined(graph_file, policy_for(graph_file, ".", allow_paths));
}

std::unique_ptr<graph::Graph> prepare_graph(const RunOptions& o) {
  if (o.log != "text" && o.log != "json")
    throw InputError("--log " + o.log + ": expected text or json");
  if (o.threads < 0) throw InputError("--threads must be ≥ 0");
  PathPolicy policy = policy_for(o.graph_file, o.out, o.allow_paths);
  std::unique_ptr<graph::Graph> g = load_confined(o.graph_file, policy);
  apply_run_options(*g, o);
  // What the user typed (--set, a manifest cell) is the user's own, not the preset's.
  for (const std::string& s : o.sets) {
    const std::string name = s.substr(0, s.find('='));
    for (const graph::ExposedParam& e : g->exposed())
      if (e.name == name) policy.trusted.insert(g->name(e.node) + "." + e.param);
  }
  for (const PathUse& use : check_path_policy(*g, policy, o.graph_file)) {
    if (use.allowed_by.empty() || o.quiet) continue;
    const std::string access = use.write ? "write" : "read";
    if (o.log == "json")
      std::cerr << log_line({{"event", "allowed"},
                             {"where", use.where},
                             {"path", use.path.string()},
                             {"access", access},
                             {"allow_path", use.allowed_by.string()}})
                << "\n";
    else
      std::cerr << "facegraph: note: --allow-path " << use.allowed_by.string() << " lets "
                << use.where << " " << access << " " << use.path.string() << "\n";
  }
  return g;
}

void apply_run_options(graph::Graph& g, const RunOptions& o) {
  for (const std::string& s : o.sets) apply_set(g, s);
  if (!o.frames.empty()) {
    nodes::parse_frame_range(o.frames, "--frames");
    for (const char* type : {nodes::kLoadAnimation, nodes::kOpenSequence})
      for (graph::NodeId id : nodes_of_type(g, type)) g.set_param(id, "frames", o.frames);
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

namespace {

// The Export nodes whose files land in --out, staged there and committed as one set.
struct StagedExport {
  graph::NodeId node;
  fs::path relative;  // to --out
  bool report;        // format json: stamped with the run id
};

std::vector<StagedExport> exports_inside_out(const graph::Graph& g,
                                             const std::vector<graph::NodeId>& exports,
                                             const fs::path& out) {
  const fs::path root = fs::absolute(out).lexically_normal();
  std::vector<StagedExport> staged;
  for (graph::NodeId id : exports) {
    const fs::path path =
        fs::absolute(std::get<std::string>(g.param(id, "path"))).lexically_normal();
    const fs::path relative = path.lexically_relative(root);
    if (relative.empty() || relative == "." || !stays_inside(relative)) continue;
    staged.push_back({id, relative, std::get<std::string>(g.param(id, "format")) == "json"});
  }
  return staged;
}

// Messages name the final paths, not the staging folder.
std::string without_staging(std::string text, const OutputSet* set) {
  if (!set) return text;
  const std::string from = set->staging().string(), to = set->out().string();
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

// Every marker gap the Load Animation nodes filled (core/io/mocap.hpp), as report.json lists them.
json gap_fills_json(const graph::Graph& g, const std::vector<graph::NodeId>& loaders,
                    const std::vector<graph::EvalResult>& results, size_t first) {
  json fills = json::array();
  for (size_t i = 0; i < loaders.size(); ++i) {
    const graph::EvalResult& r = results[first + i];
    const auto* a = r.ok() ? graph::value_if<Animation>(*r.value) : nullptr;
    if (!a) continue;
    for (const MarkerGapFill& f : a->gap_fills)
      fills.push_back({{"node", g.name(loaders[i])},
                       {"marker", f.marker},
                       {"first_frame", f.first_frame},
                       {"last_frame", f.last_frame},
                       {"method", f.method}});
  }
  return fills;
}

// report.json names the run, as the manifest does, so a report read alone still says which; and
// it lists every mocap gap the loaders filled.
void stamp_report(const fs::path& report, const std::string& run, const json& gap_fills) {
  json j = json::parse(read_file(report));
  j["run"] = run;
  j["marker_gap_fills"] = gap_fills;
  write_file_atomically(report, j.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
}

}  // namespace

int run_prepared_graph(graph::Graph& graph, const RunOptions& o, const std::string& command) {
  graph::Graph* g = &graph;
  // Core's parallel loops (TBB) and the graph's executor share the thread limit; chunking is
  // fixed by frame counts, so results do not depend on it.
  const int threads = clamped_threads(o.threads, command);
  std::optional<tbb::global_control> limit;
  if (threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, threads);
  const std::unique_ptr<graph::Executor> executor = graph::make_tbb_executor(threads);
  graph::Cache cache;
  graph::Evaluator evaluator(*g, cache, *executor);

  std::vector<graph::Plug> targets;
  const std::vector<graph::NodeId> exports = nodes_of_type(*g, nodes::kExport);
  const std::vector<graph::NodeId> reports = result_reports(*g);
  for (graph::NodeId id : exports) targets.push_back({id, "path"});
  for (graph::NodeId id : reports) targets.push_back({id, "report"});
  const size_t first_loader = targets.size();
  if (targets.empty()) {
    std::cerr << command << ": error: " << o.graph_file
              << ": the graph has no Export or Error Report node, nothing to run\n";
    return 2;
  }

  // Every Export inside --out writes into a staging folder there; the files move in together
  // when all are written (core/io/output_set.hpp), so --out never holds a mix of two runs.
  const std::vector<StagedExport> staged = exports_inside_out(*g, exports, o.out);
  std::unique_ptr<OutputSet> set;
  try {
    if (!staged.empty()) set = std::make_unique<OutputSet>(o.out);
  } catch (const std::exception& e) {
    std::cerr << command << ": error: " << e.what() << "\n";
    return 1;
  }
  std::map<graph::NodeId, std::string> final_paths;
  for (const StagedExport& s : staged) {
    final_paths[s.node] = std::get<std::string>(g->param(s.node, "path"));
    g->set_param(s.node, "path", set->staged(s.relative).string());
  }

  ProgressPrinter progress(*g, o.log, o.quiet, command);
  g->add_observer(&progress);
  const auto start = std::chrono::steady_clock::now();
  // The loaders' animations too (already computed upstream): their gap fills go in the report.
  const std::vector<graph::NodeId> loaders = nodes_of_type(*g, nodes::kLoadAnimation);
  if (!targets.empty())
    for (graph::NodeId id : loaders) targets.push_back({id, "animation"});
  const std::vector<graph::EvalResult> results = evaluator.evaluate(targets);
  g->remove_observer(&progress);
  progress.finish();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const graph::EvalFailures failures = graph::failures_of(
      {results.begin(), results.begin() + static_cast<std::ptrdiff_t>(first_loader)});
  std::set<std::string> errors;
  for (const std::string& cause : failures.causes) errors.insert(without_staging(cause, set.get()));
  if (failures.cancelled) errors.insert(without_staging("evaluation cancelled", set.get()));
  if (errors.empty() && set) {
    try {
      std::vector<fs::path> entries;
      for (const StagedExport& s : staged) {
        if (s.report)
          stamp_report(set->staged(s.relative), set->run_id(),
                       gap_fills_json(*g, loaders, results, first_loader));
        entries.push_back(s.relative);
      }
      set->commit(entries, {command, fs::absolute(o.graph_file).lexically_normal().string()});
    } catch (const std::exception& e) {
      errors.insert(without_staging(e.what(), set.get()));
    }
  }
  if (!errors.empty()) {
    for (const std::string& e : errors) {
      if (o.log == "json")
        std::cerr << log_line({{"event", "error"}, {"message", e}}) << "\n";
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
      std::cout << log_line(json::parse(
                       retarget_report_json(report->result, report->options))["summary"])
                << "\n";
    } else {
      std::cout << g->name(targets[i].node) << ":\n" << retarget_summary_table(report->result);
    }
  }
  for (size_t i = 0; i < exports.size(); ++i) {
    const auto final_path = final_paths.find(exports[i]);
    const std::string& path = final_path != final_paths.end()
                                  ? final_path->second
                                  : *graph::value_if<std::string>(*results[i].value);
    if (o.log == "json")
      std::cout << log_line({{"event", "wrote"}, {"node", g->name(exports[i])}, {"path", path}})
                << "\n";
    else
      std::cout << "wrote " << path << "\n";
  }
  if (set) {
    const std::string manifest = (fs::path(o.out) / kRunManifestName).string();
    if (o.log == "json")
      std::cout << log_line({{"event", "run"}, {"run", set->run_id()}, {"manifest", manifest}})
                << "\n";
    else
      std::cout << "run " << set->run_id() << " (" << manifest << ")\n";
  }
  if (o.log == "text") {
    char buf[64];
    std::snprintf(buf, sizeof buf, "done in %.2f s\n", seconds);
    std::cout << buf;
  }
  return 0;
}

int validate_graph(const std::string& graph_file, const std::string& out,
                   const std::vector<std::string>& allow_paths) {
  try {
    const PathPolicy policy = policy_for(graph_file, out, allow_paths);
    const std::unique_ptr<graph::Graph> g = load_confined(graph_file, policy);
    for (graph::NodeId id : nodes_of_type(*g, nodes::kExport)) {
      const fs::path path = std::get<std::string>(g->param(id, "path"));
      if (path.is_relative()) g->set_param(id, "path", (fs::path(out) / path).string());
    }
    const std::vector<PathUse> uses = check_path_policy(*g, policy, graph_file);
    std::cout << graph_file << ": valid (" << g->nodes().size() << " nodes, " << g->wires().size()
              << " wires; exposed: " << exposed_names(*g) << ")\n";
    for (const bool write : {false, true}) {
      std::cout << (write ? "writes" : "reads") << ":\n";
      for (const PathUse& use : uses)
        if (use.write == write)
          std::cout << "  " << use.path.string() << "  (" << use.where
                    << (use.allowed_by.empty()
                            ? ""
                            : ", allowed by --allow-path " + use.allowed_by.string())
                    << ")\n";
    }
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
