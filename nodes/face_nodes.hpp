// The built-in face node types (docs/design.md, "The pipeline of the paper, as nodes"):
// each a thin screen over core/ (core/retarget_stages.hpp runs the same stages as retarget()).
#pragma once

#include "graph/registry.hpp"

namespace fg::nodes {

// Node type names, for code that builds graphs.
inline constexpr const char* kLoadMesh = "Load Mesh";
inline constexpr const char* kLoadRig = "Load Rig";
inline constexpr const char* kLoadAnimation = "Load Animation";
inline constexpr const char* kOpenSequence = "Open Sequence";
inline constexpr const char* kLoadMarkers = "Load Markers";
inline constexpr const char* kTpsMatch = "TPS Match";
inline constexpr const char* kPcaCompare = "PCA Compare";
inline constexpr const char* kNnlsSolve = "NNLS Solve";
inline constexpr const char* kShellSculpt = "Shell Sculpt";
inline constexpr const char* kApplyWeights = "Apply Weights";
inline constexpr const char* kErrorReport = "Error Report";
inline constexpr const char* kStabiliseHead = "Stabilise Head";
inline constexpr const char* kChooseRetarget = "Choose Retarget";
inline constexpr const char* kSubdivide = "Subdivide";
inline constexpr const char* kExport = "Export";

// The face wire types and every node type above: the built-in plugin.
void register_face_nodes(graph::Registry& registry);

// The registry the tools share (CLI, editor, Python module): every built-in face node type, then
// the plugins on FACEGRAPH_PLUGIN_PATH (a plugin that fails to load is reported on stderr and
// skipped). Made on first use; lives until the program ends.
const graph::Registry& face_registry();

// Per file (nodes/*_nodes.cpp).
void register_load_nodes(graph::Registry& registry);
void register_retarget_nodes(graph::Registry& registry);
void register_output_nodes(graph::Registry& registry);

}  // namespace fg::nodes

#include <optional>
#include <string>

namespace fg::nodes {

// A frame-number range "A-B" (inclusive), "A-", "-B", "A", or "" for every frame. Throws
// InputError naming `parameter` on anything else or A > B.
struct FrameRange {
  std::optional<int> first, last;
  bool contains(int frame) const {
    return (!first || frame >= *first) && (!last || frame <= *last);
  }
};
FrameRange parse_frame_range(const std::string& text, const std::string& parameter);

}  // namespace fg::nodes
