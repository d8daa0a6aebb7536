// `facegraph retarget CASE_DIR --out DIR [options]`: the whole method of Kim et al. 2011 on a
// case folder (core/retarget.hpp), writing the augmented rig, the weights and a JSON report.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/io_mocap.hpp"
#include "core/retarget.hpp"
#include "core/retarget_case.hpp"
#include "core/retarget_report.hpp"

namespace fg::cli {
namespace {

struct RetargetArgs {
  std::string case_dir, out_dir;
  std::string residuals = "markers", strategy = "per_frame";
  std::string neutral_capture;
  std::vector<std::string> stable_markers;
  bool quiet = false;
  RetargetOptions options;
};

// The neutral capture's first frame, rows in the order of the case's markers.
Positions neutral_capture_markers(const std::string& path, const MarkerSet& markers) {
  const Animation capture = read_mocap(path);
  Positions out(markers.size(), 3);
  for (int m = 0; m < markers.size(); ++m) {
    const Marker& marker = markers.markers[static_cast<size_t>(m)];
    const int row = capture.find_marker(marker.source_marker);
    if (row < 0)
      throw InputError(path + ": the neutral capture has no marker '" + marker.source_marker +
                       "' (marker '" + marker.name + "' of markers.json)");
    out.row(m) = capture.frames[0].row(row);
  }
  return out;
}

void run_retarget(RetargetArgs& a) {
  RetargetOptions o = a.options;
  o.residuals = parse_residual_mode(a.residuals, "--residuals");
  o.strategy = parse_strategy(a.strategy, "--strategy");
  o.stable_markers = a.stable_markers;
  const RetargetCase c = read_case(a.case_dir);
  if (!a.neutral_capture.empty())
    o.neutral_markers = neutral_capture_markers(a.neutral_capture, c.markers);
  const RetargetResult result = retarget(c, o);
  write_retarget_outputs(a.out_dir, result, o, c.source.fps);
  if (!a.quiet) {
    std::cout << retarget_summary_table(result);
    std::cout << "wrote " << a.out_dir
              << "/{rig/, rig.glb, weights.csv, weights_base.csv, report.json}\n";
  }
}

}  // namespace

void add_retarget_command(CLI::App& app) {
  auto args = std::make_shared<RetargetArgs>();
  CLI::App* cmd = app.add_subcommand(
      "retarget", "Retarget a case folder, adding supplemental blendshapes (Kim et al. 2011)");
  RetargetOptions& o = args->options;
  cmd->add_option("case", args->case_dir, "Case folder (source/, target/, markers.json, ...)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", args->out_dir, "Output folder")->required();
  cmd->add_option("--residuals", args->residuals, "Residuals for new shapes: markers | dense")
      ->capture_default_str();
  cmd->add_option("--strategy", args->strategy,
                  "Which frames get shapes: none | per_frame | greedy | clustered")
      ->capture_default_str();
  cmd->add_option("--variance-kept", o.variance_kept, "PCA compare: variance fraction kept")
      ->capture_default_str();
  cmd->add_option("--max-new-shapes", o.max_new_shapes,
                  "Budget: greedy in all, clustered per region")
      ->capture_default_str();
  cmd->add_option("--residual-threshold", o.residual_threshold,
                  "Marker RMS (source units) under which a frame needs no shape")
      ->capture_default_str();
  cmd->add_option("--min-residual-fraction", o.min_residual_fraction,
                  "...or under this fraction of the source's own marker motion there")
      ->capture_default_str();
  cmd->add_option("--min-excursion-fraction", o.min_excursion_fraction,
                  "...or a flagged frame out of the target's range by at most this fraction of "
                  "its reach from the neutral (0: every flagged frame, the paper)")
      ->capture_default_str();
  cmd->add_option("--tps-lambda", o.tps.regularization, "TPS regularisation (0 interpolates)")
      ->capture_default_str();
  cmd->add_option("--l2", o.l2, "Bounded solve: L2 pull to zero, relative to mean diag(BᵀB)")
      ->capture_default_str();
  cmd->add_option("--temporal", o.temporal,
                  "Bounded solve: pull to the previous frame, relative to mean diag(BᵀB)")
      ->capture_default_str();
  cmd->add_option("--shared-region-fraction", o.shared_region_fraction,
                  "A shape belongs to each region with at least this share of its peak energy")
      ->capture_default_str();
  cmd->add_option("--shell-ks", o.shell.ks, "Linear shell stretch stiffness")
      ->capture_default_str();
  cmd->add_option("--shell-kb", o.shell.kb, "Linear shell bend stiffness")->capture_default_str();
  cmd->add_option("--dense-border-rings", o.dense_border_rings,
                  "Dense mode: rings at a region's border left to the shell")
      ->capture_default_str();
  cmd->add_flag("!--marker-fit", o.dense_fit,
                "Dense mode: solve the final weights at the markers, not on the whole surface");
  cmd->add_option("--dense-marker-slack", o.dense_marker_slack,
                  "Dense fit: per frame, marker RMS at most this fraction above the marker fit's "
                  "(inf: no limit)")
      ->capture_default_str();
  cmd->add_option("--shape-prefix", o.shape_prefix, "Name prefix of the new shapes")
      ->capture_default_str();
  cmd->add_option("--neutral-frame", o.neutral_frame,
                  "Marker-only source: frame index taken as the neutral")
      ->capture_default_str();
  cmd->add_option("--neutral-capture", args->neutral_capture,
                  "Marker-only source: a separate neutral capture (.csv / .trc; first frame)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--stable-markers", args->stable_markers,
                  "Marker-only source: markers for the rigid head-motion fit (comma separated)")
      ->delimiter(',');
  cmd->add_flag("--quiet", args->quiet, "Print nothing on success");
  cmd->callback([args] { run_retarget(*args); });
}

}  // namespace fg::cli
