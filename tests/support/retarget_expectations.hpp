// Assertions shared by the retarget tests (synthetic cases in tests/core, the procedural sample
// in tests/samples).
#pragma once

#include <gtest/gtest.h>

#include <vector>

#include "core/retarget.hpp"

namespace fg::testing {

// Indices of the frames some region flagged as problematic.
inline std::vector<int> flagged_frames(const RetargetResult& r) {
  std::vector<int> out;
  for (size_t f = 0; f < r.frames.size(); ++f)
    if (!r.frames[f].problematic_regions.empty()) out.push_back(static_cast<int>(f));
  return out;
}

// No frame's marker RMS (and surface RMS against the truth, when `surface`) is more than 5%
// above the base method's.
inline void expect_no_frame_worse(const RetargetResult& r, bool surface) {
  for (const FrameReport& fr : r.frames) {
    EXPECT_LE(fr.marker_final.rms, 1.05 * fr.marker_base.rms + 1e-9)
        << "marker RMS of frame " << fr.frame_number;
    if (surface) {
      EXPECT_LE(fr.surface_final->rms, 1.05 * fr.surface_base->rms + 1e-9)
          << "surface RMS of frame " << fr.frame_number;
    }
  }
}

}  // namespace fg::testing
