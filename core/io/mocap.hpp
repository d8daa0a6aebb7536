// Marker motion capture: MarkersOnly animations from CSV or TRC files.
//   CSV  header "time,NAME_x,NAME_y,NAME_z,..." (an optional "frame" column gives the frame
//        numbers; without it they are 1 + round((t − t0) · fps))
//   TRC  the standard PathFileType 4 (X/Y/Z) tab-separated layout: a 3-line header block
//        (DataRate ... Units ...), the Frame# / Time / marker-name row, the X1 Y1 Z1 row, data.
#pragma once

#include <filesystem>
#include <optional>

#include "core/animation.hpp"

namespace fg {

// Gaps (a marker occluded: its fields empty) are filled up to `max_gap` frames (frame numbers,
// first to last missing): between two recorded frames by linear interpolation in frame number,
// at the start or end of the take by holding the nearest recorded position. Each fill is listed
// in Animation::gap_fills. A longer gap is filled the same way but listed as "dropped": the
// retarget leaves that marker out of those frames' solves. A marker never recorded is an error.
inline constexpr int kDefaultMaxMarkerGap = 10;

// fps: `fps` if given, else from the frame and time columns, else from the median time spacing.
// Throws InputError naming the file and line on a missing time column, a marker without all of
// _x/_y/_z, two markers whose names are equal or differ only in case, a row with the wrong field
// count, a non-numeric value, a marker without any recorded frame, or times that do not increase.
Animation read_marker_csv(const std::filesystem::path& path, std::optional<double> fps = {},
                          int max_gap = kDefaultMaxMarkerGap);

// fps from the header's DataRate. Same errors as read_marker_csv; a row may end early at
// trailing gaps.
Animation read_marker_trc(const std::filesystem::path& path, int max_gap = kDefaultMaxMarkerGap);

// By extension: .csv or .trc.
Animation read_mocap(const std::filesystem::path& path, int max_gap = kDefaultMaxMarkerGap);

// Writes "frame,time,NAME_x,NAME_y,NAME_z,..." (time = frame / fps), exactly, atomically.
void write_marker_csv(const std::filesystem::path& path, const Animation& markers);

}  // namespace fg
