// A retargeting case on disk (docs/design.md, "Files of a retargeting case"):
//   case/source/neutral.obj           source rest pose (absent for marker-only mocap)
//   case/source/frames/frame_0001.obj source animation as an OBJ sequence
//                                     (or source/animation.glb, or source/markers.csv / .trc)
//   case/target/neutral.obj           target rest pose
//   case/target/shapes/NAME.obj       one full mesh per blendshape (delta = shape − neutral)
//   case/target/rig.json              the rig description: per-shape limits, gains, exclusive
//                                     and symmetry relations (optional; core/rig_description.hpp)
//   case/regions.json                 per-vertex regions of the target (optional)
//   case/markers.json                 source ↔ target correspondences with regions
//   case/truth/frame_0001.obj         ground-truth target frames, when known
#pragma once

#include <filesystem>
#include <optional>

#include "core/retarget_case.hpp"

namespace fg {

// The source animation of the case folder `dir`: source/frames, source/animation.glb|.gltf or
// source/markers.csv|.trc. Throws InputError when there is none, or more than one.
std::filesystem::path case_source_animation(const std::filesystem::path& dir);

// The frame rate case.json gives, if the folder has one. Throws InputError naming a malformed file.
std::optional<double> read_case_fps(const std::filesystem::path& dir);

// Reads a case folder laid out as above (exactly one source animation form; fps from case.json,
// else the glTF/mocap file, else 30). Throws InputError naming the offending file.
RetargetCase read_case(const std::filesystem::path& dir);

// Writes a case folder laid out as above (an OBJ sequence, or markers.csv for mocap), every file
// atomically, plus case.json {"fps": ...}. Frames, shapes and source forms of an older case in the
// same folder that this one does not have are removed, so read_case sees exactly this case.
void write_case(const std::filesystem::path& dir, const RetargetCase& c);

}  // namespace fg
