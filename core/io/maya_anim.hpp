// Maya .anim curve files (animImportExport) for a blendShape node's weights.
#pragma once

#include <filesystem>
#include <string>

#include "core/weights.hpp"

namespace fg {

struct MayaAnimOptions {
  double fps = 30.0;                 // the file's timeUnit
  std::string node = "blendShape1";  // the blendShape node whose weights the curves key
};

// Writes one animCurve per shape of `w` ("anim weight.NAME NAME NODE 0 0 k;"), a linear key per
// frame (frame number, weight), atomically. Maya's named rates (game 15, film 24, pal 25, ntsc
// 30, show 48, palf 50, ntscf 60) and its "<n>fps" units keep frame numbers as key times; any
// other rate is written in millisec (frame / fps · 1000). Throws InputError naming `path` on
// keyframes check_keyframes refuses, a non-positive fps, or a node or shape name that is not a
// Maya name ([A-Za-z_][A-Za-z0-9_]*).
void write_maya_anim(const std::filesystem::path& path, const Weights& w,
                     const MayaAnimOptions& options = {});

}  // namespace fg
