// A source animation: F frames of full mesh positions, or of marker positions only (mocap).
#pragma once

#include <string>
#include <vector>

#include "core/mesh.hpp"

namespace fg {

// A gap of a mocap marker (occluded in frames first..last, frame numbers) filled by the reader.
struct MarkerGapFill {
  std::string marker;
  int first_frame = 0, last_frame = 0;
  // "linear" (between the recorded frames around it), "hold" (at an end), or "dropped" (longer
  // than the reader's max_gap: positions are placeholders, and the solves leave the marker out
  // of these frames)
  std::string method;
};

struct Animation {
  enum class Kind { FullMesh, MarkersOnly };

  Kind kind = Kind::FullMesh;
  double fps = 30.0;
  std::vector<int> frame_numbers;         // #F, increasing (as in the file names / the time column)
  std::vector<Positions> frames;          // #F, each #V×3 (FullMesh) or #M×3 (MarkersOnly)
  std::vector<std::string> marker_names;  // MarkersOnly: #M names, the row order of each frame
  std::vector<MarkerGapFill> gap_fills;   // MarkersOnly: what the reader filled, by marker

  int num_frames() const { return static_cast<int>(frames.size()); }
  // Rows per frame (0 when there are no frames).
  int points_per_frame() const { return frames.empty() ? 0 : static_cast<int>(frames[0].rows()); }
  // Row of marker `name` in a MarkersOnly frame, or -1.
  int find_marker(const std::string& name) const;

  // Throws InputError naming `context` if there are no frames, frame counts disagree, frames have
  // different row counts, frame numbers are not increasing, fps ≤ 0, or a value is NaN/inf.
  void validate(const std::string& context) const;
};

}  // namespace fg
