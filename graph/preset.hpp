// Presets: graphs as human-diffable JSON.
//
//   { "format_version": 1,
//     "nodes": [ { "name": "S", "type": "Scale", "type_version": 2, "enabled": false,
//                  "params": { "factor": 3.0 } },
//                { "name": "G", "type": "Group", "type_version": 1, "params": {...},
//                  "graph": { ...a nested preset... } },
//                { "name": "R", "type": "Reference", "type_version": 1,
//                  "reference": "sub.json", "params": {...} } ],
//     "wires": [ { "from": "C.out", "to": "S.in" } ],
//     "exposed": { "gain": "S.factor" },
//     "ui": { "output_folder": "renders", "positions": { "S": [120.0, 40.0] } } }
//
// The "ui" block is the editor's: node positions and its settings by name (strings, e.g. the
// document's output folder; Graph::ui_setting); loading ignores what is malformed there.
//
// Saving writes every parameter in declaration order, nodes in creation order and wires by
// target, so save -> load -> save is byte-identical. Loading an older type version runs the
// registered upgraders; unknown types, newer versions, unknown parameters and malformed JSON
// throw PresetError naming the node (or file:line:column). Loading never evaluates anything.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "graph/graph.hpp"

namespace fg::graph {

class Registry;

inline constexpr int kPresetFormatVersion = 1;

// Bounds on what loading a preset may take, so a hostile preset fails fast with a message
// instead of exhausting the stack or memory: the file's size, its JSON nesting (a Group nests
// about 4 levels), the references one load expands in all and the depth of a reference chain.
inline constexpr std::uintmax_t kMaxPresetBytes = 16u << 20;
inline constexpr int kMaxPresetDepth = 256;
inline constexpr int kMaxReferences = 1000;
inline constexpr size_t kMaxReferenceDepth = 32;

std::string save_preset(const Graph& graph);
// Written atomically (temporary file, then rename).
void save_preset_file(const Graph& graph, const std::string& path);

// `source` names the text in messages (usually the file). Reference paths and Path parameters
// resolve against `base_dir`.
std::unique_ptr<Graph> load_preset(const Registry& registry, std::string_view text,
                                   const std::string& source = "<preset>",
                                   const std::string& base_dir = "");
std::unique_ptr<Graph> load_preset_file(const Registry& registry, const std::string& path);

// Called with the absolute path of every preset a Reference node would load, before it is
// opened; throwing refuses it (the message joins the PresetError). The headless runner confines
// references to the preset's folder this way.
using ReferenceGuard = std::function<void(const std::string& path)>;
std::unique_ptr<Graph> load_preset_file(const Registry& registry, const std::string& path,
                                        const ReferenceGuard& guard);

// A Reference node for the preset at `path` (relative to base_dir unless absolute).
std::unique_ptr<Node> make_reference_node(const Registry& registry, const std::string& path,
                                          const std::string& base_dir = "");

}  // namespace fg::graph
