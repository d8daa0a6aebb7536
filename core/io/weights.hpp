// Weights CSV (a `frame` column, then one column per shape name) and blendshape captures such as
// Apple ARKit / Live Link Face CSVs, mapped onto a rig's shape names by rule or by a mapping file.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "core/weights.hpp"

namespace fg {

// Reads a weights CSV. Throws InputError naming the file and line on a missing `frame` column,
// a row with the wrong number of fields, a non-numeric or non-finite value.
Weights read_weights_csv(const std::filesystem::path& path);

// Writes with the shortest exact digits (at most max_digits10), atomically.
void write_weights_csv(const std::filesystem::path& path, const Weights& weights);

// A capture CSV: frame numbers from a `frame` or `frame_number` column, the rate from an `fps`
// column when there is one, and every other column a weight (capture metadata `sub_frame`,
// `timecode` and `blendshapecount`, any case, are dropped).
struct Capture {
  Weights weights;   // the capture's own column names (e.g. "MouthSmileLeft")
  double fps = 0.0;  // 0 when the file does not say
};
Capture read_capture_csv(const std::filesystem::path& path);

// The ARKit naming rule: lower-case the first letter and turn a Left/Right suffix into _L/_R
// ("MouthSmileLeft" → "mouthSmile_L", "JawOpen" → "jawOpen").
std::string arkit_rule_name(const std::string& arkit_name);

// Capture column → rig shape names (several when one column drives both halves; none to ignore
// the column on purpose).
using NameMapping = std::vector<std::pair<std::string, std::vector<std::string>>>;

// A mapping file: CSV lines "from,to" (an optional "from,to" header; "to" may be empty to ignore
// a column; a repeated "from" adds targets) or JSON, either {"From": "to"} / {"From": ["a", "b"]}
// or [{"from": "From", "to": "to"}, ...]. Throws InputError naming the file (and line).
NameMapping read_name_mapping(const std::filesystem::path& path);

struct MappedWeights {
  Weights weights;                            // one column per rig shape, in the rig's order
  std::vector<std::string> unmapped_columns;  // capture columns that drive no rig shape
  std::vector<std::string> undriven_shapes;   // rig shapes no column drives (their weight is 0)
};

// Maps `capture` onto `rig_shapes`. A column listed in `mapping` goes where it says (to shapes
// the rig has); any other column by rule: the name with its first letter lower-cased if the rig
// has it ("JawLeft" → "jawLeft": a direction, not a side), else arkit_rule_name, else both
// its _L and _R halves if the rig has them (BrowInnerUp, CheekPuff), else the column's own name
// if the rig has it, else it is reported in unmapped_columns. Throws InputError naming `context`
// if two columns drive the same shape.
MappedWeights map_weights_to_rig(const Weights& capture, const std::vector<std::string>& rig_shapes,
                                 const NameMapping& mapping, const std::string& context);

// The 52 ARKit blendshape channels in Apple's order, as the shared capture and Live Link Face
// write them ("EyeBlinkLeft" … "TongueOut").
const std::vector<std::string>& arkit_channel_names();

struct ArkitWeights {
  Weights weights;  // #F×52: arkit_channel_names(), in that order
  // Channels that drive both halves of a pair read forward (BrowInnerUp, CheekPuff): they carry
  // the mean of the _L and _R weights, the one value closest to both in the least-squares sense.
  std::vector<std::string> merged_channels;
  std::vector<std::string> undriven_channels;  // no shape of `w` maps to them: written as 0
  std::vector<std::string> uncarried_shapes;   // shapes of `w` no channel carries (supplemental)
};

// map_weights_to_rig's naming rule run in reverse: each ARKit channel takes the weight of the
// shape (or the mean of the _L/_R pair) the rule would send it to among w's shape names.
ArkitWeights weights_to_arkit(const Weights& w);

// Writes `w` (any shape names, mapped by weights_to_arkit) atomically in the layout of the shared
// ARKit capture, which read_capture_csv reads: frame_number, sub_frame (0), fps, the 52 channels,
// then head and eye yaw/pitch/roll (0: facegraph retargets expressions, not pose). Returns what
// the mapping merged and lost. Throws InputError naming `path` on non-finite weights, frame
// numbers or names that do not match W, or a non-positive fps.
ArkitWeights write_arkit_csv(const std::filesystem::path& path, const Weights& w, double fps);

}  // namespace fg
