// What `retarget` produced, on disk and on a terminal: the JSON error report, the output folder
// (augmented rig, weights, report) and a short before/after table.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "core/retarget.hpp"

namespace fg {

// What each stage (or graph node) of the run cost, for the report: wall milliseconds and the bytes
// of what it produced, by name.
struct RetargetCosts {
  std::vector<std::pair<std::string, double>> timings_ms;
  std::vector<std::pair<std::string, std::size_t>> output_bytes;
};

// The error report as JSON text: options, summary (marker RMS and, with truth, surface RMS —
// mean and worst frame — before and after), the choice between two retargets if one was made
// (candidates with their mean held-out marker RMS, and the one kept), per region the PCA figures
// and problematic frames with the axes that flagged them, the added shapes, per-frame errors and
// timings_ms: `costs`' when given (then output_bytes too), else the result's own stage timings.
std::string retarget_report_json(const RetargetResult& result, const RetargetOptions& options,
                                 const RetargetCosts* costs = nullptr);

// Writes into `out` (created if missing), every file atomically:
//   rig/neutral.obj, rig/shapes/NAME.obj   the augmented target rig, one OBJ per shape
//   rig.glb                                 the same rig with the final weights as an animation
//   weights.csv, weights_base.csv           final weights (augmented rig), base weights
//   report.json                             retarget_report_json
// `fps` sets the glTF animation's key times.
void write_retarget_outputs(const std::filesystem::path& out, const RetargetResult& result,
                            const RetargetOptions& options, double fps);

// A few lines for the terminal: base vs supplemental marker RMS (mean / worst frame), the mean
// held-out marker RMS (the estimate without ground truth), surface RMS
// against the truth when the case has it, problematic frames and shapes added.
std::string retarget_summary_table(const RetargetResult& result);

}  // namespace fg
