// `facegraph run GRAPH.json ...`, `facegraph validate GRAPH.json`, `facegraph nodes`: the
// headless runner over graph presets (cli/graph_runner.hpp does the work).
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/graph_runner.hpp"

namespace fg::cli {

void add_graph_commands(CLI::App& app) {
  auto run = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run",
                                     "Evaluate a graph preset headless: every Export and "
                                     "Error Report node");
  cmd->add_option("graph", run->graph_file, "Graph preset (.json)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--set", run->sets,
                  "Override an exposed parameter: NAME=VALUE (repeatable; `facegraph validate` "
                  "lists the names)");
  cmd->add_option("--frames", run->frames,
                  "Frame numbers every Load Animation keeps: A-B, A-, -B or A");
  cmd->add_option("--out", run->out, "Folder for Export nodes' relative paths")
      ->capture_default_str();
  cmd->add_option("--threads", run->threads, "Worker threads (0: all cores)")
      ->capture_default_str();
  cmd->add_option("--log", run->log, "Progress and results as text or json lines")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  cmd->add_flag("--quiet", run->quiet, "Print nothing but errors");
  cmd->add_option("--allow-path", run->allow_paths,
                  "A folder the preset may read or write outside its own folder and --out "
                  "(repeatable; each use is logged)");
  cmd->callback([run] {
    if (const int code = run_graph(*run); code != 0) throw ExitCode{code};
  });

  auto check = std::make_shared<RunOptions>();
  CLI::App* validate = app.add_subcommand(
      "validate",
      "Load a graph preset and check it without evaluating; list every file it reads and writes");
  validate->add_option("graph", check->graph_file, "Graph preset (.json)")->required();
  validate->add_option("--out", check->out, "Folder for Export nodes' relative paths")
      ->capture_default_str();
  validate->add_option("--allow-path", check->allow_paths,
                       "A folder the preset may read or write outside its own folder and --out "
                       "(repeatable)");
  validate->callback([check] {
    if (const int code = validate_graph(check->graph_file, check->out, check->allow_paths);
        code != 0)
      throw ExitCode{code};
  });

  auto format = std::make_shared<std::string>("text");
  CLI::App* nodes = app.add_subcommand("nodes", "List the node types: ports, parameters, docs");
  nodes->add_flag_callback(
      "--json", [format] { *format = "json"; }, "As JSON");
  nodes->add_flag_callback(
      "--markdown", [format] { *format = "markdown"; },
      "As Markdown (docs/nodes.md is `facegraph nodes --markdown`)");
  nodes->callback([format] {
    const graph::Registry& r = face_registry();
    std::cout << (*format == "json"       ? nodes_json(r)
                  : *format == "markdown" ? nodes_markdown(r)
                                          : nodes_text(r));
  });
}

}  // namespace fg::cli
