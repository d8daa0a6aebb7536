// `facegraph run`, `validate` and `nodes` without the command-line parser: the registry of the
// built-in face nodes (plus plugins), loading and overriding presets, headless evaluation with
// progress, and the node catalogue as text, JSON and Markdown.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "graph/graph.hpp"
#include "graph/registry.hpp"
#include "nodes/face_nodes.hpp"

namespace fg::cli {

using nodes::face_registry;  // nodes/face_nodes.hpp

// The graph's exposed parameter names, comma separated ("(none)" when it exposes none).
std::string exposed_names(const graph::Graph& graph);

struct RunOptions {
  std::string graph_file;
  std::vector<std::string> sets;  // NAME=VALUE, NAME an exposed parameter
  std::string frames;             // frame-number range for every Load Animation ("" keeps)
  std::string out = ".";          // relative Export paths go here
  int threads = 0;                // 0: all cores; more than the cores: clamped, with a warning
  std::string log = "text";       // text | json
  bool quiet = false;
  // Folders a preset may read or write outside its own folder and --out (cli/path_policy.hpp).
  std::vector<std::string> allow_paths;
};

// Loads a preset whose References must stay inside its folder or an --allow-path folder
// (checked before each referenced file is opened). Throws InputError.
std::unique_ptr<graph::Graph> load_preset_confined(const std::string& graph_file,
                                                   const std::vector<std::string>& allow_paths);

// Loads the preset, applies --set / --frames / --out, checks the exposed input files and the path
// policy (the preset reads only inside its folder, writes only inside --out, unless
// --allow-path; each use so allowed is logged) and returns the graph ready to evaluate. Throws
// InputError (exit code 2) naming the file, the parameter or the option.
std::unique_ptr<graph::Graph> prepare_graph(const RunOptions& options);

// The part of prepare_graph after loading: --set, --frames, --out and the input-file check on a
// graph loaded some other way (options.graph_file is then only used in messages).
void apply_run_options(graph::Graph& graph, const RunOptions& options);

// The whole run; returns the exit code: 0 done, 1 evaluation failed (the message names the
// node), 2 bad command line or graph file.
int run_graph(const RunOptions& options);

// Evaluates every Export and Error Report node of a prepared graph with progress on stderr, then
// prints the reports and the files written. `command` starts every message ("facegraph run").
// Returns the exit code as run_graph does.
int run_prepared_graph(graph::Graph& graph, const RunOptions& options,
                       const std::string& command = "facegraph run");

// Loads and checks a preset without evaluating it, the path policy included, and lists every
// file it would read and write (Export paths under `out`): 0 valid, 2 not (message on stderr).
int validate_graph(const std::string& graph_file, const std::string& out = ".",
                   const std::vector<std::string>& allow_paths = {});

std::string nodes_text(const graph::Registry& registry);
std::string nodes_json(const graph::Registry& registry);
std::string nodes_markdown(const graph::Registry& registry);

}  // namespace fg::cli
