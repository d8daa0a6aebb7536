// The port names of the face nodes, one spelling for each node's declaration and its compute();
// presets wire the nodes by these names, so they never change.
#pragma once

namespace fg::nodes::port {

inline constexpr const char* animation = "animation";
inline constexpr const char* base_weights = "base_weights";
inline constexpr const char* deformed = "deformed";
inline constexpr const char* dense = "dense";
inline constexpr const char* frames = "frames";
inline constexpr const char* markers = "markers";
inline constexpr const char* mesh = "mesh";
inline constexpr const char* neutral_capture = "neutral_capture";
inline constexpr const char* path = "path";
inline constexpr const char* report = "report";
inline constexpr const char* rig = "rig";
inline constexpr const char* source = "source";
inline constexpr const char* source_neutral = "source_neutral";
inline constexpr const char* spaces = "spaces";
inline constexpr const char* supplement = "supplement";
inline constexpr const char* target = "target";
inline constexpr const char* truth = "truth";
inline constexpr const char* truth_frames = "truth_frames";
inline constexpr const char* warp = "warp";
inline constexpr const char* weights = "weights";

}  // namespace fg::nodes::port
