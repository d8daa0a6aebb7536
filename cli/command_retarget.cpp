// `facegraph retarget CASE_DIR --out DIR [options]`: the shortcut for the supplemental preset
// (samples/supplemental_retarget.json, compiled in; samples/mocap_retarget.json for a marker
// capture) on a case folder. The case's files fill the
// preset's exposed paths and every option sets a node parameter, so the command and `facegraph
// run` are one implementation, and the option docs are the parameters' own.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <iterator>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <string_view>

#include "cli/commands.hpp"
#include "cli/embedded_presets.hpp"
#include "cli/graph_runner.hpp"
#include "core/error.hpp"
#include "core/io/retarget_case.hpp"
#include "core/retarget_options.hpp"
#include "graph/error.hpp"
#include "graph/preset.hpp"
#include "nodes/face_nodes.hpp"
#include "nodes/option_params.hpp"

namespace fg::cli {
namespace {

namespace fs = std::filesystem;

// The node types whose parameters the options set (an option's help names the first that has
// it): every option of core's table is a flag (--name-with-dashes) setting the parameter of the
// same name on every node of these types that declares it.
constexpr const char* kOptionNodeTypes[] = {nodes::kShellSculpt, nodes::kPcaCompare,
                                            nodes::kTpsMatch, nodes::kNnlsSolve,
                                            nodes::kChooseRetarget};
constexpr const char* kSupplementalPreset = "samples/supplemental_retarget.json (built in)";
constexpr const char* kMocapPreset = "samples/mocap_retarget.json (built in)";

std::string flag_of(std::string_view option) {
  std::string flag = "--" + std::string(option);
  std::replace(flag.begin(), flag.end(), '_', '-');
  return flag;
}

struct RetargetArgs {
  std::string case_dir;
  RunOptions run;
  std::map<std::string, std::string> values;  // flag → text, for the options given
  std::string neutral_capture;
  bool marker_fit = false;
  bool paper = false;
};

// Node type `type`'s parameter `param`, or null if it has none.
const graph::ParamSpec* find_param_spec(const char* type, std::string_view param) {
  static std::map<std::string, std::unique_ptr<graph::Node>> prototypes;
  auto& node = prototypes[type];
  if (!node) node = face_registry().create(type);
  for (const graph::ParamSpec& spec : node->params())
    if (spec.name == param) return &spec;
  return nullptr;
}

void set_on_type(graph::Graph& g, const std::string& type, const std::string& param,
                 const graph::ParamValue& value) {
  for (graph::NodeId id : g.nodes())
    if (g.type(id) == type) g.set_param(id, param, value);
}

// A case whose source is a marker capture (source/markers.csv or .trc, as the case reader finds
// it) runs the mocap preset; a mesh animation, with or without its neutral, the supplemental one.
bool is_marker_capture(const fs::path& dir) {
  const std::string ext = case_source_animation(dir).extension().string();
  return ext == ".csv" || ext == ".trc";
}

// The options of TPS Match and Choose Retarget as the graph `g` has them (one node each).
RetargetOptions match_and_choice_options(const graph::Graph& g) {
  RetargetOptions o;
  for (const RetargetOption& d : retarget_option_table())
    if (d.group == RetargetStage::Match || d.group == RetargetStage::Choose)
      d.set(o, nodes::to_option_value(
                   g.param(g.id(d.group == RetargetStage::Match ? "Match" : "Choose"), d.name),
                   d.kind));
  return o;
}

// The nodes that feed `node`'s inputs, directly or not: those whose names start with
// `alternative_` (Choose Retarget's second candidate) when `alternative`, else the others.
std::set<graph::NodeId> upstream_of(const graph::Graph& g, graph::NodeId node, bool alternative) {
  const std::vector<graph::Wire> wires = g.wires();
  std::vector<graph::NodeId> todo;
  for (const graph::Wire& w : wires)
    if (w.to.node == node && w.to.port.starts_with("alternative_") == alternative)
      todo.push_back(w.from.node);
  std::set<graph::NodeId> seen;
  while (!todo.empty()) {
    const graph::NodeId id = todo.back();
    todo.pop_back();
    if (!seen.insert(id).second) continue;
    for (const graph::Wire& w : wires)
      if (w.to.node == id) todo.push_back(w.from.node);
  }
  return seen;
}

// The mocap preset retargets twice only where there is a choice to make (chooses_stabilisation):
// else what only its alternative branch needs goes, and Choose Retarget passes the first on.
void drop_alternative_without_choice(graph::Graph& g) {
  if (chooses_stabilisation(match_and_choice_options(g), Animation::Kind::MarkersOnly)) return;
  const graph::NodeId choose = g.id("Choose");
  const std::set<graph::NodeId> first = upstream_of(g, choose, false);
  for (graph::NodeId id : upstream_of(g, choose, true))
    if (!first.contains(id)) g.remove_node(id);
}

// The case folder's files (core/io/retarget_case.hpp) as the preset's exposed paths.
void point_at_case(graph::Graph& g, const fs::path& dir) {
  g.set_exposed("source_animation", case_source_animation(dir).string());
  if (fs::exists(dir / "source" / "neutral.obj"))
    g.set_exposed("source_neutral", (dir / "source" / "neutral.obj").string());
  else if (const graph::NodeId neutral = g.find("SourceNeutral"); neutral != graph::kNoNode)
    g.remove_node(neutral);  // the neutral is a frame of the source (or --neutral-capture)
  g.set_exposed("target_rig", (dir / "target").string());
  g.set_exposed("markers", (dir / "markers.json").string());
  g.set_exposed("regions", fs::exists(dir / "regions.json") ? (dir / "regions.json").string() : "");
  g.set_exposed("truth", (dir / "truth").string());
  if (const std::optional<double> fps = read_case_fps(dir)) {
    set_on_type(g, nodes::kLoadAnimation, "fps", *fps);
    set_on_type(g, nodes::kExport, "fps", *fps);  // rig.glb and rig.fbx keyed at the case's rate
  }
}

int run_retarget(RetargetArgs& a) {
  std::unique_ptr<graph::Graph> g;
  try {
    const bool mesh = !is_marker_capture(a.case_dir);
    a.run.graph_file = mesh ? kSupplementalPreset : kMocapPreset;
    g = graph::load_preset(face_registry(), mesh ? supplemental_preset_text() : mocap_preset_text(),
                           a.run.graph_file);
    point_at_case(*g, a.case_dir);
    if (a.paper) {  // core's paper_options(), where they differ from the defaults
      const RetargetOptions paper = paper_options();
      for (const RetargetOption& option : retarget_option_table()) {
        if (option.get(paper) == option.default_value()) continue;
        for (const char* type : kOptionNodeTypes)
          if (find_param_spec(type, option.name))
            set_on_type(*g, type, std::string(option.name),
                        nodes::to_param_value(option.get(paper)));
      }
    }
    for (const RetargetOption& option : retarget_option_table()) {
      const std::string flag = flag_of(option.name);
      const auto given = a.values.find(flag);
      if (given == a.values.end()) continue;
      for (const char* type : kOptionNodeTypes)
        if (const graph::ParamSpec* spec = find_param_spec(type, option.name)) {
          // A file typed on the command line is relative to the current folder (as with --set).
          std::string text = given->second;
          if (spec->kind == graph::ParamKind::Path && !text.empty() && fs::path(text).is_relative())
            text = fs::absolute(text).lexically_normal().string();
          set_on_type(*g, type, spec->name, graph::parse_param(*spec, text, flag));
        }
    }
    if (a.marker_fit) set_on_type(*g, nodes::kShellSculpt, "dense_fit", false);
    if (!a.neutral_capture.empty()) {
      const graph::NodeId capture = g->add_node(nodes::kLoadAnimation, "NeutralCapture");
      g->set_param(capture, "path", a.neutral_capture);
      g->connect({capture, "animation"}, {g->id("Match"), "neutral_capture"});
    }
    if (!mesh) drop_alternative_without_choice(*g);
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
  for (const RetargetOption& option : retarget_option_table()) {
    const char* const* type =
        std::find_if(std::begin(kOptionNodeTypes), std::end(kOptionNodeTypes),
                     [&](const char* t) { return find_param_spec(t, option.name) != nullptr; });
    if (type == std::end(kOptionNodeTypes)) continue;  // no node reads it
    const graph::ParamSpec& spec = *find_param_spec(*type, option.name);
    const std::string flag = flag_of(option.name);
    cmd->add_option_function<std::string>(
           flag, [args, flag](const std::string& text) { args->values[flag] = text; },
           spec.doc + " (" + *type + " " + spec.name + ", default " +
               graph::format_param(spec.default_value) + ")")
        ->type_name(graph::to_string(spec.kind));
  }
  cmd->add_flag("--paper", args->paper,
                "The paper's exact method (Kim et al. 2011) instead of the defaults: marker "
                "residuals spread by the shell, one shape per problematic frame and region; "
                "options given as well still apply");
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
