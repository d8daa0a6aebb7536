// `facegraph retarget CASE_DIR --out DIR [options]`: the shortcut for the supplemental preset
// (samples/supplemental_retarget.json, compiled in) on a case folder. The case's files fill the
// preset's exposed paths and every option sets a node parameter, so the command and `facegraph
// run` are one implementation, and the option docs are the parameters' own.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>

#include "cli/commands.hpp"
#include "cli/embedded_presets.hpp"
#include "cli/graph_runner.hpp"
#include "core/error.hpp"
#include "core/retarget_case.hpp"
#include "graph/error.hpp"
#include "graph/preset.hpp"
#include "nodes/face_nodes.hpp"

namespace fg::cli {
namespace {

namespace fs = std::filesystem;

// An option of the command that sets parameter `param` on every node of type `type`.
struct ParamOption {
  const char* flag;
  const char* type;
  const char* param;
};

constexpr ParamOption kParamOptions[] = {
    {"--residuals", nodes::kShellSculpt, "residuals"},
    {"--strategy", nodes::kShellSculpt, "strategy"},
    {"--max-new-shapes", nodes::kShellSculpt, "max_new_shapes"},
    {"--residual-threshold", nodes::kShellSculpt, "residual_threshold"},
    {"--min-residual-fraction", nodes::kShellSculpt, "min_residual_fraction"},
    {"--min-excursion-fraction", nodes::kShellSculpt, "min_excursion_fraction"},
    {"--dense-marker-slack", nodes::kShellSculpt, "dense_marker_slack"},
    {"--shell-ks", nodes::kShellSculpt, "shell_ks"},
    {"--shell-kb", nodes::kShellSculpt, "shell_kb"},
    {"--dense-border-rings", nodes::kShellSculpt, "dense_border_rings"},
    {"--shape-prefix", nodes::kShellSculpt, "shape_prefix"},
    {"--variance-kept", nodes::kPcaCompare, "variance_kept"},
    {"--tps-lambda", nodes::kTpsMatch, "tps_lambda"},
    {"--neutral-frame", nodes::kTpsMatch, "neutral_frame"},
    {"--stable-markers", nodes::kTpsMatch, "stable_markers"},
    // The bounded solve's priors act in Shell Sculpt's re-solves and in both NNLS Solves.
    {"--l2", nodes::kShellSculpt, "l2"},
    {"--l2", nodes::kNnlsSolve, "l2"},
    {"--temporal", nodes::kShellSculpt, "temporal"},
    {"--temporal", nodes::kNnlsSolve, "temporal"},
    {"--shared-region-fraction", nodes::kShellSculpt, "shared_region_fraction"},
    {"--shared-region-fraction", nodes::kNnlsSolve, "shared_region_fraction"},
};

struct RetargetArgs {
  std::string case_dir;
  RunOptions run;
  std::map<std::string, std::string> values;  // flag → text, for the options given
  std::string neutral_capture;
  bool marker_fit = false;
};

const graph::ParamSpec& param_spec(const char* type, const char* param) {
  static std::map<std::string, std::unique_ptr<graph::Node>> prototypes;
  auto& node = prototypes[type];
  if (!node) node = face_registry().create(type);
  for (const graph::ParamSpec& spec : node->params())
    if (spec.name == param) return spec;
  throw std::logic_error(std::string(type) + " has no parameter " + param);
}

void set_on_type(graph::Graph& g, const std::string& type, const std::string& param,
                 const graph::ParamValue& value) {
  for (graph::NodeId id : g.nodes())
    if (g.type(id) == type) g.set_param(id, param, value);
}

// The case folder's files (core/retarget_case.hpp) as the preset's exposed paths.
void point_at_case(graph::Graph& g, const fs::path& dir) {
  const fs::path source = dir / "source";
  g.set_exposed("source_animation", case_source_animation(dir).string());
  if (fs::exists(source / "neutral.obj"))
    g.set_exposed("source_neutral", (source / "neutral.obj").string());
  else  // marker-only mocap: the neutral is a frame of the capture (or --neutral-capture)
    g.remove_node(g.id("SourceNeutral"));
  g.set_exposed("target_rig", (dir / "target").string());
  g.set_exposed("markers", (dir / "markers.json").string());
  g.set_exposed("regions", fs::exists(dir / "regions.json") ? (dir / "regions.json").string() : "");
  g.set_exposed("truth", (dir / "truth").string());
  if (const std::optional<double> fps = read_case_fps(dir))
    set_on_type(g, nodes::kLoadAnimation, "fps", *fps);
}

int run_retarget(RetargetArgs& a) {
  std::unique_ptr<graph::Graph> g;
  try {
    g = graph::load_preset(face_registry(), supplemental_preset_text(),
                           "samples/supplemental_retarget.json (built in)");
    point_at_case(*g, a.case_dir);
    for (const ParamOption& o : kParamOptions) {
      const auto given = a.values.find(o.flag);
      if (given == a.values.end()) continue;
      set_on_type(*g, o.type, o.param,
                  graph::parse_param(param_spec(o.type, o.param), given->second, o.flag));
    }
    if (a.marker_fit) set_on_type(*g, nodes::kShellSculpt, "dense_fit", false);
    if (!a.neutral_capture.empty()) {
      const graph::NodeId capture = g->add_node(nodes::kLoadAnimation, "NeutralCapture");
      g->set_param(capture, "path", a.neutral_capture);
      g->connect({capture, "animation"}, {g->id("Match"), "neutral_capture"});
    }
    a.run.graph_file = "samples/supplemental_retarget.json (built in)";
    apply_run_options(*g, a.run);
  } catch (const std::exception& e) {
    std::cerr << "facegraph retarget: error: " << e.what() << "\n";
    return 2;
  }
  return run_prepared_graph(*g, a.run, "facegraph retarget");
}

}  // namespace

void add_retarget_command(CLI::App& app) {
  auto args = std::make_shared<RetargetArgs>();
  CLI::App* cmd = app.add_subcommand(
      "retarget",
      "Retarget a case folder with the supplemental preset (samples/supplemental_retarget.json): "
      "the whole method of Kim et al. 2011");
  cmd->add_option("case", args->case_dir, "Case folder (source/, target/, markers.json, ...)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", args->run.out, "Output folder")->required();
  std::map<std::string, bool> added;
  for (const ParamOption& o : kParamOptions) {
    if (added[o.flag]) continue;
    added[o.flag] = true;
    const graph::ParamSpec& spec = param_spec(o.type, o.param);
    const std::string flag = o.flag;
    cmd->add_option_function<std::string>(
           flag, [args, flag](const std::string& text) { args->values[flag] = text; },
           spec.doc + " (" + o.type + " " + o.param + ", default " +
               graph::format_param(spec.default_value) + ")")
        ->type_name(graph::to_string(spec.kind));
  }
  cmd->add_flag("--marker-fit", args->marker_fit,
                "Dense mode: solve the final weights at the markers, not on the whole surface");
  cmd->add_option("--neutral-capture", args->neutral_capture,
                  "Marker-only source: a separate neutral capture (.csv / .trc; first frame)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--frames", args->run.frames, "Frame numbers to retarget: A-B, A-, -B or A");
  cmd->add_option("--threads", args->run.threads, "Worker threads (0: all cores)")
      ->capture_default_str();
  cmd->add_option("--log", args->run.log, "Progress and results: text | json")
      ->capture_default_str();
  cmd->add_flag("--quiet", args->run.quiet, "Print nothing on success");
  cmd->callback([args] {
    if (const int code = run_retarget(*args); code != 0) throw ExitCode{code};
  });
}

}  // namespace fg::cli
